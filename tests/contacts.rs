//! Robots held by contacts (`Tree::contact_set`, `Tree::derive_contacts`): the paper's form
//! (no multipliers, `u_D = A u_I`, the contact forces from Eq. 96, the plastic impact onto the
//! set) against the KKT solution with multipliers (and the impact's, cross-checked against
//! Pinocchio's `impulseDynamics` for contacts with the ground), from Pinocchio's `M`, `nle`, contact Jacobians and classical
//! accelerations (`tests/reference/contacts_pinocchio.py`, which also checks that solution
//! against Pinocchio's own `constraintDynamics`: 1.7e-12 at worst), on 100 random consistent
//! states per set (every contact frame at rest).
//!
//! - solo12 floating on four feet and on a diagonal pair (point contacts), the panda's hand
//!   held rigidly (a 6-D contact, fixed base), the UR5's tool pinned (a point contact), and
//!   closed chains (`tests/reference/closed_chains/`: a planar four-bar knee closed by a
//!   revolute closure, two arms joined at their tips by a point and by a weld; Pinocchio's
//!   loop constraints between two joints), MJCF models with ball joints (a chain pinned, a free
//!   ragdoll kneeling): committed fixtures in `tests/reference/contacts/`.
//! - Robots kane has not seen (humanoids on two soles, quadrupeds of example-robot-data): the
//!   ignored `unseen_contact_sets_match_pinocchio`.
//! - Closed chains driven by some of their joints (`Tree::actuate`: the delta's three motors,
//!   the knee's crank, one arm of the two joined): `actuator_efforts`, the efforts those joints
//!   need for random accelerations of theirs and every `u'` that results, against the KKT
//!   solution's (affine in the efforts: the script solves for them, and checks them in
//!   `constraintDynamics`). The delta is also built in Rust through the tree API.
//!
//! Bound: 1e-10 relative, norm-wise (the issue's figure), or `4 ε cond(KKT)` where the KKT
//! matrix is worse conditioned than 1e5: both sides solve in `f64` (kane: `J_D^{-1}` in closed
//! form and the reduced `p × p` solve; the reference: an LU of the KKT matrix), so each is
//! accurate to about `ε cond`, and the two formulations' rounding differs. Observed worst:
//! printed by each test. A wrong sign, a missing `J' u`, a force in the wrong frame shows as
//! 1e-2 or more.

use kane_codegen::{Accelerations, Equations, Var, VarKind};
use kane_sym::generate::Options;
use kane_sym::tree::{Contact, ContactKind, Form, Tree};
use kane_tests::relative;
use serde_json::Value;
use std::path::Path;

const BOUND: f64 = 1e-10;

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// The contacts of a fixture (or a manifest line): `frame` or `frame:6d`.
fn contacts(spec: &str) -> Vec<Contact> {
    spec.split(',').map(|c| Contact::parse(c).expect("a contact")).collect()
}

/// The worst errors of one set against its fixture, each state held to its bound.
fn check_set(label: &str, tree: &Tree, contacts: &[Contact], spare: Option<&str>, fixture: &Value) -> (f64, f64) {
    let set = match spare {
        Some(foot) => tree.contact_set_sparing("held", contacts, foot),
        None => tree.contact_set("held", contacts),
    };
    let set = set.expect("the set is accepted");
    let actuated: Vec<&str> =
        fixture["actuated"].as_array().map_or(vec![], |a| a.iter().map(|j| j.as_str().expect("a joint")).collect());
    let set =
        if actuated.is_empty() { set } else { tree.actuate(&set, &actuated).expect("the actuators are accepted") };
    let eqs = tree.derive_contacts(&set, &Options::default()).expect("derived").equations().clone();
    // The generated u is [u_I; u_D]: SPEEDS say which tree speed stands where.
    let tree_speeds = tree.derive(Form::Recursive, &Options::default()).unwrap().equations().speeds.clone();
    let order: Vec<usize> =
        eqs.speeds.iter().map(|s| tree_speeds.iter().position(|t| t == s).expect("a tree speed")).collect();
    assert_eq!(eqs.n_independent + set.rows(), order.len());
    let states = fixture["states"].as_array().expect("states");
    assert!(states.len() >= 20, "{label}: too few states");
    let (mut worst_a, mut worst_f, mut worst_i, mut worst_e) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (k, s) in states.iter().enumerate() {
        let (q, v, tau) = (numbers(&s["q"]), numbers(&s["v"]), numbers(&s["tau"]));
        let none = vec![0.0; v.len()];
        let u: Vec<f64> = order.iter().map(|&i| v[i]).collect();
        let u_dot = solve(&eqs, &q, &u, &tau);
        let mut ddq = vec![0.0; u.len()];
        order.iter().zip(&u_dot).for_each(|(&i, &a)| ddq[i] = a);
        let contact = eqs.contacts.as_ref().expect("contact forces");
        let forces = eqs.graph.eval(&contact.forces, &at(&q, &u, &u_dot, &tau));
        let bound = BOUND.max(4.0 * f64::EPSILON * s["kkt_condition"].as_f64().unwrap());
        let (ea, ef) = (relative(&ddq, &numbers(&s["ddq"])), relative(&forces, &numbers(&s["lambda"])));
        assert!(ea <= bound, "{label}, state {k}: u' off by {ea:e} (bound {bound:e})");
        assert!(ef <= bound, "{label}, state {k}: contact forces off by {ef:e} (bound {bound:e})");
        // The fixture's speeds are on `J u = 0` to round-off, so `u_D - A u_I` is round-off
        // of the products `A u_I`: a few ε times `|A| |u|` (A grows near a toggle position).
        let values = at(&q, &u, &u_dot, &tau);
        let (residual, a) =
            (eqs.graph.eval(&eqs.residual_velocity, &values), eqs.graph.eval(&eqs.constraint_matrix, &values));
        let scale = u.iter().fold(1.0f64, |s, x| s.max(x.abs())) * a.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let worst = residual.iter().fold(0.0f64, |s, r| s.max(r.abs()));
        assert!(
            worst <= 1e-13 * u.len() as f64 * scale,
            "{label}, state {k}: u_D - A u_I = {worst:e} (|A| |u| = {scale:e})"
        );
        (worst_a, worst_f) = (worst_a.max(ea), worst_f.max(ef));
        // A plastic impact onto the set from speeds that break it.
        let v_minus = numbers(&s["v_minus"]);
        let before: Vec<f64> = order.iter().map(|&i| v_minus[i]).collect();
        let output = |name: &str| &eqs.outputs.iter().find(|o| o.name == name).expect("emitted").entries;
        let after = eqs.graph.eval(output("impact"), &at(&q, &before, &none, &tau));
        let mut v_plus = vec![0.0; after.len()];
        order.iter().zip(&after).for_each(|(&i, &a)| v_plus[i] = a);
        let impulse = eqs.graph.eval(output("contact_impulses"), &at(&q, &before, &none, &tau));
        let (ei, ej) = (relative(&v_plus, &numbers(&s["v_plus"])), relative(&impulse, &numbers(&s["impulse"])));
        assert!(ei <= bound && ej <= bound, "{label}, state {k}: impact off by {ei:e}, impulses by {ej:e}");
        worst_i = worst_i.max(ei.max(ej));
        if let Some(actuation) = s.get("actuation") {
            let e = check_actuation(&eqs, &set.actuated_speeds(), &order, (&q, &u, &tau), actuation);
            assert!(e <= bound, "{label}, state {k}: the actuators' efforts or u' off by {e:e} (bound {bound:e})");
            worst_e = worst_e.max(e);
        }
    }
    eprintln!(
        "{label}: worst relative error u' {worst_a:.1e}, contact forces {worst_f:.1e}, impact and impulses {worst_i:.1e}, actuators {worst_e:.1e}"
    );
    (worst_a, worst_f)
}

/// The worst relative error of `actuator_efforts` against the fixture's `actuation` (the
/// efforts, and every `u'` in the tree's order) at one state (`q`, the module's `u`, the
/// inputs): the accelerations it is given are the fixture's at the actuated speeds and NaN
/// everywhere else, so reading one it should not shows as NaN.
fn check_actuation(
    eqs: &Equations,
    actuated: &[usize],
    order: &[usize],
    state: (&[f64], &[f64], &[f64]),
    actuation: &Value,
) -> f64 {
    let (q, u, tau) = state;
    let (wanted, efforts, ddq) = (numbers(&actuation["a"]), numbers(&actuation["tau"]), numbers(&actuation["ddq"]));
    let mut u_dot = vec![f64::NAN; u.len()];
    for (&k, &a) in actuated.iter().zip(&wanted) {
        u_dot[order.iter().position(|&i| i == k).expect("an actuated speed of the module")] = a;
    }
    let output = eqs.outputs.iter().find(|o| o.name == "actuator_efforts").expect("actuator_efforts emitted");
    let values = eqs.graph.eval(&output.entries, &at(q, u, &u_dot, tau));
    let (got, solved) = values.split_at(actuated.len());
    let mut tree_order = vec![0.0; solved.len()];
    order.iter().zip(solved).for_each(|(&i, &a)| tree_order[i] = a);
    relative(got, &efforts).max(relative(&tree_order, &ddq))
}

fn at<'a>(q: &'a [f64], u: &'a [f64], u_dot: &'a [f64], w: &'a [f64]) -> impl Fn(Var) -> f64 + 'a {
    move |v| match v.kind {
        VarKind::Coordinate => q[v.index],
        VarKind::Speed => u[v.index],
        VarKind::Acceleration => u_dot[v.index],
        VarKind::Input => w[v.index],
        _ => 0.0,
    }
}

/// `u'` at the state: the closed form evaluated, or `T u' = rhs` by nalgebra's LU.
fn solve(eqs: &Equations, q: &[f64], u: &[f64], w: &[f64]) -> Vec<f64> {
    let n = u.len();
    let none = vec![0.0; n];
    match &eqs.u_dot {
        Accelerations::Explicit(roots) => eqs.graph.eval(roots, &at(q, u, &none, w)),
        Accelerations::Linear { t, rhs } => {
            let values = eqs.graph.eval(&[t.clone(), rhs.clone()].concat(), &at(q, u, &none, w));
            let (t, rhs) = values.split_at(n * n);
            let x = nalgebra::DMatrix::from_row_slice(n, n, t).lu().solve(&nalgebra::DVector::from_column_slice(rhs));
            x.expect("T is not singular").iter().copied().collect()
        }
    }
}

fn fixture(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("the fixture")).expect("JSON")
}

/// The committed fixture `name` of the robot in `urdf` (relative to the workspace; an MJCF
/// model for a `.xml`).
fn committed(name: &str, urdf: &str, floating: bool) {
    let root = xtask::workspace_root();
    let f = fixture(&root.join(format!("tests/reference/contacts/{name}.json")));
    let contacts: Vec<Contact> = f["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let frame = c["frame"].as_str().unwrap();
            let kind = match c["rows"].as_u64() {
                Some(3) => ContactKind::Point,
                Some(5) => ContactKind::Revolute,
                _ => ContactKind::Rigid,
            };
            match c["other"].as_str() {
                Some(other) => Contact::closure(kind, frame, other),
                None => Contact::new(kind, frame),
            }
        })
        .collect();
    let tree = if urdf.ends_with(".xml") {
        let tree = kane_sym::mjcf::Import::new().ignore_passive(true).tree_file(root.join(urdf)).unwrap();
        assert_eq!(tree.coordinate_names().len() < f["coordinates"].as_array().unwrap().len(), floating);
        tree
    } else {
        xtask::robot_import().floating_base(floating).tree_file(root.join(urdf)).unwrap()
    };
    check_set(name, &tree, &contacts, None, &f);
}

/// A delta robot (`tests/reference/mjcf/delta.xml`, kane's own): three actuated arms, each
/// with a parallelogram of two rods on ball joints at both ends down to the platform, which
/// rides on one rod's ball; the tree is cut at five rods' lower ends and closed there by point
/// closures (15 rows of 24 speeds: the 3 motors' degrees of freedom and each rod's spin about
/// its own axis). `u'`, the rods' forces on the platform (the passive ball joints' constraint
/// forces) and the impact, against Pinocchio's `constraintDynamics` and the KKT solution.
#[test]
fn a_delta_robot_matches_pinocchio() {
    committed("delta", "tests/reference/mjcf/delta.xml", false);
}

/// The same delta robot built in Rust through the tree API, link by link as the MJCF file
/// describes it (the joints in the file's order, so the fixture's coordinates are this tree's):
/// a user's own parallel robot, checked against Pinocchio's reading of the file, and driven
/// by its three motors (`Tree::actuate`: `actuator_efforts`, their inverse dynamics, against
/// the KKT solution's efforts for the same motor accelerations).
#[test]
fn a_delta_robot_built_in_rust_matches_pinocchio() {
    let f = fixture(&xtask::workspace_root().join("tests/reference/contacts/delta.json"));
    let closures: Vec<Contact> = ["endb1=seatb1", "enda2=seata2", "endb2=seatb2", "enda3=seata3", "endb3=seatb3"]
        .into_iter()
        .map(|c| Contact::parse(c).unwrap())
        .collect();
    check_set("delta built in Rust", &delta(), &closures, None, &f);
}

/// The delta of `tests/reference/mjcf/delta.xml`, through [`Tree`]'s API.
fn delta() -> Tree {
    use kane_sym::tree::{Inertial, JointType, Origin};
    let xyz = |x: &str, y: &str, z: &str| Origin::xyz([x, y, z]).unwrap();
    // MuJoCo's fullinertia is `ixx iyy izz ixy ixz iyz`; kane's order is `ixx ixy ixz iyy iyz izz`.
    let rod = || {
        Inertial::new(
            "0.08",
            xyz("-0.2", "0", "-0.15"),
            ["0.0006064", "0", "-0.0007952", "0.00166666667", "0", "0.00107026667"],
        )
    };
    let arm = || Inertial::new("0.3", xyz("0.125", "0", "0"), ["0.0002", "0", "0", "0.0015625", "0", "0.0015625"]);
    let mut tree = Tree::new("delta", "base").unwrap();
    let arms = [
        ("0.2", "0", "0"),
        ("-0.1", "0.173205080757", "2.0943951023932"),
        ("-0.1", "-0.173205080757", "4.18879020478639"),
    ];
    for (k, (x, y, yaw)) in arms.into_iter().enumerate() {
        let n = k + 1;
        let at = Origin::xyz_rpy([x, y, "0"], ["0", "0", yaw]).unwrap();
        let link = tree
            .joint(&format!("motor{n}"), JointType::Revolute, tree.root(), at, [0, 1, 0], &format!("arm{n}"))
            .unwrap();
        tree.inertial(link, arm().unwrap()).unwrap();
        for (side, y) in [("a", "-0.025"), ("b", "0.025")] {
            let r = tree
                .spherical(&format!("elbow{side}{n}"), link, xyz("0.25", y, "0"), &format!("rod{side}{n}"))
                .unwrap();
            tree.inertial(r, rod().unwrap()).unwrap();
            if (n, side) == (1, "a") {
                let platform = tree.spherical("wrist", r, xyz("-0.4", "0", "-0.3"), "platform").unwrap();
                tree.inertial(
                    platform,
                    Inertial::new("0.4", xyz("-0.05", "0.025", "0"), ["0.0004", "0", "0", "0.0004", "0", "0.0007"])
                        .unwrap(),
                )
                .unwrap();
                let seats = [
                    ("seatb1", "0", "0.05"),
                    ("seata2", "-0.0533493649054", "0.0808012701892"),
                    ("seatb2", "-0.0966506350946", "0.0558012701892"),
                    ("seata3", "-0.0966506350946", "-0.00580127018922"),
                    ("seatb3", "-0.0533493649054", "-0.0308012701892"),
                ];
                for (name, x, y) in seats {
                    tree.frame(name, platform, xyz(x, y, "0")).unwrap();
                }
            } else {
                tree.frame(&format!("end{side}{n}"), r, xyz("-0.4", "0", "-0.3")).unwrap();
            }
        }
    }
    tree
}

/// Ball joints held by contacts (MJCF models, `tests/reference/mjcf/`): the fixed-base chain
/// with its hand pinned (a loop through three balls), and the free ragdoll on a knee (a point)
/// and a shin (rigid), each ball's quaternion and three speeds partitioned like any speeds.
#[test]
fn ball_joints_held_by_contacts_match_pinocchio() {
    committed("balls_hand_pinned", "tests/reference/mjcf/balls.xml", false);
    committed("ragdoll_kneeling", "tests/reference/mjcf/ragdoll.xml", true);
}

#[test]
fn solo12_on_four_feet_matches_pinocchio() {
    committed("solo12_four_feet", "robots/urdf/solo12.urdf", true);
}

#[test]
fn solo12_on_a_diagonal_pair_matches_pinocchio() {
    committed("solo12_diagonal", "robots/urdf/solo12.urdf", true);
}

#[test]
fn panda_with_its_hand_held_matches_pinocchio() {
    committed("panda_hand_held", "robots/urdf/panda.urdf", false);
}

#[test]
fn ur5_with_its_tool_pinned_matches_pinocchio() {
    committed("ur5_tool_pinned", "robots/urdf/ur5.urdf", false);
}

/// A planar four-bar knee closed by a revolute closure (the coupler's end turning on the
/// rocker's about the hinge): the out-of-plane rows are no constraints, so two of five rows
/// remain, and the mechanism keeps one degree of freedom.
#[test]
fn a_four_bar_knee_closed_by_a_revolute_closure_matches_pinocchio() {
    committed("four_bar_knee", "tests/reference/closed_chains/four_bar_knee.urdf", false);
}

/// Two 6-joint arms whose tips meet, a spatial closed chain: joined at a point (3 rows, 9
/// degrees of freedom left) and welded (6 rows, 6 left).
#[test]
fn two_arms_closed_at_their_tips_match_pinocchio() {
    committed("two_arms_joined", "tests/reference/closed_chains/two_arms.urdf", false);
    committed("two_arms_welded", "tests/reference/closed_chains/two_arms.urdf", false);
}

/// Contact sets on robots kane has not seen: each line of `$KANE_CONTACT_FIXTURES/manifest.tsv`
/// (name, `fixed` or `floating`, contacts, the URDF's path; written by
/// `contacts_pinocchio.py --urdf`) checked as the committed sets are.
///
/// ```text
/// R=.../example-robot-data/robots
/// /tmp/pin/bin/python tests/reference/contacts_pinocchio.py --urdf $R/talos_data/robots/talos_reduced.urdf \
///     --name talos_two_soles --floating --contacts left_sole_link:6d,right_sole_link:6d --out /tmp/kane-contacts
/// KANE_CONTACT_FIXTURES=/tmp/kane-contacts cargo test -p kane-tests --test contacts -- --ignored --nocapture
/// ```
#[test]
#[ignore = "needs $KANE_CONTACT_FIXTURES, fixtures made by contacts_pinocchio.py --urdf"]
fn unseen_contact_sets_match_pinocchio() {
    let dir = std::env::var("KANE_CONTACT_FIXTURES").expect("KANE_CONTACT_FIXTURES: a directory of fixtures");
    let dir = Path::new(&dir);
    let manifest = std::fs::read_to_string(dir.join("manifest.tsv")).expect("manifest.tsv");
    for line in manifest.lines().filter(|l| !l.trim().is_empty()) {
        let [name, base, spec, urdf] = line.split('\t').collect::<Vec<_>>()[..] else { panic!("line {line:?}") };
        let tree = xtask::robot_import().floating_base(base == "floating").tree_file(urdf).unwrap();
        check_set(name, &tree, &contacts(spec), None, &fixture(&dir.join(format!("{name}.json"))));
    }
}

/// The committed module `solo12_floating_four_feet` (the emitted code: `linear_system`, the
/// reduced solve, `contact_forces` calling `u_dot`, `friction_cone_ratios`) against the same
/// fixture, at the same bound, and its `constraint_forces` against `J^T λ` of the reference
/// (Eq. 96: the generalized constraint forces are the contact forces mapped by the Jacobian).
#[test]
fn the_committed_four_feet_module_matches_pinocchio() {
    use kane_robots::solo12_floating_four_feet as m;
    let f = fixture(&xtask::workspace_root().join("tests/reference/contacts/solo12_four_feet.json"));
    assert_eq!(m::CONTACTS, ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"]);
    let coordinates: Vec<&str> = f["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    assert_eq!(m::COORDINATES.to_vec(), coordinates);
    // Pinocchio's speeds are the tree's: the base's six, then one per joint as the
    // coordinates list them.
    let tree_speeds: Vec<String> = ["base_vx", "base_vy", "base_vz", "base_wx", "base_wy", "base_wz"]
        .into_iter()
        .map(String::from)
        .chain(coordinates[7..].iter().map(|c| format!("u_{c}")))
        .collect();
    let order: Vec<usize> =
        m::SPEEDS.iter().map(|s| tree_speeds.iter().position(|t| t == s).expect("a speed of the tree")).collect();
    let (mut worst_a, mut worst_f) = (0.0f64, 0.0f64);
    for (k, s) in f["states"].as_array().unwrap().iter().enumerate() {
        let q: [f64; m::NQ] = numbers(&s["q"]).try_into().unwrap();
        let (v, tau) = (numbers(&s["v"]), numbers(&s["tau"]));
        let u: [f64; m::NU] = std::array::from_fn(|i| v[order[i]]);
        let w: [f64; m::NW] = tau.clone().try_into().unwrap();
        let mut u_dot = [0.0; m::NU];
        m::u_dot(0.0, &q, &u, &[0.0; m::NP], &w, &mut u_dot).unwrap();
        let mut ddq = vec![0.0; m::NU];
        order.iter().zip(&u_dot).for_each(|(&i, &a)| ddq[i] = a);
        let mut forces = [0.0; m::N_CONTACT_FORCES];
        m::contact_forces(0.0, &q, &u, &[0.0; m::NP], &w, &mut forces).unwrap();
        let lambda = numbers(&s["lambda"]);
        let bound = BOUND.max(4.0 * f64::EPSILON * s["kkt_condition"].as_f64().unwrap());
        let (ea, ef) = (relative(&ddq, &numbers(&s["ddq"])), relative(&forces, &lambda));
        assert!(ea <= bound && ef <= bound, "state {k}: u' off by {ea:e}, forces by {ef:e} (bound {bound:e})");
        let mut ratios = [0.0; m::N_POINT_CONTACTS];
        m::friction_cone_ratios(0.0, &q, &u, &[0.0; m::NP], &w, &mut ratios).unwrap();
        // The forces are good to `bound |λ|` (norm-wise), so a ratio `|f_t| / f_n` to
        // `bound |λ| (1 + ratio) / |f_n|`.
        let norm = lambda.iter().map(|x| x * x).sum::<f64>().sqrt();
        for (c, ratio) in ratios.iter().enumerate() {
            let (fx, fy, fz) = (lambda[3 * c], lambda[3 * c + 1], lambda[3 * c + 2]);
            let reference = fx.hypot(fy) / fz;
            let within = bound * norm * (1.0 + reference.abs()) / fz.abs();
            assert!((ratio - reference).abs() <= within, "state {k}, foot {c}: ratio {ratio} vs {reference}");
        }
        (worst_a, worst_f) = (worst_a.max(ea), worst_f.max(ef));
        let v_minus = numbers(&s["v_minus"]);
        let before: [f64; m::NU] = std::array::from_fn(|i| v_minus[order[i]]);
        let mut after = [0.0; m::NU];
        m::impact(0.0, &q, &before, &[0.0; m::NP], &mut after).unwrap();
        let mut v_plus = vec![0.0; m::NU];
        order.iter().zip(&after).for_each(|(&i, &a)| v_plus[i] = a);
        let ei = relative(&v_plus, &numbers(&s["v_plus"]));
        assert!(ei <= bound, "state {k}: impact off by {ei:e}");
    }
    eprintln!(
        "solo12_floating_four_feet (compiled): worst relative error u' {worst_a:.1e}, contact forces {worst_f:.1e}"
    );
}

/// Bad sets are refused where they are declared, each with what is wrong and where; options
/// a contact set cannot honour are refused by name.
#[test]
fn bad_contact_sets_are_refused_where_declared() {
    let root = xtask::workspace_root();
    let tree = xtask::robot_import().floating_base(true).tree_file(xtask::robot_file(&root, "solo12")).unwrap();
    let refused = |contacts: &[Contact]| tree.contact_set("stance", contacts).unwrap_err().to_string();
    let e = refused(&[Contact::point("NO_SUCH_FOOT")]);
    assert!(e.contains("contact `NO_SUCH_FOOT`") && e.contains("no link or frame of the tree"), "{e}");
    let e = refused(&[Contact::point("FL_FOOT"), Contact::rigid("FL_FOOT")]);
    assert!(e.contains("holds a frame another contact of the set holds"), "{e}");
    // Two points of one rigid body: the rotation about the line through them is free, so
    // their six rows have rank five: the last row that adds nothing is named.
    let e = refused(&[Contact::point("FL_FOOT"), Contact::point("FL_LOWER_LEG")]);
    assert!(e.contains("contact `FL_LOWER_LEG` row `fz`") && e.contains("redundant"), "{e}");
    // A rigid contact on a foot and a point contact on the same foot: the point adds nothing.
    let e = refused(&[Contact::rigid("FL_FOOT"), Contact::point("FL_LOWER_LEG")]);
    assert!(e.contains("contact `FL_LOWER_LEG` row `fx`") && e.contains("redundant"), "{e}");
    assert!(refused(&[]).contains("has no contacts"));
    assert!(tree.contact_set("two words", &[Contact::point("FL_FOOT")]).is_err());
    // The ground does not move: a contact there constrains nothing; nor does a closure of a
    // frame on its own body, or on itself.
    let fixed = xtask::robot_import().tree_file(xtask::robot_file(&root, "solo12")).unwrap();
    let e = fixed.contact_set("stance", &[Contact::point("base_link")]).unwrap_err().to_string();
    assert!(e.contains("no joint moves the frame") && e.contains("constrains nothing"), "{e}");
    let e = refused(&[Contact::closure(ContactKind::Rigid, "FL_FOOT", "FL_LOWER_LEG")]);
    assert!(e.contains("contact `FL_FOOT=FL_LOWER_LEG`") && e.contains("within one rigid body"), "{e}");
    assert!(refused(&[Contact::closure(ContactKind::Point, "FL_FOOT", "FL_FOOT")]).contains("by itself"));

    let set = tree.contact_set("stance", &[Contact::point("FL_FOOT"), Contact::point("HR_FOOT")]).unwrap();
    let refuses = |options: Options, what: &str| {
        let e = tree.derive_contacts(&set, &options).unwrap_err().to_string();
        assert!(e.contains(what), "{what}: {e}");
    };
    refuses(Options { linearization: true, ..Options::default() }, "linearization");
    refuses(Options { inversion: kane_sym::Inversion::Symbolic, ..Options::default() }, "Inversion::Symbolic");
    refuses(Options { joint_space: kane_sym::JointSpace::all(), ..Options::default() }, "joint-space functions");
    // A set declared on one tree is not derived on another.
    let e = fixed.derive_contacts(&set, &Options::default()).unwrap_err().to_string();
    assert!(e.contains("declared on another tree"), "{e}");
}

/// Actuated joints (`Tree::actuate`) are refused where they are named, each by name: one the
/// tree does not have, a fixed one, one named twice, none; and more than the set leaves free
/// (the four-bar knee closed has one degree of freedom: its crank and its rocker cannot both
/// be driven).
#[test]
fn bad_actuators_are_refused_by_name() {
    let root = xtask::workspace_root();
    let knee =
        kane_sym::urdf::Import::new().tree_file(root.join("tests/reference/closed_chains/four_bar_knee.urdf")).unwrap();
    let set =
        knee.contact_set("closed", &[Contact::closure(ContactKind::Revolute, "coupler_end", "rocker_end")]).unwrap();
    let refused = |joints: &[&str]| knee.actuate(&set, joints).unwrap_err().to_string();
    let e = refused(&["no_such_joint"]);
    assert!(e.contains("actuated joint `no_such_joint`") && e.contains("no joint of the tree"), "{e}");
    let e = refused(&["coupler_end_joint"]);
    assert!(e.contains("actuated joint `coupler_end_joint`") && e.contains("is fixed"), "{e}");
    let e = refused(&["crank", "crank"]);
    assert!(e.contains("actuated joint `crank`") && e.contains("named twice"), "{e}");
    assert!(refused(&[]).contains("actuated by no joint"));
    let e = refused(&["crank", "rocker"]);
    assert!(e.contains("actuated joint") && e.contains("cannot all be driven independently"), "{e}");
    // A set of another tree, refused before anything is chosen for it.
    let ur5 = xtask::robot_import().tree_file(root.join("robots/urdf/ur5.urdf")).unwrap();
    let e = ur5.actuate(&set, &["crank"]).unwrap_err().to_string();
    assert!(e.contains("contact set `closed`") && e.contains("declared on another tree"), "{e}");
    // Accepted: the crank's speed is kept independent, and the module has the efforts.
    let driven = knee.actuate(&set, &["crank"]).unwrap();
    assert!(!driven.dependent_speeds().contains(&driven.actuated_speeds()[0]));
    let options = Options::default();
    let module = knee.derive_contacts(&driven, &options).unwrap().emit(&options.codegen).unwrap();
    assert!(module.source.contains("pub const ACTUATED: [&str; N_ACTUATED] = [\"tau_crank\"];"), "ACTUATED");
    assert!(module.source.contains("pub fn actuator_efforts("), "actuator_efforts");
    // Without actuators, none of it.
    let module = knee.derive_contacts(&set, &options).unwrap().emit(&options.codegen).unwrap();
    assert!(!module.source.contains("actuator_efforts") && !module.source.contains("N_ACTUATED"));
}

/// A UR5 whose tool is held rigidly has no motion left: every speed is dependent (`p = 0`),
/// and the module still emits (its `u'` is `-J^{-1} J' u`, its forces from Eq. 96).
#[test]
fn a_fully_held_arm_has_no_independent_speeds() {
    let root = xtask::workspace_root();
    let tree = xtask::robot_import().tree_file(xtask::robot_file(&root, "ur5")).unwrap();
    let set = tree.contact_set("held", &[Contact::rigid("tool0")]).unwrap();
    let options = Options::default();
    let derived = tree.derive_contacts(&set, &options).unwrap();
    assert_eq!(derived.equations().n_independent, 0);
    let module = derived.emit(&options.codegen).unwrap();
    assert!(module.source.contains("pub const N_INDEPENDENT: usize = 0;"));
}

/// Solo-12 standing on its four feet (the committed module, simulated by kane-runtime with
/// projection): from a crouched pose, under the joint torques that hold it in static balance
/// there (gravity's generalized forces less the feet's minimum-norm forces that carry the
/// base), pushed by a small base velocity, for half a second (nothing steers it back: with the
/// push it leaves the balance and at 0.64 s a leg reaches a toggle position of the set's one
/// partition, which partition switching is for). Every recorded sample holds the feet where they
/// stand (position residuals, the anchors being the parameters) and at rest (velocity
/// residuals) to round-off: bound 1e-12 of the coordinates' and speeds' scales (the
/// projection stops at 4 ε). In the balance the feet push down (every normal force positive
/// at the start); unsteered, the motion later has a foot pull the ground (these contacts are
/// bilateral: lift-off is the issue's contact switching, not done yet), which is reported.
#[test]
fn solo12_standing_on_its_feet_keeps_them_still_at_every_sample() {
    use kane_robots::{solo12_floating as free, solo12_floating_four_feet as m};
    use nalgebra::{DMatrix, DVector};
    let mut q0 = [0.0; m::NQ];
    q0[2] = 0.25;
    q0[6] = 1.0;
    for leg in 0..4 {
        let front = leg < 2;
        q0[7 + 3 * leg + 1] = if front { 0.8 } else { -0.8 };
        q0[7 + 3 * leg + 2] = if front { -1.6 } else { 1.6 };
    }
    let mut poses = [0.0; 12 * free::NF];
    free::forward_kinematics(0.0, &q0, &[], &mut poses).unwrap();
    let feet: Vec<usize> = m::CONTACTS.iter().map(|c| free::FRAMES.iter().position(|f| f == c).unwrap()).collect();
    let p: Vec<f64> = feet.iter().flat_map(|&f| poses[12 * f..12 * f + 3].to_vec()).collect();
    // Static balance: g = tau + J^T f, no effort on the base, the feet's forces f the
    // minimum-norm ones that carry the base's share of g.
    let mut gravity = [0.0; free::NU];
    free::gravity(0.0, &q0, &[], &mut gravity).unwrap();
    let mut jacobians = [0.0; 6 * free::NU * free::NF];
    free::frame_jacobian(0.0, &q0, &[], &mut jacobians).unwrap();
    let nu = free::NU;
    let j = DMatrix::from_fn(12, nu, |r, c| jacobians[(6 * feet[r / 3] + r % 3) * nu + c]);
    let jb = j.columns(0, 6).into_owned();
    let lambda = &jb * (jb.transpose() * &jb).lu().solve(&DVector::from_column_slice(&gravity[..6])).unwrap();
    let tau = DVector::from_column_slice(&gravity) - j.transpose() * &lambda;
    assert!(tau.rows(0, 6).amax() < 1e-9, "the base carries no effort");
    let mut u0 = [0.0; m::NU];
    u0[..6].copy_from_slice(&[0.05, -0.03, 0.02, 0.1, -0.05, 0.08]);
    let sim = kane_runtime::Simulation {
        params: p,
        inputs: tau.iter().copied().collect(),
        q0: q0.to_vec(),
        u0: u0.to_vec(),
        t0: 0.0,
        t_end: 0.5,
        samples: 101,
        method: kane_runtime::Method::Dopri5 { rtol: 1e-8, atol: 1e-10 },
        stabilization: kane_runtime::Stabilization::Projection,
    };
    // The start as given has the legs at rest under a moving base: put it on the constraints.
    let mut sim = sim;
    let mut x: Vec<f64> = sim.q0.iter().chain(&sim.u0).copied().collect();
    kane_runtime::project(&m::Model, 0.0, &mut x, &sim.params, &sim.inputs);
    (sim.q0, sim.u0) = (x[..m::NQ].to_vec(), x[m::NQ..].to_vec());
    let rec = kane_runtime::simulate(&m::Model, &sim, &|_, _| {}).unwrap();
    let (mut worst, mut first_pull) = ((0.0f64, 0.0f64), None);
    for k in 0..rec.t.len() {
        let qs = rec.q[k].iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let us = rec.u[k].iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let rp = rec.residual_position[k].iter().fold(0.0f64, |s, x| s.max(x.abs())) / qs;
        let rv = rec.residual_velocity[k].iter().fold(0.0f64, |s, x| s.max(x.abs())) / us;
        worst = (worst.0.max(rp), worst.1.max(rv));
        let (q, u): ([f64; m::NQ], [f64; m::NU]) =
            (rec.q[k].clone().try_into().unwrap(), rec.u[k].clone().try_into().unwrap());
        let w: [f64; m::NW] = sim.inputs.clone().try_into().unwrap();
        let mut forces = [0.0; m::N_CONTACT_FORCES];
        m::contact_forces(rec.t[k], &q, &u, &sim.params.clone().try_into().unwrap(), &w, &mut forces).unwrap();
        let pulls = (0..4).any(|foot| forces[3 * foot + 2] <= 0.0);
        assert!(k > 0 || !pulls, "in the balance every foot pushes down: {forces:?}");
        if pulls && first_pull.is_none() {
            first_pull = Some(rec.t[k]);
        }
    }
    eprintln!(
        "solo12 standing, 0.5 s: worst recorded residuals, relative: position {:.1e}, velocity {:.1e}; a foot first pulls at t = {first_pull:?}",
        worst.0, worst.1
    );
    assert!(worst.0 <= 1e-12 && worst.1 <= 1e-12, "{worst:?}");
}

/// Partition switching for a contact set: where a stance leg nearly folds (a knee near ±π
/// among the fixture's states), the set's first partition (that leg's joints dependent) has a
/// large `A`; the partition that spares that foot (`Tree::contact_set_sparing`: its rows
/// taken by the base) keeps `A` small there, and gives the same `u'` and forces (checked
/// against the same fixture at the same bound), so a runtime can switch to it
/// (`kane_runtime::Partitioned` picks the smallest `max |A|`).
#[test]
fn a_partition_sparing_a_folded_leg_keeps_the_equations_well_conditioned() {
    let root = xtask::workspace_root();
    let f = fixture(&root.join("tests/reference/contacts/solo12_four_feet.json"));
    let tree = xtask::robot_import().floating_base(true).tree_file(xtask::robot_file(&root, "solo12")).unwrap();
    let feet = ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"];
    let contacts: Vec<Contact> = feet.iter().map(|c| Contact::point(c)).collect();
    // `max |A|` of a set's equations at state `s` (`A` depends on `q` only).
    let largest_a = |eqs: &Equations, s: &Value| {
        let q = numbers(&s["q"]);
        let a = eqs.graph.eval(&eqs.constraint_matrix, &at(&q, &[], &[], &[]));
        a.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    };
    let derive =
        |set: &kane_sym::tree::ContactSet| tree.derive_contacts(set, &Options::default()).unwrap().equations().clone();
    let first = derive(&tree.contact_set("four_feet", &contacts).unwrap());
    let states = f["states"].as_array().unwrap();
    let (worst, size) = states
        .iter()
        .map(|s| largest_a(&first, s))
        .enumerate()
        .fold((0, 0.0f64), |(k, m), (i, x)| if x > m { (i, x) } else { (k, m) });
    let spared: Vec<(usize, f64)> = feet
        .iter()
        .map(|foot| {
            let set = tree.contact_set_sparing("four_feet_spare", &contacts, foot).unwrap();
            (set.dependent_speeds().iter().filter(|&&k| k < 6).count(), largest_a(&derive(&set), &states[worst]))
        })
        .collect();
    let best = spared.iter().map(|(_, a)| *a).fold(f64::INFINITY, f64::min);
    eprintln!("state {worst}: max |A| {size:.3e} with the legs dependent; sparing each foot: {spared:?}");
    assert!(spared.iter().all(|(base, _)| *base == 3), "a spared foot's rows are taken by the base");
    assert!(best * 10.0 < size, "sparing the folded leg's foot keeps A small: {best:e} vs {size:e}");
    // The spared partition is the same dynamics: the fixture again, at the same bound.
    let spare = feet[spared.iter().position(|(_, a)| *a == best).unwrap()];
    check_set(&format!("solo12_four_feet sparing {spare}"), &tree, &contacts, Some(spare), &f);
}
