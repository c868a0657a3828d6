//! A derivation's progress (`kane_sym::progress`): the observer carried by the options hears
//! every stage, in the order the derivation runs them, and the counts of the stages that count
//! (`Form::Auto`'s candidates, a dense derivation's bodies, derivative directions, emitted
//! functions); a derivation without one reports nothing and derives the same module.

use kane_sym::generate::{Options, derive};
use kane_sym::progress::{Observer, Progress, Stage};
use kane_sym::tree::{Contact, Form, Inertial, JointType, Origin, Tree};
use std::sync::{Arc, Mutex};

/// Every report, as text: a stage's name, or `done/total`.
#[derive(Default)]
struct Log(Mutex<Vec<String>>);

impl Observer for Log {
    fn stage(&self, stage: Stage) {
        self.0.lock().unwrap().push(stage.name().to_string());
    }

    fn items(&self, done: usize, total: usize) {
        self.0.lock().unwrap().push(format!("{done}/{total}"));
    }
}

/// `options` reporting to a fresh log, and the log.
fn observed(options: Options) -> (Options, Arc<Log>) {
    let log = Arc::new(Log::default());
    (Options { progress: Progress::to(log.clone()), ..options }, log)
}

fn reports(log: &Log) -> Vec<String> {
    log.0.lock().unwrap().clone()
}

/// The counted steps of emitting `module`: one per function its banner counts, then printing.
fn emission(module: &kane_sym::generate::Generated) -> Vec<String> {
    let steps = module.counts.len() + 1;
    (0..steps).map(|k| format!("{k}/{steps}")).collect()
}

#[test]
fn a_systems_derivation_reports_its_stages_in_order() {
    let system = kane_sym::models::by_name("paper_ex3").unwrap().unwrap();
    let mut wanted = Options { energy: true, ..Options::default() };
    wanted.joint_space.mass_matrix = true;
    let (options, log) = observed(wanted.clone());
    let observed_module = derive(&system, &options).unwrap().emit(&options.codegen).unwrap();
    // Example 3 has one particle and one load (the spring): two items of Kane's sums.
    let mut expected: Vec<String> = [
        "checking",
        "kinematics",
        "partial velocities",
        "generalized forces",
        "0/2",
        "1/2",
        "constraints",
        "energy",
        "solving for u'",
        "joint-space functions",
        "lowering",
        "emitting",
    ]
    .map(String::from)
    .to_vec();
    expected.extend(emission(&observed_module));
    assert_eq!(reports(&log), expected);
    // Unobserved, the same module.
    let plain = derive(&system, &wanted).unwrap().emit(&wanted.codegen).unwrap();
    assert_eq!(plain.source, observed_module.source);
}

#[test]
fn a_trees_automatic_form_reports_each_candidate_and_its_passes() {
    let mut tree = Tree::new("pendulum", "ground").unwrap();
    let arm = tree.joint("swing", JointType::Revolute, tree.root(), Origin::identity(), [0, 1, 0], "arm").unwrap();
    tree.inertial(arm, Inertial::point(2, Origin::xyz([0.0, 0.0, -0.5]).unwrap()).unwrap()).unwrap();
    let (options, log) = observed(Options::default());
    let module = tree.derive(Form::Auto, &options).unwrap().emit(&options.codegen).unwrap();
    let recursive = ["kinematics", "generalized forces", "mass matrix", "solving for u'"];
    let articulated = ["kinematics", "generalized forces", "solving for u'"];
    // The arm as a `System`: its body, its weight and the joint's effort.
    let dense = [
        "checking",
        "kinematics",
        "partial velocities",
        "generalized forces",
        "0/3",
        "1/3",
        "2/3",
        "constraints",
        "solving for u'",
        "lowering",
    ];
    let mut expected = vec!["checking", "recursive form", "0/3"];
    expected.extend(recursive);
    expected.extend(["articulated form", "1/3"]);
    expected.extend(articulated);
    expected.extend(["dense form", "2/3"]);
    expected.extend(dense);
    expected.push("emitting");
    let mut expected: Vec<String> = expected.into_iter().map(String::from).collect();
    expected.extend(emission(&module));
    assert_eq!(reports(&log), expected);
}

#[test]
fn nothing_is_reported_outside_an_observed_derivation() {
    let system = kane_sym::models::by_name("paper_ex1").unwrap().unwrap();
    let (options, log) = observed(Options::default());
    let derived = derive(&system, &options).unwrap();
    let heard = reports(&log).len();
    // Another derivation on the thread, unobserved: the first's observer hears nothing of it.
    derive(&system, &Options::default()).unwrap().emit(&Options::default().codegen).unwrap();
    assert_eq!(reports(&log).len(), heard);
    let module = derived.emit(&options.codegen).unwrap();
    assert_eq!(reports(&log)[heard..], [vec!["emitting".to_string()], emission(&module)].concat());
    assert_eq!(format!("{:?}", Options::default().progress), "Progress(none)");
}

#[test]
fn options_carrying_an_observer_stay_unwind_safe() {
    fn unwind_safe<T: std::panic::UnwindSafe + std::panic::RefUnwindSafe + Send + Sync>(_: &T) {}
    let (options, _) = observed(Options::default());
    unwind_safe(&options);
}

#[test]
fn a_trees_derivatives_count_their_directions() {
    // A double pendulum: two coordinates and two speeds, a column of `∂τ/∂q` and of `∂τ/∂u`
    // each, four directions in all (a tree this small is also derived by forward mode, a pass
    // per direction, beside the analytic recursions, which are one uncounted pass for all).
    let mut tree = Tree::new("double", "ground").unwrap();
    let upper =
        tree.joint("shoulder", JointType::Revolute, tree.root(), Origin::identity(), [0, 1, 0], "upper").unwrap();
    let below = Origin::xyz([0.0, 0.0, -1.0]).unwrap();
    let lower = tree.joint("elbow", JointType::Revolute, upper, below, [0, 1, 0], "lower").unwrap();
    for link in [upper, lower] {
        tree.inertial(link, Inertial::point(1, Origin::xyz([0.0, 0.0, -0.5]).unwrap()).unwrap()).unwrap();
    }
    let mut wanted = Options::default();
    wanted.joint_space.u_dot_derivatives = true;
    let (options, log) = observed(wanted);
    tree.derive(Form::Recursive, &options).unwrap();
    let heard = reports(&log);
    let at = heard.iter().position(|r| r == "derivatives").expect("a derivatives stage");
    assert_eq!(heard[at + 1..at + 5], ["0/4", "1/4", "2/4", "3/4"]);
}

#[test]
fn a_contact_sets_derivation_reports_its_stages_and_directions() {
    // Four joints, the tip pinned: one independent speed, so `manifold_derivatives` has one
    // position direction, one speed direction and the four joints' efforts, six in all.
    let mut tree = Tree::new("arm", "ground").unwrap();
    let o = |x: f64| Origin::xyz([x, 0.0, 0.0]).unwrap();
    let mut link = tree.root();
    for (k, axis) in [[0, 0, 1], [0, 1, 0], [0, 1, 0], [0, 0, 1]].into_iter().enumerate() {
        let at = if k == 0 { o(0.0) } else { o(0.5) };
        link = tree.joint(&format!("j{k}"), JointType::Revolute, link, at, axis, &format!("l{k}")).unwrap();
        tree.inertial(link, Inertial::point(1, o(0.25)).unwrap()).unwrap();
    }
    tree.frame("tip", link, o(0.5)).unwrap();
    let set = tree.contact_set("pinned", &[Contact::point("tip")]).unwrap();
    let (options, log) = observed(Options { manifold_derivatives: true, ..Options::default() });
    let module = tree.derive_contacts(&set, &options).unwrap().emit(&options.codegen).unwrap();
    let mut expected: Vec<String> = [
        "checking",
        "kinematics",
        "generalized forces",
        "mass matrix",
        "constraints",
        "solving for u'",
        "derivatives",
        "0/6",
        "1/6",
        "2/6",
        "3/6",
        "4/6",
        "5/6",
        "emitting",
    ]
    .map(String::from)
    .to_vec();
    expected.extend(emission(&module));
    assert_eq!(reports(&log), expected);
}
