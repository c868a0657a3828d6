//! Lowering Symbolica expressions into kane-codegen's [`Graph`](kane_codegen::Graph).
//!
//! Each symbol maps to a variable of a generated function's arguments; sums, products, powers
//! and the elementary functions map to graph nodes, where structurally equal subexpressions of
//! all outputs become one node. Quotients are kept as quotients (`a / b`, one division) rather
//! than products with reciprocals.

use crate::error::{KaneError, Result};
use crate::kane::{Accelerations, KaneEquations, Solution};
use kane_codegen::{Equations, Func, Graph, NodeId, Rational, Var, VarKind};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomView, Symbol};
use symbolica::coefficient::CoefficientView;

struct Lowerer {
    graph: Graph,
    vars: HashMap<Symbol, Var>,
    /// Intermediates (named subexpressions of the compact closed form) already lowered.
    defs: HashMap<Symbol, NodeId>,
}

impl Lowerer {
    /// A lowerer that knows the model's symbols as the code generator's variables (with the
    /// constraint shifts when `corrected`).
    fn for_equations(eqs: &KaneEquations, corrected: bool) -> Lowerer {
        let s = &eqs.symbols;
        let mut l = Lowerer { graph: Graph::new(), vars: HashMap::new(), defs: HashMap::new() };
        let bind = |l: &mut Lowerer, sym: Symbol, kind: VarKind, index: usize, name: String| {
            let v = Var { kind, index };
            l.vars.insert(sym, v);
            l.graph.name_var(v, name);
        };
        bind(&mut l, s.time, VarKind::Time, 0, "t".into());
        for (i, (n, sym)) in s.coordinates.iter().enumerate() {
            bind(&mut l, *sym, VarKind::Coordinate, i, n.clone());
        }
        for (k, &i) in eqs.order.iter().enumerate() {
            let (n, sym) = &s.speeds[i];
            bind(&mut l, *sym, VarKind::Speed, k, n.clone());
            bind(&mut l, s.speed_rates[i], VarKind::Acceleration, k, format!("{n}_dot"));
        }
        for (i, (n, sym)) in s.parameters.iter().enumerate() {
            bind(&mut l, *sym, VarKind::Parameter, i, n.clone());
        }
        for (i, (n, sym)) in s.inputs.iter().enumerate() {
            bind(&mut l, *sym, VarKind::Input, i, n.clone());
        }
        if corrected {
            for k in 0..eqs.n_speeds() - eqs.n_independent {
                bind(&mut l, eqs.correction_symbol(k), VarKind::Correction, k, format!("shift_{k}"));
            }
        }
        l
    }

    fn rational(v: CoefficientView<'_>) -> Result<Rational> {
        match v {
            CoefficientView::Natural(n, d, 0, _) => {
                Rational::new(n as i128, d as i128).map_err(|e| KaneError::unsupported(format!("number {n}/{d}: {e}")))
            }
            CoefficientView::Natural(..) => Err(KaneError::unsupported("complex numbers in equations of motion")),
            CoefficientView::Float(..) => Err(KaneError::unsupported(
                "floating-point numbers in a model: write exact numbers (kane_sym::number(0.5), or 1/2) so literals stay exact",
            )),
            _ => Err(KaneError::unsupported("a coefficient too large for 64-bit numerator and denominator")),
        }
    }

    fn lower(&mut self, v: AtomView<'_>) -> Result<NodeId> {
        Ok(match v {
            AtomView::Num(n) => match n.get_coeff_view() {
                CoefficientView::Large(..) => {
                    let text = v.to_string();
                    let x = crate::exact::big_rational_to_f64(&text).ok_or_else(|| {
                        KaneError::unsupported(format!("the number {text} is outside the range of f64"))
                    })?;
                    self.graph.float(x)
                }
                c => {
                    let r = Self::rational(c)?;
                    self.graph.num(r)
                }
            },
            AtomView::Var(x) => {
                let s = x.get_symbol();
                if let Some(id) = self.defs.get(&s) {
                    return Ok(*id);
                }
                let var = self.vars.get(&s).ok_or_else(|| KaneError::UnknownSymbol {
                    symbol: s.get_name().to_string(),
                    context: "the equations of motion".into(),
                })?;
                self.graph.var(*var)
            }
            AtomView::Fun(f) => {
                let s = f.get_symbol();
                let func = if s == Symbol::SIN {
                    Func::Sin
                } else if s == Symbol::COS {
                    Func::Cos
                } else if s == Symbol::EXP {
                    Func::Exp
                } else if s == Symbol::LOG {
                    Func::Ln
                } else if s == Symbol::SQRT {
                    Func::Sqrt
                } else {
                    return Err(KaneError::unsupported(format!("function `{}` has no code generator", s.get_name())));
                };
                if f.get_nargs() != 1 {
                    return Err(KaneError::unsupported(format!("`{}` with {} arguments", s.get_name(), f.get_nargs())));
                }
                if matches!(func, Func::Sin | Func::Cos)
                    && let Some((sin, cos)) = self.angle_sum(f.get(0))?
                {
                    return Ok(if func == Func::Sin { sin } else { cos });
                }
                let a = self.lower(f.get(0))?;
                self.graph.call(func, a)
            }
            AtomView::Pow(p) => {
                let (b, e) = p.get_base_exp();
                let base = self.lower(b)?;
                match e {
                    AtomView::Num(n) => {
                        let r = Self::rational(n.get_coeff_view())?;
                        self.graph.pow_rational(base, r)
                    }
                    _ => return Err(KaneError::unsupported(format!("symbolic exponent in `{}`", p.as_view()))),
                }
            }
            AtomView::Mul(m) => {
                let (mut num, mut den) = (Vec::new(), Vec::new());
                for f in m.iter() {
                    if let AtomView::Pow(p) = f {
                        let (b, e) = p.get_base_exp();
                        if let AtomView::Num(n) = e {
                            let r = Self::rational(n.get_coeff_view())?;
                            if r.is_negative() {
                                let base = self.lower(b)?;
                                den.push(self.graph.pow_rational(base, r.abs()));
                                continue;
                            }
                        }
                    }
                    num.push(self.lower(f)?);
                }
                let top = self.graph.mul(num);
                if den.is_empty() {
                    top
                } else {
                    let bottom = self.graph.mul(den);
                    self.graph.div(top, bottom)
                }
            }
            AtomView::Add(a) => {
                let terms = a.iter().map(|t| self.lower(t)).collect::<Result<Vec<_>>>()?;
                self.graph.add(terms)
            }
        })
    }

    /// `(sin, cos)` of a sum of two or three angles `±x_k` by the angle-addition formulas, over
    /// the shared `sin x_k`, `cos x_k`: a chain's `cos(q_i - q_j)` for every pair costs two
    /// products and a sum instead of a libm call each (n(n+1) calls become 2n). `None` when
    /// `arg` is not such a sum.
    fn angle_sum(&mut self, arg: AtomView<'_>) -> Result<Option<(NodeId, NodeId)>> {
        let AtomView::Add(a) = arg else { return Ok(None) };
        if !(2..=3).contains(&a.get_nargs()) {
            return Ok(None);
        }
        let mut angles = Vec::new();
        for t in a.iter() {
            let (x, negated) = match t {
                AtomView::Var(_) => (t, false),
                AtomView::Mul(m) if m.get_nargs() == 2 => {
                    let (f0, f1) = (m.iter().next().expect("two factors"), m.iter().nth(1).expect("two factors"));
                    match (f0, f1) {
                        (AtomView::Var(_), AtomView::Num(n)) | (AtomView::Num(n), AtomView::Var(_))
                            if Self::rational(n.get_coeff_view())?
                                == Rational::new(-1, 1).expect("nonzero denominator") =>
                        {
                            (if matches!(f0, AtomView::Var(_)) { f0 } else { f1 }, true)
                        }
                        _ => return Ok(None),
                    }
                }
                _ => return Ok(None),
            };
            angles.push((self.lower(x)?, negated));
        }
        // Combine in the graph's canonical order, not Symbolica's term order (which is not
        // fixed by the expression alone), so the program's shape is a function of the math.
        angles.sort_by_key(|(x, negated)| (self.graph.key(*x), *negated));
        let mut terms = Vec::new();
        for (xn, negated) in angles {
            let (sin, cos) = (self.graph.call(Func::Sin, xn), self.graph.call(Func::Cos, xn));
            terms.push((if negated { self.graph.neg(sin) } else { sin }, cos));
        }
        let mut acc = terms[0];
        for &(s2, c2) in &terms[1..] {
            let (s1, c1) = acc;
            let (sc, cs, cc, ss) = (
                self.graph.mul([s1, c2]),
                self.graph.mul([c1, s2]),
                self.graph.mul([c1, c2]),
                self.graph.mul([s1, s2]),
            );
            let nss = self.graph.neg(ss);
            acc = (self.graph.add([sc, cs]), self.graph.add([cc, nss]));
        }
        Ok(Some(acc))
    }

    fn all(&mut self, xs: &[Atom]) -> Result<Vec<NodeId>> {
        xs.iter().map(|x| self.lower(x.as_view())).collect()
    }
}

/// The code generator's view of a solved model: everything derived and solved is lowered
/// (the constraint forces when [`crate::kane::Outputs::constraint_forces`] asked for them, the
/// energies when the model has them), nothing else.
pub fn lower(eqs: &KaneEquations, sol: &Solution) -> Result<Equations> {
    lower_all(eqs, sol, &[], &[])
}

/// [`lower()`], with the joint-space functions `outputs` as well, over the kinematic frames
/// `frame_names` (empty when no kinematic function is wanted).
pub(crate) fn lower_all(
    eqs: &KaneEquations,
    sol: &Solution,
    outputs: &[crate::joint_space::Entries<Atom>],
    frame_names: &[String],
) -> Result<Equations> {
    let with_constraint_forces = !sol.constraint_forces.is_empty();
    let with_energy = eqs.energy.is_some();
    crate::error::guarded("lowering to the code generator's graph", || {
        lower_guarded(eqs, sol, with_constraint_forces, with_energy, outputs, frame_names)
    })
}

fn lower_guarded(
    eqs: &KaneEquations,
    sol: &Solution,
    with_constraint_forces: bool,
    with_energy: bool,
    outputs: &[crate::joint_space::Entries<Atom>],
    frame_names: &[String],
) -> Result<Equations> {
    let s = &eqs.symbols;
    let mut l = Lowerer::for_equations(eqs, sol.corrected);
    let q_dot = l.all(&eqs.q_dot)?;
    let mut u_dot_corrected = None;
    let mut intermediates = Vec::new();
    let (u_dot, constraint_forces) = match (&sol.compact, &sol.u_dot) {
        (Some(c), _) => {
            for (label, sym, def) in &c.defs {
                let id = l.lower(def.as_view())?;
                l.defs.insert(*sym, id);
                intermediates.push((label.clone(), id));
            }
            let fc = if with_constraint_forces { Some(l.all(&c.constraint_forces)?) } else { None };
            if let Some(x) = &c.u_dot_corrected {
                u_dot_corrected = Some(kane_codegen::Corrected::Explicit(l.all(x)?));
            }
            (kane_codegen::Accelerations::Explicit(l.all(&c.u_dot)?), fc)
        }
        (None, Accelerations::Explicit(x)) => {
            let fc = if with_constraint_forces { Some(l.all(&sol.constraint_forces)?) } else { None };
            (kane_codegen::Accelerations::Explicit(l.all(x)?), fc)
        }
        (None, Accelerations::Linear { t, rhs }) => {
            let flat: Vec<Atom> = t.iter().flatten().cloned().collect();
            let fc = if with_constraint_forces { Some(l.all(&sol.constraint_forces)?) } else { None };
            if sol.corrected {
                u_dot_corrected = Some(kane_codegen::Corrected::ShiftedRhs);
            }
            (kane_codegen::Accelerations::Linear { t: l.all(&flat)?, rhs: l.all(rhs)? }, fc)
        }
    };
    // `A` over the closed form's names where it has them (one node for the code and the
    // printed forms), else as derived.
    let a_flat: Vec<Atom> = match &sol.compact {
        Some(c) => c.a.clone(),
        None => eqs.a.concat(),
    };
    let constraint_matrix = l.all(&a_flat)?;
    let constraint_offset = l.all(&eqs.b)?;
    let residual_position = l.all(&eqs.position_residuals)?;
    let residual_velocity = l.all(&eqs.velocity_residuals)?;
    let outputs = outputs
        .iter()
        .map(|e| {
            let atoms = l.all(&e.atoms)?;
            Ok(crate::joint_space::output(&mut l.graph, &e.with(atoms), &q_dot, eqs.n_speeds()))
        })
        .collect::<Result<Vec<_>>>()?;
    let energy = match &eqs.energy {
        Some(e) if with_energy => {
            let v = l.all(e)?;
            Some([v[0], v[1]])
        }
        _ => None,
    };
    Ok(Equations {
        name: eqs.name.clone(),
        title: eqs.title.clone(),
        coordinates: s.coordinates.iter().map(|(n, _)| n.clone()).collect(),
        speeds: eqs.speed_names(),
        n_independent: eqs.n_independent,
        parameters: s.parameters.iter().map(|(n, _)| n.clone()).collect(),
        inputs: s.inputs.iter().map(|(n, _)| n.clone()).collect(),
        graph: l.graph,
        q_dot,
        u_dot,
        u_dot_corrected,
        constraint_forces,
        constraint_matrix,
        residual_position,
        residual_velocity,
        constraint_offset,
        intermediates,
        patterns: patterns(eqs),
        linearization: None,
        energy,
        unit_norm: vec![],
        frames: frame_names.to_vec(),
        outputs,
        contacts: None,
    })
}

/// Which entries of `Q` and of the reduced mass matrix `A2 Q A2^T` are not identically zero
/// (the latter structurally: a product of nonzero entries counts even where it would cancel).
fn patterns(eqs: &KaneEquations) -> Vec<kane_codegen::Pattern> {
    let (n, p) = (eqs.n_speeds(), eqs.n_independent);
    let q: Vec<Vec<bool>> = eqs.q_matrix.iter().map(|r| r.iter().map(|e| !e.is_zero()).collect()).collect();
    // A2 = [I A^T]: column j of row i is nonzero for j = i and for the dependent speeds whose
    // row of A has a nonzero entry i.
    let a2 = |i: usize, j: usize| if j < p { i == j } else { !eqs.a[j - p][i].is_zero() };
    let reduced: Vec<Vec<bool>> = (0..if p < n { p } else { 0 })
        .map(|i| (0..p).map(|j| (0..n).any(|k| a2(i, k) && (0..n).any(|m| q[k][m] && a2(j, m)))).collect())
        .collect();
    let mut out = vec![kane_codegen::Pattern { matrix: "Q".into(), nonzero: q }];
    if p < n {
        out.push(kane_codegen::Pattern { matrix: "A2 Q A2^T".into(), nonzero: reduced });
    }
    out
}

/// `atoms` as one graph over the model's variables (for numeric checks during derivation).
pub(crate) fn lower_atoms(eqs: &KaneEquations, atoms: &[Atom]) -> Result<(Graph, Vec<NodeId>)> {
    let mut l = Lowerer::for_equations(eqs, false);
    let roots = l.all(atoms)?;
    Ok((l.graph, roots))
}

#[cfg(test)]
mod tests {
    use crate::exact::big_rational_to_f64;

    /// Against `f64` arithmetic on values it holds exactly or rounds once: 2 ulps is the
    /// documented bound.
    #[test]
    fn big_rationals_round_to_their_nearest_f64() {
        let close = |text: &str, want: f64| {
            let got = big_rational_to_f64(text).expect(text);
            assert!((got - want).abs() <= 2.0 * f64::EPSILON * want.abs(), "{text}: {got:e}, want {want:e}");
        };
        close("1/3", 1.0 / 3.0);
        close("5", 5.0);
        close("-7/2", -3.5);
        close("123456789012345678901234567890123456789/1000", 1.2345678901234568e35);
        close("2/100000000000000000000000000000000000000000", 2e-41);
        close("-31415926535897932384626433832795/10000000000000000000000000000000", -std::f64::consts::PI);
        assert_eq!(big_rational_to_f64("1/0"), None, "a zero denominator is not a number");
        assert_eq!(big_rational_to_f64("x/3"), None);
        assert_eq!(big_rational_to_f64(&format!("1{}", "0".repeat(400))), None, "beyond f64's range");
    }
}
