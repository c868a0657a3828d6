//! A joint's axis as an exact unit vector, which the rotations about it need (both forms get
//! the same numbers).

use super::mass::{Vector, dot};
use super::model::Value;
use crate::exact::Exact;

/// The axis as an exact unit vector (`None` for the zero vector): as written when its length
/// is exactly one; divided by its exact, symbolic length when the squared length is a small
/// rational (`1 1 0` becomes `1/√2 1/√2 0`); otherwise (a length like `0.7071067811865476² +
/// 0.7071067811865475²`, whose exact square root would need the factors of a 40-digit integer,
/// which is no bounded work) the rational unit vector [`rational_unit`] nearest the `f64`
/// direction (`None` too when that direction is not finite: a component beyond `f64`).
pub(crate) fn unit(axis: &[Value; 3]) -> Option<Vector> {
    let k = axis.clone().map(|v| v.exact);
    let norm2 = dot(&k, &k);
    if norm2.is_zero() {
        return None;
    }
    if norm2.is_one() {
        return Some(k);
    }
    let mut g = kane_codegen::Graph::new();
    let small = norm2.node(&mut g).is_ok_and(|id| matches!(g.node(id), kane_codegen::Node::Num(_)));
    if let Some(norm) = norm2.sqrt().filter(|_| small) {
        return Some(k.map(|c| &c / &norm));
    }
    let approx = axis.clone().map(|v| v.approx);
    if !approx.iter().all(|x| x.is_finite()) || approx.iter().all(|x| *x == 0.0) {
        return None;
    }
    Some(rational_unit(approx))
}

/// A unit vector of exact rationals within a few ulps of the direction of `a` (nonzero): the
/// inverse stereographic projection `(2 t, 1 - |t|²) / (1 + |t|²)` of the shortest decimals
/// `t` of the direction's projection (from the pole opposite the direction's `z`, so `|t| <= 1`
/// and the map is well conditioned). Its length is exactly one.
fn rational_unit(a: [f64; 3]) -> Vector {
    // Scaled by the largest component first, so that neither a tiny axis (`1e-170 0 0`) nor
    // a huge one (`0 1e200 0`) under- or overflows when squared.
    let largest = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let a = a.map(|c| c / largest);
    let length = a.iter().map(|x| x * x).sum::<f64>().sqrt();
    let [x, y, z] = a.map(|c| c / length);
    let pole = if z >= 0.0 { 1.0 } else { -1.0 };
    let exact = |v: f64| crate::number::IntoNumber::into_number(v).expect("a finite projection").to_exact();
    let (t1, t2) = (exact(x / (1.0 + pole * z)), exact(y / (1.0 + pole * z)));
    let s = &t1 * &t1 + &t2 * &t2;
    let d = Exact::int(1) + &s;
    let two = Exact::int(2);
    [&two * &t1 / &d, &two * &t2 / &d, Exact::int(pole as i64) * (Exact::int(1) - &s) / &d]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of an exact constant, through the code generator's graph.
    fn value(a: &Exact) -> f64 {
        let mut g = kane_codegen::Graph::new();
        let id = a.node(&mut g).unwrap();
        g.eval(&[id], &|_| f64::NAN)[0]
    }

    #[test]
    fn a_rational_unit_axis_is_exactly_unit_and_within_ulps_of_the_direction() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let cases = [[h, 0.0, h], [0.3, -0.4, -0.866], [-1e-9, 1e-9, -1.0], [0.577, 0.577, 0.577], [1.0, 2.0, 3.0]];
        // Tiny and huge axes: their squares under- and overflow f64.
        let extreme = [[1e-170, 0.0, 0.0], [0.0, 1e200, 0.0], [3e-200, -4e-200, 1e-201]];
        for a in cases.into_iter().chain(extreme) {
            let n = rational_unit(a);
            assert!(dot(&n, &n).is_one(), "{a:?}: not exactly unit");
            let largest = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            let scaled = a.map(|c| c / largest);
            let length = scaled.iter().map(|x| x * x).sum::<f64>().sqrt();
            for i in 0..3 {
                // The projection's decimals are the shortest that round-trip (half an ulp of
                // t), and the map's derivative is at most 2: 4 ulps of 1 is ample.
                let (got, want) = (value(&n[i]), scaled[i] / length);
                assert!((got - want).abs() <= 4.0 * f64::EPSILON, "{a:?}[{i}]: {got} against {want}");
            }
        }
    }
}
