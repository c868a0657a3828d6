//! MJCF import (`kane_sym::mjcf`) against MuJoCo itself: its compiler of the XML and its
//! recursive algorithms (`mj_fullM`, `mj_rne`, `qacc` of `mj_forward`), on the committed models
//! of `tests/reference/mjcf/` (the UR5, the panda and a free-floating Solo-12 as MuJoCo writes
//! them from URDF; dm_control's cheetah, walker and free-floating humanoid, with `<default>`
//! classes, `childclass`, `euler` in degrees, several joints per body, skew axes, both with
//! MuJoCo's inertials written out and as they are, masses from geoms; kane's own models of every
//! geom shape and of `<frame>`s), at the 100
//! states of each fixture (`tests/reference/mjcf_mujoco.py`, which documents the conversion of
//! MuJoCo's free joint to kane's); and the named error each kind of bad file gets.
//!
//! Bound: 1e-10 relative, norm-wise per output and state (as the issue asks). Both sides are
//! `f64` evaluations of the same rigid-body equations from the same decimal numbers (MuJoCo
//! normalizes each quaternion in `f64`, kane divides its length out exactly; an `euler` is the
//! same `f64` quaternion on both sides), so each rounds at some 1e-16 to 1e-15 relative per
//! operation over a few thousand operations; forward dynamics solves with the mass matrix, which
//! multiplies that by its condition number (up to some 1e4 for these models: light feet under a
//! heavy torso). Observed worst (each test prints its own): 1.5e-14 for the mass matrix, the
//! bias and inverse dynamics of every model (most under 3e-15), `u'` under 8e-14 but the
//! humanoid's 1.2e-12;
//! 1e-10 leaves a margin of 80 on the humanoid's `u'`. A wrong inertia, axis, frame, sign,
//! convention or joint order shows as 1e-3 or more.

use kane_codegen::Var;
use kane_sym::generate::Options;
use kane_sym::mjcf::Import;
use kane_sym::tree::Form;
use kane_sym::{Inversion, JointSpace, KaneError};
use kane_tests::{Rng, State, output, relative, u_dot};
use serde_json::Value;

const BOUND: f64 = 1e-10;

fn path(file: &str) -> String {
    format!("{}/reference/mjcf/{file}", env!("CARGO_MANIFEST_DIR"))
}

/// The fixture's seed: the model's name, FNV-1a (as `mjcf_mujoco.py` has it).
fn seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// A state as `mjcf_mujoco.py` draws it: coordinates (each unit quaternion x y z w, a free
/// base's and then each ball joint's, starting where `quaternions` says), speeds,
/// accelerations, efforts.
fn draw(rng: &mut Rng, quaternions: &[usize], nq: usize, nu: usize) -> State {
    let mut q: Vec<f64> = (0..nq).map(|_| rng.range(-1.5, 1.5)).collect();
    for &i in quaternions {
        let quat: Vec<f64> = (0..4).map(|_| rng.range(-1.0, 1.0)).collect();
        let norm = (quat[0] * quat[0] + quat[1] * quat[1] + quat[2] * quat[2] + quat[3] * quat[3]).sqrt();
        q.splice(i..i + 4, quat.iter().map(|c| c / norm));
    }
    let mut draw = |a: f64, b: f64| (0..nu).map(|_| rng.range(a, b)).collect::<Vec<f64>>();
    let (u, a, w) = (draw(-2.0, 2.0), draw(-3.0, 3.0), draw(-4.0, 4.0));
    State { q, u, a, w }
}

/// The sum of a state's numbers: the fixture's check that its states are these.
fn sum(s: &State) -> f64 {
    [&s.q, &s.u, &s.a, &s.w].iter().map(|v| v.iter().sum::<f64>()).sum()
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect()
}

/// kane's model of `model` against MuJoCo's fixture, output by output and state by state.
fn against_mujoco(model: &str) {
    against_mujoco_from(model, model);
}

/// [`against_mujoco`], kane reading the model from `file.xml` (the same bodies as `model`'s).
fn against_mujoco_from(model: &str, file: &str) {
    let fixture: Value =
        serde_json::from_str(&std::fs::read_to_string(path(&format!("{model}.json"))).expect("fixture")).expect("JSON");
    let tree = Import::new().ignore_passive(true).tree_file(path(&format!("{file}.xml"))).unwrap();
    let options = Options { joint_space: JointSpace::all(), inversion: Inversion::Numeric, ..Options::default() };
    let derived = tree.derive(Form::Recursive, &options).unwrap();
    let eqs = derived.equations();
    let names = |key: &str| -> Vec<String> {
        fixture[key].as_array().unwrap().iter().map(|j| j.as_str().unwrap().into()).collect()
    };
    let (joints, balls) = (names("coordinates"), names("balls"));
    // Each unit quaternion is one coordinate more than speeds: a ball's, and a free joint's.
    let floating = eqs.coordinates.len() - eqs.speeds.len() > balls.len();
    let named: Vec<String> = joints
        .iter()
        .skip(usize::from(floating))
        .flat_map(|j| {
            let c = kane_sym::tree::coordinate_name(j);
            if balls.contains(j) { ["qx", "qy", "qz", "qw"].map(|s| format!("{c}_{s}")).to_vec() } else { vec![c] }
        })
        .collect();
    assert_eq!(tree.coordinate_names(), named, "{model}: MuJoCo's joint order (after a free joint's seven)");
    let (nq, nu) = (eqs.coordinates.len(), eqs.speeds.len());
    let quaternions: Vec<usize> = eqs.unit_norm.iter().map(|block| block[0]).collect();
    assert_eq!(
        quaternions.len(),
        usize::from(floating) + balls.len(),
        "{model}: a unit quaternion per ball and free joint"
    );
    let mut rng = Rng(seed(model));
    let (mut worst, mut total) = (vec![("M", 0.0f64), ("bias", 0.0), ("id", 0.0), ("u_dot", 0.0)], 0.0);
    for (k, s) in fixture["states"].as_array().unwrap().iter().enumerate() {
        let state = draw(&mut rng, &quaternions, nq, nu);
        total += sum(&state);
        let value = |v: Var| state.value(v);
        let mass = output(eqs, "mass_matrix", &value);
        let lower: Vec<f64> =
            (0..nu).flat_map(|i| (0..=i).map(move |j| (i, j))).map(|(i, j)| mass[i * nu + j]).collect();
        let ours = [
            ("M", lower),
            ("bias", output(eqs, "bias", &value)),
            ("id", output(eqs, "inverse_dynamics", &value)),
            ("u_dot", u_dot(eqs, &value)),
        ];
        for ((name, x), (_, w)) in ours.iter().zip(worst.iter_mut()) {
            if s.get(*name).is_none() {
                continue;
            }
            let e = relative(x, &numbers(&s[*name]));
            assert!(e <= BOUND, "{model}, state {k}, {name}: relative error {e:e} over {BOUND:e}");
            *w = w.max(e);
        }
    }
    let input_sum = fixture["input_sum"].as_f64().unwrap();
    assert!((total - input_sum).abs() <= 1e-9 * input_sum.abs().max(1.0), "{model}: not the fixture's states");
    eprintln!("{file} against MuJoCo, worst relative errors over 100 states: {worst:?}");
}

#[test]
fn ur5_matches_mujoco() {
    against_mujoco("ur5");
}

#[test]
fn panda_matches_mujoco() {
    against_mujoco("panda");
}

#[test]
fn floating_solo12_matches_mujoco() {
    against_mujoco("solo12");
}

#[test]
fn cheetah_matches_mujoco() {
    against_mujoco("cheetah");
}

#[test]
fn walker_matches_mujoco() {
    against_mujoco("walker");
}

#[test]
fn humanoid_matches_mujoco() {
    against_mujoco("humanoid");
}

/// dm_control's cheetah, walker and humanoid as they are: every body's mass from its geoms
/// (capsules by `size` and by `fromto`, spheres), as MuJoCo's compiler takes it, the cheetah's
/// scaled by `settotalmass`.
#[test]
fn cheetah_from_its_geoms_matches_mujoco() {
    against_mujoco_from("cheetah", "cheetah_geoms");
}

#[test]
fn walker_from_its_geoms_matches_mujoco() {
    against_mujoco_from("walker", "walker_geoms");
}

#[test]
fn humanoid_from_its_geoms_matches_mujoco() {
    against_mujoco_from("humanoid", "humanoid_geoms");
}

/// kane's own model of every shape (`shapes.xml`: boxes, cylinders, ellipsoids, a geom's
/// `mass` and `density`, geom classes, a group outside `inertiagrouprange`).
#[test]
fn every_geom_shape_matches_mujoco() {
    against_mujoco("shapes");
}

/// kane's own model of ball joints (`balls.xml`: a fixed-base chain and a branch, a ball
/// through a joint `pos` in a rotated body, beside a hinge in one body, under a skew gravity).
#[test]
fn ball_joints_match_mujoco() {
    against_mujoco("balls");
}

/// kane's own ragdoll (`ragdoll.xml`): a free torso, shoulders and hips on ball joints.
#[test]
fn a_free_body_on_ball_joints_matches_mujoco() {
    against_mujoco("ragdoll");
}

/// kane's own model of `<frame>`s (`frames.xml`: nested, rotated, with a `childclass`, placing
/// bodies and geoms).
#[test]
fn frames_match_mujoco() {
    against_mujoco("frames");
}

/// The mass matrix and bias of `xml`'s model at a few states: what two spellings of one model
/// must agree on.
fn dynamics(xml: &str) -> Vec<f64> {
    let tree = Import::new().tree_text("model.xml", xml).unwrap_or_else(|e| panic!("{e}"));
    let options = Options { joint_space: JointSpace::all(), inversion: Inversion::Numeric, ..Options::default() };
    let derived = tree.derive(Form::Recursive, &options).unwrap();
    let eqs = derived.equations();
    let mut rng = Rng(7);
    let mut out = vec![];
    for _ in 0..5 {
        let state = draw(&mut rng, &[], eqs.coordinates.len(), eqs.speeds.len());
        let value = |v: Var| state.value(v);
        out.extend(output(eqs, "mass_matrix", &value));
        out.extend(output(eqs, "bias", &value));
    }
    out
}

/// A two-link arm: `{orient}` on the upper body, `{inertial}` its inertial element, `{extra}`
/// anything else in the file.
fn arm(orient: &str, inertial: &str, extra: &str) -> String {
    format!(
        r#"<mujoco model="arm">{extra}
  <worldbody>
    <body name="upper" pos="0 0 1" {orient}>
      <joint name="shoulder" axis="0 1 0" pos="0 0 0.1"/>
      {inertial}
      <body name="lower" pos="0.5 0 0">
        <joint name="elbow" type="slide" axis="1 0 0.5"/>
        <inertial pos="0.2 0.1 0" mass="1.5" diaginertia="0.01 0.02 0.03"/>
      </body>
    </body>
  </worldbody>
</mujoco>"#
    )
}

const UPPER: &str = r#"<inertial pos="0.25 0 0" mass="2" diaginertia="0.01 0.05 0.06"/>"#;

/// Spellings of one model agree to rounding: 1e-14 relative, norm-wise, a few ulps of these
/// O(1) numbers (the orientations other than `quat` are `f64` sines and cosines).
fn same(a: &str, b: &str, what: &str) {
    let e = relative(&dynamics(a), &dynamics(b));
    assert!(e <= 1e-14, "{what}: the two spellings differ by {e:e}");
}

#[test]
fn every_orientation_of_a_quarter_turn_is_one_model() {
    let quat = arm(r#"quat="0.7071067811865476 0 0 0.7071067811865476""#, UPPER, "");
    same(&quat, &arm(r#"quat="1 0 0 1""#, UPPER, ""), "a quaternion's length is divided out");
    same(&quat, &arm(r#"euler="0 0 90""#, UPPER, ""), "euler in degrees (the default)");
    let radian = r#"<compiler angle="radian"/>"#;
    same(&quat, &arm(r#"euler="0 0 1.5707963267948966""#, UPPER, radian), "euler in radians");
    same(&quat, &arm(r#"axisangle="0 0 3 90""#, UPPER, ""), "axisangle");
    same(&quat, &arm(r#"xyaxes="0 1 0 -2 0 0""#, UPPER, ""), "xyaxes");
    // The z axis onto x: a quarter turn about y.
    let about_y = arm(r#"quat="1 0 1 0""#, UPPER, "");
    same(&about_y, &arm(r#"zaxis="1 0 0""#, UPPER, ""), "zaxis");
    // Fixed axes XYZ are rotating axes zyx reversed.
    let fixed = arm(r#"euler="10 20 30""#, UPPER, r#"<compiler eulerseq="XYZ"/>"#);
    same(&fixed, &arm(r#"euler="30 20 10""#, UPPER, r#"<compiler eulerseq="zyx"/>"#), "eulerseq");
}

#[test]
fn fullinertia_is_mujocos_order_and_diaginertia_turns_with_its_quat() {
    // Skew axes, so that every product of inertia enters.
    let upper = |i: &str| arm("", i, "").replace(r#"axis="0 1 0""#, r#"axis="1 2 3""#);
    // A diagonal inertia turned a quarter about z swaps its x and y moments.
    let turned = r#"<inertial pos="0.25 0 0" quat="1 0 0 1" mass="2" diaginertia="0.05 0.01 0.06"/>"#;
    same(&upper(UPPER), &upper(turned), "diaginertia with quat");
    // Turned an eighth: `ixx = iyy = (0.01 + 0.05) / 2`, `ixy = (0.01 - 0.05) / 2`, in MuJoCo's
    // order `ixx iyy izz ixy ixz iyz`.
    let eighth = r#"<inertial pos="0.25 0 0" axisangle="0 0 1 45" mass="2" diaginertia="0.01 0.05 0.06"/>"#;
    let full = r#"<inertial pos="0.25 0 0" mass="2" fullinertia="0.03 0.03 0.06 -0.02 0 0"/>"#;
    same(&upper(eighth), &upper(full), "fullinertia");
    let skew = r#"<inertial pos="0.25 0 0" mass="2" fullinertia="0.04 0.05 0.06 0.001 0.002 0.003"/>"#;
    let permuted = r#"<inertial pos="0.25 0 0" mass="2" fullinertia="0.04 0.05 0.06 0.001 0.003 0.002"/>"#;
    // They differ by 1e-5 or so, relative: a thousand million times the rounding.
    assert!(relative(&dynamics(&upper(permuted)), &dynamics(&upper(skew))) > 1e-7, "ixz and iyz are told apart");
}

#[test]
fn default_classes_apply_to_joints_by_class_and_childclass() {
    let written = arm("", UPPER, "");
    let classes = r#"<default><joint axis="0 1 0"/>
        <default class="slider"><joint type="slide" axis="1 0 0.5"/><default class="inner"/></default></default>"#;
    // The shoulder's axis from `main`; the elbow's type and axis from a class's child class,
    // through the upper body's childclass.
    let by_class = written
        .replace(r#"<mujoco model="arm">"#, &format!(r#"<mujoco model="arm">{classes}"#))
        .replace(
            r#"<joint name="shoulder" axis="0 1 0" pos="0 0 0.1"/>"#,
            r#"<joint name="shoulder" class="main" pos="0 0 0.1"/>"#,
        )
        .replace(r#"<body name="upper" pos="0 0 1" >"#, r#"<body name="upper" pos="0 0 1" childclass="inner">"#)
        .replace(r#"<joint name="elbow" type="slide" axis="1 0 0.5"/>"#, r#"<joint name="elbow"/>"#);
    assert!(by_class.contains("childclass"), "the template changed");
    same(&written, &by_class, "<default> classes");
}

#[test]
fn a_pendulum_is_what_the_hand_derivation_says() {
    // Mass 2 kg at 0.3 m from a hinge about y, inertia 0.1 about the centre's y: J = 0.28, and
    // gravity's torque at rest m g r cos q (the centre at height -r sin q... see tests/urdf.rs).
    let xml = r#"<mujoco><option gravity="0 0 -9.81"/><compiler angle="radian"/><worldbody>
      <body name="arm" pos="0 0 0.5"><joint name="hinge" axis="0 1 0"/>
        <inertial pos="0.3 0 0" mass="2" diaginertia="0.05 0.1 0.07"/></body></worldbody></mujoco>"#;
    let d = dynamics(xml);
    let tree = Import::new().tree_text("pendulum.xml", xml).unwrap();
    assert_eq!(tree.coordinate_names(), ["hinge"]);
    let mut rng = Rng(7);
    let q = draw(&mut rng, &[], 1, 1).q[0];
    assert!((d[0] - 0.28).abs() <= 1e-15, "J = {}", d[0]);
    let gravity = -2.0 * 9.81 * 0.3 * q.cos();
    assert!((d[1] - gravity).abs() <= 1e-14, "bias {} against {gravity}", d[1]);
    // With `damping`, the joint's `damping` is the viscous effort `-d u`: the bias gains `d u`.
    let damped = xml.replace(r#"axis="0 1 0""#, r#"axis="0 1 0" damping="0.3""#);
    let tree = Import::new().damping(true).tree_text("damped.xml", &damped).unwrap();
    let options = Options { joint_space: JointSpace::all(), inversion: Inversion::Numeric, ..Options::default() };
    let derived = tree.derive(Form::Recursive, &options).unwrap();
    let mut rng = Rng(7);
    let state = draw(&mut rng, &[], 1, 1);
    let bias = output(derived.equations(), "bias", &|v| state.value(v))[0];
    assert!((bias - (gravity + 0.3 * state.u[0])).abs() <= 1e-14, "damped bias {bias}");
}

fn refused_by(import: &Import, xml: &str) -> KaneError {
    import.tree_text("bad.xml", xml).and_then(|t| t.check()).expect_err(&format!("a bad file is refused: {xml}"))
}

fn says(e: &KaneError, words: &[&str]) {
    let text = e.to_string();
    assert!(matches!(e, KaneError::Mjcf { .. }), "not an MJCF error: {text}");
    for w in words {
        assert!(text.contains(w), "`{text}` does not say `{w}`");
    }
}

#[test]
fn bad_files_are_refused_by_name() {
    let refused = |xml: &str| refused_by(&Import::new(), xml);
    let good = arm("", UPPER, "");
    let with = |from: &str, to: &str| {
        assert!(good.contains(from), "`{from}` is not in the template");
        good.replace(from, to)
    };
    says(&refused("<mujoco><worldbody>"), &["bad.xml", "XML"]);
    says(&refused("<robot name='r'/>"), &["<robot>, not <mujoco>"]);
    says(
        &refused(&with(r#"type="slide""#, r#"type="screw""#)),
        &["joint `elbow`", "`screw` is not an MJCF joint type"],
    );
    says(
        &refused(&with(r#"<joint name="elbow" type="slide" axis="1 0 0.5"/>"#, "<freejoint/>")),
        &["lower", "free joint below"],
    );
    says(
        &refused(&with(r#"<joint name="shoulder""#, r#"<freejoint name="f"/><joint name="shoulder""#)),
        &["beside other joints"],
    );
    let two_free = with(
        "</worldbody>",
        r#"<body name="ball2"><freejoint/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody>"#,
    )
    .replace(r#"<joint name="shoulder" axis="0 1 0" pos="0 0 0.1"/>"#, "<freejoint/>");
    says(&refused(&two_free), &["ball2", "second free body"]);
    let beside = with(
        "</worldbody>",
        r#"<body name="box"><freejoint/><inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody>"#,
    );
    says(&refused(&beside), &["body `upper`", "beside the free body `box`"]);
    says(&refused(&with(r#"mass="2""#, "")), &["body `upper`", "<inertial>", "no `mass`"]);
    says(&refused(&with(r#"mass="2""#, r#"mass="-2""#)), &["body `upper`", "negative"]);
    says(&refused(&with(r#"<inertial pos="0.25 0 0""#, "<inertial")), &["no `pos`"]);
    says(&refused(&with(r#"mass="2""#, r#"mass="two""#)), &["upper", "mass", "`two`"]);
    says(&refused(&with(r#"pos="0 0 1""#, r#"pos="0 1""#)), &["body `upper`", "2 numbers, not 3"]);
    says(&refused(&with(r#"diaginertia="0.01 0.05 0.06""#, r#"diaginertia="0.01 0.05 0.6""#)), &["upper", "triangle"]);
    says(
        &refused(&with(r#"axis="0 1 0""#, r#"axis="0 1 0" class="heavy""#)),
        &["joint `shoulder`", "class `heavy` is not declared"],
    );
    says(&refused(&with(r#"pos="0 0 1""#, r#"pos="0 0 1" childclass="light""#)), &["body `upper`", "class `light`"]);
    says(&refused(&with(UPPER, r#"<geom type="mesh" mesh="m"/>"#)), &["body `upper`", "geom `geom0`", "`mesh`"]);
    says(&refused(&with(UPPER, r#"<geom type="capsule" size="0.1"/>"#)), &["geom `geom0`", "fewer than 2 numbers"]);
    says(&refused(&with(UPPER, r#"<geom type="box" fromto="0 0 0 1 0 0" size="0.1"/>"#)), &["geom `geom0`", "fromto"]);
    says(&refused(&with("<worldbody>", r#"<include file="other.xml"/><worldbody>"#)), &["<include>"]);
    let framed_joint = with(
        r#"<joint name="shoulder" axis="0 1 0" pos="0 0 0.1"/>"#,
        r#"<frame name="f"><joint name="shoulder"/></frame>"#,
    );
    says(&refused(&framed_joint), &["<frame name=\"f\">", "<joint>", "belongs in a <body>"]);
    says(
        &refused(&with("</mujoco>", r#"<equality><weld body1="lower"/></equality></mujoco>"#)),
        &["<equality>", "weld"],
    );
    says(
        &refused(&with(r#"axis="0 1 0""#, r#"axis="0 1 0" armature="0.1""#)),
        &["joint `shoulder`", "armature", "ignore_passive"],
    );
    says(&refused(&with(r#"axis="0 1 0""#, r#"axis="0 1 0" damping="0.1""#)), &["joint `shoulder`", "damping"]);
    says(&refused(&with(r#"axis="0 1 0""#, r#"axis="0 1 0" ref="0.3""#)), &["joint `shoulder`", "ref"]);
    says(&refused(&with(r#"axis="0 1 0""#, r#"axis="0 0 0""#)), &["shoulder", "zero vector"]);
    says(&refused(&arm(r#"quat="1 0 0 0" euler="0 0 0""#, UPPER, "")), &["body `upper`", "2 orientations"]);
    says(&refused(&arm(r#"quat="0 0 0 0""#, UPPER, "")), &["body `upper`", "zero quaternion"]);
    says(&refused(&arm("", UPPER, r#"<compiler angle="gradian"/>"#)), &["<compiler angle=\"gradian\">"]);
    says(&refused(&arm("", UPPER, r#"<compiler boundmass="0.5"/>"#)), &["boundmass"]);
    says(&refused(&arm("", UPPER, r#"<compiler inertiafromgeom="true"/>"#)), &["inertiafromgeom"]);
    let full_and_quat = r#"<inertial pos="0 0 0" quat="1 0 0 1" mass="2" fullinertia="1 1 1 0 0 0"/>"#;
    says(&refused(&arm("", full_and_quat, "")), &["fullinertia", "quat"]);
    let lower = r#"<inertial pos="0.2 0.1 0" mass="1.5" diaginertia="0.01 0.02 0.03"/>"#;
    says(&refused(&with(lower, "")), &["elbow", "moves nothing massive"]);
    let damped_free = with(
        r#"<joint name="shoulder" axis="0 1 0" pos="0 0 0.1"/>"#,
        r#"<joint name="float" type="free" damping="1"/>"#,
    );
    says(&refused_by(Import::new().damping(true), &damped_free), &["joint `float`", "free joint's damping"]);
    says(
        &refused(&with(r#"pos="0 0 1""#, r#"pos="0 0 1" gravcomp="1""#)),
        &["body `upper`", "gravcomp", "ignore_passive"],
    );
    says(&refused(&arm("", UPPER, r#"<option density="1.2"/>"#)), &["<option>", "density", "fluid"]);
    let tendon = r#"<tendon><fixed name="t"><joint joint="shoulder" coef="1"/></fixed></tendon>"#;
    says(&refused(&arm("", UPPER, tendon)), &["<tendon>, <fixed>", "ignore_passive"]);
    // Passive properties are read on request: the same file is accepted.
    let damped = with(r#"axis="0 1 0""#, r#"axis="0 1 0" damping="0.1" armature="0.2""#);
    assert!(Import::new().ignore_passive(true).tree_text("ok.xml", &damped).and_then(|t| t.check()).is_ok());
    let only_damping = with(r#"axis="0 1 0""#, r#"axis="0 1 0" damping="0.1""#);
    assert!(Import::new().damping(true).tree_text("ok.xml", &only_damping).and_then(|t| t.check()).is_ok());
    // Massless by MuJoCo's own rule: a body with neither <inertial> nor geoms.
    let frame = with(
        "</body>\n    </body>",
        r#"<body name="tip" pos="0.1 0 0"/></body>
    </body>"#,
    );
    assert!(Import::new().tree_text("ok.xml", &frame).and_then(|t| t.check()).is_ok());
}
