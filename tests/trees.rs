//! Trees built in Rust (`kane_sym::tree::Tree`): the recursive form against independent
//! formulations of the same mechanism, and problems refused where they are declared.
//!
//! - The chain of `models::pendulum_cart_tree` (relative angles, Pinocchio's chain), in the
//!   recursive and the articulated-body forms, against the
//!   zoo's hand-written `pendulum_cart(n)` `System` (absolute angles, Kane's dense sums over
//!   particles, `T u' = rhs` solved here by nalgebra's LU): a second model written
//!   independently, through a change of coordinates.
//! - A branched 3-D tree (skew and prismatic axes, `rpy` placements, a welded link with an
//!   inertia of its own, a named frame, a ball joint), fixed and floating, in the recursive and the
//!   articulated-body forms against its own dense form (`Tree::system`: the frames, points and bodies of a `System`, Kane's
//!   partial velocities), function by function; and the committed robots (panda, UR5,
//!   Solo-12 fixed and floating) in every form against their dense form.
//!
//! Bound: 1e-12 relative, norm-wise per output. Both sides compute in `f64` with a few
//! hundred operations on O(1) values (masses 0.3–2 kg, lengths 0.1–1.4 m), so each rounds at
//! some 1e-15; `u'` goes through a solve with the mass matrix, whose condition number here is
//! about 1e3 for the 8-link chain. Observed worst: 1.9e-13 (the 8-link chain's `u'`), 9.4e-15
//! on the branched tree (its floating `u'`), each test prints its own; 1e-12 leaves a margin
//! of 5 on the chain. A wrong sign, axis, offset or mass shows as 1e-3 or more.

use kane_codegen::{Equations, Var, VarKind};
use kane_sym::generate::{Options, derive};
use kane_sym::tree::{Form, Inertial, JointType, Origin, Tree};
use kane_sym::{Inversion, JointSpace, KaneError, Scene};
use kane_tests::{State, output, u_dot};

const BOUND: f64 = 1e-12;

/// `|x - reference| / |reference|` in the Euclidean norm (absolute when the reference is 0).
fn relative(x: &[f64], reference: &[f64]) -> f64 {
    assert_eq!(x.len(), reference.len());
    let diff = x.iter().zip(reference).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    let norm = reference.iter().map(|b| b * b).sum::<f64>().sqrt();
    if norm > 0.0 { diff / norm } else { diff }
}

/// A small deterministic generator (xorshift), for states.
struct Random(u64);

impl Random {
    fn next(&mut self, a: f64, b: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        a + (b - a) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn vector(&mut self, n: usize, a: f64, b: f64) -> Vec<f64> {
        (0..n).map(|_| self.next(a, b)).collect()
    }
}

/// A random state of `eqs`: coordinates in ±1.5 (each unit quaternion, a free base's or a
/// ball joint's, made unit), speeds, accelerations and inputs.
fn random_state(random: &mut Random, eqs: &Equations) -> State {
    let mut q = random.vector(eqs.coordinates.len(), -1.5, 1.5);
    for group in &eqs.unit_norm {
        let norm = group.iter().map(|&i| q[i] * q[i]).sum::<f64>().sqrt();
        group.iter().for_each(|&i| q[i] /= norm);
    }
    let n = eqs.speeds.len();
    let (u, a, w) = (random.vector(n, -2.0, 2.0), random.vector(n, -3.0, 3.0), random.vector(n, -4.0, 4.0));
    State { q, u, a, w }
}

/// The zoo's values `m0..mn, l1..ln, g` for an `n`-link chain: unequal, so that a swapped
/// index shows.
fn chain_values(n: usize) -> Vec<f64> {
    let masses = (0..=n).map(|i| 1.0 + 0.1 * i as f64);
    let lengths = (1..=n).map(|i| 0.5 + 0.07 * i as f64);
    masses.chain(lengths).chain([9.81]).collect()
}

#[test]
fn the_tree_chain_is_the_zoo_s_pendulum_on_a_cart() {
    let mut worst = 0.0f64;
    for n in [1, 2, 3, 5, 8] {
        let values = chain_values(n);
        let tree = kane_sym::models::pendulum_cart_tree(n, &values).unwrap();
        let options = Options::default();
        let recursive = tree.derive(Form::Recursive, &options).unwrap();
        let articulated = tree.derive(Form::Articulated, &options).unwrap();
        let mut scene = Scene::new();
        let names = (0..=n).map(|i| format!("m{i}")).chain((1..=n).map(|i| format!("l{i}"))).chain(["g".into()]);
        for (name, v) in names.zip(&values) {
            scene = scene.fix(&name, *v).unwrap();
        }
        let zoo_options = Options { scene, inversion: Inversion::Numeric, ..Options::default() };
        let zoo = derive(&kane_sym::models::pendulum_cart(n).unwrap(), &zoo_options).unwrap();
        let (tree_eqs, zoo_eqs) = (recursive.equations(), zoo.equations());
        let articulated = articulated.equations();
        assert_eq!(tree_eqs.inputs.len(), n + 1, "an effort per joint");
        let mut random = Random(0x9e37_79b9_7f4a_7c15 ^ n as u64);
        for _ in 0..20 {
            let (theta, omega) = (random.vector(n + 1, -1.5, 1.5), random.vector(n + 1, -2.0, 2.0));
            let force = random.next(-5.0, 5.0);
            // The zoo's absolute angles and rates: running sums of the tree's relative ones.
            let absolute = |x: &[f64]| -> Vec<f64> {
                let mut sum = 0.0;
                (0..=n)
                    .map(|i| {
                        if i == 0 {
                            x[0]
                        } else {
                            sum += x[i];
                            sum
                        }
                    })
                    .collect()
            };
            let (q, u) = (absolute(&theta), absolute(&omega));
            let at_tree = |v: Var| match v.kind {
                VarKind::Coordinate => theta[v.index],
                VarKind::Speed => omega[v.index],
                VarKind::Input if v.index == 0 => force,
                _ => 0.0,
            };
            let at_zoo = |v: Var| match v.kind {
                VarKind::Coordinate => q[v.index],
                VarKind::Speed => u[v.index],
                VarKind::Input => force,
                _ => 0.0,
            };
            let reference = u_dot(zoo_eqs, &at_zoo);
            for (form, eqs) in [("recursive", tree_eqs), ("articulated", articulated)] {
                let e = relative(&absolute(&u_dot(eqs, &at_tree)), &reference);
                assert!(e <= BOUND, "n = {n}, {form} form: u' differs by {e:e}");
                worst = worst.max(e);
            }
        }
    }
    eprintln!("the tree chain against the zoo's pendulum on a cart, worst relative error of u': {worst:e}");
}

/// A branched arm: a turntable about `z`, a shoulder about a skew axis placed with an `rpy`, a
/// prismatic forearm, a wrist welded to a tool link with an inertia of its own, and a second
/// branch off the turntable; a named frame at the tool's tip.
fn branched(name: &str, floating: bool) -> Tree {
    let mut t = Tree::new(name, "base").unwrap();
    t.float_root(floating);
    let inertial = |m: f64, c: [f64; 3], i: [f64; 6]| Inertial::new(m, Origin::xyz(c).unwrap(), i).unwrap();
    // Products of inertia of a few per cent of the smallest moment: a body's inertia still.
    let diagonal = |a: f64, b: f64, c: f64| {
        let s = a.min(b).min(c);
        [a, 0.05 * s, -0.04 * s, b, 0.03 * s, c]
    };
    t.inertial(t.root(), inertial(2.0, [0.0, 0.0, 0.05], diagonal(0.2, 0.25, 0.3))).unwrap();
    let root = t.root();
    let turntable =
        t.joint("turn", JointType::Revolute, root, Origin::xyz([0.0, 0.0, 0.1]).unwrap(), [0, 0, 1], "table");
    let turntable = turntable.unwrap();
    t.inertial(turntable, inertial(1.2, [0.02, 0.0, 0.1], diagonal(0.05, 0.06, 0.04))).unwrap();
    // Upstream of the prismatic joint, right angles only: the dense form's reaction on the
    // parent cancels the action's power through the turntable exactly only when the rotations
    // in between are exactly orthogonal (`rpy` sines and cosines are decimals of f64s).
    let at = Origin::xyz_rpy([0.1, 0.0, 0.3], [0.0, 0.0, std::f64::consts::FRAC_PI_2]).unwrap();
    let upper = t.joint("shoulder", JointType::Revolute, turntable, at, [1.0, 1.0, 0.5], "upper").unwrap();
    t.inertial(upper, inertial(0.9, [0.3, 0.05, 0.0], diagonal(0.01, 0.08, 0.08))).unwrap();
    let at = Origin::xyz_rpy([0.6, 0.0, 0.0], [0.0, std::f64::consts::FRAC_PI_2, 0.0]).unwrap();
    let fore = t.joint("slide", JointType::Prismatic, upper, at, [0.0, 0.6, 0.8], "fore").unwrap();
    t.inertial(fore, inertial(0.6, [0.0, 0.0, 0.2], diagonal(0.02, 0.02, 0.005))).unwrap();
    let at = Origin::xyz_rpy([0.0, 0.05, 0.4], [0.2, 0.0, 0.0]).unwrap();
    let wrist = t.joint("wrist", JointType::Revolute, fore, at, [0, 1, 0], "wrist").unwrap();
    t.inertial(wrist, inertial(0.3, [0.0, 0.0, 0.05], diagonal(0.002, 0.003, 0.002))).unwrap();
    let at = Origin::xyz_rpy([0.0, 0.0, 0.1], [0.0, 0.0, 0.7]).unwrap();
    let tool = t.joint("tool_mount", JointType::Fixed, wrist, at, [1, 0, 0], "tool").unwrap();
    t.inertial(tool, inertial(0.4, [0.05, 0.0, 0.02], diagonal(0.001, 0.002, 0.0025))).unwrap();
    t.frame("tip", tool, Origin::xyz([0.12, 0.0, 0.0]).unwrap()).unwrap();
    let at = Origin::xyz_rpy([-0.1, 0.1, 0.2], [0.0, 0.4, 0.0]).unwrap();
    let side = t.joint("side", JointType::Revolute, turntable, at, [0, 1, 0], "side").unwrap();
    t.inertial(side, inertial(0.5, [0.0, 0.0, 0.25], diagonal(0.01, 0.012, 0.003))).unwrap();
    let at = Origin::xyz_rpy([0.05, 0.0, 0.5], [0.3, -0.2, 0.6]).unwrap();
    let foot = t.spherical("ankle", side, at, "foot").unwrap();
    t.inertial(foot, inertial(0.35, [0.04, -0.02, 0.1], diagonal(0.004, 0.005, 0.002))).unwrap();
    t
}

/// The committed robots read from their URDF files: every form against the dense one.
#[test]
fn every_form_of_the_committed_robots_is_their_dense_form() {
    let options = Options { joint_space: JointSpace::all(), inversion: Inversion::Numeric, ..Options::default() };
    for (robot, floating) in [("ur5", false), ("solo12", false), ("panda", false), ("solo12", true)] {
        let file = format!("{}/../robots/urdf/{robot}.urdf", env!("CARGO_MANIFEST_DIR"));
        let tree = xtask::robot_import().floating_base(floating).tree_file(&file).unwrap();
        let dense = tree.derive(Form::Dense, &options).unwrap();
        let d = dense.equations();
        let mut worst = 0.0f64;
        for form in [Form::Recursive, Form::Articulated] {
            let derived = tree.derive(form, &options).unwrap();
            let r = derived.equations();
            assert_eq!((&r.coordinates, &r.speeds, &r.frames), (&d.coordinates, &d.speeds, &d.frames));
            let mut random = Random(11);
            for _ in 0..10 {
                let state = random_state(&mut random, r);
                let value = |v: Var| state.value(v);
                let mut pairs = vec![(u_dot(r, &value), u_dot(d, &value))];
                for o in &d.outputs {
                    pairs.push((output(r, &o.name, &value), output(d, &o.name, &value)));
                }
                for (x, reference) in pairs {
                    let e = relative(&x, &reference);
                    assert!(
                        e <= BOUND,
                        "{robot} (floating {floating}), {form:?}: differs from the dense form by {e:e}"
                    );
                    worst = worst.max(e);
                }
            }
        }
        eprintln!("{robot} (floating {floating}): recursive and articulated against dense, worst {worst:e}");
    }
}

#[test]
fn the_recursive_form_of_a_tree_is_its_dense_form() {
    let joint_space = JointSpace::all();
    let options = Options { joint_space, energy: true, inversion: Inversion::Numeric, ..Options::default() };
    let functions = [
        "mass_matrix",
        "bias",
        "gravity",
        "inverse_dynamics",
        "forward_kinematics",
        "frame_jacobian",
        "frame_acceleration_bias",
    ];
    for (floating, damped) in [(false, true), (false, false), (true, true), (true, false)] {
        let mut tree = branched(if floating { "branched_floating" } else { "branched" }, floating);
        if damped {
            for (link, d) in [("side", 0.3), ("foot", 0.2)] {
                let link = tree.link_named(link).expect("declared");
                tree.damping(link, d).unwrap();
            }
        }
        let recursive = tree.derive(Form::Recursive, &options).unwrap();
        let articulated = tree.derive(Form::Articulated, &options).unwrap();
        let dense = tree.derive(Form::Dense, &options).unwrap();
        let (r, d) = (recursive.equations(), dense.equations());
        let ab = articulated.equations();
        assert_eq!(r.energy.is_some(), !damped, "the recursive form's energies, defined as the dense form's");
        assert_eq!(r.coordinates, d.coordinates);
        assert_eq!(r.speeds, d.speeds);
        assert_eq!(r.inputs, d.inputs);
        assert_eq!(r.frames, d.frames);
        assert_eq!(r.frames.last().map(String::as_str), Some("foot"), "every link a frame, in the joints' order");
        assert_eq!(d.energy.is_some(), !damped, "the dense form's energies are defined without damping");
        let mut random = Random(0x2545_f491_4f6c_dd1d ^ u64::from(floating));
        let mut worst: Vec<(&str, f64)> = vec![];
        for _ in 0..20 {
            let state = random_state(&mut random, r);
            let value = |v: Var| state.value(v);
            let mut check = |what: &'static str, x: Vec<f64>, reference: Vec<f64>| {
                let e = relative(&x, &reference);
                assert!(e <= BOUND, "floating {floating}: {what} differs by {e:e}");
                match worst.iter_mut().find(|(o, _)| *o == what) {
                    Some((_, m)) => *m = m.max(e),
                    None => worst.push((what, e)),
                }
            };
            for f in functions {
                check(f, output(r, f, &value), output(d, f, &value));
            }
            check("u_dot", u_dot(r, &value), u_dot(d, &value));
            check("u_dot (articulated)", u_dot(ab, &value), u_dot(d, &value));
            for f in functions {
                check("articulated's functions", output(ab, f, &value), output(d, f, &value));
            }
            check("q_dot", r.graph.eval(&r.q_dot, &value), d.graph.eval(&d.q_dot, &value));
            // The dense form defines the energies where every load but gravity vanishes with
            // the inputs: not with the side joint's damping.
            if let (Some(re), Some(de)) = (r.energy, d.energy) {
                check("energy", r.graph.eval(&re, &value), d.graph.eval(&de, &value));
            }
        }
        eprintln!("branched tree (floating {floating}, damped {damped}), recursive against dense, worst: {worst:?}");
    }
}

/// Fails unless the error's text has every one of `words`.
fn says(e: KaneError, words: &[&str]) {
    let text = e.to_string();
    for w in words {
        assert!(text.contains(w), "`{text}` does not say `{w}`");
    }
}

/// A problem in a tree is refused by the call that declares it, naming the joint or link.
#[test]
fn bad_trees_are_refused_where_they_are_declared() {
    let mut t = Tree::new("arm", "base").unwrap();
    let root = t.root();
    let o = Origin::identity;
    says(t.joint("j", JointType::Revolute, root, o(), [0, 0, 0], "l").unwrap_err(), &["joint `j`", "zero vector"]);
    let link = t.joint("j1", JointType::Revolute, root, o(), [0, 0, 1], "l1").unwrap();
    says(t.joint("j1", JointType::Revolute, link, o(), [0, 0, 1], "l2").unwrap_err(), &["joint `j1`", "twice"]);
    says(t.joint("j2", JointType::Revolute, link, o(), [0, 0, 1], "l1").unwrap_err(), &["link `l1`", "twice"]);
    t.joint("j_2", JointType::Revolute, link, o(), [0, 0, 1], "l2").unwrap();
    says(t.joint("j 2", JointType::Revolute, link, o(), [0, 0, 1], "l3").unwrap_err(), &["joint `j 2`", "`j_2`"]);
    // A coordinate named as another joint's speed, or as time.
    says(t.joint("u_j1", JointType::Revolute, link, o(), [0, 0, 1], "l4").unwrap_err(), &["joint `u_j1`", "`u_j1`"]);
    says(t.joint("t", JointType::Revolute, link, o(), [0, 0, 1], "l5").unwrap_err(), &["joint `t`", "time"]);
    // An axis whose square under- or overflows f64 is still its direction, exactly unit.
    t.joint("tiny", JointType::Revolute, link, o(), [1e-170, 0.0, 0.0], "l6").unwrap();
    t.joint("huge", JointType::Revolute, link, o(), [0.0, 1e200, 0.0], "l7").unwrap();
    says(Inertial::point(-1.0, o()).unwrap_err(), &["mass", "negative"]);
    says(Origin::xyz([f64::NAN, 0.0, 0.0]).unwrap_err(), &["origin", "finite"]);
    says(t.damping(root, 1).unwrap_err(), &["link `base`", "no movable joint"]);
    says(t.damping(link, -1).unwrap_err(), &["joint `j1`", "negative"]);
    says(Tree::new("fn", "base").unwrap_err(), &["fn"]);
    let mut big = Tree::new("big", "base").unwrap();
    let mut far = big.root();
    for i in 0..5 {
        far = big.joint(&format!("k{i}"), JointType::Fixed, far, o(), [1, 0, 0], &format!("m{i}")).unwrap();
    }
    says(
        t.joint("x", JointType::Revolute, far, o(), [0, 0, 1], "x").unwrap_err(),
        &["link #5", "not a link of this tree"],
    );
    t.inertial(link, Inertial::point(1, Origin::xyz([0.5, 0.0, 0.0]).unwrap()).unwrap()).unwrap();
    says(t.inertial(link, Inertial::point(1, o()).unwrap()).unwrap_err(), &["link `l1`", "already"]);
    // A chain deeper than the limit is refused at the joint that makes it so.
    let mut deep = Tree::new("deep", "base").unwrap();
    let mut parent = deep.root();
    let mut refused = None;
    for i in 0..=kane_sym::tree::MAX_DEPTH {
        match deep.joint(&format!("j{i}"), JointType::Revolute, parent, o(), [0, 0, 1], &format!("l{i}")) {
            Ok(l) => parent = l,
            Err(e) => refused = Some((i, e)),
        }
    }
    let (at, e) = refused.expect("refused");
    assert_eq!(at, kane_sym::tree::MAX_DEPTH, "the joint one past the limit");
    says(e, &["more than 64 movable joints"]);
}

/// A ball joint (`Tree::spherical`): declared only so, its symbols kept apart from every other
/// joint's, and a ball that moves no mass (a point mass at its centre) refused at the joint.
/// (Its dynamics and derivatives are checked against the dense form in
/// `the_recursive_form_of_a_tree_is_its_dense_form`, against MuJoCo in `tests/mjcf.rs`, against
/// Pinocchio in `tests/derivatives.rs`, and held by contacts in `tests/contacts.rs`.)
#[test]
fn ball_joints_are_declared_by_name() {
    let mut t = Tree::new("ball", "base").unwrap();
    let (root, o) = (t.root(), Origin::identity);
    let e = t.joint("b", JointType::Spherical, root, o(), [0, 0, 1], "l").unwrap_err();
    says(e, &["joint `b`", "no axis", "Tree::spherical"]);
    let arm = t.spherical("b", root, o(), "arm").unwrap();
    says(t.joint("b_qx", JointType::Revolute, arm, o(), [0, 0, 1], "l").unwrap_err(), &["joint `b_qx`", "`b_qx`"]);
    says(t.joint("u_b_y", JointType::Revolute, arm, o(), [0, 0, 1], "l").unwrap_err(), &["joint `u_b_y`", "`u_b_y`"]);
    t.joint("q", JointType::Revolute, arm, o(), [0, 0, 1], "l").unwrap();
    says(t.spherical("q", arm, o(), "m").unwrap_err(), &["joint `q`", "twice"]);
    assert_eq!(t.coordinate_names(), ["b_qx", "b_qy", "b_qz", "b_qw", "q"]);
    assert_eq!(t.speed_names(), ["u_b_x", "u_b_y", "u_b_z", "u_q"]);
    let mut point = Tree::new("point", "base").unwrap();
    let root = point.root();
    let bob = point.spherical("pivot", root, o(), "bob").unwrap();
    point.inertial(bob, Inertial::point(1, o()).unwrap()).unwrap();
    says(point.check().unwrap_err(), &["joint `pivot`", "moves no mass"]);
    let mut pendulum = Tree::new("spherical_pendulum", "base").unwrap();
    let root = pendulum.root();
    let bob = pendulum.spherical("pivot", root, o(), "bob").unwrap();
    let inertia = [0.01, 0.0, 0.0, 0.02, 0.0, 0.03];
    pendulum.inertial(bob, Inertial::new(1, Origin::xyz([0.1, 0.0, -1.0]).unwrap(), inertia).unwrap()).unwrap();
    let derived = pendulum.derive(Form::Auto, &Options::default()).expect("the automatic form is a tree form");
    assert_eq!(derived.equations().unit_norm, vec![vec![0, 1, 2, 3]], "the ball's quaternion is kept unit");
}

/// Options that do not apply to the form asked for are refused by name, not ignored; a tree
/// that moves no mass is refused by both forms with one error.
#[test]
fn options_that_do_not_apply_are_refused_by_name() {
    let tree = branched("branched", false);
    let symbolic = Options { inversion: Inversion::Symbolic, ..Options::default() };
    let e = tree.derive(Form::Recursive, &symbolic).unwrap_err().to_string();
    assert!(e.contains("Inversion::Symbolic") && e.contains("L^T D L"), "{e}");
    let scene = Options { scene: Scene::new().without_input("tau_turn"), ..Options::default() };
    let e = tree.derive(Form::Recursive, &scene).unwrap_err().to_string();
    assert!(e.contains("scene"), "{e}");
    let mut named = branched("named", false);
    named.name_inertial_parameters(true);
    let e = named.derive(Form::Dense, &Options::default()).unwrap_err().to_string();
    assert!(e.contains("name_inertial_parameters") && e.contains("recursive form"), "{e}");
    let mut massless = Tree::new("massless", "base").unwrap();
    let root = massless.root();
    massless.joint("j", JointType::Revolute, root, Origin::identity(), [0, 0, 1], "l").unwrap();
    let dense = massless.derive(Form::Dense, &Options::default()).unwrap_err().to_string();
    let recursive = massless.derive(Form::Recursive, &Options::default()).unwrap_err().to_string();
    assert_eq!(dense, recursive, "one verdict");
    assert!(dense.contains("tree `massless`: joint `j`: moves nothing massive"), "{dense}");
}

/// A 7-joint arm (the panda's joint placements, made-up inertias) as the numbers a user has.
struct ArmLink {
    xyz: [f64; 3],
    rpy: [f64; 3],
    mass: f64,
    com: [f64; 3],
    inertia: [f64; 6],
}

fn arm_links() -> Vec<ArmLink> {
    let h = std::f64::consts::FRAC_PI_2;
    let placements = [
        ([0.0, 0.0, 0.333], [0.0, 0.0, 0.0]),
        ([0.0, 0.0, 0.0], [-h, 0.0, 0.0]),
        ([0.0, -0.316, 0.0], [h, 0.0, 0.0]),
        ([0.0825, 0.0, 0.0], [h, 0.0, 0.0]),
        ([-0.0825, 0.384, 0.0], [-h, 0.0, 0.0]),
        ([0.0, 0.0, 0.0], [h, 0.0, 0.0]),
        ([0.088, 0.0, 0.0], [h, 0.0, 0.0]),
    ];
    placements
        .iter()
        .enumerate()
        .map(|(i, &(xyz, rpy))| {
            let m = 4.0 - 0.4 * i as f64;
            let s = 0.02 + 0.003 * i as f64;
            ArmLink {
                xyz,
                rpy,
                mass: m,
                com: [0.01 * i as f64, -0.03, 0.05],
                inertia: [s, 0.001, -0.0005, 1.2 * s, 0.0007, 0.8 * s],
            }
        })
        .collect()
}

/// The arm built through the tree's API, as a user's `build.rs` would.
fn hand_built_arm() -> Tree {
    arm_of(&arm_links())
}

/// The arm of `links`.
fn arm_of(links: &[ArmLink]) -> Tree {
    let mut t = Tree::new("arm7", "arm_link0").unwrap();
    let mut parent = t.root();
    for (i, l) in links.iter().enumerate() {
        let at = Origin::xyz_rpy(l.xyz, l.rpy).unwrap();
        let link = t.joint(
            &format!("arm_joint{}", i + 1),
            JointType::Revolute,
            parent,
            at,
            [0, 0, 1],
            &format!("arm_link{}", i + 1),
        );
        let link = link.unwrap();
        t.inertial(link, Inertial::new(l.mass, Origin::xyz(l.com).unwrap(), l.inertia).unwrap()).unwrap();
        parent = link;
    }
    t.frame("arm_tool", parent, Origin::xyz([0.0, 0.0, 0.107]).unwrap()).unwrap();
    t
}

/// The same arm written as a URDF file.
fn arm_urdf() -> String {
    let triple = |v: [f64; 3]| format!("{} {} {}", v[0], v[1], v[2]);
    let mut xml = String::from("<robot name=\"arm7\"><link name=\"arm_link0\"/>");
    for (i, l) in arm_links().iter().enumerate() {
        let [xx, xy, xz, yy, yz, zz] = l.inertia;
        xml += &format!(
            "<link name=\"arm_link{k}\"><inertial><origin xyz=\"{}\"/><mass value=\"{}\"/><inertia ixx=\"{xx}\" ixy=\"{xy}\" \
             ixz=\"{xz}\" iyy=\"{yy}\" iyz=\"{yz}\" izz=\"{zz}\"/></inertial></link><joint name=\"arm_joint{k}\" type=\"revolute\">\
             <parent link=\"arm_link{i}\"/><child link=\"arm_link{k}\"/><origin xyz=\"{}\" rpy=\"{}\"/><axis xyz=\"0 0 1\"/></joint>",
            triple(l.com),
            l.mass,
            triple(l.xyz),
            triple(l.rpy),
            k = i + 1,
        );
    }
    xml += "<link name=\"arm_tool\"/><joint name=\"arm_tool_joint\" type=\"fixed\"><parent link=\"arm_link7\"/>\
            <child link=\"arm_tool\"/><origin xyz=\"0 0 0.107\"/></joint></robot>";
    xml
}

/// A user's arm built in Rust gets the code the same arm read from URDF gets: the same
/// operation count per function (the issue asks within 5 %: it is exact, as both are one
/// tree) and the same values.
#[test]
fn a_hand_built_arm_is_the_same_arm_read_from_urdf() {
    let options = Options { joint_space: JointSpace::all(), ..Options::default() };
    let from_file = kane_sym::urdf::Import::new().tree_text("arm7.urdf", &arm_urdf()).unwrap();
    let hand = hand_built_arm();
    let (a, b) = (hand.derive(Form::Auto, &options).unwrap(), from_file.derive(Form::Auto, &options).unwrap());
    let (ga, gb) = (a.emit(&options.codegen).unwrap(), b.emit(&options.codegen).unwrap());
    assert_eq!(ga.counts, gb.counts, "the same operations, function by function");
    let (ea, eb) = (a.equations(), b.equations());
    assert_eq!((&ea.coordinates, &ea.frames), (&eb.coordinates, &eb.frames));
    let mut random = Random(7);
    let (q, u) = (random.vector(7, -2.0, 2.0), random.vector(7, -1.0, 1.0));
    let value = |v: Var| match v.kind {
        VarKind::Coordinate => q[v.index],
        VarKind::Speed => u[v.index],
        _ => 0.5,
    };
    assert_eq!(u_dot(ea, &value), u_dot(eb, &value), "the same numbers, to the bit");
}

/// One link's inertia named alone (`Tree::name_inertial_parameters_of`), the rest folded in:
/// the arm with a payload welded to its last link, the payload and the fourth link named,
/// evaluated with the parameters 1.7 and 0.6 times their nominal values (each link that much
/// heavier, its centre where it was), is the arm with those numbers folded in, to round-off
/// (two graphs of one model in `f64`: the bound of the module, 1e-12). Nominal values give
/// the nominal arm.
#[test]
fn one_link_s_inertia_named_is_that_link_s_numbers() {
    let with_payload = |links: &[ArmLink], payload: f64| {
        let mut t = arm_of(links);
        let last = t.link_named("arm_link7").unwrap();
        let held = Origin::xyz([0.0, 0.0, 0.15]).unwrap();
        let p = t.joint("grip", JointType::Fixed, last, held, [1, 0, 0], "payload").unwrap();
        let inertia = [0.002 * payload, 0.0, 0.0, 0.003 * payload, 0.0, 0.001 * payload];
        t.inertial(p, Inertial::new(0.8 * payload, Origin::xyz([0.01, -0.02, 0.03]).unwrap(), inertia).unwrap())
            .unwrap();
        t
    };
    let (k4, kp) = (1.7, 0.6);
    let mut named = with_payload(&arm_links(), 1.0);
    for link in ["arm_link4", "payload"] {
        let id = named.link_named(link).unwrap();
        named.name_inertial_parameters_of(id).unwrap();
    }
    let nominal = named.inertial_parameters().unwrap();
    assert_eq!(nominal.len(), 20, "ten for each named link, none for the others");
    let scaled: Vec<f64> = nominal.iter().map(|(n, v)| v * if n.starts_with("arm_link4_") { k4 } else { kp }).collect();
    let mut links = arm_links();
    links[3].mass *= k4;
    links[3].inertia = links[3].inertia.map(|x| x * k4);
    let folded = with_payload(&links, kp);
    let options = Options::default();
    let (a, b) = (named.derive(Form::Recursive, &options).unwrap(), folded.derive(Form::Recursive, &options).unwrap());
    let (ea, eb) = (a.equations(), b.equations());
    assert_eq!(ea.parameters, nominal.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>());
    assert!(eb.parameters.is_empty());
    let plain = with_payload(&arm_links(), 1.0).derive(Form::Recursive, &options).unwrap();
    let values: Vec<f64> = nominal.iter().map(|(_, v)| *v).collect();
    let mut random = Random(11);
    for _ in 0..20 {
        let State { q, u, w, .. } = random_state(&mut random, ea);
        let at = |p: &[f64]| {
            let (q, u, w, p) = (q.clone(), u.clone(), w.clone(), p.to_vec());
            move |v: Var| match v.kind {
                VarKind::Coordinate => q[v.index],
                VarKind::Speed => u[v.index],
                VarKind::Input => w[v.index],
                VarKind::Parameter => p[v.index],
                _ => 0.0,
            }
        };
        let e = relative(&u_dot(ea, &at(&scaled)), &u_dot(eb, &at(&[])));
        assert!(e <= BOUND, "named and folded differ by {e:e}");
        let e = relative(&u_dot(ea, &at(&values)), &u_dot(plain.equations(), &at(&[])));
        assert!(e <= BOUND, "nominal parameters and the nominal arm differ by {e:e}");
    }
    // Refused by name: a link without an inertial element, the dense form.
    let mut bare = hand_built_arm();
    let tool = bare.link_named("arm_tool").unwrap();
    says(bare.name_inertial_parameters_of(tool).map(|_| ()).unwrap_err(), &["link `arm_tool`", "no inertial element"]);
    let e = named.derive(Form::Dense, &options).unwrap_err().to_string();
    assert!(e.contains("named inertial parameters") && e.contains("recursive form"), "{e}");
}

/// `Form::Auto` picks by the measured rule (BENCHMARKS.md, "Trees: which form"): on the
/// chain, the dense closed form at n = 1, the recursive form at n = 5, the articulated-body
/// form from n = 8 on.
#[test]
fn the_automatic_form_follows_the_measured_rule() {
    for (n, form) in [(1, "dense"), (5, "recursive"), (8, "articulated-body"), (20, "articulated-body")] {
        let values: Vec<f64> = (0..2 * n + 2).map(|k| 1.0 + 0.1 * k as f64).collect();
        let tree = kane_sym::models::pendulum_cart_tree(n, &values).unwrap();
        let derived = tree.derive(Form::Auto, &Options::default()).unwrap();
        let title = &derived.equations().title;
        let chosen = if title.ends_with("(recursive)") {
            "recursive"
        } else if title.ends_with("(articulated-body)") {
            "articulated-body"
        } else {
            "dense"
        };
        assert_eq!(chosen, form, "n = {n}: {title}");
    }
}
