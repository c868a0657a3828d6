//! The constraints in velocity form, solved for the dependent speeds: `u_D = A u_I + B`
//! (Eq. 5), with `A'` and `B'` along the motion for the acceleration form (Eq. 12), the
//! configuration constraints `f(q, t)` and the velocity residuals `u_D - A u_I - B`.

use crate::error::{KaneError, Result};
use crate::linsolve;
use crate::motion::Motion;
use crate::simplify::simplify;
use crate::substitute::substitute;
use crate::system::Constraint;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};

/// `A`, `B`, `A'`, `B'` and the residuals.
pub(crate) struct ConstraintMatrices {
    pub(crate) a: Vec<Vec<Atom>>,
    pub(crate) b: Vec<Atom>,
    pub(crate) a_dot: Vec<Vec<Atom>>,
    pub(crate) b_dot: Vec<Atom>,
    pub(crate) position_residuals: Vec<Atom>,
    pub(crate) velocity_residuals: Vec<Atom>,
}

/// The constraint matrices of the motion's system with `p` independent speeds; refuses a count
/// of constraints other than the dependent speeds', constraints that are not linear in the
/// speeds, a speed nothing moves, and constraints that cannot be solved for `u_D`.
pub(crate) fn constraint_matrices(m: &mut Motion<'_>, p: usize) -> Result<ConstraintMatrices> {
    let (rows, position_residuals) = velocity_rows(m)?;
    let n = m.n();
    if rows.len() != n - p {
        return Err(KaneError::ConstraintMismatch {
            detail: format!(
                "{} constraint equation(s) for {} dependent speed(s); each dependent speed needs exactly one",
                rows.len(),
                n - p
            ),
        });
    }
    let sy = &m.system.symbols;
    let zero_speeds: HashMap<Symbol, Atom> = sy.speeds.iter().map(|(_, s)| (*s, Atom::num(0))).collect();
    let mut m_i = vec![vec![Atom::num(0); p]; n - p];
    let mut m_d = vec![vec![Atom::num(0); n - p]; n - p];
    let mut g0 = vec![Atom::num(0); n - p];
    for (k, g) in rows.iter().enumerate() {
        for s in 0..n {
            let c = simplify(&g.derivative(m.speed(s)));
            if sy.has_speed(&c) {
                return Err(KaneError::NotLinearInSpeeds { context: format!("constraint `{g}`") });
            }
            m.moved[s] |= !c.is_zero();
            if s < p { m_i[k][s] = c } else { m_d[k][s - p] = c }
        }
        g0[k] = -simplify(&substitute(g, &zero_speeds));
    }
    if let Some(k) = m.moved.iter().position(|moved| !moved) {
        return Err(KaneError::UnusedSpeed { speed: sy.speeds[m.order[k]].0.clone() });
    }
    let (a, b) = if n == p { (vec![], vec![]) } else { solved_for_dependent(m, m_i, m_d, &g0)? };
    let a_dot = a.iter().map(|r| r.iter().map(|x| m.dt(x).map(|d| simplify(&d))).collect()).collect::<Result<_>>()?;
    let b_dot = b.iter().map(|x| m.dt(x).map(|d| simplify(&d))).collect::<Result<_>>()?;
    let velocity_residuals = (0..n - p)
        .map(|k| {
            let mut r = Atom::var(m.speed(p + k)) - &b[k];
            for s in 0..p {
                r -= &(&a[k][s] * &Atom::var(m.speed(s)));
            }
            simplify(&r)
        })
        .collect();
    Ok(ConstraintMatrices { a, b, a_dot, b_dot, position_residuals, velocity_residuals })
}

/// Every constraint as a velocity-level row (configuration constraints differentiated), and
/// the configuration constraints themselves.
fn velocity_rows(m: &mut Motion<'_>) -> Result<(Vec<Atom>, Vec<Atom>)> {
    let mut rows = Vec::new();
    let mut position_residuals = Vec::new();
    for c in &m.system.constraints {
        match c {
            Constraint::Configuration(g) => {
                position_residuals.push(g.clone());
                rows.push(simplify(&m.dt(g)?));
            }
            Constraint::Velocity(g) => rows.push(g.clone()),
            Constraint::NoSlip { frame, center, offset, direction } => {
                let v = m.velocity(*center)? + m.frames.cross(&m.frames.ang_vel(*frame, m.system.inertial), offset);
                rows.push(simplify(&m.frames.dot(&v, direction)));
            }
        }
    }
    Ok((rows, position_residuals))
}

/// `M_D u_D + M_I u_I = g0` solved: `A = -M_D^{-1} M_I`, `B = M_D^{-1} g0`.
fn solved_for_dependent(
    m: &Motion<'_>,
    m_i: Vec<Vec<Atom>>,
    m_d: Vec<Vec<Atom>>,
    g0: &[Atom],
) -> Result<(Vec<Vec<Atom>>, Vec<Atom>)> {
    let p = m.n() - m_d.len();
    let mut rhs: Vec<Vec<Atom>> = m_i.iter().map(|r| r.iter().map(|x| -x).collect()).collect();
    for (r, g) in rhs.iter_mut().zip(g0) {
        r.push(g.clone());
    }
    let x = linsolve::solve(m_d, rhs, &crate::kane::reference_configuration(&m.system.symbols)).ok_or_else(|| {
        KaneError::ConstraintMismatch {
            detail: "the constraints cannot be solved for the dependent speeds (their coefficient matrix is singular)"
                .into(),
        }
    })?;
    Ok((x.iter().map(|r| r[..p].to_vec()).collect(), x.iter().map(|r| r[p].clone()).collect()))
}

#[cfg(test)]
mod tests {
    use crate::frame::Axis;
    use crate::kane::derive;
    use crate::simplify::assert_same;
    use crate::{System, Vector};
    use symbolica::atom::Atom;

    /// Two particles on a line with `u2 = u1 + c t` given in velocity form as `u2 - u1 - c t = 0`.
    /// By hand: `A = 1`, `B = c t`, `A' = 0`, `B' = c`, velocity residual `u2 - u1 - c t`, and
    /// no configuration constraint.
    #[test]
    fn a_rheonomic_velocity_constraint_gives_a_and_b_by_hand() {
        let mut s = System::new("hand_joined").unwrap();
        let (x1, x2) = (s.coordinate("x1").unwrap(), s.coordinate("x2").unwrap());
        let u1 = s.speed("u1").unwrap();
        let u2 = s.dependent_speed("u2").unwrap();
        let c = s.parameter("c").unwrap();
        let t = s.time();
        s.kinematic(&x1, u1.clone()).unwrap();
        s.kinematic(&x2, u2.clone()).unwrap();
        s.velocity_constraint(&u2 - &u1 - &c * &t).unwrap();
        let (n, o) = (s.inertial_frame(), s.origin());
        let m = s.parameter("m").unwrap();
        for (name, x) in [("P1", &x1), ("P2", &x2)] {
            let p = s.point_at(name, o, Vector::unit(n, Axis::X) * x).unwrap();
            s.particle(name, p, m.clone()).unwrap();
        }
        let eqs = derive(&s).unwrap();
        assert_same(&eqs.a[0][0], &Atom::num(1), "A");
        assert_same(&eqs.b[0], &(&c * &t), "B");
        assert_same(&eqs.a_dot[0][0], &Atom::num(0), "A'");
        assert_same(&eqs.b_dot[0], &c, "B'");
        assert_same(&eqs.velocity_residuals[0], &(&u2 - &u1 - &c * &t), "u_D - A u_I - B");
        assert!(eqs.position_residuals.is_empty());
    }
}
