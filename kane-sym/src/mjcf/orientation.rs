//! MJCF's five ways of writing a frame's orientation, each made the quaternion `w x y z` the
//! MuJoCo compiler makes of it (`mjs_resolveOrientation`): `quat` as written (exact; its
//! length divided out exactly by the tree), `axisangle`, `euler` (in the compiler's `angle`
//! unit and `eulerseq` order), `xyaxes` and `zaxis`, whose sines, cosines and square roots
//! are computed in `f64` as MuJoCo computes them and enter as the shortest decimals of
//! those values.

/// The compiler's settings that orientations are read with.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Angles {
    /// Angles in degrees (MuJoCo's default) rather than radians.
    pub(crate) degree: bool,
    /// `eulerseq`: three of `xyzXYZ`, lower case for the rotating axes, upper case for fixed.
    pub(crate) sequence: [u8; 3],
}

impl Default for Angles {
    fn default() -> Self {
        Angles { degree: true, sequence: *b"xyz" }
    }
}

impl Angles {
    fn radians(&self, a: f64) -> f64 {
        if self.degree { a * std::f64::consts::PI / 180.0 } else { a }
    }

    /// `euler`: a rotation about each axis of the sequence in turn, composed on the right
    /// for rotating axes and on the left for fixed ones.
    pub(crate) fn euler(&self, angles: [f64; 3]) -> [f64; 4] {
        let mut q = [1.0, 0.0, 0.0, 0.0];
        for (&axis, angle) in self.sequence.iter().zip(angles) {
            let half = self.radians(angle) / 2.0;
            let mut turn = [half.cos(), 0.0, 0.0, 0.0];
            turn[1 + usize::from(axis.to_ascii_lowercase() - b'x')] = half.sin();
            q = if axis.is_ascii_lowercase() { multiply(&q, &turn) } else { multiply(&turn, &q) };
        }
        q
    }

    /// `axisangle`: the angle about the axis made unit.
    pub(crate) fn axis_angle(&self, v: [f64; 4]) -> Option<[f64; 4]> {
        let axis = unit([v[0], v[1], v[2]])?;
        let half = self.radians(v[3]) / 2.0;
        let s = half.sin();
        Some([half.cos(), s * axis[0], s * axis[1], s * axis[2]])
    }
}

/// `xyaxes`: the frame's x axis, and its y axis made orthogonal to x; z completes them.
pub(crate) fn xy_axes(v: [f64; 6]) -> Option<[f64; 4]> {
    let x = unit([v[0], v[1], v[2]])?;
    let y = [v[3], v[4], v[5]];
    let d = dot(&x, &y);
    let y = unit([y[0] - d * x[0], y[1] - d * x[1], y[2] - d * x[2]])?;
    let z = unit(cross(&x, &y))?;
    Some(matrix_quaternion([[x[0], y[0], z[0]], [x[1], y[1], z[1]], [x[2], y[2], z[2]]]))
}

/// `zaxis`: the shortest rotation taking the z axis to the one given.
pub(crate) fn z_axis(v: [f64; 3]) -> Option<[f64; 4]> {
    let z = unit(v)?;
    let axis = cross(&[0.0, 0.0, 1.0], &z);
    let s = dot(&axis, &axis).sqrt();
    let axis = if s < 1e-10 { [1.0, 0.0, 0.0] } else { axis.map(|a| a / s) };
    let half = s.atan2(z[2]) / 2.0;
    Some([half.cos(), half.sin() * axis[0], half.sin() * axis[1], half.sin() * axis[2]])
}

/// The Hamilton product `a b` of quaternions `w x y z`.
pub(crate) fn multiply(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// The unit quaternion of a rotation matrix (Shepperd's method: from its largest diagonal).
fn matrix_quaternion(r: [[f64; 3]; 3]) -> [f64; 4] {
    let trace = r[0][0] + r[1][1] + r[2][2];
    if trace > 0.0 {
        let s = 0.5 / (trace + 1.0).sqrt();
        return [0.25 / s, (r[2][1] - r[1][2]) * s, (r[0][2] - r[2][0]) * s, (r[1][0] - r[0][1]) * s];
    }
    let i = (0..3).fold(0, |m, k| if r[k][k] > r[m][m] { k } else { m });
    let (j, k) = ((i + 1) % 3, (i + 2) % 3);
    let s = 2.0 * (1.0 + r[i][i] - r[j][j] - r[k][k]).sqrt();
    let mut q = [0.0; 4];
    q[0] = (r[k][j] - r[j][k]) / s;
    q[1 + i] = 0.25 * s;
    q[1 + j] = (r[j][i] + r[i][j]) / s;
    q[1 + k] = (r[k][i] + r[i][k]) / s;
    q
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn cross(a: &[f64; 3], b: &[f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// `v / |v|`, or `None` for a zero (or not finite) vector.
fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    let n = dot(&v, &v).sqrt();
    (n > 0.0 && n.is_finite()).then(|| v.map(|x| x / n))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 4], b: [f64; 4]) -> bool {
        // Equal rotations up to the quaternion's sign; 1e-15 is a few ulps of unit numbers.
        let same = a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-15);
        let opposite = a.iter().zip(&b).all(|(x, y)| (x + y).abs() < 1e-15);
        same || opposite
    }

    #[test]
    fn every_orientation_of_a_quarter_turn_about_z_is_one_quaternion() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let want = [h, 0.0, 0.0, h];
        let degree = Angles::default();
        assert!(close(degree.euler([0.0, 0.0, 90.0]), want));
        assert!(close(degree.axis_angle([0.0, 0.0, 2.0, 90.0]).unwrap(), want));
        assert!(close(xy_axes([0.0, 1.0, 0.0, -1.0, 0.0, 0.0]).unwrap(), want));
        let radian = Angles { degree: false, sequence: *b"XYZ" };
        assert!(close(radian.euler([0.0, 0.0, std::f64::consts::FRAC_PI_2]), want));
        // z onto x: a quarter turn about y.
        assert!(close(z_axis([1.0, 0.0, 0.0]).unwrap(), [h, 0.0, h, 0.0]));
    }

    #[test]
    fn rotating_and_fixed_sequences_compose_in_opposite_orders() {
        let rotating = Angles { degree: true, sequence: *b"xyz" }.euler([30.0, 40.0, 50.0]);
        let fixed = Angles { degree: true, sequence: *b"ZYX" }.euler([50.0, 40.0, 30.0]);
        assert!(close(rotating, fixed));
    }
}
