//! A derivation's progress (`kane_sym::progress`): the observer carried by the options hears
//! every stage, in the order the derivation runs them, and the candidate count of
//! `Form::Auto`; a derivation without one reports nothing and derives the same module.

use kane_sym::generate::{Options, derive};
use kane_sym::progress::{Observer, Progress, Stage};
use kane_sym::tree::{Form, Inertial, JointType, Origin, Tree};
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

#[test]
fn a_systems_derivation_reports_its_stages_in_order() {
    let system = kane_sym::models::by_name("paper_ex3").unwrap().unwrap();
    let mut wanted = Options { energy: true, ..Options::default() };
    wanted.joint_space.mass_matrix = true;
    let (options, log) = observed(wanted.clone());
    let observed_module = derive(&system, &options).unwrap().emit(&options.codegen).unwrap();
    let expected = [
        "checking",
        "kinematics",
        "partial velocities",
        "generalized forces",
        "constraints",
        "energy",
        "solving for u'",
        "joint-space functions",
        "lowering",
        "emitting",
    ];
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
    tree.derive(Form::Auto, &options).unwrap().emit(&options.codegen).unwrap();
    let recursive = ["kinematics", "generalized forces", "mass matrix", "solving for u'"];
    let articulated = ["kinematics", "generalized forces", "solving for u'"];
    let dense = [
        "checking",
        "kinematics",
        "partial velocities",
        "generalized forces",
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
    derived.emit(&options.codegen).unwrap();
    assert_eq!(reports(&log).last().map(String::as_str), Some("emitting"));
    assert_eq!(format!("{:?}", Options::default().progress), "Progress(none)");
}

#[test]
fn options_carrying_an_observer_stay_unwind_safe() {
    fn unwind_safe<T: std::panic::UnwindSafe + std::panic::RefUnwindSafe + Send + Sync>(_: &T) {}
    let (options, _) = observed(Options::default());
    unwind_safe(&options);
}
