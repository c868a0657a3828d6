//! kane's generated robots against Pinocchio (an independent formulation: Featherstone's
//! spatial-vector ABA, RNEA and CRBA, its frame placements, Jacobians and classical
//! accelerations, in `tests/reference/robots_pinocchio.py`), on the 100 random states of each
//! committed fixture (`tests/reference/robots/<robot>.json`).
//!
//! Bound: 1e-13 relative, norm-wise per output (the issue asks for 1e-11). Both sides compute
//! in `f64` with a few thousand operations on O(1) terms in SI units, so each side's rounding
//! is some 1e-16 to 1e-15 relative; forward dynamics solves with the mass matrix, which can
//! multiply that by its condition number. Observed worst over the 3 × 100 states and five
//! outputs: 2.4e-15 (solo12's `u_dot`). 1e-13 leaves a margin of 40 for another platform's
//! `sin`/`cos`, while a wrong inertia, axis, sign or joint order shows as 1e-3 or more.

use kane_robots::{panda, solo12, solo12_floating, ur5};
use kane_tests::{at_state, numbers, relative};
use serde_json::Value;

const BOUND: f64 = 1e-13;

fn fixture(robot: &str) -> Value {
    let path = format!("{}/reference/robots/{robot}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("JSON")
}

fn vector<const N: usize>(v: &Value) -> [f64; N] {
    let xs: Vec<f64> = v.as_array().expect("array").iter().map(|x| x.as_f64().expect("number")).collect();
    xs.try_into().expect("length")
}

/// The worst error per output over the fixture's states, after checking each against `BOUND`.
struct Worst {
    robot: &'static str,
    worst: Vec<(&'static str, f64)>,
}

impl Worst {
    fn check(&mut self, output: &'static str, state: usize, x: &[f64], reference: &[f64]) {
        self.check_within(output, state, x, reference, BOUND);
    }

    fn check_within(&mut self, output: &'static str, state: usize, x: &[f64], reference: &[f64], bound: f64) {
        let e = relative(x, reference);
        assert!(e <= bound, "{} {output}, state {state}: relative error {e:e} over {bound:e}", self.robot);
        match self.worst.iter_mut().find(|(o, _)| *o == output) {
            Some((_, w)) => *w = w.max(e),
            None => self.worst.push((output, e)),
        }
    }
}

impl Drop for Worst {
    fn drop(&mut self) {
        eprintln!("{} against Pinocchio, worst relative errors: {:?}", self.robot, self.worst);
    }
}

macro_rules! against_pinocchio {
    ($test:ident, $robot:ident) => {
        #[test]
        fn $test() {
            use $robot as m;
            let f = fixture(stringify!($robot));
            let coordinates: Vec<&str> =
                f["coordinates"].as_array().unwrap().iter().map(|j| j.as_str().unwrap()).collect();
            assert_eq!(m::COORDINATES.to_vec(), coordinates, "kane's coordinates are Pinocchio's, in order");
            let frames: Vec<&str> = f["frames"].as_array().unwrap().iter().map(|j| j.as_str().unwrap()).collect();
            assert_eq!(m::FRAMES.to_vec(), frames, "kane's frames are Pinocchio's links, in order");
            let states = f["states"].as_array().unwrap();
            assert_eq!(states.len(), 100);
            let mut worst = Worst { robot: stringify!($robot), worst: vec![] };
            for (k, s) in states.iter().enumerate() {
                let (q, u): ([f64; m::NQ], [f64; m::NU]) = (vector(&s["q"]), vector(&s["v"]));
                let (a, tau): ([f64; m::NU], [f64; m::NW]) = (vector(&s["a"]), vector(&s["tau"]));
                let p = [0.0; m::NP];
                let mut out = [0.0; m::NU];
                m::u_dot(0.0, &q, &u, &p, &tau, &mut out).unwrap();
                worst.check("u_dot vs aba", k, &out, &vector::<{ m::NU }>(&s["aba"]));
                let mut efforts = [0.0; m::NW];
                m::inverse_dynamics(0.0, &q, &u, &a, &p, &mut efforts).unwrap();
                worst.check("inverse_dynamics vs rnea", k, &efforts, &vector::<{ m::NW }>(&s["rnea"]));
                let mut mass = [0.0; m::NU * m::NU];
                m::mass_matrix(0.0, &q, &p, &mut mass).unwrap();
                worst.check("mass_matrix vs crba", k, &mass, &vector::<{ m::NU * m::NU }>(&s["crba"]));
                m::bias(0.0, &q, &u, &p, &mut out).unwrap();
                worst.check("bias vs nonLinearEffects", k, &out, &vector::<{ m::NU }>(&s["nle"]));
                m::gravity(0.0, &q, &p, &mut out).unwrap();
                worst.check("gravity vs computeGeneralizedGravity", k, &out, &vector::<{ m::NU }>(&s["g"]));
                let mut poses = [0.0; 12 * m::NF];
                m::forward_kinematics(0.0, &q, &p, &mut poses).unwrap();
                worst.check("forward_kinematics vs oMf", k, &poses, &vector::<{ 12 * m::NF }>(&s["poses"]));
                let mut jacobians = [0.0; 6 * m::NU * m::NF];
                m::frame_jacobian(0.0, &q, &p, &mut jacobians).unwrap();
                let reference = vector::<{ 6 * m::NU * m::NF }>(&s["jacobians"]);
                worst.check("frame_jacobian vs getFrameJacobian", k, &jacobians, &reference);
                let mut bias = [0.0; 6 * m::NF];
                m::frame_acceleration_bias(0.0, &q, &u, &p, &mut bias).unwrap();
                let reference = vector::<{ 6 * m::NF }>(&s["frame_acceleration_bias"]);
                worst.check("frame_acceleration_bias vs getFrameClassicalAcceleration", k, &bias, &reference);
            }
        }
    };
}

against_pinocchio!(panda_matches_pinocchio, panda);
against_pinocchio!(ur5_matches_pinocchio, ur5);
against_pinocchio!(solo12_matches_pinocchio, solo12);
against_pinocchio!(solo12_floating_matches_pinocchio, solo12_floating);

/// The functions agree with each other: `M u' + bias = inverse_dynamics`, and forward
/// dynamics inverts inverse dynamics (checks of kane against itself, beside Pinocchio's).
#[test]
fn the_functions_agree_with_each_other() {
    let f = fixture("ur5");
    for s in f["states"].as_array().unwrap().iter().take(10) {
        let (q, u, a): ([f64; 6], [f64; 6], [f64; 6]) = (vector(&s["q"]), vector(&s["v"]), vector(&s["a"]));
        let (mut mass, mut bias, mut tau, mut back) = ([0.0; 36], [0.0; 6], [0.0; 6], [0.0; 6]);
        ur5::mass_matrix(0.0, &q, &[], &mut mass).unwrap();
        ur5::bias(0.0, &q, &u, &[], &mut bias).unwrap();
        ur5::inverse_dynamics(0.0, &q, &u, &a, &[], &mut tau).unwrap();
        let ma: Vec<f64> = (0..6).map(|r| (0..6).map(|c| mass[r * 6 + c] * a[c]).sum::<f64>() + bias[r]).collect();
        assert!(relative(&ma, &tau) <= BOUND);
        ur5::u_dot(0.0, &q, &u, &[], &tau, &mut back).unwrap();
        assert!(relative(&back, &a) <= BOUND, "u_dot(inverse_dynamics(a)) = {back:?}, not {a:?}");
    }
}

/// The floating base's quaternion is a unit-norm group: `normalize_coordinates` (which the
/// `Model` impl's `normalize` calls, before every simulation step) removes a drift, and
/// `unit_norm_residuals` reports it. The rest of `q` is left alone.
#[test]
fn the_floating_base_quaternion_is_kept_unit() {
    use kane_runtime::Model;
    use solo12_floating as m;
    assert_eq!(m::UNIT_NORM, [&[3usize, 4, 5, 6][..]]);
    let f = fixture("solo12_floating");
    let mut q: [f64; m::NQ] = vector(&f["states"][0]["q"]);
    let before = q;
    let mut residual = [0.0; 1];
    m::unit_norm_residuals(&q, &mut residual);
    // The fixture's quaternion is unit to rounding: a few ulps of 1.
    assert!(residual[0].abs() <= 8.0 * f64::EPSILON, "{residual:?}");
    q[3..7].iter_mut().for_each(|x| *x *= 1.0 + 1e-6);
    m::unit_norm_residuals(&q, &mut residual);
    // (1 + 1e-6)^2 - 1 = 2e-6 + 1e-12, plus the few-ulp residual above: 1e-9 separates
    // reporting the drift from missing it.
    assert!((residual[0] - 2e-6).abs() < 1e-9, "the residual reports the drift: {residual:?}");
    assert!(m::Model.normalize(&mut q), "a drifted quaternion moves");
    m::unit_norm_residuals(&q, &mut residual);
    assert!(residual[0].abs() <= 8.0 * f64::EPSILON, "normalized: {residual:?}");
    for k in (0..m::NQ).filter(|k| !(3..7).contains(k)) {
        assert_eq!(q[k], before[k], "coordinate {k} is not in the group");
    }
    for k in 3..7 {
        assert!((q[k] - before[k]).abs() <= 4.0 * f64::EPSILON, "the direction is kept");
    }
}

/// The recursive form (`Import::derive_file`: Kane's equations summed by subtree, built on the
/// code generator's graph; the floating base too) and the articulated-body form (the same
/// functions, `u'` by the articulated-body algorithm) against the same Pinocchio fixtures,
/// evaluated on the graph itself
/// (`Graph::eval`, in `f64`, the generated code's arithmetic before `let` scheduling) and with
/// `u'` from nalgebra's LU of `M u' = w - bias`. Same bound as the committed modules, for the
/// same reasons: the two sides are two formulations in `f64`.
#[test]
fn the_recursive_form_matches_pinocchio() {
    for ((robot, urdf, floating), form) in [
        ("panda", "panda", false),
        ("ur5", "ur5", false),
        ("solo12", "solo12", false),
        ("solo12_floating", "solo12", true),
    ]
    .into_iter()
    .flat_map(|r| TREE_FORMS.map(|f| (r, f)))
    {
        let file = format!("{}/../robots/urdf/{urdf}.urdf", env!("CARGO_MANIFEST_DIR"));
        let tree = xtask::robot_import().floating_base(floating).tree_file(&file).expect("reads");
        let derived = tree.derive(form, &tree_options()).expect("derives");
        let mut worst = Worst { robot: format!("{robot} ({form:?})").leak(), worst: vec![] };
        tree_matches_fixture(&mut worst, derived.equations(), &fixture(robot), |_| BOUND);
    }
}

/// The tree forms the fixtures check.
const TREE_FORMS: [kane_sym::tree::Form; 2] = [kane_sym::tree::Form::Recursive, kane_sym::tree::Form::Articulated];

/// What the tree forms derive for the fixtures: every joint-space function.
fn tree_options() -> kane_sym::generate::Options {
    kane_sym::generate::Options { joint_space: kane_sym::JointSpace::all(), ..Default::default() }
}

/// A tree form's equations `eqs` against the Pinocchio fixture `f`: its coordinates and frames
/// are Pinocchio's, in order, and every output (`u'` too) on every state of the fixture is
/// within `BOUND` of Pinocchio's, each evaluated on the graph (`Graph::eval`).
fn tree_matches_fixture(worst: &mut Worst, eqs: &kane_codegen::Equations, f: &Value, u_dot_bound: fn(&[f64]) -> f64) {
    use kane_codegen::Accelerations;
    let robot = worst.robot;
    let names = |key: &str| -> Vec<&str> { f[key].as_array().unwrap().iter().map(|j| j.as_str().unwrap()).collect() };
    let coordinates: Vec<String> = names("coordinates").into_iter().map(kane_sym::tree::coordinate_name).collect();
    assert_eq!(eqs.coordinates, coordinates, "{robot}: the coordinates are Pinocchio's joints, in order");
    assert_eq!(eqs.frames, names("frames"), "{robot}: the frames are Pinocchio's links, in order");
    let output = |name: &str| eqs.outputs.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("{name}"));
    for (k, s) in f["states"].as_array().unwrap().iter().enumerate() {
        let take = |key: &str| numbers(s, key);
        let value = at_state(s, vec![]);
        for (name, key, label) in [
            ("inverse_dynamics", "rnea", "inverse_dynamics vs rnea"),
            ("mass_matrix", "crba", "mass_matrix vs crba"),
            ("bias", "nle", "bias vs nonLinearEffects"),
            ("gravity", "g", "gravity vs computeGeneralizedGravity"),
            ("forward_kinematics", "poses", "forward_kinematics vs oMf"),
            ("frame_jacobian", "jacobians", "frame_jacobian vs getFrameJacobian"),
            (
                "frame_acceleration_bias",
                "frame_acceleration_bias",
                "frame_acceleration_bias vs getFrameClassicalAcceleration",
            ),
        ] {
            worst.check(label, k, &eqs.graph.eval(&output(name).entries, &value), &take(key));
        }
        let Accelerations::Explicit(u_dot) = &eqs.u_dot else { panic!("u' is the tree's factorization") };
        let bound = u_dot_bound(&take("crba"));
        worst.check_within("u_dot vs aba", k, &eqs.graph.eval(u_dot, &value), &take("aba"), bound);
    }
}

/// The bound on `u'`, which both sides get by solving `M u' = w - bias`: each solve is
/// backward stable (a backward error of a few ulps), so each `u'` is within
/// `cond(M) · ε` of the exact one, relatively, and the two within twice that. `BOUND` where
/// that is smaller; more on a badly conditioned robot (example-robot-data's G1 reaches 1.8e5,
/// iCub 1.8e10), where two correct solvers' answers differ by as much (Pinocchio's own ABA and
/// an LU of its mass matrix differ by 1.8e-11 on `human`). For robots kane has not seen; the
/// committed ones are held to `BOUND` itself (their condition numbers reach 970 for the
/// panda and 3.5e4 for the floating Solo-12, yet their `u'` are within 2.4e-15). `m` is
/// Pinocchio's mass matrix, row-major.
fn solve_bound(m: &[f64]) -> f64 {
    BOUND.max(2.0 * f64::EPSILON * kane_tests::condition_number(m))
}

/// The tree forms against Pinocchio on robots kane has never seen (example-robot-data's, or any
/// URDF file): for each robot of `$KANE_PINOCCHIO_FIXTURES/manifest.tsv` (name, `fixed` or
/// `floating`, the URDF's path, tab-separated) and its fixture `<name>.json` there, both
/// written by `tests/reference/robots_pinocchio.py --urdf`, the recursive and the
/// articulated-body form as `the_recursive_form_matches_pinocchio` checks them (same bound,
/// same reasons). Every robot is checked before the test fails, with each mismatch listed; a
/// robot kane refuses (a named error: an inertia that is not physical, a joint that moves
/// nothing) is listed, not a failure. Mimic joints are independent, as in Pinocchio's reading.
/// `u'` is held to `solve_bound`: example-robot-data's G1, human and iCub have mass matrices
/// whose condition numbers (1e4 to 1e10) put two correct solves further apart than `BOUND`
/// (each side solves `M u' = w - bias` to a backward error under 1e-16).
/// The fixtures are not committed (tests/reference/unseen_robots.sh makes them):
///
/// ```text
/// bench/peers/.venv/bin/python tests/reference/robots_pinocchio.py --urdf <file> --name <name> \
///     [--floating] --out /tmp/kane-unseen --states 20        # once per robot
/// KANE_PINOCCHIO_FIXTURES=/tmp/kane-unseen \
///     cargo test -p kane-tests --test robots unseen_robots_match_pinocchio -- --ignored --nocapture
/// ```
#[test]
#[ignore = "needs $KANE_PINOCCHIO_FIXTURES, fixtures made by robots_pinocchio.py --urdf (tests/reference/unseen_robots.sh)"]
fn unseen_robots_match_pinocchio() {
    let dir = std::env::var("KANE_PINOCCHIO_FIXTURES").expect("KANE_PINOCCHIO_FIXTURES: a directory of fixtures");
    let dir = std::path::Path::new(&dir);
    let manifest = std::fs::read_to_string(dir.join("manifest.tsv")).expect("the fixtures' manifest.tsv");
    let (mut checked, mut refused, mut failed) = (vec![], vec![], vec![]);
    for line in manifest.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let [name, base, urdf] = line.split('\t').collect::<Vec<_>>()[..] else { panic!("manifest line {line:?}") };
        let floating = match base {
            "fixed" => false,
            "floating" => true,
            other => panic!("{name}: the base is `fixed` or `floating`, not {other:?}"),
        };
        let tree = match xtask::robot_import().floating_base(floating).tree_file(urdf) {
            Ok(tree) => tree,
            Err(e) => {
                refused.push(format!("{name}: {e}"));
                continue;
            }
        };
        for form in TREE_FORMS {
            let label: &'static str = format!("{name} ({form:?})").leak();
            let derived = match tree.derive(form, &tree_options()) {
                Ok(derived) => derived,
                Err(e) => {
                    refused.push(format!("{label}: {e}"));
                    continue;
                }
            };
            // Read only for a robot kane takes: Pinocchio's ABA of a robot kane refuses as
            // singular is NaN, which is not JSON.
            let run = std::panic::catch_unwind(|| {
                let text = std::fs::read_to_string(dir.join(format!("{name}.json"))).expect("the robot's fixture");
                let f: Value = serde_json::from_str(&text).expect("the fixture is JSON (Pinocchio's numbers finite)");
                tree_matches_fixture(&mut Worst { robot: label, worst: vec![] }, derived.equations(), &f, solve_bound);
            });
            match run {
                Ok(()) => checked.push(label),
                Err(why) => {
                    let why = why
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| why.downcast_ref::<&str>().map(|s| s.to_string()));
                    let why = why.unwrap_or_default();
                    failed.push(if why.starts_with(label) { why } else { format!("{label}: {why}") });
                }
            }
        }
    }
    eprintln!("matched Pinocchio: {checked:?}");
    eprintln!("refused by kane: {refused:#?}");
    assert!(failed.is_empty(), "against Pinocchio, failed: {failed:#?}");
    assert!(!checked.is_empty(), "no robot checked (refused: {refused:#?})");
}

/// `Import::symbolic_inertia`: each massive link's ten inertial parameters stay named, and with
/// the file's values (`Import::inertial_parameters`) the dynamics are Pinocchio's again (same
/// bound and reasons as above: two formulations in `f64`). The panda's fingers and hand are
/// welded links, so this also checks that the parameters are carried into their bodies.
#[test]
fn named_inertial_parameters_give_pinocchio_s_dynamics() {
    use kane_codegen::Accelerations;
    let options = kane_sym::generate::Options {
        joint_space: kane_sym::JointSpace { mass_matrix: true, inverse_dynamics: true, ..Default::default() },
        ..Default::default()
    };
    let file = format!("{}/../robots/urdf/panda.urdf", env!("CARGO_MANIFEST_DIR"));
    let mut import = xtask::robot_import();
    import.symbolic_inertia(true);
    let derived = import.derive_file(&file, &options).expect("derives");
    let eqs = derived.equations();
    let values = import.inertial_parameters(&file).expect("the file's values");
    let names: Vec<&str> = values.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(eqs.parameters, names, "the parameters are named in the order their values come");
    assert_eq!(names.len() % 10, 0);
    assert!(names.contains(&"panda_link7_mcz") && names.contains(&"panda_hand_izz"), "{names:?}");
    let f = fixture("panda");
    let mut worst = Worst { robot: "panda, named inertia", worst: vec![] };
    let output = |name: &str| eqs.outputs.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("{name}"));
    for (k, s) in f["states"].as_array().unwrap().iter().enumerate().take(20) {
        let take = |key: &str| numbers(s, key);
        let value = at_state(s, values.iter().map(|(_, x)| *x).collect());
        worst.check(
            "inverse_dynamics vs rnea",
            k,
            &eqs.graph.eval(&output("inverse_dynamics").entries, &value),
            &take("rnea"),
        );
        worst.check("mass_matrix vs crba", k, &eqs.graph.eval(&output("mass_matrix").entries, &value), &take("crba"));
        let Accelerations::Explicit(u_dot) = &eqs.u_dot else { panic!("u' is the tree's factorization") };
        worst.check("u_dot vs aba", k, &eqs.graph.eval(u_dot, &value), &take("aba"));
    }
    // The dense form has no named inertia: refused by name, not ignored.
    let err = import.file(&file).unwrap_err().to_string();
    assert!(err.contains("symbolic_inertia") && err.contains("recursive form"), "{err}");
}

/// The committed ragdoll (`kane_robots::ragdoll`, from MJCF: a free torso, four ball joints),
/// compiled, against Pinocchio reading the same file (`tests/reference/spherical/ragdoll.json`,
/// `spherical_pinocchio.py`) at its 25 states: `u'`, the mass matrix, the bias, inverse
/// dynamics and `∂u'/∂q`, `∂u'/∂u` (a ball's tangent space Pinocchio's). Bounds: `BOUND` for
/// the mass matrix, 1e-12 for the bias and inverse dynamics (the fixture's numbers have 15
/// digits, and these sum gravity and inertia terms that cancel; observed 2.4e-15 on the
/// graph, `tests/derivatives.rs`), [`solve_bound`] for what solves with `M`; the compiled code
/// is the graph's arithmetic in another order.
#[test]
fn the_ragdoll_on_ball_joints_matches_pinocchio() {
    use kane_robots::ragdoll as m;
    let path = format!("{}/reference/spherical/ragdoll.json", env!("CARGO_MANIFEST_DIR"));
    let f: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("fixture")).expect("JSON");
    let coordinates: Vec<&str> = f["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    assert_eq!(m::COORDINATES.to_vec(), coordinates, "Pinocchio's configuration, in order");
    let mut worst = Worst { robot: "ragdoll", worst: vec![] };
    for (k, s) in f["states"].as_array().unwrap().iter().enumerate() {
        let (q, u): ([f64; m::NQ], [f64; m::NU]) = (vector(&s["q"]), vector(&s["v"]));
        let (a, w): ([f64; m::NU], [f64; m::NW]) = (vector(&s["a"]), vector(&s["tau"]));
        let mut mass = [0.0; m::NU * m::NU];
        m::mass_matrix(0.0, &q, &[], &mut mass).unwrap();
        let by_solve = solve_bound(&mass);
        worst.check("mass_matrix", k, &mass, &numbers(s, "mass_matrix"));
        let mut out = [0.0; m::NU];
        m::bias(0.0, &q, &u, &[], &mut out).unwrap();
        worst.check_within("bias", k, &out, &numbers(s, "bias"), 1e-12);
        m::inverse_dynamics(0.0, &q, &u, &a, &[], &mut out).unwrap();
        worst.check_within("inverse_dynamics", k, &out, &numbers(s, "inverse_dynamics"), 1e-12);
        m::u_dot(0.0, &q, &u, &[], &w, &mut out).unwrap();
        worst.check_within("u_dot", k, &out, &numbers(s, "u_dot"), by_solve);
        let (mut dq, mut du) = ([0.0; m::NU * m::NU], [0.0; m::NU * m::NU]);
        let mut dw = [0.0; m::NU * m::NW];
        m::u_dot_derivatives(0.0, &q, &u, &[], &w, &mut dq, &mut du, &mut dw).unwrap();
        worst.check_within("du_dq", k, &dq, &numbers(s, "ddq_dq"), by_solve);
        worst.check_within("du_du", k, &du, &numbers(s, "ddq_dv"), by_solve);
    }
}

/// The ragdoll tumbling in free flight for 2 s (kane-runtime's DOPRI5 at rtol 1e-11, no
/// efforts, gravity on), from a spin and a toss: its energy `T + V` is conserved and every
/// ball's quaternion stays unit (normalized before each step). Bounds: the energy to 1e-9 of
/// its scale (the integrator's local tolerance 1e-11 over some 10³ steps, were every error to
/// add up, is 1e-8; observed 3e-12, as they do not), where a wrong velocity-product term or
/// quaternion rate of a ball loses 1e-3 or more; `|q|² - 1` of each quaternion to 1e-12 (a
/// step's drift, at the integrator's tolerance, is removed before the next; observed 2e-14).
#[test]
fn the_ragdoll_tumbles_with_its_energy_conserved() {
    use kane_robots::ragdoll as m;
    let mut q0 = [0.0; m::NQ];
    q0[2] = 2.0;
    for group in m::UNIT_NORM {
        q0[group[3]] = 1.0;
    }
    // A shoulder and a hip turned out of line.
    let turned = [(m::UNIT_NORM[1][0], [0.2, -0.1, 0.3]), (m::UNIT_NORM[3][0], [-0.3, 0.2, 0.1])];
    for (at, v) in turned {
        let n = (1.0 + v.iter().map(|x| x * x).sum::<f64>()).sqrt();
        q0[at..at + 4].copy_from_slice(&[v[0] / n, v[1] / n, v[2] / n, 1.0 / n]);
    }
    let mut u0 = [0.0; m::NU];
    u0[..6].copy_from_slice(&[0.5, -0.2, 3.0, 2.0, -1.0, 4.0]);
    for (k, x) in u0.iter_mut().enumerate().skip(6) {
        *x = 0.7 * ((k as f64) * 1.3).sin();
    }
    let sim = kane_runtime::Simulation {
        params: vec![],
        inputs: vec![0.0; m::NW],
        q0: q0.to_vec(),
        u0: u0.to_vec(),
        t0: 0.0,
        t_end: 2.0,
        samples: 201,
        method: kane_runtime::Method::Dopri5 { rtol: 1e-11, atol: 1e-11 },
        stabilization: kane_runtime::Stabilization::None,
    };
    let rec = kane_runtime::simulate(&m::Model, &sim, &|_, _| {}).unwrap();
    let total = |e: &[f64]| e[0] + e[1];
    let start = total(&rec.energy[0]);
    let scale = rec.energy[0][0].abs().max(rec.energy[0][1].abs());
    let (mut drift, mut norm) = (0.0f64, 0.0f64);
    for (e, q) in rec.energy.iter().zip(&rec.q) {
        drift = drift.max((total(e) - start).abs() / scale);
        let q: [f64; m::NQ] = q.clone().try_into().unwrap();
        let mut residuals = [0.0; 5];
        m::unit_norm_residuals(&q, &mut residuals);
        norm = residuals.iter().fold(norm, |w, r| w.max(r.abs()));
    }
    eprintln!(
        "ragdoll, 2 s of flight: energy drift {drift:.1e} of {scale:.1} J, worst |q|² - 1 {norm:.1e}, {} rhs calls",
        rec.rhs_calls
    );
    assert!(drift <= 1e-9, "energy drift {drift:e}");
    assert!(norm <= 1e-12, "quaternion norm drift {norm:e}");
}
