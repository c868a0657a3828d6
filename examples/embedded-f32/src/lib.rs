//! Example 2's dynamics in `f32`, for targets without an FPU for doubles. `#![no_std]`, no
//! allocation: the generated functions take and fill fixed-size arrays.
#![no_std]

/// Example 2 in `f32`.
pub mod paper_ex2 {
    include!(concat!(env!("OUT_DIR"), "/paper_ex2.rs"));
}
/// Example 3 in `f32` (for the accuracy table).
pub mod paper_ex3 {
    include!(concat!(env!("OUT_DIR"), "/paper_ex3.rs"));
}
/// The double pendulum on a cart in `f32` (for the accuracy table).
pub mod pendulum_cart_2 {
    include!(concat!(env!("OUT_DIR"), "/pendulum_cart_2.rs"));
}
/// The 5-link chain in `f32` (for the accuracy table; LDL^T solve).
pub mod pendulum_cart_5 {
    include!(concat!(env!("OUT_DIR"), "/pendulum_cart_5.rs"));
}
/// The Franka Panda's forward dynamics and the derivatives a controller calls, in `f32`
/// (`u_dot_derivatives`, `inverse_dynamics_derivatives`, `mass_matrix_inverse`), also as
/// kane-runtime's typed traits on `panda::Model` (`Dynamics`, `UDotDerivatives`, ...).
pub mod panda {
    include!(concat!(env!("OUT_DIR"), "/panda.rs"));
}

#[cfg(test)]
mod tests {
    use kane_runtime::Model;

    /// Uniform numbers in `[a, b)` from an xorshift sequence started at `seed`: the same
    /// states on every run.
    fn uniform(mut seed: u64) -> impl FnMut(f64, f64) -> f64 {
        move |a, b| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            a + (b - a) * ((seed >> 11) as f64 / (1u64 << 53) as f64)
        }
    }

    /// f32 code agrees with the f64 model to f32 accuracy: each output is ~20 operations on
    /// O(1) values, so a few hundred f32 ulps (2^-23 ~ 1.2e-7) bound it; 1e-5 relative.
    #[test]
    fn f32_matches_f64() {
        let (q, u, p, w) = ([0.1f64, -0.2, 0.7], [0.3, -0.5, 0.41], [1.7], [0.2, -0.4, 0.9, 0.2, 0.35]);
        let mut ref64 = [0.0; 3];
        kane_zoo::paper_ex2::Model.u_dot(0.0, &q, &u, &p, &w, &mut ref64).unwrap();
        let f = |a: &[f64]| a.iter().map(|x| *x as f32).collect::<std::vec::Vec<f32>>();
        extern crate std;
        let (q32, u32_, p32, w32) = (f(&q), f(&u), f(&p), f(&w));
        let mut out = [0.0f32; 3];
        super::paper_ex2::u_dot(
            0.0,
            &q32.try_into().unwrap(),
            &u32_.try_into().unwrap(),
            &p32.try_into().unwrap(),
            &w32.try_into().unwrap(),
            &mut out,
        )
        .unwrap();
        for i in 0..3 {
            let rel = ((out[i] as f64) - ref64[i]).abs() / ref64[i].abs().max(1e-3);
            assert!(rel < 1e-5, "u{}': f32 {} vs f64 {} (rel {rel:e})", i + 1, out[i], ref64[i]);
        }
    }

    /// Rounding of the f32 code in f32 ulps (2^-23 ~ 1.2e-7), norm-wise on u', over 200 random
    /// states per model. The reference is the f64 model evaluated at the same (f32-rounded)
    /// inputs: its own error (at most ~140 f64 ulps, see BENCHMARKS.md) is 1e-9 of an f32 ulp.
    /// Measured worst: 28 f32 ulps (pendulum_cart_5, through its LDL^T solve); the bound 300 is
    /// ten times that (the same sequences reach ~150 ulps in f64 for larger chains), and a
    /// wrong term would be O(1) = 8e6 ulps. Printed for BENCHMARKS.md:
    /// `cargo test -p kane-example-embedded-f32 -- --nocapture`.
    #[test]
    fn f32_rounding_in_ulps() {
        extern crate std;
        use std::println;
        use std::vec::Vec;
        let mut rnd = uniform(0x9E37_79B9_7F4A_7C15);
        macro_rules! table {
            ($m32:ident, $m64:ident, $state:expr) => {{
                use super::$m32 as m;
                let (mut worst, mut sum, mut count) = (0.0f64, 0.0f64, 0usize);
                for _ in 0..200 {
                    let (q, u, p, w): (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) = $state(&mut rnd);
                    let r32 = |v: &[f64]| v.iter().map(|x| *x as f32).collect::<Vec<f32>>();
                    let (q32, u32_, p32, w32) = (r32(&q), r32(&u), r32(&p), r32(&w));
                    let back = |v: &[f32]| v.iter().map(|x| *x as f64).collect::<Vec<f64>>();
                    let mut reference = [0.0f64; m::NU];
                    if kane_zoo::$m64::Model
                        .u_dot(0.0, &back(&q32), &back(&u32_), &back(&p32), &back(&w32), &mut reference)
                        .is_err()
                    {
                        continue;
                    }
                    let mut out = [0.0f32; m::NU];
                    m::u_dot(
                        0.0,
                        &q32.try_into().unwrap(),
                        &u32_.try_into().unwrap(),
                        &p32.try_into().unwrap(),
                        &w32.try_into().unwrap(),
                        &mut out,
                    )
                    .unwrap();
                    let scale = reference.iter().fold(0.0f64, |a, x| a.max(x.abs()));
                    let err = out.iter().zip(&reference).fold(0.0f64, |a, (x, y)| a.max((*x as f64 - y).abs())) / scale;
                    let ulps = err / f32::EPSILON as f64;
                    worst = worst.max(ulps);
                    sum += ulps;
                    count += 1;
                }
                println!(
                    "{}: f32 u' norm-wise, worst {worst:.1} ulps, mean {:.1} ulps over {count} states",
                    m::NAME,
                    sum / count as f64
                );
                assert!(count >= 150 && worst < 300.0, "{}: worst {worst} f32 ulps over {count} states", m::NAME);
            }};
        }
        type State = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>);
        table!(paper_ex2, paper_ex2, |r: &mut dyn FnMut(f64, f64) -> f64| -> State {
            let (z, u1, alpha) = (r(-2.0, 2.0), r(-2.0, 2.0), r(-1.0, 1.0));
            (
                std::vec![r(-2.0, 2.0), r(-2.0, 2.0), z],
                std::vec![u1, r(-2.0, 2.0), z * u1 + alpha],
                std::vec![r(0.5, 5.0)],
                std::vec![r(-3.0, 3.0), r(-3.0, 3.0), r(-3.0, 3.0), alpha, r(-1.0, 1.0)],
            )
        });
        table!(paper_ex3, paper_ex3, |r: &mut dyn FnMut(f64, f64) -> f64| -> State {
            let (a, b, c, x0) = (r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0), r(-1.0, 1.0));
            let th = r(0.2, 2.9) * if r(0.0, 1.0) < 0.5 { 1.0 } else { -1.0 };
            let (x, y) = (x0 + (c / a).sqrt() * th.cos(), (c / b).sqrt() * th.sin());
            let u1 = r(-2.0, 2.0);
            (
                std::vec![x, y],
                std::vec![u1, -a * (x - x0) / (b * y) * u1],
                std::vec![r(0.5, 5.0), r(0.5, 5.0), a, b, c, x0],
                std::vec![],
            )
        });
        table!(pendulum_cart_2, pendulum_cart_2, |r: &mut dyn FnMut(f64, f64) -> f64| -> State {
            (
                std::vec![r(-3.0, 3.0), r(-3.0, 3.0), r(-3.0, 3.0)],
                std::vec![r(-2.0, 2.0), r(-2.0, 2.0), r(-2.0, 2.0)],
                std::vec![r(0.5, 2.0), r(0.5, 2.0), r(0.5, 2.0), r(0.5, 1.5), r(0.5, 1.5), 9.81],
                std::vec![r(-5.0, 5.0)],
            )
        });
        table!(pendulum_cart_5, pendulum_cart_5, |r: &mut dyn FnMut(f64, f64) -> f64| -> State {
            let q = (0..6).map(|_| r(-3.0, 3.0)).collect();
            let u = (0..6).map(|_| r(-2.0, 2.0)).collect();
            let mut p: Vec<f64> = (0..6).map(|_| r(0.5, 2.0)).collect();
            p.extend((0..5).map(|_| r(0.5, 1.5)));
            p.push(9.81);
            (q, u, p, std::vec![r(-5.0, 5.0)])
        });
    }

    /// The panda's f32 derivatives against the f64 ones of kane-robots (the same algorithm;
    /// the committed module, checked against Pinocchio in tests/derivatives.rs) at the same
    /// f32-rounded inputs, norm-wise per matrix, over 100 random states. `∂τ/∂q` and `∂τ/∂u`
    /// are sums of products, a few f32 ulps each where nothing cancels: bound 100 ulps (worst
    /// seen 5). `∂u'/∂·` solves with `M`, which multiplies the rounding by up to its condition
    /// number (970 for the panda, tests/robots.rs): bound 4 cond(M) ulps, at most 4e3 (5e-4;
    /// worst seen 37). A wrong term is O(1), 8e6 ulps.
    /// Printed: `cargo test -p kane-example-embedded-f32 -- --nocapture`.
    #[test]
    fn panda_derivatives_in_f32() {
        extern crate std;
        use super::panda as m32;
        use kane_robots::panda as m64;
        use std::println;
        const N: usize = m32::NU;
        let mut rnd = uniform(0x2545_F491_4F6C_DD1D);
        let relative = |x: &[f32], y: &[f64]| {
            let d: f64 = x.iter().zip(y).map(|(a, b)| (*a as f64 - b).powi(2)).sum::<f64>().sqrt();
            d / y.iter().map(|b| b * b).sum::<f64>().sqrt().max(f64::MIN_POSITIVE)
        };
        let mut worst = [0.0f64; 3];
        for _ in 0..100 {
            let q: [f32; N] = core::array::from_fn(|_| rnd(-2.5, 2.5) as f32);
            let u: [f32; N] = core::array::from_fn(|_| rnd(-1.0, 1.0) as f32);
            let w: [f32; N] = core::array::from_fn(|_| rnd(-5.0, 5.0) as f32);
            let a: [f32; N] = core::array::from_fn(|_| rnd(-1.0, 1.0) as f32);
            let wide = |x: &[f32; N]| -> [f64; N] { core::array::from_fn(|i| x[i] as f64) };
            let (mut d32, mut e32, mut f32_) = ([0.0f32; N * N], [0.0f32; N * N], [0.0f32; N * N]);
            let (mut d64, mut e64, mut f64_) = ([0.0f64; N * N], [0.0f64; N * N], [0.0f64; N * N]);
            m32::u_dot_derivatives(0.0, &q, &u, &[], &w, &mut d32, &mut e32, &mut f32_).unwrap();
            m64::u_dot_derivatives(0.0, &wide(&q), &wide(&u), &[], &wide(&w), &mut d64, &mut e64, &mut f64_).unwrap();
            let mut m = [0.0f64; N * N];
            m64::mass_matrix(0.0, &wide(&q), &[], &mut m).unwrap();
            let eigen = nalgebra::DMatrix::from_row_slice(N, N, &m).symmetric_eigen().eigenvalues;
            let condition = eigen.max() / eigen.min();
            let solved = [relative(&d32, &d64), relative(&e32, &e64), relative(&f32_, &f64_)];
            let bound = (4.0 * condition).min(4e3) * f32::EPSILON as f64;
            for (k, e) in solved.iter().enumerate() {
                assert!(*e < bound, "u_dot_derivatives block {k}: {e:.2e} > {bound:.2e}");
            }
            m32::inverse_dynamics_derivatives(0.0, &q, &u, &a, &[], &mut d32, &mut e32, &mut f32_).unwrap();
            let a64 = wide(&a);
            m64::inverse_dynamics_derivatives(0.0, &wide(&q), &wide(&u), &a64, &[], &mut d64, &mut e64, &mut f64_)
                .unwrap();
            let direct = [relative(&d32, &d64), relative(&e32, &e64), relative(&f32_, &f64_)];
            for (k, e) in direct.iter().enumerate() {
                assert!(*e < 100.0 * f32::EPSILON as f64, "inverse_dynamics_derivatives block {k}: {e:.2e}");
            }
            for (w, e) in worst.iter_mut().zip([solved[0], solved[1], direct[0]]) {
                *w = w.max(e / f32::EPSILON as f64);
            }
        }
        println!(
            "panda f32 derivatives, worst ulps: du_dq {:.0}, du_du {:.0}, dtau_dq {:.0}",
            worst[0], worst[1], worst[2]
        );
    }

    /// The f32 module at the typed traits' nalgebra boundary: a linearization step written
    /// over `UDotDerivatives<.., Real = f32>` hands out what the module's function computes,
    /// entry for entry (the same computation, so exactly: tolerance 0), rows as rows.
    #[test]
    fn panda_typed_traits_in_f32() {
        use kane_runtime::typed::{Dynamics, Precision, UDotDerivatives};
        use nalgebra::{SMatrix, SVector};
        type V = SVector<f32, 9>;
        /// `x' ≈ A x + B w` about a state: `[∂u'/∂q  ∂u'/∂u]` and `∂u'/∂w`.
        fn linearization<M: UDotDerivatives<9, 9, 0, 9> + Precision<Real = f32>>(
            robot: &M,
            q: &V,
            u: &V,
            w: &V,
        ) -> (SMatrix<f32, 9, 18>, SMatrix<f32, 9, 9>) {
            let (dq, du, dw) = robot.u_dot_derivatives(0.0, q, u, &SVector::zeros(), w).unwrap();
            let mut a = SMatrix::<f32, 9, 18>::zeros();
            a.fixed_columns_mut::<9>(0).copy_from(&dq);
            a.fixed_columns_mut::<9>(9).copy_from(&du);
            (a, dw)
        }
        use super::panda as m;
        let mut rnd = uniform(11);
        let q = V::from_fn(|_, _| rnd(-2.0, 2.0) as f32);
        let u = V::from_fn(|_, _| rnd(-1.0, 1.0) as f32);
        let w = V::from_fn(|_, _| rnd(-5.0, 5.0) as f32);
        let (a, b) = linearization(&m::Model, &q, &u, &w);
        let (mut dq, mut du, mut dw) = ([0.0f32; 81], [0.0f32; 81], [0.0f32; 81]);
        let (qa, ua, wa): ([f32; 9], [f32; 9], [f32; 9]) = (q.into(), u.into(), w.into());
        m::u_dot_derivatives(0.0, &qa, &ua, &[], &wa, &mut dq, &mut du, &mut dw).unwrap();
        for i in 0..9 {
            for j in 0..9 {
                assert_eq!((a[(i, j)], a[(i, 9 + j)], b[(i, j)]), (dq[9 * i + j], du[9 * i + j], dw[9 * i + j]));
            }
        }
        let mut acc = [0.0f32; 9];
        m::u_dot(0.0, &qa, &ua, &[], &wa, &mut acc).unwrap();
        assert_eq!(Dynamics::u_dot(&m::Model, 0.0, &q, &u, &SVector::zeros(), &w).unwrap(), V::from(acc));
    }
}
