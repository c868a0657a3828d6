//! The benchmark bicycle's linearized lean and steer equations, from the generated nonlinear
//! model.
//!
//! Meijaard et al. (2007) write the linearized equations about upright, straight running at
//! forward speed `v` as `M q'' + v C1 q' + (g K0 + v^2 K2) q = f` with `q = (phi, delta)` and
//! `f = (T_phi, T_delta)`. Nothing of that form is typed in here: [`benchmark_matrices`] calls
//! the generated `linearize` of `whipple_bicycle` (exact Jacobians of the full nonlinear
//! model, with the pitch and the five dependent speeds eliminated through the constraints) and
//! reads the matrices off its state-space form `x' = A x + B w`:
//! `M^-1` is the block of `B` mapping the two torques to the two accelerations, and
//! `K(v) = -M A_(u,q)`, `C(v) = -M A_(u,u)` on the lean and steer rows and columns.

use kane_zoo::whipple_bicycle as bike;

/// The benchmark's parameters in the generated model's order, with `lambda = pi/10`.
pub fn benchmark_parameters() -> Result<[f64; bike::NP], String> {
    let mut p = [f64::NAN; bike::NP];
    for (k, name) in bike::PARAMETERS.iter().enumerate() {
        p[k] = if *name == "lambda" {
            std::f64::consts::PI / 10.0
        } else {
            let (_, num, den) = kane_sym::bicycle_benchmark::BENCHMARK_PARAMETERS
                .iter()
                .find(|(n, _, _)| n == name)
                .ok_or_else(|| format!("the benchmark table has no parameter `{name}`"))?;
            *num as f64 / *den as f64
        };
    }
    Ok(p)
}

/// A 2 × 2 matrix, rows and columns `(phi, delta)`.
pub type Mat2 = [[f64; 2]; 2];

/// `M`, `C1`, `K0`, `K2` and the gravity they were read with.
#[derive(Clone, Copy, Debug)]
pub struct Benchmark {
    /// Mass matrix.
    pub m: Mat2,
    /// Velocity-proportional damping-like matrix (`C(v) = v C1`).
    pub c1: Mat2,
    /// Gravity stiffness (`K(v) = g K0 + v^2 K2`).
    pub k0: Mat2,
    /// Velocity stiffness.
    pub k2: Mat2,
    /// `g`.
    pub g: f64,
}

fn index(names: &[&str], name: &str) -> Result<usize, String> {
    names.iter().position(|n| *n == name).ok_or_else(|| format!("whipple_bicycle has no `{name}`"))
}

/// `M`, `C(v)` and `K(v)` at forward speed `v` from the generated linearization.
pub fn lean_steer(p: &[f64; bike::NP], v: f64) -> Result<(Mat2, Mat2, Mat2), String> {
    let q = [0.0; bike::NQ];
    let mut u = [0.0; bike::NU];
    let r_r = p[index(&bike::PARAMETERS, "rR")?];
    u[index(&bike::SPEEDS, "u_thetaR")?] = -v / r_r;
    // Dependent speeds from the constraints, u_D = A u_I (B = 0: the constraints are
    // scleronomic), so the point is on the constraint manifold.
    let mut a = [0.0; bike::N_VELOCITY_CONSTRAINTS * bike::N_INDEPENDENT];
    bike::constraint_matrix(0.0, &q, p, &[0.0; bike::NW], &mut a).map_err(|e| format!("{e:?}"))?;
    for r in 0..bike::N_VELOCITY_CONSTRAINTS {
        u[bike::N_INDEPENDENT + r] = (0..bike::N_INDEPENDENT).map(|s| a[r * bike::N_INDEPENDENT + s] * u[s]).sum();
    }
    let mut am = [[0.0; bike::N_STATES]; bike::N_STATES];
    let mut bm = [[0.0; bike::NW]; bike::N_STATES];
    bike::linearize(0.0, &q, &u, p, &[0.0; bike::NW], &mut am, &mut bm).map_err(|e| format!("linearize: {e:?}"))?;
    let qi = [index(&bike::STATES, "phi")?, index(&bike::STATES, "delta")?];
    let ui = [index(&bike::STATES, "u_phi")?, index(&bike::STATES, "u_delta")?];
    let wi = [index(&bike::INPUTS, "T_phi")?, index(&bike::INPUTS, "T_delta")?];
    let minv: Mat2 = [[bm[ui[0]][wi[0]], bm[ui[0]][wi[1]]], [bm[ui[1]][wi[0]], bm[ui[1]][wi[1]]]];
    let m = inv2(&minv)?;
    let block = |cols: [usize; 2]| -> Mat2 {
        [[am[ui[0]][cols[0]], am[ui[0]][cols[1]]], [am[ui[1]][cols[0]], am[ui[1]][cols[1]]]]
    };
    let neg_m_times = |x: Mat2| -> Mat2 {
        let mut o = [[0.0; 2]; 2];
        for i in 0..2 {
            for j in 0..2 {
                o[i][j] = -(m[i][0] * x[0][j] + m[i][1] * x[1][j]);
            }
        }
        o
    };
    Ok((m, neg_m_times(block(ui)), neg_m_times(block(qi))))
}

fn inv2(a: &Mat2) -> Result<Mat2, String> {
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    if !(det.abs() > 0.0) || !det.is_finite() {
        return Err("the lean/steer block of B is singular".into());
    }
    Ok([[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]])
}

/// The benchmark matrices: `K0 = K(0)/g`, `C1 = C(1)`, `K2 = K(1) - g K0`.
pub fn benchmark_matrices(p: &[f64; bike::NP]) -> Result<Benchmark, String> {
    let g = p[index(&bike::PARAMETERS, "g")?];
    let (m, _, k_0) = lean_steer(p, 0.0)?;
    let (_, c_1, k_1) = lean_steer(p, 1.0)?;
    let mut k0 = [[0.0; 2]; 2];
    let mut k2 = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            k0[i][j] = k_0[i][j] / g;
            k2[i][j] = k_1[i][j] - k_0[i][j];
        }
    }
    Ok(Benchmark { m, c1: c_1, k0, k2, g })
}

impl Benchmark {
    /// Coefficients `a4..a0` of `det(M s^2 + v C1 s + g K0 + v^2 K2)`.
    pub fn characteristic(&self, v: f64) -> [f64; 5] {
        // Entry (i, j) is the quadratic m s^2 + c s + k.
        let e = |i: usize, j: usize| [self.m[i][j], v * self.c1[i][j], self.g * self.k0[i][j] + v * v * self.k2[i][j]];
        let mulq = |a: [f64; 3], b: [f64; 3]| {
            [
                a[0] * b[0],
                a[0] * b[1] + a[1] * b[0],
                a[0] * b[2] + a[1] * b[1] + a[2] * b[0],
                a[1] * b[2] + a[2] * b[1],
                a[2] * b[2],
            ]
        };
        let (d, o) = (mulq(e(0, 0), e(1, 1)), mulq(e(0, 1), e(1, 0)));
        [d[0] - o[0], d[1] - o[1], d[2] - o[2], d[3] - o[3], d[4] - o[4]]
    }

    /// The four eigenvalues at speed `v`, sorted by real part then imaginary part.
    pub fn eigenvalues(&self, v: f64) -> Vec<(f64, f64)> {
        let minv = inv2(&self.m).expect("M is positive definite");
        let mut a = nalgebra::Matrix4::<f64>::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for i in 0..2 {
            for j in 0..2 {
                let (mut k, mut c) = (0.0, 0.0);
                for l in 0..2 {
                    k += minv[i][l] * (self.g * self.k0[l][j] + v * v * self.k2[l][j]);
                    c += minv[i][l] * v * self.c1[l][j];
                }
                a[(2 + i, j)] = -k;
                a[(2 + i, 2 + j)] = -c;
            }
        }
        let mut ev: Vec<(f64, f64)> = a.complex_eigenvalues().iter().map(|z| (z.re, z.im)).collect();
        ev.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        ev
    }

    /// The weave speed: where the oscillatory pair crosses to the left half-plane, the zero of
    /// the Routh–Hurwitz determinant `a3 a2 a1 - a4 a1^2 - a3^2 a0` of the quartic.
    pub fn weave_speed(&self) -> Result<f64, String> {
        let h = |v: f64| {
            let a = self.characteristic(v);
            a[1] * a[2] * a[3] - a[0] * a[3] * a[3] - a[1] * a[1] * a[4]
        };
        // Stable between the weave and capsize speeds: the weave speed is the first sign
        // change of the determinant below the capsize speed.
        let vc = self.capsize_speed()?;
        let mut hi = vc;
        while hi > 0.01 {
            let lo = hi - 0.01;
            if h(lo) * h(hi) < 0.0 {
                return bisect(h, lo, hi, "weave");
            }
            hi = lo;
        }
        Err("no weave speed below the capsize speed".into())
    }

    /// The capsize speed: where the real capsize root crosses zero, `a0(v) = det(g K0 + v^2 K2) = 0`.
    pub fn capsize_speed(&self) -> Result<f64, String> {
        // a0 is a quadratic in v^2; its positive root.
        let gk = |i: usize, j: usize| self.g * self.k0[i][j];
        let k2 = &self.k2;
        let (c2, c1, c0) = (
            k2[0][0] * k2[1][1] - k2[0][1] * k2[1][0],
            gk(0, 0) * k2[1][1] + k2[0][0] * gk(1, 1) - gk(0, 1) * k2[1][0] - k2[0][1] * gk(1, 0),
            gk(0, 0) * gk(1, 1) - gk(0, 1) * gk(1, 0),
        );
        let v2 = if c2.abs() < 1e-300 {
            -c0 / c1
        } else {
            let disc = (c1 * c1 - 4.0 * c2 * c0).sqrt();
            let roots = [(-c1 + disc) / (2.0 * c2), (-c1 - disc) / (2.0 * c2)];
            roots.into_iter().filter(|r| *r > 0.0).fold(f64::NAN, f64::min)
        };
        if !(v2 > 0.0) {
            return Err("no capsize speed: det(g K0 + v^2 K2) has no positive root in v^2".into());
        }
        Ok(v2.sqrt())
    }
}

/// A sign change of `f` in `[lo, hi]`, bisected to adjacent floating-point numbers.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, what: &str) -> Result<f64, String> {
    let (mut flo, fhi) = (f(lo), f(hi));
    if !(flo * fhi < 0.0) {
        return Err(format!("no {what} speed between {lo} and {hi} m/s"));
    }
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return Ok(if f(lo).abs() <= f(hi).abs() { lo } else { hi });
        }
        let fm = f(mid);
        if fm == 0.0 {
            return Ok(mid);
        }
        if (fm < 0.0) == (flo < 0.0) {
            lo = mid;
            flo = fm;
        } else {
            hi = mid;
        }
    }
}
