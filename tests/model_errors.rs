//! Bad models get errors that name the problem, never panics.

use kane_sym::kane::derive;
use kane_sym::{Axis, Inversion, KaneError, System, Vector};

fn particle(name: &str) -> (System, kane_sym::Atom, kane_sym::Atom, kane_sym::Point) {
    let mut s = System::new(name).unwrap();
    let x = s.coordinate("x").unwrap();
    let v = s.speed("v").unwrap();
    let m = s.parameter("m").unwrap();
    let n = s.inertial_frame();
    let o = s.origin();
    let p = s.point_at("P", o, Vector::unit(n, Axis::X) * &x).unwrap();
    s.particle("P", p, m).unwrap();
    (s, x, v, p)
}

#[test]
fn speed_declared_twice() {
    let mut s = System::new("dup_speed").unwrap();
    let _ = s.speed("u1").unwrap();
    assert_eq!(s.speed("u1").unwrap_err(), KaneError::DuplicateName("u1".into()));
}

#[test]
fn unknown_symbol_in_a_load() {
    let (mut s, _, _, p) = particle("unknown_load");
    let n = s.inertial_frame();
    let stranger = symbolica::parse!("somewhere_else::F");
    let err = s.force(p, Vector::unit(n, Axis::X) * &stranger).unwrap_err();
    match err {
        KaneError::UnknownSymbol { symbol, context } => {
            assert_eq!(symbol, "somewhere_else::F");
            assert!(context.contains("force on point `P`"), "{context}");
        }
        e => panic!("wrong error {e}"),
    }
}

#[test]
fn coordinate_without_kinematic_equation() {
    let (s, _, _, _) = particle("no_kde");
    assert_eq!(derive(&s).unwrap_err(), KaneError::MissingKinematics("x".into()));
}

#[test]
fn velocity_not_linear_in_speeds() {
    let mut s = System::new("nonlinear_velocity").unwrap();
    let x = s.coordinate("x").unwrap();
    let v = s.speed("v").unwrap();
    let m = s.parameter("m").unwrap();
    s.kinematic(&x, v.clone()).unwrap();
    let n = s.inertial_frame();
    let p = s.point_with_velocity("P", Vector::unit(n, Axis::X) * &(&v * &v)).unwrap();
    s.particle("P", p, m).unwrap();
    assert!(matches!(derive(&s).unwrap_err(), KaneError::NotLinearInSpeeds { context } if context.contains("`P`")));
}

#[test]
fn constraint_count_does_not_match_dependent_speeds() {
    let mut s = System::new("constraint_count").unwrap();
    let x = s.coordinate("x").unwrap();
    let y = s.coordinate("y").unwrap();
    let u1 = s.speed("u1").unwrap();
    let u2 = s.dependent_speed("u2").unwrap();
    s.kinematic(&x, u1).unwrap();
    s.kinematic(&y, u2).unwrap();
    let err = derive(&s).unwrap_err();
    assert!(matches!(&err, KaneError::ConstraintMismatch(m) if m.contains("0 constraint equation(s) for 1 dependent speed(s)")), "{err}");
}

#[test]
fn structurally_singular_t() {
    // A speed that moves no mass: A2 Q A2^T is singular everywhere.
    let mut s = System::new("massless_speed").unwrap();
    let x = s.coordinate("x").unwrap();
    let y = s.coordinate("y").unwrap();
    let u1 = s.speed("u1").unwrap();
    let u2 = s.speed("u2").unwrap();
    let m = s.parameter("m").unwrap();
    s.kinematic(&x, u1).unwrap();
    s.kinematic(&y, u2).unwrap();
    let n = s.inertial_frame();
    let o = s.origin();
    let p = s.point_at("P", o, Vector::unit(n, Axis::X) * &x).unwrap();
    s.particle("P", p, m).unwrap();
    let eqs = derive(&s).unwrap();
    assert!(matches!(eqs.solve(Inversion::Symbolic).unwrap_err(), KaneError::StructurallySingular(_)));
}

#[test]
fn bad_names_are_rejected() {
    assert_eq!(System::new("not a name").unwrap_err(), KaneError::BadName("not a name".into()));
    let mut s = System::new("bad_names").unwrap();
    assert_eq!(s.coordinate("2x").unwrap_err(), KaneError::BadName("2x".into()));
}

/// Asking for a closed form too large to build is an error naming the size, not an
/// out-of-memory abort (a 6-DOF chain's fully simplified closed form exhausted 24 GiB).
#[test]
fn symbolic_inversion_beyond_its_limit_is_refused() {
    let s = kane_sym::models::pendulum_cart(5).unwrap();
    let eqs = derive(&s).unwrap();
    let err = eqs.solve(Inversion::Symbolic).unwrap_err();
    assert!(matches!(&err, KaneError::Unsupported(m) if m.contains("6 degrees of freedom")), "{err}");
    // The limit itself still inverts (p = 4), and Auto still works for p = 6.
    assert!(derive(&kane_sym::models::pendulum_cart(3).unwrap()).unwrap().solve(Inversion::Symbolic).is_ok());
    assert!(eqs.solve(Inversion::Auto).is_ok());
}
