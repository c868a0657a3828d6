//! Mass properties in exact arithmetic: a link's inertial element in its link's axes, moved
//! along fixed joints and merged into the rigid body they weld together (the parallel-axis
//! theorem), and the check that an inertia is physical.

use super::model::{Inertial, Value};
use crate::exact::Exact;
use crate::number::IntoNumber;

/// A rotation matrix (columns: the rotated axes in the reference axes).
pub(crate) type Matrix = [[Exact; 3]; 3];

/// A vector, exactly.
pub(crate) type Vector = [Exact; 3];

/// The identity.
pub(crate) fn identity() -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| Exact::int(i64::from(i == j))))
}

/// The zero vector.
pub(crate) fn zero() -> Vector {
    std::array::from_fn(|_| Exact::zero())
}

/// `a b`.
pub(crate) fn matmul(a: &Matrix, b: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| (0..3).fold(Exact::zero(), |acc, k| acc + &a[i][k] * &b[k][j])))
}

/// `aᵀ`.
pub(crate) fn transpose(a: &Matrix) -> Matrix {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i].clone()))
}

/// `a + b`.
pub(crate) fn add(a: &Vector, b: &Vector) -> Vector {
    std::array::from_fn(|i| &a[i] + &b[i])
}

/// `a · b`.
pub(crate) fn dot(a: &Vector, b: &Vector) -> Exact {
    (0..3).fold(Exact::zero(), |acc, i| acc + &a[i] * &b[i])
}

/// Mass, centre of mass and the inertia about it, in one set of axes.
#[derive(Clone, Debug)]
pub(crate) struct MassProperties {
    pub(crate) mass: Exact,
    pub(crate) center: Vector,
    pub(crate) inertia: Matrix,
}

/// `cos` and `sin` of an angle of the file. The angle is exact, but its sine and cosine are
/// not rational: they enter as the shortest decimals of their `f64` values (what any double
/// precision tool computes). One exception: an angle that `f64` cannot tell from a multiple
/// of a right angle `k π/2` (within 4 ulps: `1.5707963267948966` is how tools print π/2) is
/// that multiple, with its exact sine and cosine `0` and `±1`. Otherwise `cos(π/2)` would be
/// `6.1e-17`, a term that changes nothing a double can hold but doubles the equations'
/// terms at every such joint. `1.5708` is 3.7e-6 away from π/2 and stays as written.
fn cos_sin(angle: &Value) -> (Exact, Exact) {
    let a = angle.approx;
    let k = (a / std::f64::consts::FRAC_PI_2).round();
    let right = k * std::f64::consts::FRAC_PI_2;
    if (a - right).abs() <= 4.0 * f64::EPSILON * right.abs() {
        let (c, s) = match (k as i64).rem_euclid(4) {
            0 => (1, 0),
            1 => (0, 1),
            2 => (-1, 0),
            _ => (0, -1),
        };
        return (Exact::int(c), Exact::int(s));
    }
    let exact = |x: f64| x.into_number().expect("the cosine and sine of a finite angle are finite").to_exact();
    (exact(a.cos()), exact(a.sin()))
}

/// URDF's `rpy`: `R = Rz(yaw) Ry(pitch) Rx(roll)`, rotating the reference axes onto the new ones.
pub(crate) fn rpy_matrix(rpy: &[Value; 3]) -> Matrix {
    let (cr, sr) = cos_sin(&rpy[0]);
    let (cp, sp) = cos_sin(&rpy[1]);
    let (cy, sy) = cos_sin(&rpy[2]);
    // Rz Ry Rx multiplied out (as `rpy_matrix_f64`): a right angle's zeros and ones cost nothing.
    let (sp_sr, sp_cr) = (&sp * &sr, &sp * &cr);
    [
        [&cy * &cp, &cy * &sp_sr - &sy * &cr, &cy * &sp_cr + &sy * &sr],
        [&sy * &cp, &sy * &sp_sr + &cy * &cr, &sy * &sp_cr - &cy * &sr],
        [-&sp, &cp * &sr, &cp * &cr],
    ]
}

/// The rotation of the quaternion `q = w x y z` (any nonzero length), exactly: with
/// `n = |q|²`, `R = I + 2 (w [v]x + [v]x²) / n`, rational in the four numbers and orthogonal.
pub(crate) fn quaternion_matrix(q: &[Value; 4]) -> Matrix {
    let [w, x, y, z] = q.clone().map(|v| v.exact);
    let n = &w * &w + &x * &x + &y * &y + &z * &z;
    let two = |a: Exact| Exact::int(2) * a / &n;
    let one = Exact::int(1);
    [
        [&one - two(&y * &y + &z * &z), two(&x * &y - &w * &z), two(&x * &z + &w * &y)],
        [two(&x * &y + &w * &z), &one - two(&x * &x + &z * &z), two(&y * &z - &w * &x)],
        [two(&x * &z - &w * &y), two(&y * &z + &w * &x), &one - two(&x * &x + &y * &y)],
    ]
}

/// [`quaternion_matrix`] in `f64`, for the checks that need an order.
pub(crate) fn quaternion_matrix_f64(q: &[f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = *q;
    let n = w * w + x * x + y * y + z * z;
    let two = |a: f64| 2.0 * a / n;
    [
        [1.0 - two(y * y + z * z), two(x * y - w * z), two(x * z + w * y)],
        [two(x * y + w * z), 1.0 - two(x * x + z * z), two(y * z - w * x)],
        [two(x * z - w * y), two(y * z + w * x), 1.0 - two(x * x + y * y)],
    ]
}

/// [`rpy_matrix`] in `f64`.
pub(crate) fn rpy_matrix_f64(rpy: &[f64; 3]) -> [[f64; 3]; 3] {
    let ([cr, cp, cy], [sr, sp, sy]) = (rpy.map(f64::cos), rpy.map(f64::sin));
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// `R v`.
pub(crate) fn apply(r: &Matrix, v: &Vector) -> Vector {
    std::array::from_fn(|i| (0..3).fold(Exact::zero(), |acc, k| acc + &r[i][k] * &v[k]))
}

impl MassProperties {
    /// A link's inertial element, in the link's axes.
    pub(crate) fn of(inertial: &Inertial) -> MassProperties {
        let [ixx, ixy, ixz, iyy, iyz, izz] = inertial.inertia.clone().map(|v| v.exact);
        let in_own_axes = [[ixx, ixy.clone(), ixz.clone()], [ixy, iyy, iyz.clone()], [ixz, iyz, izz]];
        let r = inertial.origin.matrix();
        MassProperties {
            mass: inertial.mass.exact.clone(),
            center: inertial.origin.xyz.clone().map(|v| v.exact),
            inertia: matmul(&r, &matmul(&in_own_axes, &transpose(&r))),
        }
    }

    /// The same body described in axes in which the present ones are rotated by `r` and
    /// displaced by `p`.
    pub(crate) fn moved(&self, r: &Matrix, p: &Vector) -> MassProperties {
        let rc = apply(r, &self.center);
        MassProperties {
            mass: self.mass.clone(),
            center: std::array::from_fn(|i| &p[i] + &rc[i]),
            inertia: matmul(r, &matmul(&self.inertia, &transpose(r))),
        }
    }

    /// Two bodies welded together: total mass, common centre, the inertia about it.
    pub(crate) fn merged(&self, other: &MassProperties) -> MassProperties {
        let mass = &self.mass + &other.mass;
        if mass.is_zero() {
            return self.clone();
        }
        // One of the two massless (a body's first link, most often): the other's centre, the
        // inertias summed, what the general case gives without its rational divisions.
        if self.mass.is_zero() || other.mass.is_zero() {
            let center = if self.mass.is_zero() { &other.center } else { &self.center };
            let inertia = std::array::from_fn(|i| std::array::from_fn(|j| &self.inertia[i][j] + &other.inertia[i][j]));
            return MassProperties { mass, center: center.clone(), inertia };
        }
        let center: Vector =
            std::array::from_fn(|i| (&self.mass * &self.center[i] + &other.mass * &other.center[i]) / &mass);
        let about = |b: &MassProperties| -> Matrix {
            let d: Vector = std::array::from_fn(|i| &b.center[i] - &center[i]);
            let d2 = dot(&d, &d);
            std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let e = if i == j { d2.clone() } else { Exact::zero() };
                    &b.inertia[i][j] + &b.mass * &(e - &d[i] * &d[j])
                })
            })
        };
        let (a, b) = (about(self), about(other));
        let inertia = std::array::from_fn(|i| std::array::from_fn(|j| &a[i][j] + &b[i][j]));
        MassProperties { mass, center, inertia }
    }

    /// Nothing at all.
    pub(crate) fn none() -> MassProperties {
        MassProperties { mass: Exact::zero(), center: zero(), inertia: identity().map(|r| r.map(|_| Exact::zero())) }
    }
}

/// Why a rigid body's mass `m` and inertia about its centre of mass `[xx, xy, xz, yy, yz, zz]`
/// are not a body's, if they are not: a negative mass, an inertia without mass, an inertia
/// matrix that is not positive semi-definite, or one that breaks the triangle inequality of a
/// real body's principal moments (`I1 + I2 >= I3`). The last is a second
/// positive-semi-definiteness: the inertia of a mass distribution is `tr(S) 1 - S` with `S`
/// its second moment `∫ r rᵀ dm`, so `S = tr(I)/2 1 - I` must be positive semi-definite (its
/// eigenvalues are `(I1 + I2 - I3) / 2` and the like), and that implies the first. Both run in
/// `f64` and allow 1e-12 of `scale` (the robot's largest moment of inertia, so that the
/// allowance is the same for every body: a point mass's merged inertia of `-5e-20` kg m² next
/// to moments of `1e-1` is rounding in the file's decimals, not a body) to the power of each
/// minor. A thin rod or a flat plate sits on the triangle's edge, so the allowance matters.
pub(crate) fn unphysical(m: f64, inertia: [f64; 6], scale: f64) -> Option<String> {
    let [xx, xy, xz, yy, yz, zz] = inertia;
    if m < 0.0 {
        return Some(format!("the mass {m} is negative"));
    }
    let written = format!("(ixx {xx}, ixy {xy}, ixz {xz}, iyy {yy}, iyz {yz}, izz {zz})");
    if m == 0.0 && inertia.iter().any(|v| *v != 0.0) {
        return Some(format!("the mass is zero but the inertia {written} is not (a massless body has neither)"));
    }
    if !semi_definite(inertia, scale) {
        return Some(format!("the inertia {written} is not positive semi-definite"));
    }
    let half = (xx + yy + zz) / 2.0;
    if !semi_definite([half - xx, -xy, -xz, half - yy, -yz, half - zz], scale) {
        return Some(format!(
            "the inertia {written} breaks the triangle inequality of principal moments (I1 + I2 >= I3): \
             no distribution of mass has it"
        ));
    }
    None
}

/// Whether the symmetric `[xx, xy, xz, yy, yz, zz]` is positive semi-definite: every
/// principal minor non-negative, to 1e-12 of `scale` (at least the largest diagonal entry)
/// to the minor's power.
fn semi_definite([xx, xy, xz, yy, yz, zz]: [f64; 6], scale: f64) -> bool {
    let scale = scale.max(xx.abs()).max(yy.abs()).max(zz.abs());
    let tol = |power: i32| -1e-12 * scale.powi(power);
    let minors2 = [xx * yy - xy * xy, xx * zz - xz * xz, yy * zz - yz * yz];
    let det = xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
    [xx, yy, zz].iter().all(|d| *d >= tol(1)) && minors2.iter().all(|d| *d >= tol(2)) && det >= tol(3)
}
