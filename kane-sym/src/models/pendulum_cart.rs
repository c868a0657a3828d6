//! The planar n-link pendulum on a cart.

use crate::error::Result;
use crate::frame::Axis;
use crate::system::System;
use crate::vector::Vector;

/// `pendulum_cart_<n>`: a cart (particle `m0` at `(q0, 0)`, sliding along `x`, pushed by the
/// input `F`) carrying `n` links; link `i` has length `l<i>`, absolute angle `q<i>` from `+x`
/// counter-clockwise about `z`, and a point mass `m<i>` at its far end. Gravity `g` along `-y`.
/// Speeds `u<i> = q<i>'`.
pub fn pendulum_cart(n: usize) -> Result<System> {
    let mut s = System::new(&format!("pendulum_cart_{n}"))?;
    s.set_title(&format!("Planar {n}-link pendulum on a cart (point masses at the link ends)"));
    let q: Vec<_> = (0..=n).map(|i| s.coordinate(&format!("q{i}"))).collect::<Result<_>>()?;
    let u: Vec<_> = (0..=n).map(|i| s.speed(&format!("u{i}"))).collect::<Result<_>>()?;
    let m: Vec<_> = (0..=n).map(|i| s.parameter(&format!("m{i}"))).collect::<Result<_>>()?;
    let l: Vec<_> = (1..=n).map(|i| s.parameter(&format!("l{i}"))).collect::<Result<_>>()?;
    let g = s.parameter("g")?;
    let f = s.input("F")?;
    for i in 0..=n {
        s.kinematic(&q[i], u[i].clone())?;
    }
    let nf = s.inertial_frame();
    let cart = s.point_at("cart", s.origin(), Vector::unit(nf, Axis::X) * &q[0])?;
    s.particle("cart", cart, m[0].clone())?;
    s.force(cart, Vector::unit(nf, Axis::X) * &f)?;
    let mut prev = cart;
    for i in 1..=n {
        let frame = s.orient_axis(&format!("L{i}"), nf, Axis::Z, &q[i])?;
        let p = s.point_at(&format!("P{i}"), prev, Vector::unit(frame, Axis::X) * &l[i - 1])?;
        s.particle(&format!("P{i}"), p, m[i].clone())?;
        prev = p;
    }
    s.gravity(Vector::unit(nf, Axis::Y) * &(-&g))?;
    Ok(s)
}
