//! Generalized active forces `F` and the generalized inertia forces `F* = -Q u' - L`, formed
//! from accelerations as the paper recommends (not from kinetic energy): for a particle of
//! mass `m` with partial velocities `v_r` and acceleration `a = sum_s v_s u_s' + a_rem`,
//! `Q_rs = m v_r · v_s` and `L_r = m v_r · a_rem`; a rigid body adds the same with its angular
//! velocity and inertia.

use crate::arith::batch;
use crate::error::Result;
use crate::frame::Frames;
use crate::motion::Motion;
use crate::simplify::simplify;
use crate::system::{Body, Inertia, Load};
use crate::vector::Vector;
use symbolica::atom::Atom;

/// `F`, `Q` and `L`, one entry per speed in `u` order.
pub(crate) struct GeneralizedForces {
    pub(crate) f: Vec<Atom>,
    pub(crate) q: Vec<Vec<Atom>>,
    pub(crate) l: Vec<Atom>,
}

/// The terms of `F`, `Q` and `L`, summed once at the end (one n-way merge per entry instead of
/// a re-normalization of a growing sum for every body).
struct Terms {
    f: Vec<Vec<Atom>>,
    q: Vec<Vec<Vec<Atom>>>,
    l: Vec<Vec<Atom>>,
}

impl Terms {
    /// `Q_rs += d_rs` (both halves) and `L_r += l_r` for partials `vr` of a point or frame:
    /// `d(r, s)` and `l(r)` are the terms, formed in one workspace batch.
    fn inertia(
        &mut self,
        vr: &[Vector],
        l: impl Fn(&crate::arith::Arith<'_>, usize) -> Atom,
        d: impl Fn(&crate::arith::Arith<'_>, usize, usize) -> Atom,
    ) {
        let n = vr.len();
        batch(|ar| {
            for r in 0..n {
                if vr[r].is_zero() {
                    continue;
                }
                self.l[r].push(l(ar, r));
                // Q is symmetric: each pair once.
                for s in r..n {
                    if !vr[s].is_zero() {
                        let d = d(ar, r, s);
                        if s != r {
                            self.q[s][r].push(d.clone());
                        }
                        self.q[r][s].push(d);
                    }
                }
            }
        });
    }
}

/// `F`, `Q` and `L` of the system's loads and bodies.
pub(crate) fn generalized_forces(m: &mut Motion<'_>) -> Result<GeneralizedForces> {
    let n = m.n();
    let system = m.system;
    let mut t = Terms { f: vec![vec![]; n], q: vec![vec![vec![]; n]; n], l: vec![vec![]; n] };
    let mut count = crate::progress::Count::of(system.loads.len() + system.bodies.len());
    for load in &system.loads {
        count.next();
        let (vr, along) = match load {
            Load::Force { point, force } => {
                let ctx = format!("the velocity of point `{}`", system.points[point.0].name);
                let v = m.velocity(*point)?;
                (m.partials(&v, &ctx)?, force)
            }
            Load::Torque { frame, torque } => {
                let w = m.angular_velocity(*frame);
                (m.partials(&w, &format!("the angular velocity of frame `{}`", m.frames.name(*frame)))?, torque)
            }
        };
        for k in 0..n {
            t.f[k].push(m.frames.dot(&vr[k], along));
        }
    }
    for body in &system.bodies {
        count.next();
        let (name, point, mass) = body.mass_point();
        let v = m.velocity(point)?;
        let vr = m.partials(&v, &format!("the velocity of `{name}`"))?;
        // Acceleration without the u' terms: a = sum_s v_s u_s' + a_rem.
        let a_rem = m.dt_vector(&v)?.map(simplify);
        let frames = &m.frames;
        let mvr: Vec<Vector> = batch(|ar| vr.iter().map(|v| v.scaled_in(ar, mass)).collect());
        t.inertia(&vr, |ar, r| frames.dot_in(ar, &mvr[r], &a_rem), |ar, r, s| frames.dot_in(ar, &mvr[r], &vr[s]));
        if let Body::Rigid { frame, inertia, .. } = body {
            let w = m.angular_velocity(*frame);
            let wr = m.partials(&w, &format!("the angular velocity of `{name}`"))?;
            let alpha_rem = m.dt_vector(&w)?.map(simplify);
            let frames = &m.frames;
            let iw = dyadic_dot(frames, inertia, &w);
            let torque_rem = dyadic_dot(frames, inertia, &alpha_rem) + frames.cross(&w, &iw);
            let iwr: Vec<Vector> = wr.iter().map(|w| dyadic_dot(frames, inertia, w)).collect();
            t.inertia(
                &wr,
                |ar, r| frames.dot_in(ar, &wr[r], &torque_rem),
                |ar, r, s| frames.dot_in(ar, &wr[r], &iwr[s]),
            );
        }
    }
    let sum = |t: &Vec<Atom>| simplify(&Atom::add_many(t.iter()));
    // Q is symmetric and its terms were pushed to both halves: sum the upper half, mirror it.
    let mut q: Vec<Vec<Atom>> =
        t.q.iter()
            .enumerate()
            .map(|(r, row)| row.iter().enumerate().map(|(s, t)| if s >= r { sum(t) } else { Atom::num(0) }).collect())
            .collect();
    for r in 0..n {
        for s in 0..r {
            q[r][s] = q[s][r].clone();
        }
    }
    Ok(GeneralizedForces { f: t.f.iter().map(sum).collect(), q, l: t.l.iter().map(sum).collect() })
}

/// `I · w` for a dyadic given in its frame.
pub(crate) fn dyadic_dot(frames: &Frames, inertia: &Inertia, w: &Vector) -> Vector {
    let c = frames.express(w, inertia.frame).components(inertia.frame);
    let m = &inertia.matrix;
    let rows = batch(|ar| {
        let row =
            |i: usize| ar.sum(&(0..3).map(|j| ar.mul(&m[i][j], &c[j])).filter(|p| !p.is_zero()).collect::<Vec<_>>());
        [row(0), row(1), row(2)]
    });
    Vector::from_components(inertia.frame, rows)
}

#[cfg(test)]
mod tests {
    use crate::frame::Axis;
    use crate::kane::{Outputs, derive_for};
    use crate::simplify::assert_same;
    use crate::{System, Vector};
    use symbolica::atom::{Atom, AtomCore};

    /// A particle `m` at `l B.x` on a frame `B` turned by `theta` about `N.z`, gravity `-g N.y`.
    /// By hand: `v = l u B.y`, so `Q = m l^2`, `L = 0` (the centripetal acceleration is normal
    /// to the partial velocity), `F = l B.y · (-m g N.y) = -m g l cos(theta)`; `T = m l^2 u^2/2`,
    /// `V = m g l sin(theta)`.
    #[test]
    fn a_pendulum_has_the_forces_and_energies_worked_by_hand() {
        let mut s = System::new("hand_pendulum").unwrap();
        let theta = s.coordinate("theta").unwrap();
        let u = s.speed("u").unwrap();
        let (m, l, g) = (s.parameter("m").unwrap(), s.parameter("l").unwrap(), s.parameter("g").unwrap());
        s.kinematic(&theta, u.clone()).unwrap();
        let n = s.inertial_frame();
        let b = s.orient_axis("B", n, Axis::Z, &theta).unwrap();
        let o = s.origin();
        let p = s.point_at("P", o, Vector::unit(b, Axis::X) * &l).unwrap();
        s.particle("P", p, m.clone()).unwrap();
        s.gravity(Vector::unit(n, Axis::Y) * &(-&g)).unwrap();
        let eqs = derive_for(&s, Outputs { energy: true, ..Outputs::default() }).unwrap();
        assert_same(&eqs.q_matrix[0][0], &(&m * &l * &l), "Q");
        assert_same(&eqs.l[0], &Atom::num(0), "L");
        assert_same(&eqs.f[0], &(-(&m * &g * &l * theta.cos())), "F");
        let [t, v] = eqs.energy.clone().expect("gravity alone: energies are defined");
        assert_same(&t, &(&m * &l * &l * &u * &u / Atom::num(2)), "T");
        assert_same(&v, &(&m * &g * &l * theta.sin()), "V");
    }
}
