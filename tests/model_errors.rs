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
    assert!(matches!(s.speed("u1").unwrap_err(), KaneError::DuplicateName { name } if name == "u1"));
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
    assert!(matches!(derive(&s).unwrap_err(), KaneError::MissingKinematics { coordinate } if coordinate == "x"));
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
    assert!(
        matches!(&err, KaneError::ConstraintMismatch { detail: m } if m.contains("0 constraint equation(s) for 1 dependent speed(s)")),
        "{err}"
    );
}

#[test]
fn a_speed_that_moves_nothing_is_named() {
    // u2 is the rate of y, and y appears in no position: nothing moves with it.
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
    let err = derive(&s).unwrap_err();
    assert!(matches!(&err, KaneError::UnusedSpeed { speed } if speed == "u2"), "{err}");
}

#[test]
fn a_mass_matrix_singular_everywhere_is_caught_at_derivation() {
    // Both speeds move the particle, but only their sum does: Q = m [[1, 1], [1, 1]].
    let mut s = System::new("redundant_speeds").unwrap();
    let (x, y) = (s.coordinate("x").unwrap(), s.coordinate("y").unwrap());
    let (u1, u2) = (s.speed("u1").unwrap(), s.speed("u2").unwrap());
    let m = s.parameter("m").unwrap();
    s.kinematic(&x, u1).unwrap();
    s.kinematic(&y, u2).unwrap();
    let n = s.inertial_frame();
    let p = s.point_at("P", s.origin(), Vector::unit(n, Axis::X) * &(&x + &y)).unwrap();
    s.particle("P", p, m).unwrap();
    let err = derive(&s).unwrap_err();
    match &err {
        KaneError::StructurallySingular { null_combination, .. } => assert_eq!(null_combination, "u1 - u2"),
        e => panic!("wrong error {e}"),
    }
    assert!(err.to_string().contains("singular at every configuration"), "{err}");
}

#[test]
fn four_angles_for_three_rotational_freedoms_are_singular_under_every_inversion() {
    // One rigid body turned by four body-fixed rotations z, x, z, x (a gimbal with a massless
    // extra ring): four speeds, three rotational freedoms. This used to derive silently (then
    // fail at every call) or panic inside the symbolic engine under Inversion::Symbolic.
    let mut s = System::new("gimbal_four").unwrap();
    let qs: Vec<_> = ["a", "b", "c", "d"].iter().map(|n| s.coordinate(n).unwrap()).collect();
    let us: Vec<_> = ["ua", "ub", "uc", "ud"].iter().map(|n| s.speed(n).unwrap()).collect();
    for (q, u) in qs.iter().zip(&us) {
        s.kinematic(q, u.clone()).unwrap();
    }
    let [m, ixx, iyy, izz] = ["m", "Ixx", "Iyy", "Izz"].map(|n| s.parameter(n).unwrap());
    let n = s.inertial_frame();
    let b = s
        .orient_body_fixed("B", n, [(Axis::Z, &qs[0]), (Axis::X, &qs[1]), (Axis::Z, &qs[2]), (Axis::X, &qs[3])])
        .unwrap();
    let o = s.origin();
    s.rigid_body("rotor", b, o, m, kane_sym::Inertia::principal(b, ixx, iyy, izz)).unwrap();
    let err = derive(&s).unwrap_err();
    assert!(matches!(&err, KaneError::StructurallySingular { .. }), "{err}");
}

#[test]
fn no_panic_escapes_an_entry_point() {
    // Whatever happens inside the symbolic engine comes out as an error; here the engine is
    // asked (through the public API) for nothing unusual, so the guard must stay silent.
    let (mut s, x, v, _) = particle("guarded");
    s.kinematic(&x, v).unwrap();
    let eqs = derive(&s).unwrap();
    for how in [Inversion::Symbolic, Inversion::Numeric, Inversion::Auto] {
        assert!(eqs.solve(how).is_ok());
    }
}

#[test]
fn bad_names_are_rejected() {
    let err = System::new("not a name").unwrap_err();
    assert!(matches!(&err, KaneError::BadName { name, .. } if name == "not a name"), "{err}");
    assert!(err.to_string().contains("starting with a letter"), "the rule is in the message: {err}");
    // A model name becomes a module name: no keywords.
    assert!(matches!(System::new("type").unwrap_err(), KaneError::BadName { .. }));
    let mut s = System::new("bad_names").unwrap();
    assert!(matches!(s.coordinate("2x").unwrap_err(), KaneError::BadName { name, what: "coordinate" } if name == "2x"));
    assert!(
        matches!(s.parameter("_k0").unwrap_err(), KaneError::BadName { .. }),
        "the generated code's own names start with `_`"
    );
    assert!(matches!(s.parameter("t").unwrap_err(), KaneError::ReservedName { .. }), "`t` is time");
}

#[test]
fn names_an_engineer_picks_are_all_accepted() {
    // Names that clash with Rust or with the generated code are accepted: the emitter renames
    // the local variables that hold them (tests/names.rs compiles and runs such a model).
    let mut s = System::new("engineer").unwrap();
    for n in ["k1", "K1", "w", "p", "u", "q", "out", "rhs", "shift", "self", "type", "NQ", "u_dot", "Ok", "Model"] {
        let _ = s.parameter(n).unwrap_or_else(|e| panic!("`{n}`: {e}"));
    }
}

/// Asking for a closed form too large to build is an error naming the size, not an
/// out-of-memory abort (a 6-DOF chain's fully simplified closed form exhausted 24 GiB).
#[test]
fn symbolic_inversion_beyond_its_limit_is_refused() {
    let s = kane_sym::models::pendulum_cart(5).unwrap();
    let eqs = derive(&s).unwrap();
    let err = eqs.solve(Inversion::Symbolic).unwrap_err();
    assert!(matches!(&err, KaneError::Unsupported { what: m } if m.contains("6 degrees of freedom")), "{err}");
    // The limit itself still inverts (p = 4), and Auto still works for p = 6.
    assert!(derive(&kane_sym::models::pendulum_cart(3).unwrap()).unwrap().solve(Inversion::Symbolic).is_ok());
    assert!(eqs.solve(Inversion::Auto).is_ok());
}

#[test]
fn the_generator_refuses_before_it_writes() {
    use kane_sym::generate::Generator;
    let dir = std::env::temp_dir().join(format!("kane-generator-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // An unknown zoo model and a duplicate file are refused by name.
    let err = Generator::new().model("paper_ex9").out_dir(&dir).generate().unwrap_err();
    assert!(
        matches!(&err, KaneError::UnknownModel { name, known } if name == "paper_ex9" && known.contains(&"paper_ex3")),
        "{err}"
    );
    let err = Generator::new().model("paper_ex1").model("paper_ex1").out_dir(&dir).generate().unwrap_err();
    assert!(matches!(&err, KaneError::DuplicateName { name } if name == "paper_ex1.rs"), "{err}");
    // A model that fails to derive leaves every file as it was, the good model's included.
    let (bad, _, _, _) = particle("no_kinematics");
    std::fs::write(dir.join("paper_ex1.rs"), "previous contents").unwrap();
    let err = Generator::new().model("paper_ex1").system(bad).out_dir(&dir).generate().unwrap_err();
    assert!(matches!(err, KaneError::MissingKinematics { .. }));
    assert_eq!(std::fs::read_to_string(dir.join("paper_ex1.rs")).unwrap(), "previous contents");
    assert!(!dir.join("no_kinematics.rs").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn zoo_names_are_canonical() {
    // `pendulum_cart_05` would build `pendulum_cart_5` under another file name.
    assert!(kane_sym::models::by_name("pendulum_cart_05").is_none());
    assert!(kane_sym::models::by_name("pendulum_cart_0").is_none());
    assert_eq!(kane_sym::models::by_name("pendulum_cart_5").unwrap().unwrap().name(), "pendulum_cart_5");
}

/// A named quantity is checked when it is defined: its name like any declaration, its
/// expression for symbols of the model, and a later declaration cannot take its name.
#[test]
fn bad_definitions_are_refused_at_once() {
    let (mut s, x, v, _) = particle("bad_definition");
    assert!(matches!(s.define("x", x.clone()).unwrap_err(), KaneError::DuplicateName { name } if name == "x"));
    assert!(matches!(s.define("2x", x.clone()).unwrap_err(), KaneError::BadName { .. }));
    let stranger = symbolica::parse!("somewhere_else::k");
    match s.define("kx", &stranger * &x).unwrap_err() {
        KaneError::UnknownSymbol { symbol, context } => {
            assert_eq!(symbol, "somewhere_else::k");
            assert!(context.contains("definition of `kx`"), "{context}");
        }
        e => panic!("wrong error {e}"),
    }
    s.define("xv", &x * &v).unwrap();
    assert!(matches!(s.parameter("xv").unwrap_err(), KaneError::DuplicateName { name } if name == "xv"));
}
