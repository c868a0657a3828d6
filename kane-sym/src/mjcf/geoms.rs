//! A body's mass from its geoms, as MuJoCo's compiler takes it for a body without
//! `<inertial>` (`inertiafromgeom="auto"`): each solid primitive's mass (its `mass`, else
//! `density` × volume, density 1000 by default) and inertia about its centre in its axes,
//! summed about their common centre of mass (parallel axes). MuJoCo computes these in `f64`
//! (the volumes hold π); so does kane, and the body's inertial element enters as the shortest
//! decimals of those values.

use crate::error::Result;
use crate::tree::{Inertial, Origin, Value};

/// A primitive's shape, with its half-sizes in its own axes.
#[derive(Clone, Debug)]
pub(crate) enum Shape {
    Sphere(f64),
    /// Radius and half-length of the cylindrical part (along z).
    Capsule(f64, f64),
    Cylinder(f64, f64),
    /// Half-sizes along x, y, z.
    Box([f64; 3]),
    Ellipsoid([f64; 3]),
    /// A type whose inertia kane does not compute (`mesh`, `plane`, `hfield`, `sdf`).
    Other(String),
}

/// A geom as far as its mass goes.
#[derive(Clone, Debug)]
pub(crate) struct Geom {
    pub(crate) name: String,
    pub(crate) shape: Shape,
    /// Its centre, and its orientation (`w x y z`, unit), in its body's frame.
    pub(crate) pos: [f64; 3],
    pub(crate) quat: [f64; 4],
    /// `mass`, when given; else `density` × volume.
    pub(crate) mass: Option<f64>,
    pub(crate) density: f64,
}

impl Geom {
    /// The geom as placed in its body by the `<frame>`s around it (`outer`), in `f64`.
    pub(crate) fn placed_in(mut self, outer: Option<&Origin>) -> Geom {
        let Some(outer) = outer else { return self };
        let q = outer.quaternion.clone().map_or([1.0, 0.0, 0.0, 0.0], |q| q.map(|v| v.approx));
        let n = q.iter().map(|x| x * x).sum::<f64>().sqrt();
        let r = crate::tree::mass::quaternion_matrix_f64(&q);
        self.pos = std::array::from_fn(|i| outer.xyz[i].approx + (0..3).map(|k| r[i][k] * self.pos[k]).sum::<f64>());
        self.quat = super::orientation::multiply(&q.map(|x| x / n), &self.quat);
        self
    }

    fn volume(&self) -> f64 {
        use std::f64::consts::PI;
        match &self.shape {
            Shape::Sphere(r) => 4.0 / 3.0 * PI * r * r * r,
            Shape::Capsule(r, h) => PI * r * r * 2.0 * h + 4.0 / 3.0 * PI * r * r * r,
            Shape::Cylinder(r, h) => PI * r * r * 2.0 * h,
            Shape::Box([a, b, c]) => 8.0 * a * b * c,
            Shape::Ellipsoid([a, b, c]) => 4.0 / 3.0 * PI * a * b * c,
            Shape::Other(_) => 0.0,
        }
    }

    /// Its mass, and its principal moments about its centre in its axes.
    fn mass_inertia(&self) -> (f64, [f64; 3]) {
        let volume = self.volume();
        let density = self.mass.map_or(self.density, |m| m / volume);
        let m = density * volume;
        let inertia = match &self.shape {
            Shape::Sphere(r) => [0.4 * m * r * r; 3],
            Shape::Capsule(r, h) => {
                // The cylinder, and the two caps (a sphere's mass) at their centres' distance.
                let (length, cylinder) = (2.0 * h, density * std::f64::consts::PI * r * r * 2.0 * h);
                let caps = density * 4.0 / 3.0 * std::f64::consts::PI * r * r * r;
                let side = cylinder * (3.0 * r * r + length * length) / 12.0
                    + caps * (0.4 * r * r + length * length / 4.0 + 3.0 * length * r / 8.0);
                [side, side, cylinder * r * r / 2.0 + caps * 0.4 * r * r]
            }
            Shape::Cylinder(r, h) => {
                let side = m * (3.0 * r * r + 4.0 * h * h) / 12.0;
                [side, side, m * r * r / 2.0]
            }
            Shape::Box([a, b, c]) => [m * (b * b + c * c) / 3.0, m * (a * a + c * c) / 3.0, m * (a * a + b * b) / 3.0],
            Shape::Ellipsoid([a, b, c]) => {
                [m * (b * b + c * c) / 5.0, m * (a * a + c * c) / 5.0, m * (a * a + b * b) / 5.0]
            }
            Shape::Other(_) => [0.0; 3],
        };
        (m, inertia)
    }
}

/// The inertial element of a body made of `geoms` (all of known shape): mass, centre, and the
/// inertia about the centre in the body's axes; `None` for no mass; an error for a value past
/// `f64`'s range.
pub(crate) fn inertial(geoms: &[Geom]) -> Result<Option<Inertial>> {
    let parts: Vec<(f64, [f64; 3], [[f64; 3]; 3])> = geoms
        .iter()
        .map(|g| {
            let (m, d) = g.mass_inertia();
            let r = crate::tree::mass::quaternion_matrix_f64(&g.quat);
            let i = std::array::from_fn(|a| std::array::from_fn(|b| (0..3).map(|k| r[a][k] * d[k] * r[b][k]).sum()));
            (m, g.pos, i)
        })
        .collect();
    let mass: f64 = parts.iter().map(|p| p.0).sum();
    if mass <= 0.0 {
        return Ok(None);
    }
    let center: [f64; 3] = std::array::from_fn(|a| parts.iter().map(|(m, p, _)| m * p[a]).sum::<f64>() / mass);
    let mut inertia = [[0.0; 3]; 3];
    for (m, p, i) in &parts {
        let d: [f64; 3] = std::array::from_fn(|a| p[a] - center[a]);
        let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for a in 0..3 {
            for b in 0..3 {
                let delta = if a == b { dd } else { 0.0 };
                inertia[a][b] += i[a][b] + m * (delta - d[a] * d[b]);
            }
        }
    }
    let value = |x: f64| Value::of(x, "the inertia from the geoms");
    let [c0, c1, c2] = center.map(value);
    let origin = Origin { xyz: [c0?, c1?, c2?], ..Origin::identity() };
    let row = |a: usize, b: usize| value(inertia[a][b]);
    let inertia = [row(0, 0)?, row(0, 1)?, row(0, 2)?, row(1, 1)?, row(1, 2)?, row(2, 2)?];
    Ok(Some(Inertial { origin, mass: value(mass)?, inertia }))
}
