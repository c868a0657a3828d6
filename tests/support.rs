//! Helpers shared by kane's end-to-end tests.

/// The modelling guide, `docs/modelling.md`: its Rust blocks run as this item's doctests.
#[doc = include_str!("../docs/modelling.md")]
pub mod modelling_guide {}

/// The README: its build script runs as this item's doctest (the tour is `kane-sym/examples/tour.rs`).
#[doc = include_str!("../README.md")]
pub mod readme {}

use kane_sym::{Atom, KaneEquations};

/// Parse `src` as an expression in the model's symbols: `{name}` is replaced by the model's
/// namespaced symbol for `name`, so the paper's formulas can be typed as written.
pub fn paper_expr(eqs: &KaneEquations, src: &str) -> Atom {
    let mut out = String::new();
    let mut rest = src;
    while let Some(i) = rest.find('{') {
        out.push_str(&rest[..i]);
        let j = rest[i..].find('}').expect("closing brace") + i;
        let name = &rest[i + 1..j];
        let sym = eqs.symbol(name).unwrap_or_else(|| panic!("no symbol `{name}`"));
        out.push_str(&format!("({})", sym_name(&sym)));
        rest = &rest[j + 1..];
    }
    out.push_str(rest);
    symbolica::parse!(out)
}

fn sym_name(a: &Atom) -> String {
    use symbolica::atom::AtomCore;
    a.get_symbol().expect("a symbol").get_name().to_string()
}

use kane_examples::eval::{evaluate, parse_cases};
use serde_json::Value;

/// A small deterministic generator (xorshift), so failures reproduce.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
}

/// Run a reference script of `tests/reference/` on `{"model": .., "cases": [..]}`.
pub fn run_reference(script: &str, doc: &Value) -> Value {
    kane_examples::scenarios::run_reference(script, doc).unwrap_or_else(|e| panic!("reference {script} failed: {e}"))
}

/// How an output vector's error is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Per component, relative to the component (or to 1e-3 of the vector's largest entry
    /// when the component is smaller: cancellation to near zero cannot have a small relative
    /// error in any finite-precision evaluation). For closed forms.
    Componentwise,
    /// Each component's error relative to the vector's largest entry: the forward-error
    /// measure of a backward-stable linear solve (its bound is cond(T) eps in this norm). For
    /// models whose generated code solves `T u' = rhs` numerically.
    Normwise,
}

/// Compare the compiled model (through kane-eval's evaluation) with a reference on every
/// output, returning the worst relative error; panics past `tolerance`.
pub fn compare_with_reference(model_name: &str, doc: &Value, script: &str, tolerance: f64) -> f64 {
    compare_with_reference_by(model_name, doc, script, tolerance, Metric::Componentwise)
}

/// [`compare_with_reference`] with an explicit [`Metric`].
pub fn compare_with_reference_by(model_name: &str, doc: &Value, script: &str, tolerance: f64, metric: Metric) -> f64 {
    let model = kane_zoo::by_name(model_name).unwrap_or_else(|| panic!("{model_name} is not compiled in"));
    let mut input = doc.clone();
    input.as_object_mut().unwrap().remove("model");
    let parsed = parse_cases(model, &input).unwrap();
    let reference = run_reference(script, doc);
    let mut worst = 0.0f64;
    let mut worst_norm = 0.0f64;
    for (i, c) in parsed.iter().enumerate() {
        let ours = evaluate(model, c).unwrap();
        {
            let r = reference["cases"][i]["u_dot"].as_object().unwrap();
            let (mut num, mut den) = (0.0f64, 0.0f64);
            for (name, v) in r {
                let exact: f64 = v.as_str().unwrap().parse().unwrap();
                num += (ours["u_dot"][name].as_f64().unwrap() - exact).powi(2);
                den += exact * exact;
            }
            worst_norm = worst_norm.max((num / den.max(f64::MIN_POSITIVE)).sqrt());
        }
        for section in ["q_dot", "u_dot", "constraint_forces"] {
            let r = &reference["cases"][i][section];
            let parse = |v: &Value| v.as_str().unwrap().parse::<f64>().unwrap();
            if section == "constraint_forces" && ours.get(section).is_none() {
                // A model without constraints emits no constraint forces: the reference's must
                // vanish (F^c = -F + Q u' + L = 0 identically when Q u' = F - L).
                assert_eq!(model.n_independent(), model.speeds().len(), "{}: constraint forces missing", model.name());
                let scale = reference["cases"][i]["u_dot"]
                    .as_object()
                    .unwrap()
                    .values()
                    .map(|v| parse(v).abs())
                    .fold(1.0, f64::max);
                assert!(
                    r.as_object().unwrap().values().all(|v| parse(v).abs() <= 1e-40 * scale),
                    "{}: reference F^c not zero",
                    model.name()
                );
                continue;
            }
            let scale = r.as_object().unwrap().values().map(|v| parse(v).abs()).fold(0.0, f64::max);
            for (name, v) in r.as_object().unwrap() {
                let exact = parse(v);
                let got = ours[section][name].as_f64().unwrap();
                let denom = match metric {
                    Metric::Componentwise => exact.abs().max(1e-3 * scale),
                    Metric::Normwise => scale,
                };
                let rel = if denom == 0.0 { got.abs() } else { (got - exact).abs() / denom };
                worst = worst.max(rel);
                assert!(
                    rel <= tolerance,
                    "{model_name} case {i} {section}.{name}: kane {got:e}, reference {exact:e}, relative error {rel:e}"
                );
            }
        }
    }
    eprintln!(
        "{model_name}: worst relative error {worst:e} = {:.1} ulps (norm-wise on u': {worst_norm:e} = {:.1} ulps) over {} cases",
        worst / f64::EPSILON,
        worst_norm / f64::EPSILON,
        parsed.len()
    );
    worst
}

/// `|x - reference| / |reference|` in the Euclidean norm (absolute when the reference is 0):
/// how the tests against Pinocchio compare a vector or a matrix, norm-wise.
pub fn relative(x: &[f64], reference: &[f64]) -> f64 {
    let diff = x.iter().zip(reference).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    let norm = reference.iter().map(|b| b * b).sum::<f64>().sqrt();
    if norm > 0.0 { diff / norm } else { diff }
}

/// The 2-norm condition number of the symmetric matrix `m` (row-major, `n × n`): how much a
/// solve with it may multiply the relative rounding of its data.
pub fn condition_number(m: &[f64]) -> f64 {
    let n = (m.len() as f64).sqrt() as usize;
    let eigen = nalgebra::DMatrix::from_row_slice(n, n, m).symmetric_eigen().eigenvalues;
    let (small, large) = eigen.iter().fold((f64::INFINITY, 0.0f64), |(s, l), &x| (s.min(x.abs()), l.max(x.abs())));
    large / small
}

/// The numbers of fixture state `s` under `key` (a Pinocchio fixture's JSON).
pub fn numbers(s: &serde_json::Value, key: &str) -> Vec<f64> {
    s[key].as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// Each variable's value at a Pinocchio fixture's state `s` (`q`, `v`, `a`, `tau`), the
/// parameters from `parameters`: what the derived graphs are evaluated at.
pub fn at_state(s: &serde_json::Value, parameters: Vec<f64>) -> impl Fn(kane_codegen::Var) -> f64 {
    use kane_codegen::VarKind;
    let (q, u, a, tau) = (numbers(s, "q"), numbers(s, "v"), numbers(s, "a"), numbers(s, "tau"));
    move |v| match v.kind {
        VarKind::Coordinate => q[v.index],
        VarKind::Speed => u[v.index],
        VarKind::Acceleration => a[v.index],
        VarKind::Input => tau[v.index],
        VarKind::Parameter => parameters[v.index],
        VarKind::Time | VarKind::Correction => 0.0,
    }
}

/// A state at which derived equations are evaluated: coordinates, speeds, accelerations and
/// inputs, each in the equations' order.
pub struct State {
    /// Coordinates.
    pub q: Vec<f64>,
    /// Speeds.
    pub u: Vec<f64>,
    /// Accelerations (the speeds' derivatives, for inverse dynamics).
    pub a: Vec<f64>,
    /// Inputs.
    pub w: Vec<f64>,
}

impl State {
    /// Each variable's value (parameters, time and corrections 0).
    pub fn value(&self, v: kane_codegen::Var) -> f64 {
        use kane_codegen::VarKind;
        match v.kind {
            VarKind::Coordinate => self.q[v.index],
            VarKind::Speed => self.u[v.index],
            VarKind::Acceleration => self.a[v.index],
            VarKind::Input => self.w[v.index],
            _ => 0.0,
        }
    }
}

/// `u'` of derived equations at `value`: the closed form, or `T u' = rhs` by LU.
pub fn u_dot(eqs: &kane_codegen::Equations, value: &dyn Fn(kane_codegen::Var) -> f64) -> Vec<f64> {
    match &eqs.u_dot {
        kane_codegen::Accelerations::Explicit(x) => eqs.graph.eval(x, value),
        kane_codegen::Accelerations::Linear { t, rhs } => {
            let n = rhs.len();
            let t = nalgebra::DMatrix::from_row_slice(n, n, &eqs.graph.eval(t, value));
            let rhs = nalgebra::DVector::from_vec(eqs.graph.eval(rhs, value));
            t.lu().solve(&rhs).expect("regular").as_slice().to_vec()
        }
    }
}

/// The values of derived equations' output `name` at `value`.
pub fn output(eqs: &kane_codegen::Equations, name: &str, value: &dyn Fn(kane_codegen::Var) -> f64) -> Vec<f64> {
    let o = eqs.outputs.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("no output `{name}`"));
    eqs.graph.eval(&o.entries, value)
}
