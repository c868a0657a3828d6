//! The closed forms kane derives equal the paper's, as expressions (not at sample points):
//! each difference simplifies to exactly zero. The paper's formulas are typed in from the
//! paper (Eqs. 62–64, 83–85, 118–122), with `1/tan` written as `cos/sin`.

use kane_sym::kane::{Accelerations, derive};
use kane_sym::{Inversion, KaneEquations, Solution, is_zero, models, substitute};
use kane_tests::paper_expr;
use std::collections::HashMap;
use symbolica::atom::AtomCore;

fn solved(name: &str) -> (KaneEquations, Solution) {
    solved_system(&models::by_name(name).unwrap().unwrap())
}

fn solved_system(s: &kane_sym::System) -> (KaneEquations, Solution) {
    let eqs = derive(s).unwrap();
    let sol = eqs.solve(Inversion::Symbolic).unwrap();
    (eqs, sol)
}

fn explicit(sol: &Solution) -> &[symbolica::atom::Atom] {
    match &sol.u_dot {
        Accelerations::Explicit(x) => x,
        _ => panic!("expected a closed form"),
    }
}

fn assert_equal(eqs: &KaneEquations, ours: &symbolica::atom::Atom, paper: &str, label: &str) {
    let theirs = paper_expr(eqs, paper);
    let diff = ours - &theirs;
    assert!(is_zero(&diff), "{label}: kane gives {ours}\n paper gives {theirs}\n difference does not simplify to 0");
}

#[test]
fn example_1_equations_62_to_64() {
    let (eqs, sol) = solved("paper_ex1");
    let u = explicit(&sol);
    let a = "({m}^2*(1+{phi}^2))";
    let bracket = "({u2}^2 + {u3}^2 - {phi}*{u2}^2*cos({phi})/sin({phi}))";
    assert_equal(
        &eqs,
        &u[0],
        &format!("({{m}}/{a})*({{F_r}} + {{phi}}*{{F_phi}}) + ({{m}}^2/({a}*{{r}}))*{bracket}"),
        "Eq. 62",
    );
    assert_equal(&eqs, &u[1], "{F_theta}/{m} - (1/{r})*({u1}*{u2} - {u2}*{u3}*cos({phi})/sin({phi}))", "Eq. 63");
    assert_equal(
        &eqs,
        &u[2],
        &format!(
            "({{m}}*{{phi}}/{a})*({{F_r}} + {{phi}}*{{F_phi}}) + ({{m}}^2*{{phi}}/({a}*{{r}}))*{bracket} - {{u1}}*{{u3}}/{{r}}"
        ),
        "Eq. 64",
    );
    // The constraint matrices of Eqs. 51–53.
    assert_equal(&eqs, &eqs.a[0][0], "{phi}", "Eq. 51");
    assert_equal(&eqs, &eqs.a_dot[0][0], "-{u3}/{r}", "Eq. 53");
}

#[test]
fn example_2_equations_83_to_85() {
    let (eqs, sol) = solved("paper_ex2");
    let u = explicit(&sol);
    let a = "({m}*(1+{z}^2))";
    assert_equal(
        &eqs,
        &u[0],
        &format!("(-{{m}}*{{z}}/{a})*({{u1}}*{{u2}} + {{alpha_dot}}) + (1/{a})*({{F_x}} + {{F_y}}*{{z}})"),
        "Eq. 83",
    );
    assert_equal(&eqs, &u[1], "{F_z}/{m}", "Eq. 84");
    assert_equal(
        &eqs,
        &u[2],
        &format!("({{m}}/{a})*({{u1}}*{{u2}} + {{alpha_dot}}) + ({{z}}/{a})*({{F_x}} + {{F_y}}*{{z}})"),
        "Eq. 85",
    );
    assert_equal(&eqs, &eqs.b[0], "{alpha}", "Eq. 67 (B)");
    assert_equal(&eqs, &eqs.a_dot[0][0], "{u2}", "Eq. 68");
}

/// The paper's `eps`, `e1`, `e2`, `d` of Example 3 (Eqs. 99, 115, 116, 120).
fn ex3_terms() -> [(&'static str, &'static str); 4] {
    [
        ("eps", "({a}*({x}-{x0})/({b}*{y}))"),
        ("e1", "({a}*{b}*{u1}*(-{y}*{u1} + ({x}-{x0})*{u2})/({b}*{y})^2)"),
        ("e2", "((1-{a}/{b})*{K}*{x} + ({a}/{b})*{K}*{x0})"),
        ("d", "(({a}*({x}-{x0})/({b}*{y}))^2 + 1)"),
    ]
}

fn ex3(src: &str) -> String {
    let mut s = src.to_string();
    for (k, v) in ex3_terms() {
        s = s.replace(&format!("<{k}>"), v);
    }
    s
}

#[test]
fn example_3_equations_118_to_122() {
    let (eqs, sol) = solved("paper_ex3");
    let u = explicit(&sol);
    assert_equal(&eqs, &u[0], &ex3("(1/({m}*<d>))*({m}*<eps>*<e1> - <e2>)"), "Eq. 118");
    assert_equal(&eqs, &u[1], &ex3("(1/({m}*<d>))*({m}*<e1> + <eps>*<e2>)"), "Eq. 119");
    // Constraint forces: Eq. 110 evaluated at the accelerations, i.e. Eqs. 121-122.
    let udot: HashMap<_, _> = (0..2).map(|k| (eqs.u_dot_symbol(k).get_symbol().unwrap(), u[k].clone())).collect();
    let f1 = substitute(&sol.constraint_forces[0], &udot);
    let f2 = substitute(&sol.constraint_forces[1], &udot);
    assert_equal(&eqs, &f1, &ex3("(1/<d>)*({m}*<eps>*<e1> - <e2>) + {K}*{x}"), "Eq. 121");
    assert_equal(&eqs, &f2, &ex3("(1/<d>)*({m}*<e1> + <eps>*<e2>) + {K}*{y}"), "Eq. 122");
    // The auxiliary-speed result (Eq. 139) is the same vector, identically.
    assert_equal(&eqs, &f1, &ex3("(<eps>/<d>)*({m}*<e1> + {K}*(<eps>*{x} + {y}))"), "Eq. 139, i component");
    assert_equal(&eqs, &f2, &ex3("(1/<d>)*({m}*<e1> + {K}*(<eps>*{x} + {y}))"), "Eq. 139, j component");
}

/// Example 3 with the paper's `eps` named (`System::define`): the closed forms are still
/// Eqs. 118–122 as expressions, and print over `eps` and `d = 1 + eps^2` the way the paper
/// writes them.
#[test]
fn example_3_prints_over_the_users_eps() {
    let mut s = models::by_name("paper_ex3").unwrap().unwrap();
    let sym = |n: &str| s.symbol(n).unwrap();
    let eps = sym("a") * (sym("x") - sym("x0")) / (sym("b") * sym("y"));
    s.define("eps", eps).unwrap();
    let (eqs, sol) = solved_system(&s);
    let u = explicit(&sol);
    assert_equal(&eqs, &u[0], &ex3("(1/({m}*<d>))*({m}*<eps>*<e1> - <e2>)"), "Eq. 118 over eps");
    assert_equal(&eqs, &u[1], &ex3("(1/({m}*<d>))*({m}*<e1> + <eps>*<e2>)"), "Eq. 119 over eps");
    let text = kane_sym::generate::derive(&s, &Default::default()).unwrap().closed_forms().text();
    for line in ["  eps = a*(x - x0)/(b*y)", "  A_1_1 = -eps", "  d_1 = 1 + eps^2"] {
        assert!(text.lines().any(|l| l == line), "no line `{line}` in\n{text}");
    }
    assert!(text.lines().any(|l| l.starts_with("  u1' = ") && l.contains("eps") && l.ends_with("/(m*d_1)")), "{text}");
}

/// The printed closed forms of Examples 1–3 are short programs: every line within 100
/// characters, the paper's quantities named (`A_1_1`, `e_1`, `d_1`) and each output written
/// over them. (That the forms equal the paper's is what the tests above prove; these lines are
/// printed from the same graph the generated code computes.)
#[test]
fn examples_print_as_short_programs() {
    for (name, expected) in [
        ("paper_ex1", &["  A_1_1 = phi", "  e_1 = -u1*u3/r", "  d_1 = 1 + phi^2", "  u2' = FL_2/m"][..]),
        ("paper_ex2", &["  A_1_1 = z", "  B_1 = alpha", "  e_1 = alpha_dot + u1*u2", "  d_1 = 1 + z^2"][..]),
        ("paper_ex3", &["  A_1_1 = -a*(x - x0)/(b*y)", "  d_1 = 1 + A_1_1^2"][..]),
    ] {
        let s = models::by_name(name).unwrap().unwrap();
        let text = kane_sym::generate::derive(&s, &Default::default()).unwrap().closed_forms().text();
        for line in text.lines() {
            assert!(line.chars().count() <= 100, "{name}: a line of {} characters: {line}", line.chars().count());
        }
        for line in expected {
            assert!(text.lines().any(|l| l == *line), "{name}: no line `{line}` in\n{text}");
        }
        for rate in ["u1' = ", "u2' = "] {
            assert!(text.lines().any(|l| l.trim_start().starts_with(rate)), "{name}: no `{rate}` in\n{text}");
        }
    }
}

/// A wrong formula must not pass: the equality check itself can fail.
#[test]
fn equality_check_rejects_a_wrong_formula() {
    let (eqs, sol) = solved("paper_ex2");
    let u = explicit(&sol);
    let wrong = paper_expr(&eqs, "{F_z}/{m} + {z}^2*{u1}*0 + 1/{m}");
    assert!(!is_zero(&(&u[1] - &wrong)));
}

/// Without constraints T = Q and the closed form is Q^{-1}(F - L).
#[test]
fn unconstrained_case_uses_t_equal_to_q() {
    let s = models::by_name("paper_ex2").unwrap().unwrap();
    let _ = s; // the zoo model has a constraint; build a free particle instead
    let mut s = kane_sym::System::new("free_particle").unwrap();
    let x = s.coordinate("x").unwrap();
    let v = s.speed("v").unwrap();
    let m = s.parameter("m").unwrap();
    let f = s.input("F").unwrap();
    s.kinematic(&x, v).unwrap();
    let n = s.inertial_frame();
    let o = s.origin();
    let p = s.point_at("P", o, kane_sym::Vector::unit(n, kane_sym::Axis::X) * &x).unwrap();
    s.particle("P", p, m).unwrap();
    s.force(p, kane_sym::Vector::unit(n, kane_sym::Axis::X) * &f).unwrap();
    let eqs = derive(&s).unwrap();
    assert_eq!(eqs.n_independent(), 1);
    let t = eqs.t_matrix();
    assert!(is_zero(&(&t[0][0] - &eqs.q_matrix[0][0])));
    let sol = eqs.solve(Inversion::Auto).unwrap();
    assert_equal(&eqs, &explicit(&sol)[0], "{F}/{m}", "free particle");
}

/// The numeric form keeps T and the right-hand side of Eq. 19 (Example 1, Eq. 60 up to sign).
#[test]
fn numeric_form_keeps_t_and_rhs() {
    let s = models::by_name("paper_ex1").unwrap().unwrap();
    let eqs = derive(&s).unwrap();
    let sol = eqs.solve(Inversion::Numeric).unwrap();
    let Accelerations::Linear { t, rhs } = &sol.u_dot else { panic!("expected T and rhs") };
    // Paper Eq. 60 rows 2-3 are -(A2 Q) and -(A2 (F - L)); row 1 is A1.
    let expect_t = [["-{phi}", "0", "1"], ["{m}", "0", "{m}*{phi}"], ["0", "{m}", "0"]];
    for i in 0..3 {
        for j in 0..3 {
            assert_equal(&eqs, &t[i][j], expect_t[i][j], &format!("T[{i}][{j}]"));
        }
    }
    assert_equal(&eqs, &rhs[0], "-{u1}*{u3}/{r}", "Eq. 55");
    assert_equal(
        &eqs,
        &rhs[1],
        "({m}/{r})*({u2}^2 + {u3}^2 - {phi}*{u1}*{u3} - {phi}*{u2}^2*cos({phi})/sin({phi})) + {F_r} + {phi}*{F_phi}",
        "Eq. 60 row 2 (negated)",
    );
    assert_equal(
        &eqs,
        &rhs[2],
        "-({m}/{r})*({u1}*{u2} - {u2}*{u3}*cos({phi})/sin({phi})) + {F_theta}",
        "Eq. 60 row 3 (negated)",
    );
}
