//! The README's tour, compiled by `cargo test` so it stays true.
use kane_sym::{Axis, System, Vector};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // Paper Example 3: a particle on the wire a (x - x0)^2 + b y^2 = c, spring K to the origin.
    let mut s = System::new("my_ellipse")?;
    let (x, y) = (s.coordinate("x")?, s.coordinate("y")?);
    let u1 = s.speed("u1")?; // independent
    let u2 = s.dependent_speed("u2")?; // fixed by the constraint
    let [m, k, a, b, c, x0] = ["m", "K", "a", "b", "c", "x0"].map(|n| s.parameter(n).unwrap());
    s.kinematic(&x, u1)?; // q' = C u + D, or s.define_speed(&u, expr in s.rate(&q))
    s.kinematic(&y, u2)?;
    let n = s.inertial_frame();
    let r = Vector::unit(n, Axis::X) * &x + Vector::unit(n, Axis::Y) * &y;
    let p = s.point_at("P", s.origin(), r.clone())?;
    s.particle("P", p, m)?;
    s.force(p, r * &(-&k))?;
    let xb = &x - &x0;
    s.configuration_constraint(&a * &(&xb * &xb) + &b * &(&y * &y) - &c)?;

    let eqs = kane_sym::kane::derive(&s)?; // F, Q, L, A, B, A', B'
    let sol = eqs.solve(kane_sym::Inversion::Auto)?; // closed form or T u' = rhs
    let ir = kane_sym::lower(&eqs, &sol)?; // Symbolica-free graph
    let src = kane_codegen::emit(&ir, &kane_codegen::Config::new())?; // Rust module
    eprintln!("{src}");
    Ok(())
}
