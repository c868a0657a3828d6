//! The typed traits (`kane_runtime::typed`) on the committed robots: every method, in its
//! array form and at the nalgebra boundary, hands out what the module's function computes,
//! entry for entry in the right place; and a controller written once over the traits runs
//! on every robot.
//!
//! The layout checks compare a trait method with the module function it forwards to: the
//! same computation, so they must agree exactly (tolerance 0). What can go wrong is where an
//! entry lands (a row read as a column, one array for another), which exact equality catches
//! only where the matrix is not symmetric: the derivatives and the frame Jacobians are not,
//! the mass matrix's transpose is checked through `M^{-1}`'s product with it instead.

use kane_robots::{panda, solo12_floating, ur5};
use kane_runtime::EvalError;
use kane_runtime::typed::{
    Dynamics, ForwardKinematics, FrameJacobian, InverseDynamics, InverseDynamicsDerivatives, Linearization, MassMatrix,
    MassMatrixInverse, Precision, UDotDerivatives,
};
use kane_tests::{Rng, condition_number, relative};
use nalgebra::SVector;

/// A state of a robot with `NQ` coordinates (a unit quaternion at 3..7 when `NQ > NU`).
fn state<const NQ: usize, const NU: usize>(rng: &mut Rng) -> (SVector<f64, NQ>, SVector<f64, NU>) {
    let mut q = SVector::<f64, NQ>::from_fn(|_, _| rng.range(-1.5, 1.5));
    if NQ > NU {
        let n = q.fixed_rows::<4>(3).norm();
        q.fixed_rows_mut::<4>(3).unscale_mut(n);
    }
    (q, SVector::from_fn(|_, _| rng.range(-2.0, 2.0)))
}

/// Row `i`, column `j` of a row-major matrix `m` with `cols` columns.
fn at(m: &[f64], cols: usize, i: usize, j: usize) -> f64 {
    m[i * cols + j]
}

#[test]
fn the_nalgebra_forms_hand_out_the_functions_entries_in_place() {
    let (m, mut rng) = (solo12_floating::Model, Rng(0x5eed));
    type S = solo12_floating::Model;
    let (nu, nw, nf) = (solo12_floating::NU, solo12_floating::NW, solo12_floating::NF);
    let (q, u) = state::<19, 18>(&mut rng);
    let w = SVector::<f64, 18>::from_fn(|_, _| rng.range(-5.0, 5.0));
    let p = SVector::<f64, 0>::zeros();
    let (qa, ua, wa) = (q.into(), u.into(), w.into());

    let mut a = [0.0; 18];
    solo12_floating::u_dot(0.0, &qa, &ua, &[], &wa, &mut a).unwrap();
    assert_eq!(<S as Dynamics<19, 18, 0, 18>>::u_dot(&m, 0.0, &q, &u, &p, &w).unwrap(), SVector::from(a));
    let mut qd = [0.0; 19];
    solo12_floating::q_dot(0.0, &qa, &ua, &[], &wa, &mut qd).unwrap();
    assert_eq!(Dynamics::q_dot(&m, 0.0, &q, &u, &p, &w).unwrap(), SVector::from(qd));

    let (mut dq, mut du, mut dw) = ([0.0; 18 * 18], [0.0; 18 * 18], [0.0; 18 * 18]);
    solo12_floating::u_dot_derivatives(0.0, &qa, &ua, &[], &wa, &mut dq, &mut du, &mut dw).unwrap();
    let (tdq, tdu, tdw) = m.u_dot_derivatives(0.0, &q, &u, &p, &w).unwrap();
    for i in 0..nu {
        for j in 0..nu {
            assert_eq!((tdq[(i, j)], tdu[(i, j)]), (at(&dq, nu, i, j), at(&du, nu, i, j)), "row {i}, column {j}");
        }
        for j in 0..nw {
            assert_eq!(tdw[(i, j)], at(&dw, nw, i, j), "du_dw row {i}, column {j}");
        }
    }
    assert_ne!(tdq, tdq.transpose(), "the check needs a matrix that is not symmetric");

    let (mut jac, mut fk) = ([0.0; 6 * 18 * 17], [0.0; 12 * 17]);
    solo12_floating::frame_jacobian(0.0, &qa, &[], &mut jac).unwrap();
    solo12_floating::forward_kinematics(0.0, &qa, &[], &mut fk).unwrap();
    let (tjac, tfk) = (m.frame_jacobian(0.0, &q, &p).unwrap(), m.forward_kinematics(0.0, &q, &p).unwrap());
    for f in 0..nf {
        for r in 0..6 {
            for c in 0..nu {
                assert_eq!(tjac[f][(r, c)], jac[(f * 6 + r) * nu + c], "frame {f}, row {r}, column {c}");
            }
        }
        let (origin, rotation) = tfk[f];
        assert_eq!(origin.as_slice(), &fk[12 * f..12 * f + 3], "frame {f}'s origin");
        for r in 0..3 {
            for c in 0..3 {
                assert_eq!(rotation[(r, c)], fk[12 * f + 3 + 3 * r + c], "frame {f}'s R{r}{c}");
            }
        }
    }
}

#[test]
fn the_array_forms_write_rows_and_refuse_nothing_they_should_not() {
    let (m, mut rng) = (panda::Model, Rng(7));
    let (q, u) = state::<9, 9>(&mut rng);
    let (qa, ua): ([f64; 9], [f64; 9]) = (q.into(), u.into());
    let a = [0.3; 9];
    let (mut dq, mut du, mut da) = ([[0.0; 9]; 9], [[0.0; 9]; 9], [[0.0; 9]; 9]);
    m.inverse_dynamics_derivatives_into(0.0, &qa, &ua, &a, &[], &mut dq, &mut du, &mut da).unwrap();
    let (mut fq, mut fu, mut fa) = ([0.0; 81], [0.0; 81], [0.0; 81]);
    panda::inverse_dynamics_derivatives(0.0, &qa, &ua, &a, &[], &mut fq, &mut fu, &mut fa).unwrap();
    assert_eq!((dq.as_flattened(), du.as_flattened(), da.as_flattened()), (&fq[..], &fu[..], &fa[..]));

    // M M^{-1} = I through the nalgebra forms: the transposes line up.
    let (mass, inverse) = (
        m.mass_matrix(0.0, &q, &SVector::zeros()).unwrap(),
        m.mass_matrix_inverse(0.0, &q, &SVector::zeros()).unwrap(),
    );
    let residual = (mass * inverse - nalgebra::SMatrix::<f64, 9, 9>::identity()).norm();
    let cond = condition_number(mass.transpose().as_slice());
    // Both are exact to a few ulps of M's entries; the product's error is then bounded by
    // cond(M) rounding units (times a small factor for the 9-term sums).
    assert!(residual <= 16.0 * cond * f64::EPSILON, "|M M^-1 - I| = {residual:e}, cond {cond:e}");

    // A non-finite input: an error, and the outputs keep what they held.
    let mut out = [[7.0; 9]; 9];
    let bad = [f64::NAN; 9];
    assert!(matches!(m.mass_matrix_into(0.0, &bad, &[], &mut out), Err(EvalError::NonFinite { .. })));
    assert_eq!(out, [[7.0; 9]; 9]);
}

/// Computed torque, written once over the traits: the efforts that give `a`, then the
/// accelerations those efforts give, for any robot whose efforts are its speeds' (`NW = NU`).
fn round_trip<M, const NQ: usize, const NU: usize>(
    robot: &M,
    q: &SVector<f64, NQ>,
    u: &SVector<f64, NU>,
    a: &SVector<f64, NU>,
) -> Result<SVector<f64, NU>, EvalError>
where
    M: Dynamics<NQ, NU, 0, NU> + InverseDynamics<NQ, NU, 0, NU> + Precision<Real = f64>,
{
    let p = SVector::zeros();
    let tau = robot.inverse_dynamics(0.0, q, u, a, &p)?;
    Dynamics::u_dot(robot, 0.0, q, u, &p, &tau)
}

/// `u'(τ(a)) = a` to the rounding that solving with `M` allows: the inverse dynamics (RNEA)
/// and the forward dynamics (`L^T D L`) are two algorithms, so they agree to about
/// `cond(M) ε` relative, not exactly; 16 covers the sums' lengths.
fn check_round_trip<M, const NQ: usize, const NU: usize>(robot: &M, seed: u64)
where
    M: Dynamics<NQ, NU, 0, NU> + InverseDynamics<NQ, NU, 0, NU> + MassMatrix<NQ, NU, 0, NU> + Precision<Real = f64>,
{
    let mut rng = Rng(seed);
    for _ in 0..20 {
        let (q, u) = state::<NQ, NU>(&mut rng);
        let a = SVector::<f64, NU>::from_fn(|_, _| rng.range(-3.0, 3.0));
        let back = round_trip(robot, &q, &u, &a).unwrap();
        let mass = robot.mass_matrix(0.0, &q, &SVector::zeros()).unwrap();
        let bound = (16.0 * condition_number(mass.as_slice()) * f64::EPSILON).max(1e-14);
        let error = relative(back.as_slice(), a.as_slice());
        assert!(error <= bound, "u'(tau(a)) vs a: {error:e} > {bound:e}");
    }
}

#[test]
fn one_controller_runs_on_every_robot() {
    check_round_trip(&panda::Model, 1);
    check_round_trip(&ur5::Model, 2);
    check_round_trip(&solo12_floating::Model, 3);
}

/// A contact set's functions (Eq. 96's forces in closed form, the cones, the impact, the
/// derivatives along the set) and a constrained zoo model's generalized constraint forces, at the nalgebra boundary: what the
/// module's functions compute, exactly (the same computation).
#[test]
fn the_contact_and_constraint_traits_hand_out_the_functions_values() {
    use kane_robots::solo12_floating_four_feet as feet;
    use kane_runtime::typed::{ConstraintForces, ContactForces, FrictionConeRatios, Impact};
    let (m, mut rng) = (feet::Model, Rng(42));
    let (q, u) = state::<19, 18>(&mut rng);
    let p = SVector::<f64, 12>::from_fn(|_, _| rng.range(-0.3, 0.3));
    let w = SVector::<f64, 18>::from_fn(|_, _| rng.range(-2.0, 2.0));
    let (qa, ua, pa, wa): ([f64; 19], [f64; 18], [f64; 12], [f64; 18]) = (q.into(), u.into(), p.into(), w.into());
    let (mut forces, mut ratios, mut after, mut impulses) = ([0.0; 12], [0.0; 4], [0.0; 18], [0.0; 12]);
    feet::contact_forces(0.0, &qa, &ua, &pa, &wa, &mut forces).unwrap();
    feet::friction_cone_ratios(0.0, &qa, &ua, &pa, &wa, &mut ratios).unwrap();
    feet::impact(0.0, &qa, &ua, &pa, &mut after).unwrap();
    feet::contact_impulses(0.0, &qa, &ua, &pa, &mut impulses).unwrap();
    assert_eq!(m.contact_forces(0.0, &q, &u, &p, &w).unwrap(), SVector::from(forces));
    assert_eq!(m.friction_cone_ratios(0.0, &q, &u, &p, &w).unwrap(), SVector::from(ratios));
    assert_eq!(m.impact(0.0, &q, &u, &p).unwrap(), SVector::from(after));
    assert_eq!(m.contact_impulses(0.0, &q, &u, &p).unwrap(), SVector::from(impulses));

    // The derivatives along a set's constraints (the UR5 with its tool pinned), named.
    use kane_robots::ur5_tool_pinned as tool;
    use kane_runtime::typed::ManifoldDerivatives;
    let (q, u) = state::<6, 6>(&mut rng);
    // The parameters are where the tool is held, which the derivatives do not read.
    let (p, w) = (SVector::<f64, { tool::NP }>::zeros(), SVector::<f64, 6>::from_fn(|_, _| rng.range(-2.0, 2.0)));
    let d = tool::Model.manifold_derivatives(0.0, &q, &u, &p, &w).unwrap();
    let (mut uq, mut uu, mut uw, mut fq, mut fu, mut fw) =
        ([0.0; 18], [0.0; 18], [0.0; 36], [0.0; 9], [0.0; 9], [0.0; 18]);
    let (qa, ua, wa): ([f64; 6], [f64; 6], [f64; 6]) = (q.into(), u.into(), w.into());
    tool::manifold_derivatives(0.0, &qa, &ua, &p.into(), &wa, &mut uq, &mut uu, &mut uw, &mut fq, &mut fu, &mut fw)
        .unwrap();
    let same = |m: &dyn Fn(usize, usize) -> f64, flat: &[f64], cols: usize| {
        (0..flat.len() / cols).all(|i| (0..cols).all(|j| m(i, j) == at(flat, cols, i, j)))
    };
    let ni = tool::N_INDEPENDENT;
    assert!(same(&|i, j| d.du_dq[(i, j)], &uq, ni), "du_dq");
    assert!(same(&|i, j| d.du_du[(i, j)], &uu, ni), "du_du");
    assert!(same(&|i, j| d.du_dw[(i, j)], &uw, 6), "du_dw");
    assert!(same(&|i, j| d.dforce_dq[(i, j)], &fq, ni), "dforce_dq");
    assert!(same(&|i, j| d.dforce_du[(i, j)], &fu, ni), "dforce_du");
    assert!(same(&|i, j| d.dforce_dw[(i, j)], &fw, 6), "dforce_dw");

    use kane_zoo::four_bar as bar;
    let q = SVector::<f64, 3>::from([0.4, 1.1, -0.7]);
    let u = SVector::<f64, 3>::from([0.3, -0.2, 0.5]);
    let a = SVector::<f64, 3>::from([1.0, 2.0, -1.0]);
    let p = SVector::<f64, 7>::from([1.0, 1.2, 1.5, 2.0, 1.0, 0.7, 0.5]);
    let mut fc = [0.0; 3];
    bar::constraint_forces(0.0, &q.into(), &u.into(), &a.into(), &p.into(), &[], &mut fc).unwrap();
    assert_eq!(bar::Model.constraint_forces(0.0, &q, &u, &a, &p, &SVector::zeros()).unwrap(), SVector::from(fc));
}

/// `Linearization` on the pendulum on a cart (no constraints: the states are `[q; u]`),
/// against central differences of `Dynamics` (an independent computation of the same
/// Jacobians): step `h = 1e-6` per unit state, whose error is about `ε / h + h²` times the
/// dynamics' scale, 1e-10 here, so 1e-7 of the largest entry leaves a thousandfold margin. The
/// array form must then hand out the nalgebra form's entries exactly (one computation).
#[test]
fn the_linearization_is_the_dynamics_jacobian() {
    use kane_zoo::pendulum_cart_1 as cart;
    let (m, mut rng) = (cart::Model, Rng(0x11ea));
    let p = SVector::<f64, 4>::from([1.5, 0.7, 0.9, 9.81]);
    let (q, u) = state::<2, 2>(&mut rng);
    let w = SVector::<f64, 1>::from([rng.range(-3.0, 3.0)]);
    let (a, b) = Linearization::linearize(&m, 0.0, &q, &u, &p, &w).unwrap();
    let rates = |q: &SVector<f64, 2>, u: &SVector<f64, 2>, w: &SVector<f64, 1>| {
        let (qd, ud) = (Dynamics::q_dot(&m, 0.0, q, u, &p, w).unwrap(), Dynamics::u_dot(&m, 0.0, q, u, &p, w).unwrap());
        SVector::<f64, 4>::from([qd[0], qd[1], ud[0], ud[1]])
    };
    let h = 1e-6;
    let scale = a.amax().max(b.amax());
    for k in 0..5 {
        let (mut qp, mut up, mut wp) = (q, u, w);
        let (mut qm, mut um, mut wm) = (q, u, w);
        match k {
            0 | 1 => (qp[k] += h, qm[k] -= h),
            2 | 3 => (up[k - 2] += h, um[k - 2] -= h),
            _ => (wp[0] += h, wm[0] -= h),
        };
        let column = (rates(&qp, &up, &wp) - rates(&qm, &um, &wm)) / (2.0 * h);
        let got = if k < 4 { a.column(k).into_owned() } else { b.column(0).into_owned() };
        let error = (got - column).amax();
        assert!(error <= 1e-7 * scale, "column {k}: off by {error:e} of {scale}");
    }
    let (mut aa, mut ba) = ([[0.0; 4]; 4], [[0.0; 1]; 4]);
    m.linearize_into(0.0, &q.into(), &u.into(), &p.into(), &w.into(), &mut aa, &mut ba).unwrap();
    for i in 0..4 {
        assert_eq!((aa[i], ba[i][0]), (std::array::from_fn(|j| a[(i, j)]), b[(i, 0)]), "row {i}");
    }
}
