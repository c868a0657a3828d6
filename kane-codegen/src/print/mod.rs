//! Closed forms for people: a model's equations as a short program of named quantities, in
//! plain text (snapshots, consoles, generated docs) or as Markdown with LaTeX.
//!
//! The names are the paper's (`A_1_1`, `e_1` for `A' u_I + B'`, `FL_1` for `F - L`, `d_1` for a
//! determinant), the user's ([`Equations::intermediates`]), an output's own label where
//! another output builds on it (`u1'` in `F^c`), and `s_1, s_2, ...` for any other
//! subexpression used more than once. A line that would still be longer than a reader can take
//! in is written by its first levels, with the size of what is left out.

mod formula;
mod program;
mod style;

use crate::equations::{Accelerations, Equations};
use crate::ir::NodeId;
pub(crate) use formula::remembering_ops;
use program::Line;
pub(crate) use program::{DOC_LINES, Program, Section, first_levels};
use std::fmt::Write as _;
pub(crate) use style::{Label, Style};

/// A model's closed forms, planned once and printed as text or Markdown.
///
/// ```
/// use kane_codegen::{Accelerations, ClosedForms, Equations, Graph, Var, VarKind};
/// let mut g = Graph::new();
/// let (x, v, k) = (Var { kind: VarKind::Coordinate, index: 0 }, Var { kind: VarKind::Speed, index: 0 },
///     Var { kind: VarKind::Parameter, index: 0 });
/// g.name_var(x, "x");
/// g.name_var(v, "v");
/// g.name_var(k, "omega");
/// let (xn, vn, kn) = (g.var(x), g.var(v), g.var(k));
/// let acc = g.mul([kn, kn, xn]);
/// let acc = g.neg(acc);
/// let eqs = Equations {
///     name: "oscillator".into(), title: "x'' = -omega^2 x".into(),
///     coordinates: vec!["x".into()], speeds: vec!["v".into()], n_independent: 1,
///     parameters: vec!["omega".into()], inputs: vec![], graph: g,
///     q_dot: vec![vn], u_dot: Accelerations::Explicit(vec![acc]), u_dot_corrected: None,
///     constraint_forces: None, constraint_matrix: vec![], constraint_offset: vec![], intermediates: vec![],
///     patterns: vec![], residual_position: vec![], residual_velocity: vec![],
///     linearization: None, energy: None, unit_norm: vec![], frames: vec![], outputs: vec![], contacts: None,
/// };
/// let forms = ClosedForms::of(&eqs);
/// assert!(forms.text().contains("  v' = -omega^2*x"));
/// assert!(forms.markdown().contains(r"\dot{v} &= -\omega^{2} \, x"));
/// ```
pub struct ClosedForms<'e> {
    eqs: &'e Equations,
    program: Program<'e>,
}

impl<'e> ClosedForms<'e> {
    /// Plan the printed forms of `eqs`: the kinematic equations, `A` and `B`, `u'`, the
    /// constraint forces and the constraint residuals.
    pub fn of(eqs: &'e Equations) -> Self {
        let (n, p) = (eqs.speeds.len(), eqs.n_independent);
        let name = |s: String| Label::Name(s);
        let entries = |prefix: &str, nodes: &[NodeId]| -> Vec<(Label, NodeId)> {
            nodes.iter().enumerate().map(|(i, id)| (name(format!("{prefix}_{}", i + 1)), *id)).collect()
        };
        let mut sections = vec![Section {
            title: "kinematic equations q' = C u + D".into(),
            outputs: eqs.coordinates.iter().cloned().map(Label::Rate).zip(eqs.q_dot.iter().copied()).collect(),
        }];
        if n > p {
            let mut outputs: Vec<(Label, NodeId)> = eqs
                .constraint_matrix
                .iter()
                .enumerate()
                .map(|(k, id)| (name(format!("A_{}_{}", k / p.max(1) + 1, k % p.max(1) + 1)), *id))
                .collect();
            outputs.extend(entries("B", &eqs.constraint_offset));
            sections.push(Section { title: "constraints u_D = A u_I + B".into(), outputs });
        }
        sections.push(match &eqs.u_dot {
            Accelerations::Explicit(roots) => Section {
                title: "accelerations u'".into(),
                outputs: eqs.speeds.iter().cloned().map(Label::Rate).zip(roots.iter().copied()).collect(),
            },
            Accelerations::Linear { t, rhs } => {
                let mut outputs: Vec<(Label, NodeId)> = t
                    .iter()
                    .enumerate()
                    .filter(|(k, id)| (n > p || k % n >= k / n) && !is_zero(eqs, **id))
                    .map(|(k, id)| (name(format!("T_{}_{}", k / n + 1, k % n + 1)), *id))
                    .collect();
                outputs.extend(entries("rhs", rhs));
                let title = if n > p {
                    "accelerations: T u' = rhs"
                } else {
                    "accelerations: T u' = rhs (T symmetric: its upper triangle)"
                };
                Section { title: title.into(), outputs }
            }
        });
        if let Some(fc) = &eqs.constraint_forces {
            sections.push(Section {
                title: "constraint forces F^c = -F + Q u' + L (Eq. 96)".into(),
                outputs: eqs.speeds.iter().cloned().map(Label::Force).zip(fc.iter().copied()).collect(),
            });
        }
        let residuals = |plain: &str, latex: &str, nodes: &[NodeId]| -> Vec<(Label, NodeId)> {
            let label = |i| Label::Entry { plain: format!("{plain}_{i}"), latex: format!("{latex}_{{{i}}}") };
            nodes.iter().enumerate().map(|(i, id)| (label(i + 1), *id)).collect()
        };
        if !eqs.residual_position.is_empty() {
            sections.push(Section {
                title: "configuration constraints f(q, t) = 0".into(),
                outputs: residuals("residual_position", "f", &eqs.residual_position),
            });
        }
        if !eqs.residual_velocity.is_empty() {
            sections.push(Section {
                title: "velocity residuals u_D - A u_I - B".into(),
                outputs: residuals("residual_velocity", "(u_D - A u_I - B)", &eqs.residual_velocity),
            });
        }
        ClosedForms { eqs, program: Program::new(&eqs.graph, &eqs.intermediates, sections) }
    }

    /// Plain text: a summary of sizes and coupling, then each section's lines, indented.
    pub fn text(&self) -> String {
        let mut s = String::new();
        writeln!(s, "{}: {}", self.eqs.name, self.eqs.title).unwrap();
        s.push_str(&self.summary());
        for pattern in &self.eqs.patterns {
            writeln!(s, "{} (x: an entry that can be nonzero):", pattern.matrix).unwrap();
            for (i, row) in pattern.nonzero.iter().enumerate() {
                let cells: Vec<&str> = row.iter().map(|&b| if b { "x" } else { "." }).collect();
                writeln!(s, "  {:>w$} | {}", self.speed(i), cells.join(" "), w = self.speed_width()).unwrap();
            }
        }
        for (title, lines) in &self.program.sections {
            writeln!(s, "\n{title}").unwrap();
            for line in self.shown(lines) {
                writeln!(s, "  {}", self.line(line, Style::Plain)).unwrap();
            }
        }
        if self.program.large() {
            writeln!(s, "\nnamed quantities (operations):").unwrap();
            for l in wrapped(&self.named_sizes(), 96) {
                writeln!(s, "  {l}").unwrap();
            }
        }
        s
    }

    /// The lines a printed form shows: all of them, or for a large program only the outputs
    /// (over the names, by their first levels where long) and, in [`ClosedForms::named_sizes`],
    /// the size of every named quantity.
    fn shown<'a>(&self, lines: &'a [Line]) -> impl Iterator<Item = &'a Line> {
        let all = !self.program.large();
        lines.iter().filter(move |l| all || l.output)
    }

    /// `name (ops)` for every named quantity that is not an output, in definition order.
    fn named_sizes(&self) -> Vec<String> {
        let defs = self.program.sections.iter().flat_map(|s| &s.1).filter(|l| l.definition && !l.output);
        defs.map(|l| format!("{} ({})", Style::Plain.label(&l.label), self.program.ops(l))).collect()
    }

    /// Markdown with LaTeX math (`$$ ... $$`, one `aligned` block per section), for pages
    /// people read next to a paper.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        writeln!(s, "# `{}`\n\n{}\n", self.eqs.name, self.eqs.title).unwrap();
        for l in self.summary().lines() {
            writeln!(s, "- {l}").unwrap();
        }
        for pattern in &self.eqs.patterns {
            let w = pattern.nonzero.len();
            writeln!(s, "\nEntries of ${}$ that can be nonzero:\n", tex_matrix_name(&pattern.matrix)).unwrap();
            let head: Vec<String> = (0..w).map(|j| format!("`{}`", self.speed(j))).collect();
            writeln!(s, "| | {} |\n|---|{}", head.join(" | "), "---|".repeat(w)).unwrap();
            for (i, row) in pattern.nonzero.iter().enumerate() {
                let cells: Vec<&str> = row.iter().map(|&b| if b { "×" } else { " " }).collect();
                writeln!(s, "| `{}` | {} |", self.speed(i), cells.join(" | ")).unwrap();
            }
        }
        for (title, lines) in &self.program.sections {
            writeln!(s, "\n## {}\n\n$$\n\\begin{{aligned}}", capitalized(title)).unwrap();
            let body: Vec<String> = self.shown(lines).map(|l| self.line(l, Style::Latex)).collect();
            writeln!(s, "{}\n\\end{{aligned}}\n$$", body.join(" \\\\\n")).unwrap();
        }
        if self.program.large() {
            writeln!(s, "\n## Named quantities (operations)\n").unwrap();
            let named: Vec<String> = self.named_sizes().iter().map(|n| format!("`{n}`")).collect();
            writeln!(s, "{}", named.join(", ")).unwrap();
        }
        s
    }

    fn line(&self, line: &Line, style: Style) -> String {
        let (formula, elided) = self.program.formula(line, style);
        let eq = if style == Style::Latex { " &= " } else { " = " };
        let mut out = format!("{}{eq}{formula}", style.label(&line.label));
        if elided {
            let ops = self.program.ops(line);
            out.push_str(&if style == Style::Latex {
                format!(" \\quad ({ops}\\ \\mathrm{{ops}})")
            } else {
                format!("   ({ops} ops)")
            });
        }
        out
    }

    fn summary(&self) -> String {
        let e = self.eqs;
        let (n, p) = (e.speeds.len(), e.n_independent);
        let mut s = format!(
            "{}, {} ({p} independent), {}, {}\n",
            count(e.coordinates.len(), "coordinate"),
            count(n, "speed"),
            count(e.parameters.len(), "parameter"),
            count(e.inputs.len(), "input"),
        );
        if n > p || !e.residual_position.is_empty() {
            let (f, c) = (count(e.residual_position.len(), "configuration constraint"), count(n - p, "constraint"));
            writeln!(s, "{f}, {c} on the speeds").unwrap();
        }
        let linear = matches!(e.u_dot, Accelerations::Linear { .. });
        let how = if linear { "u' from T u' = rhs (solved numerically)" } else { "u' in closed form" };
        writeln!(s, "{how}; {} named quantities", self.program.n_names()).unwrap();
        s
    }

    fn speed(&self, i: usize) -> &str {
        &self.eqs.speeds[i]
    }

    fn speed_width(&self) -> usize {
        self.eqs.speeds.iter().map(|s| s.len()).max().unwrap_or(0)
    }
}

impl std::fmt::Display for ClosedForms<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text())
    }
}

fn is_zero(eqs: &Equations, id: NodeId) -> bool {
    matches!(eqs.graph.node(id), crate::ir::Node::Num(r) if r.num() == 0)
}

/// `items` joined by `, ` into lines of at most `width` characters.
fn wrapped(items: &[String], width: usize) -> Vec<String> {
    let mut lines: Vec<String> = vec![];
    for item in items {
        match lines.last_mut() {
            Some(l) if l.len() + 2 + item.len() <= width => {
                l.push_str(", ");
                l.push_str(item);
            }
            _ => lines.push(item.clone()),
        }
    }
    lines
}

/// `1 speed`, `2 speeds`.
fn count(k: usize, what: &str) -> String {
    if k == 1 { format!("1 {what}") } else { format!("{k} {what}s") }
}

fn capitalized(s: &str) -> String {
    let mut c = s.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}

fn tex_matrix_name(m: &str) -> String {
    m.replace("A2", "A_2").replace("^T", "^{T}")
}
