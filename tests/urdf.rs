//! URDF import: what a file becomes (checked against hand-derived mechanics), and the named
//! error each kind of bad file gets before anything is derived or written.

use kane_codegen::{Var, VarKind};
use kane_sym::generate::{Generator, Options, derive};
use kane_sym::{JointSpace, KaneError, urdf::Import};

/// A one-link pendulum about the parent's y axis, its joint 0.5 m up, the centre of mass
/// 0.3 m along the link's x, mass 2 kg, inertia 0.1 about the centre of mass's y.
fn pendulum(joint: &str, inertial: &str) -> String {
    format!(
        r#"<robot name="Pendulum-1">
  <link name="base"/>
  <link name="arm">{inertial}</link>
  {joint}
</robot>"#
    )
}

const ARM: &str = r#"<inertial><origin xyz="0.3 0 0"/><mass value="2"/>
  <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.07"/></inertial>"#;
const HINGE: &str = r#"<joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/>
  <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/></joint>"#;

/// Evaluate a derived model's functions at `(q, u, u')` with inputs `w`.
fn evaluate(system: &kane_sym::System, q: &[f64], u: &[f64], a: &[f64], w: &[f64]) -> Vec<(String, Vec<f64>)> {
    let o = Options { joint_space: JointSpace::all(), inversion: kane_sym::Inversion::Symbolic, ..Options::default() };
    let d = derive(system, &o).unwrap();
    let eqs = d.equations();
    let value = |v: Var| match v.kind {
        VarKind::Coordinate => q[v.index],
        VarKind::Speed => u[v.index],
        VarKind::Acceleration => a[v.index],
        VarKind::Input => w[v.index],
        _ => 0.0,
    };
    let mut out = Vec::new();
    if let kane_codegen::Accelerations::Explicit(x) = &eqs.u_dot {
        out.push(("u_dot".to_string(), eqs.graph.eval(x, &value)));
    }
    for f in &eqs.outputs {
        out.push((f.name.clone(), eqs.graph.eval(&f.entries, &value)));
    }
    out
}

/// The pendulum by hand: about the hinge, `J = I_yy + m r^2 = 0.1 + 2 * 0.09 = 0.28`. The
/// link's x axis turns about y by `q` to `(cos q, 0, -sin q)`, so the centre of mass is at
/// height `0.5 - r sin q`, `V = m g (0.5 - r sin q)`, and `J q'' = tau + m g r cos q`: the
/// gravity term (bias at rest) is `-m g r cos q`, and a single fixed axis has no Coriolis term.
#[test]
fn a_pendulum_is_what_the_hand_derivation_says() {
    let s = Import::new().text("pendulum.urdf", &pendulum(HINGE, ARM)).unwrap();
    assert_eq!(s.name(), "pendulum_1", "the robot's name made a module name");
    assert_eq!(s.coordinate_names(), ["hinge"]);
    assert_eq!(s.input_names(), ["tau_hinge"]);
    let (q, u, a, tau) = (0.7_f64, 1.3_f64, -0.4_f64, 0.9_f64);
    let (j, mgr) = (0.28, 2.0 * 9.81 * 0.3);
    let gravity = -mgr * q.cos();
    let expected = [
        ("u_dot", vec![(tau - gravity) / j]),
        ("mass_matrix", vec![j]),
        ("bias", vec![gravity]),
        ("gravity", vec![gravity]),
        ("inverse_dynamics", vec![j * a + gravity]),
    ];
    let got = evaluate(&s, &[q], &[u], &[a], &[tau]);
    for ((name, want), (got_name, value)) in expected.iter().zip(&got) {
        assert_eq!(name, got_name);
        // Exact numbers on both sides; 1e-14 is a few ulps of these O(1) values.
        assert!((value[0] - want[0]).abs() <= 1e-14 * want[0].abs().max(1.0), "{name}: {value:?}, by hand {want:?}");
    }
}

/// A fixed joint welds its child into the parent exactly (parallel axes), and an `rpy` of
/// a right angle turns the axes: the same pendulum as two welded halves gives the same
/// equations.
#[test]
fn welded_links_are_one_body() {
    let halves = r#"<robot name="welded">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
    <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.035"/></inertial></link>
  <link name="tip"><inertial><origin xyz="0 0 0" rpy="0 0 1.5707963267948966"/><mass value="1"/>
    <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.025" iyz="0" izz="0.035"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/></joint>
  <joint name="weld" type="fixed"><parent link="arm"/><child link="tip"/><origin xyz="0.4 0 0"/></joint>
</robot>"#;
    // Masses 1 + 1 at x = 0.2 and 0.4: centre 0.3, each 0.1 from it (2 * 1 * 0.01 = 0.02), and
    // the tip's y moment is its 0.025 turned by 90° about z to 0.04... so I_yy = 0.04 + 0.04 + 0.02
    // = 0.1 about the centre: the pendulum above.
    let welded = Import::new().text("welded.urdf", halves).unwrap();
    let single = Import::new().text("pendulum.urdf", &pendulum(HINGE, ARM)).unwrap();
    let state = ([0.3], [-2.0], [0.5], [1.5]);
    let (a, b) = (
        evaluate(&welded, &state.0, &state.1, &state.2, &state.3),
        evaluate(&single, &state.0, &state.1, &state.2, &state.3),
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!((x[0] - y[0]).abs() <= 1e-14 * y[0].abs().max(1.0), "{name}: welded {x:?}, single {y:?}");
    }
}

fn refused(xml: &str) -> KaneError {
    Import::new().text("bad.urdf", xml).expect_err("a bad file is refused")
}

fn says(e: &KaneError, words: &[&str]) {
    let text = e.to_string();
    assert!(matches!(e, KaneError::Urdf { .. }), "not a URDF error: {text}");
    for w in words {
        assert!(text.contains(w), "`{text}` does not say `{w}`");
    }
}

#[test]
fn bad_files_are_refused_by_name() {
    says(&refused("<robot name='r'><link name='a'>"), &["bad.urdf", "XML"]);
    says(
        &refused(&pendulum(&HINGE.replace("link=\"arm\"", "link=\"hand\""), ARM)),
        &["hinge", "`hand` is not declared"],
    );
    says(&refused(&pendulum(&HINGE.replace("revolute", "planar"), ARM)), &["hinge", "planar"]);
    says(&refused(&pendulum(&HINGE.replace("revolute", "screw"), ARM)), &["`screw` is not a URDF joint type"]);
    says(&refused(&pendulum(HINGE, "")), &["hinge", "moves nothing massive", "arm"]);
    says(&refused(&pendulum(HINGE, &ARM.replace("value=\"2\"", "value=\"-2\""))), &["link `arm`", "negative"]);
    says(
        &refused(&pendulum(HINGE, &ARM.replace("ixy=\"0\"", "ixy=\"0.2\""))),
        &["link `arm`", "positive semi-definite"],
    );
    says(&refused(&pendulum(HINGE, &ARM.replace("value=\"2\"", "value=\"nan\""))), &["arm", "mass", "nan"]);
    says(&refused(&pendulum(&HINGE.replace("xyz=\"0 0 0.5\"", "xyz=\"0 0.5\""), ARM)), &["hinge", "2 numbers, not 3"]);
    says(&refused(&pendulum(&HINGE.replace("xyz=\"0 1 0\"", "xyz=\"0 0 0\""), ARM)), &["hinge", "zero vector"]);
    says(&refused("<robot name='rock'><link name='body'/></robot>"), &["rock", "no movable joint"]);
    // Two roots: a link no joint reaches.
    says(
        &refused(&pendulum(HINGE, ARM).replace("<link name=\"base\"/>", "<link name=\"base\"/><link name=\"stray\"/>")),
        &["2 root links", "`stray`"],
    );
    // A loop: the arm is the base's parent too.
    let looped = pendulum(HINGE, ARM).replace(
        "</robot>",
        r#"<link name="c"/><joint name="back" type="fixed"><parent link="arm"/><child link="c"/></joint>
           <joint name="close" type="fixed"><parent link="c"/><child link="arm"/></joint></robot>"#,
    );
    says(&refused(&looped), &["arm", "child of two joints"]);
}

/// A robot refused at import leaves the generator's directory untouched.
#[test]
fn nothing_is_written_for_a_refused_robot() {
    let dir = std::env::temp_dir().join(format!("kane-urdf-{}", std::process::id()));
    let result = Import::new().text("bad.urdf", &pendulum(HINGE, "")).map(|s| {
        let mut g = Generator::new();
        g.out_dir(&dir).system(s);
        g.generate()
    });
    assert!(result.is_err());
    assert!(!dir.exists(), "{} was created", dir.display());
}
