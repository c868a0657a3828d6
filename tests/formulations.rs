//! Properties across formulations, over random parameters and states (proptest, a bounded
//! number of cases; `PROPTEST_CASES=500 cargo test -p kane-tests --test formulations` for a
//! longer run):
//!
//! - the closed-form `u'` (symbolic elimination of the p × p block) equals `T u' = rhs` solved
//!   numerically (nalgebra LU) for every small zoo model;
//! - the full-order `u'` of Example 3 (coordinates x, y, one constraint) equals a reduced-order
//!   derivation of the same particle in one angle, mapped to x'', y''.
//!
//! Both sides are evaluated from the lowered graphs in f64 (`Graph::eval`), so what is compared
//! is the mathematics of the two derivations, at machine precision.

use kane_codegen::{Accelerations, Equations, Var, VarKind};
use kane_sym::{Axis, Inversion, System, Vector, kane::derive, lower, models};
use nalgebra::{DMatrix, DVector};
use proptest::prelude::*;
use symbolica::atom::AtomCore;

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(16),
        ..ProptestConfig::default()
    }
}

fn lowered(s: &System, how: Inversion) -> Equations {
    let eqs = derive(s).unwrap();
    let outputs = kane_sym::kane::Outputs { constraint_forces: false, ..Default::default() };
    lower(&eqs, &eqs.solve_for(how, outputs).unwrap()).unwrap()
}

/// `u'` of `eqs` at the values `x` (by kind and index), with the condition number of `T` for
/// the numeric form (1 for closed forms).
fn u_dot(eqs: &Equations, x: &dyn Fn(Var) -> f64) -> (Vec<f64>, f64) {
    match &eqs.u_dot {
        Accelerations::Explicit(roots) => (eqs.graph.eval(roots, x), 1.0),
        Accelerations::Linear { t, rhs } => {
            let n = rhs.len();
            let t = DMatrix::from_row_slice(n, n, &eqs.graph.eval(t, x));
            let b = DVector::from_vec(eqs.graph.eval(rhs, x));
            let sv = t.clone().svd(false, false).singular_values;
            let cond = sv.max() / sv.min();
            (t.lu().solve(&b).map(|v| v.as_slice().to_vec()).unwrap_or_else(|| vec![f64::NAN; n]), cond)
        }
    }
}

/// Values for every variable: coordinates, speeds, inputs from `seed` in [-1.5, 1.5];
/// parameters in [0.5, 2] (masses, lengths, radii positive), time 0.
fn values(seed: &[f64]) -> impl Fn(Var) -> f64 + '_ {
    move |v: Var| {
        let k = match v.kind {
            VarKind::Coordinate => v.index,
            VarKind::Speed => 10 + v.index,
            VarKind::Input => 20 + v.index,
            VarKind::Parameter => return 0.5 + 1.5 * (0.5 + seed[(30 + v.index) % seed.len()] / 3.0),
            _ => return 0.0,
        };
        seed[k % seed.len()]
    }
}

const SMALL: [&str; 9] = [
    "paper_ex1",
    "paper_ex2",
    "paper_ex3",
    "four_bar",
    "chaplygin_sleigh",
    "rolling_disc",
    "pendulum_cart_1",
    "pendulum_cart_2",
    "pendulum_cart_3",
];

proptest! {
    #![proptest_config(config())]

    /// Closed form against the numeric solve of the same `T u' = rhs`. Bound: the LU solve is
    /// backward stable, so the two agree to about n · cond(T) · eps norm-wise (the closed form's
    /// own rounding is of the same order); 1e3 · cond(T) · eps leaves margin for the few
    /// hundred operations of each side, and a wrong term is O(1). States where cond(T) > 1e8
    /// (near a toggle position) are rejected: there neither side is accurate.
    #[test]
    fn closed_form_equals_the_numeric_solve(k in 0usize..SMALL.len(), seed in proptest::collection::vec(-1.5f64..1.5, 64)) {
        let s = models::by_name(SMALL[k]).unwrap().unwrap();
        let (closed, numeric) = (lowered(&s, Inversion::Symbolic), lowered(&s, Inversion::Numeric));
        let x = values(&seed);
        let ((a, _), (b, cond)) = (u_dot(&closed, &x), u_dot(&numeric, &x));
        prop_assume!(cond < 1e8 && b.iter().all(|v| v.is_finite()));
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs())).max(1e-300);
        let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale;
        prop_assert!(diff <= 1e3 * cond * f64::EPSILON, "{}: |closed - numeric| / |u'| = {diff:e}, cond(T) = {cond:e}", SMALL[k]);
    }

    /// Example 3 in full order (x, y; u1 = x' independent, u2 = y' dependent) against the same
    /// particle derived in one angle theta: x = x0 + alpha cos(theta), y = beta sin(theta),
    /// alpha = sqrt(c / a), beta = sqrt(c / b), mapped by x'' = -alpha (cos θ θ'^2 + sin θ θ''),
    /// y'' = beta (-sin θ θ'^2 + cos θ θ''). Bound: both are closed forms of a few dozen
    /// operations (rounding ~1e-15 of the acceleration scale); the full order's
    /// A = -a (x - x0) / (b y) amplifies by at most 1 / |sin θ| <= 5 at the sampled angles, so
    /// 1e-12 relative leaves margin; a wrong term is O(1).
    #[test]
    fn full_order_equals_reduced_order(m in 0.5f64..3.0, k in 0.5f64..3.0, a in 0.5f64..2.0, b in 0.5f64..2.0, c in 0.5f64..2.0,
                                       x0 in -1.0f64..1.0, th in 0.2f64..2.9, sign in prop::bool::ANY, w in -2.0f64..2.0) {
        let th = if sign { th } else { -th };
        let (alpha, beta) = ((c / a).sqrt(), (c / b).sqrt());
        let full = lowered(&models::paper_ex3().unwrap(), Inversion::Auto);
        let reduced = lowered(&ellipse_in_one_angle(), Inversion::Auto);
        let (x, y, u1, u2) = (x0 + alpha * th.cos(), beta * th.sin(), -alpha * th.sin() * w, beta * th.cos() * w);
        let p_full = [("m", m), ("K", k), ("a", a), ("b", b), ("c", c), ("x0", x0)];
        let p_red = [("m", m), ("K", k), ("alpha", alpha), ("beta", beta), ("x0", x0)];
        let param = |eqs: &Equations, ps: &[(&str, f64)], i: usize| ps.iter().find(|(n, _)| *n == eqs.parameters[i]).unwrap().1;
        let (f, _) = u_dot(&full, &|v: Var| match v.kind {
            VarKind::Coordinate => [x, y][v.index],
            VarKind::Speed => [u1, u2][v.index],
            VarKind::Parameter => param(&full, &p_full, v.index),
            _ => 0.0,
        });
        let (r, _) = u_dot(&reduced, &|v: Var| match v.kind {
            VarKind::Coordinate => th,
            VarKind::Speed => w,
            VarKind::Parameter => param(&reduced, &p_red, v.index),
            _ => 0.0,
        });
        let th_dd = r[0];
        let (xdd, ydd) = (-alpha * (th.cos() * w * w + th.sin() * th_dd), beta * (-th.sin() * w * w + th.cos() * th_dd));
        let scale = xdd.abs().max(ydd.abs()).max(k / m);
        prop_assert!((f[0] - xdd).abs() <= 1e-12 * scale && (f[1] - ydd).abs() <= 1e-12 * scale,
            "full order ({}, {}) vs reduced order ({xdd}, {ydd})", f[0], f[1]);
    }
}

/// Example 3's particle on the ellipse, parametrized by the angle theta: no constraint.
fn ellipse_in_one_angle() -> System {
    let mut s = System::new("ellipse_in_one_angle").unwrap();
    let th = s.coordinate("theta").unwrap();
    let w = s.speed("w").unwrap();
    let [m, k, alpha, beta, x0] = ["m", "K", "alpha", "beta", "x0"].map(|n| s.parameter(n).unwrap());
    s.kinematic(&th, w).unwrap();
    let n = s.inertial_frame();
    let r = Vector::unit(n, Axis::X) * &(&x0 + &(&alpha * &th.cos())) + Vector::unit(n, Axis::Y) * &(&beta * &th.sin());
    let p = s.point_at("P", s.origin(), r.clone()).unwrap();
    s.particle("P", p, m).unwrap();
    s.force(p, r * &(-&k)).unwrap();
    s
}
