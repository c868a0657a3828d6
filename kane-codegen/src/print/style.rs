//! How printed forms are spelled: plain text for consoles and snapshots, or LaTeX for
//! Markdown pages.

use crate::rational::Rational;

/// Plain text or LaTeX.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Style {
    /// `a*x^2/b`, `u1'`, `sin(q)`.
    Plain,
    /// `\frac{a\,x^{2}}{b}`, `\dot{u}_{1}`, `\sin(q)`.
    Latex,
}

/// Names LaTeX writes as Greek letters (the capitals LaTeX has commands for).
const GREEK: [&str; 37] = [
    "alpha",
    "beta",
    "gamma",
    "delta",
    "epsilon",
    "varepsilon",
    "zeta",
    "eta",
    "theta",
    "vartheta",
    "iota",
    "kappa",
    "lambda",
    "mu",
    "nu",
    "xi",
    "pi",
    "rho",
    "sigma",
    "tau",
    "upsilon",
    "phi",
    "varphi",
    "chi",
    "psi",
    "omega",
    "Gamma",
    "Delta",
    "Theta",
    "Lambda",
    "Xi",
    "Pi",
    "Sigma",
    "Upsilon",
    "Phi",
    "Psi",
    "Omega",
];

/// What a printed line defines, or what a named node is called.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Label {
    /// A name: a variable, an intermediate (`A_1_1`, `e_1`), an entry (`residual_position_1`).
    Name(String),
    /// The time derivative of the named quantity (`u1'`).
    Rate(String),
    /// The generalized constraint force on the named speed (`F^c_u1`).
    Force(String),
    /// An entry spelled its own way in each style (`residual_position_1`, `f_{1}`).
    Entry {
        /// As plain text writes it.
        plain: String,
        /// As LaTeX writes it.
        latex: String,
    },
}

impl Style {
    /// A label as this style writes it.
    pub(crate) fn label(self, label: &Label) -> String {
        match (self, label) {
            (_, Label::Name(n)) => self.name(n),
            (_, Label::Rate(n)) => self.rate(n),
            (Style::Plain, Label::Force(n)) => format!("F^c_{n}"),
            (Style::Latex, Label::Force(n)) => format!("F^{{c}}_{{{}}}", latex_name(n)),
            (Style::Plain, Label::Entry { plain, .. }) => plain.clone(),
            (Style::Latex, Label::Entry { latex, .. }) => latex.clone(),
        }
    }

    /// A name of the model (a variable, an intermediate) as this style writes it.
    pub(crate) fn name(self, name: &str) -> String {
        match self {
            Style::Plain => name.to_string(),
            Style::Latex => latex_name(name),
        }
    }

    /// The time derivative of the quantity `name`.
    pub(crate) fn rate(self, name: &str) -> String {
        match self {
            Style::Plain => format!("{name}'"),
            Style::Latex => {
                let (base, sub) = split_name(name);
                format!("\\dot{{{}}}{}", latex_part(base), latex_sub(&sub))
            }
        }
    }

    /// A rational constant and its binding strength.
    pub(crate) fn number(self, r: Rational) -> (String, u8) {
        let prec = if r.is_negative() {
            3
        } else if r.is_integer() {
            4
        } else {
            2
        };
        match self {
            Style::Latex if !r.is_integer() => {
                let sign = if r.is_negative() { "-" } else { "" };
                (format!("{sign}\\frac{{{}}}{{{}}}", r.num().abs(), r.den()), prec.max(3))
            }
            _ => (r.to_string(), prec),
        }
    }

    pub(crate) fn times(self) -> &'static str {
        match self {
            Style::Plain => "*",
            Style::Latex => " \\, ",
        }
    }

    pub(crate) fn power(self, base: &str, exponent: &str) -> String {
        match self {
            Style::Plain if exponent.chars().all(|c| c.is_ascii_digit()) => format!("{base}^{exponent}"),
            Style::Plain => format!("{base}^({exponent})"),
            Style::Latex => format!("{base}^{{{exponent}}}"),
        }
    }

    pub(crate) fn quotient(self, a: (String, u8), b: (String, u8)) -> (String, u8) {
        match self {
            Style::Plain => (format!("{}/{}", super::formula::wrap(a, 2), super::formula::wrap(b, 3)), 2),
            Style::Latex => (format!("\\frac{{{}}}{{{}}}", a.0, b.0), 4),
        }
    }

    /// `c * body` for a positive `c` other than 1.
    pub(crate) fn scaled(self, c: Rational, body: (String, u8)) -> (String, u8) {
        let inner = if body.1 < 2 { format!("({})", body.0) } else { body.0 };
        match self {
            Style::Plain if c.is_integer() => (format!("{c}*{inner}"), 2),
            Style::Plain if c.num() == 1 => (format!("{inner}/{}", c.den()), 2),
            Style::Plain => (format!("({c})*{inner}"), 2),
            Style::Latex if c.is_integer() => (format!("{c} \\, {inner}"), 2),
            Style::Latex => (format!("\\frac{{{}}}{{{}}} \\, {inner}", c.num(), c.den()), 2),
        }
    }

    pub(crate) fn call(self, f: &str, arg: &str) -> String {
        match (self, f) {
            (Style::Plain, _) => format!("{f}({arg})"),
            (Style::Latex, "sqrt") => format!("\\sqrt{{{arg}}}"),
            (Style::Latex, "log") => format!("\\ln({arg})"),
            (Style::Latex, _) => format!("\\{f}({arg})"),
        }
    }

    /// A subexpression left out of a first-levels form.
    pub(crate) fn elided(self, ops: usize) -> String {
        match self {
            Style::Plain => format!("[{ops} ops]"),
            Style::Latex => format!("\\langle {ops}\\ \\mathrm{{ops}} \\rangle"),
        }
    }

    /// The terms of a sum left out of a first-levels form.
    pub(crate) fn more_terms(self, terms: usize, ops: usize) -> String {
        match self {
            Style::Plain => format!("[{terms} more terms, {ops} ops]"),
            Style::Latex => format!("\\langle {terms}\\ \\mathrm{{more\\ terms}},\\ {ops}\\ \\mathrm{{ops}} \\rangle"),
        }
    }
}

/// `theta1` → (`theta`, [`1`]); `A_1_2` → (`A`, [`1`, `2`]); `u_phi` → (`u`, [`phi`]).
fn split_name(name: &str) -> (&str, Vec<&str>) {
    let mut parts = name.split('_').filter(|p| !p.is_empty());
    let first = parts.next().unwrap_or(name);
    let mut sub: Vec<&str> = parts.collect();
    let digits = first.len() - first.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits > 0 && digits < first.len() {
        let (base, num) = first.split_at(first.len() - digits);
        sub.insert(0, num);
        return (base, sub);
    }
    (first, sub)
}

/// One part of a name: a Greek letter's command, a single letter, or upright text.
fn latex_part(part: &str) -> String {
    if part == "eps" {
        return "\\epsilon".into();
    }
    if GREEK.contains(&part) {
        return format!("\\{part}");
    }
    if part.chars().count() == 1 || part.chars().all(|c| c.is_ascii_digit()) {
        return part.into();
    }
    // `thetaR` → `\theta_{R}`: a Greek name with a capital tag.
    if let Some(g) = GREEK.iter().find(|g| part.starts_with(**g))
        && part[g.len()..].chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit())
    {
        return format!("\\{g}_{{{}}}", &part[g.len()..]);
    }
    format!("\\mathrm{{{}}}", part.replace('_', "\\_"))
}

fn latex_sub(sub: &[&str]) -> String {
    match sub {
        [] => String::new(),
        _ => format!("_{{{}}}", sub.iter().map(|p| latex_part(p)).collect::<Vec<_>>().join(",")),
    }
}

fn latex_name(name: &str) -> String {
    for (suffix, accent) in [("_ddot", "ddot"), ("_dot", "dot")] {
        if let Some(base) = name.strip_suffix(suffix) {
            let (base, sub) = split_name(base);
            return format!("\\{accent}{{{}}}{}", latex_part(base), latex_sub(&sub));
        }
    }
    let (base, sub) = split_name(name);
    format!("{}{}", latex_part(base), latex_sub(&sub))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn latex_names_read_as_the_paper_writes_them() {
        let cases = [
            ("theta1", "\\theta_{1}"),
            ("A_1_2", "A_{1,2}"),
            ("u_phi", "u_{\\phi}"),
            ("eps", "\\epsilon"),
            ("FL_3", "\\mathrm{FL}_{3}"),
            ("x0", "x_{0}"),
            ("Omega", "\\Omega"),
            ("tau_elbow", "\\tau_{\\mathrm{elbow}}"),
            ("m", "m"),
            ("alpha_dot", "\\dot{\\alpha}"),
            ("thetaR", "\\theta_{R}"),
            ("x_ddot", "\\ddot{x}"),
        ];
        for (name, tex) in cases {
            assert_eq!(latex_name(name), tex, "{name}");
        }
        assert_eq!(Style::Latex.rate("u1"), "\\dot{u}_{1}");
        assert_eq!(Style::Plain.rate("u1"), "u1'");
    }
}
