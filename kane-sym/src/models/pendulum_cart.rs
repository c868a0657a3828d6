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

/// `pendulum_cart_<n>` as a [`Tree`](crate::tree::Tree) for the tree engine, named
/// `pendulum_cart_tree_<n>`: Pinocchio's chain of `bench/peers/pinocchio_chain.cpp`. The cart
/// (a point mass `m0`, joint `cart`) slides along `x`; joint `j<i>` turns link `i` about `z`
/// at the previous link's end (the cart for `i = 1`), and its point mass `m<i>` sits at
/// `(l<i>, 0, 0)` in the link's frame; gravity `g` along `-y`. The values are in the zoo's
/// order `m0 ..= mn, l1 ..= ln, g` (`2 n + 2` of them), folded in exactly. The joint angles are
/// relative to the previous link (the zoo's `q<i>` are absolute: `q<i> = j1 + ... + j<i>`).
///
/// ```
/// let tree = kane_sym::models::pendulum_cart_tree(2, &[1.0, 1.0, 1.0, 0.5, 0.5, 9.81]).unwrap();
/// assert_eq!(tree.coordinate_names(), ["cart", "j1", "j2"]);
/// ```
pub fn pendulum_cart_tree(n: usize, values: &[f64]) -> Result<crate::tree::Tree> {
    use crate::tree::{Inertial, JointType, Origin, Tree};
    if values.len() != 2 * n + 2 {
        let what =
            format!("pendulum_cart_tree({n}) takes {} values (m0..m{n}, l1..l{n}, g), not {}", 2 * n + 2, values.len());
        return Err(crate::KaneError::Unsupported { what });
    }
    let (m, l, g) = (&values[..=n], &values[n + 1..2 * n + 1], values[2 * n + 1]);
    let mut tree = Tree::new(&format!("pendulum_cart_tree_{n}"), "ground")?;
    tree.set_title(&format!(
        "Planar {n}-link pendulum on a cart (a tree: relative angles, point masses at the link ends)"
    ));
    tree.set_gravity([0.0, -g, 0.0])?;
    let cart = tree.joint("cart", JointType::Prismatic, tree.root(), Origin::identity(), [1, 0, 0], "cart")?;
    tree.inertial(cart, Inertial::point(m[0], Origin::identity())?)?;
    let (mut parent, mut at) = (cart, 0.0);
    for i in 1..=n {
        let origin = Origin::xyz([at, 0.0, 0.0])?;
        let link = tree.joint(&format!("j{i}"), JointType::Revolute, parent, origin, [0, 0, 1], &format!("link{i}"))?;
        tree.inertial(link, Inertial::point(m[i], Origin::xyz([l[i - 1], 0.0, 0.0])?)?)?;
        (parent, at) = (link, l[i - 1]);
    }
    Ok(tree)
}
