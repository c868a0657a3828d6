//! The derivative functions a controller calls (`mass_matrix_inverse`,
//! `inverse_dynamics_derivatives`, `u_dot_derivatives`) against Pinocchio's analytic
//! derivatives (`computeMinverse`, `computeRNEADerivatives`, `computeABADerivatives`: the
//! derivative recursions of Carpentier and Mansard, an independent formulation), on the 100
//! random states of each committed fixture (`tests/reference/derivatives/<robot>.json`, from
//! `tests/reference/derivatives_pinocchio.py`), fixed and floating base, both tree forms, and
//! the dense form's (a `System`'s) `M^{-1}` and `∇τ` on the UR5.
//!
//! Bounds, norm-wise per matrix:
//! - `∂τ/∂q`, `∂τ/∂u`, `∂τ/∂u'`: [`DIRECT`] = 1e-12. No solve: each side sums a few thousand
//!   products of O(1) terms, some 1e-15 relative each; terms cancel inside a column (the
//!   derivative of a sum of a body's gravity and its inertia forces), so the norm-wise error is
//!   held at 1e-12, three orders above the worst seen (reported by the test), where a wrong
//!   sign, a tangent convention other than Pinocchio's or a missed chain-rule term shows as 1e-2
//!   or more.
//! - `M^{-1}`, `∂u'/∂q`, `∂u'/∂u`, `∂u'/∂w`: both sides solve with `M`, each backward stable, so
//!   each is within `cond(M) ε` of the exact one and the two within twice that: the bound is
//!   `max(DIRECT, 4 cond(M) ε)` ([`solved`]).

use kane_codegen::{Equations, Var, VarKind};
use kane_sym::tree::{Form, Tree};
use kane_tests::{at_state, condition_number, numbers, relative};
use serde_json::Value;

const DIRECT: f64 = 1e-12;

/// The bound on a quantity solved with `M` (`m` row-major): `max(DIRECT, 4 cond(M) ε)`.
fn solved(m: &[f64]) -> f64 {
    DIRECT.max(4.0 * condition_number(m) * f64::EPSILON)
}

/// The derivative functions of `eqs` against fixture `f` on every state (those `eqs` has: a
/// `System` solved numerically has no `u_dot_derivatives`); the worst relative error of each,
/// after checking each state against its bound.
fn matches_fixture(label: &str, eqs: &Equations, f: &Value) -> Vec<(&'static str, f64)> {
    let names = f["coordinates"].as_array().unwrap().iter().map(|j| j.as_str().unwrap());
    let coordinates: Vec<String> = names.map(kane_sym::tree::coordinate_name).collect();
    assert_eq!(eqs.coordinates, coordinates, "{label}: the coordinates are Pinocchio's joints, in order");
    let output = |name: &str| &eqs.outputs.iter().find(|o| o.name == name).unwrap_or_else(|| panic!("{name}")).entries;
    let forward = eqs.outputs.iter().any(|o| o.name == "u_dot_derivatives");
    let n = eqs.speeds.len();
    let mut worst: Vec<(&'static str, f64)> = vec![];
    for (k, s) in f["states"].as_array().unwrap().iter().enumerate() {
        let m = numbers(s, "dtau_da");
        let (value, by_solve) = (at_state(s, vec![]), solved(&m));
        let id = eqs.graph.eval(output("inverse_dynamics_derivatives"), &value);
        let minv = eqs.graph.eval(output("mass_matrix_inverse"), &value);
        let blocks = |x: &[f64]| -> Vec<Vec<f64>> { x.chunks(n * n).map(<[f64]>::to_vec).collect() };
        let id = blocks(&id);
        let mut checks: Vec<(&'static str, Vec<f64>, &str, f64)> = vec![
            ("dtau_dq vs computeRNEADerivatives", id[0].clone(), "dtau_dq", DIRECT),
            ("dtau_du vs computeRNEADerivatives", id[1].clone(), "dtau_dv", DIRECT),
            ("dtau_da vs computeRNEADerivatives", id[2].clone(), "dtau_da", DIRECT),
            ("mass_matrix_inverse vs computeMinverse", minv, "ddq_dtau", by_solve),
        ];
        if forward {
            let fd = blocks(&eqs.graph.eval(output("u_dot_derivatives"), &value));
            checks.push(("du_dq vs computeABADerivatives", fd[0].clone(), "ddq_dq", by_solve));
            checks.push(("du_du vs computeABADerivatives", fd[1].clone(), "ddq_dv", by_solve));
            checks.push(("du_dw vs computeABADerivatives", fd[2].clone(), "ddq_dtau", by_solve));
        }
        for (what, x, key, bound) in checks {
            let x = &x;
            let e = relative(x, &numbers(s, key));
            assert!(e <= bound, "{label} state {k}: {what}: {e:.2e} > {bound:.1e}");
            match worst.iter_mut().find(|(w, _)| *w == what) {
                Some((_, w)) => *w = w.max(e),
                None => worst.push((what, e)),
            }
        }
    }
    worst
}

fn fixture(path: &std::path::Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).expect("fixture")).expect("JSON")
}

/// The derivatives, as `Options` asks for them.
fn options() -> kane_sym::generate::Options {
    kane_sym::generate::Options { joint_space: kane_sym::JointSpace::derivatives(), ..Default::default() }
}

/// Both tree forms of `tree` against fixture `f`; `Err` (kane's named error) where the tree is
/// refused.
fn check_tree(label: &str, tree: &Tree, f: &Value) -> Result<(), String> {
    for form in [Form::Recursive, Form::Articulated] {
        let derived = tree.derive(form, &options()).map_err(|e| e.to_string())?;
        let worst = matches_fixture(&format!("{label} ({form:?})"), derived.equations(), f);
        let worst: Vec<String> = worst.iter().map(|(w, e)| format!("{w} {e:.1e}")).collect();
        eprintln!("{label} ({form:?}): worst {}", worst.join(", "));
    }
    Ok(())
}

#[test]
fn committed_robots_match_pinocchio_s_derivatives() {
    for (robot, urdf, floating) in [
        ("panda", "panda", false),
        ("ur5", "ur5", false),
        ("solo12", "solo12", false),
        ("solo12_floating", "solo12", true),
    ] {
        let file = format!("{}/../robots/urdf/{urdf}.urdf", env!("CARGO_MANIFEST_DIR"));
        let tree = xtask::robot_import().floating_base(floating).tree_file(&file).expect("reads");
        let path = format!("{}/reference/derivatives/{robot}.json", env!("CARGO_MANIFEST_DIR"));
        check_tree(robot, &tree, &fixture(std::path::Path::new(&path))).expect("derives");
    }
}

/// Ball joints (`tests/reference/mjcf/balls.xml`, fixed base; `ragdoll.xml`, a free torso on
/// balls) against Pinocchio reading the same files with its own MJCF parser
/// (`tests/reference/spherical_pinocchio.py`): the derivatives (the tangent space of each
/// ball's quaternion is Pinocchio's, `q ⊕ exp(δ)` with `δ` in the child's axes), and the mass
/// matrix, bias, inverse dynamics and `u'` at the same states, in both tree forms. The bounds
/// are the derivatives' (module doc): the dynamics are the same sums and solves as the
/// derivatives' blocks `∂τ/∂u'` and `∂u'/∂w`.
#[test]
fn ball_joints_match_pinocchio_s_derivatives() {
    for model in ["balls", "ragdoll"] {
        let file = format!("{}/reference/mjcf/{model}.xml", env!("CARGO_MANIFEST_DIR"));
        let tree = kane_sym::mjcf::Import::new().ignore_passive(true).tree_file(&file).expect("reads");
        let path = format!("{}/reference/spherical/{model}.json", env!("CARGO_MANIFEST_DIR"));
        let f = fixture(std::path::Path::new(&path));
        for form in [Form::Recursive, Form::Articulated] {
            let options =
                kane_sym::generate::Options { joint_space: kane_sym::JointSpace::all(), ..Default::default() };
            let derived = tree.derive(form, &options).expect("derives");
            let eqs = derived.equations();
            let mut worst = [0.0f64; 4];
            for s in f["states"].as_array().unwrap() {
                let (value, m) = (at_state(s, vec![]), numbers(s, "mass_matrix"));
                let ours = [
                    ("mass_matrix", kane_tests::output(eqs, "mass_matrix", &value), DIRECT),
                    ("bias", kane_tests::output(eqs, "bias", &value), DIRECT),
                    ("inverse_dynamics", kane_tests::output(eqs, "inverse_dynamics", &value), DIRECT),
                    ("u_dot", kane_tests::u_dot(eqs, &value), solved(&m)),
                ];
                for ((name, x, bound), w) in ours.iter().zip(&mut worst) {
                    let e = relative(x, &numbers(s, name));
                    assert!(e <= *bound, "{model} ({form:?}): {name}: {e:.2e} > {bound:.1e}");
                    *w = w.max(e);
                }
            }
            eprintln!("{model} ({form:?}): M, bias, inverse dynamics, u' worst {worst:?}");
        }
        check_tree(model, &tree, &f).expect("derives");
    }
}

/// The same on robots kane has never seen: each robot of
/// `$KANE_DERIVATIVE_FIXTURES/manifest.tsv` (name, `fixed` or `floating`, the URDF's path) with
/// its `<name>.json`, both written by `tests/reference/derivatives_pinocchio.py --urdf`
/// (`tests/reference/unseen_robots.sh --derivatives` makes them from example-robot-data).
/// A robot kane refuses with a named error is listed, not a failure.
#[test]
#[ignore = "needs $KANE_DERIVATIVE_FIXTURES, fixtures made by derivatives_pinocchio.py --urdf"]
fn unseen_robots_derivatives_match_pinocchio() {
    let dir = std::env::var("KANE_DERIVATIVE_FIXTURES").expect("KANE_DERIVATIVE_FIXTURES: a directory of fixtures");
    let dir = std::path::Path::new(&dir);
    let manifest = std::fs::read_to_string(dir.join("manifest.tsv")).expect("the fixtures' manifest.tsv");
    let (mut checked, mut refused) = (vec![], vec![]);
    for line in manifest.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let [name, base, urdf] = line.split('\t').collect::<Vec<_>>()[..] else { panic!("manifest line {line:?}") };
        let floating = base == "floating";
        let tree = xtask::robot_import().floating_base(floating).tree_file(urdf).map_err(|e| e.to_string());
        match tree.and_then(|tree| check_tree(name, &tree, &fixture(&dir.join(format!("{name}.json"))))) {
            Ok(()) => checked.push(name),
            Err(e) => refused.push(format!("{name}: {e}")),
        }
    }
    eprintln!("matched Pinocchio: {checked:?}\nrefused by kane: {refused:#?}");
    assert!(!checked.is_empty(), "no robot checked (refused: {refused:#?})");
}

/// A `System`'s `M^{-1}` (a dense `L^T D L` in the generated code) and `∇τ` (forward mode on
/// its inverse dynamics): the UR5's dense form, Kane's method on the whole arm, against the
/// same Pinocchio fixture and bounds as the trees'. Its `u'` is solved numerically (six
/// speeds), so its `u_dot_derivatives` are refused by name, as the next test checks.
#[test]
fn a_system_s_inverse_and_inverse_dynamics_derivatives_match_pinocchio() {
    let file = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let tree = xtask::robot_import().tree_file(&file).expect("reads");
    let joint_space =
        kane_sym::JointSpace { mass_matrix_inverse: true, inverse_dynamics_derivatives: true, ..Default::default() };
    let options = kane_sym::generate::Options { joint_space, ..Default::default() };
    let derived = tree.derive(Form::Dense, &options).expect("derives");
    let names: Vec<&str> = derived.equations().outputs.iter().map(|o| o.name.as_str()).collect();
    // The mass matrix and inverse dynamics they are formed from are not emitted unasked.
    assert_eq!(names, ["mass_matrix_inverse", "inverse_dynamics_derivatives"]);
    let source = derived.emit(&options.codegen).expect("emits").source;
    assert!(source.contains("dtau_dq: &mut [f64; NU * NQ]") && source.contains("pub fn mass_matrix_inverse("));
    let path = format!("{}/reference/derivatives/ur5.json", env!("CARGO_MANIFEST_DIR"));
    let worst = matches_fixture("ur5 (dense)", derived.equations(), &fixture(std::path::Path::new(&path)));
    eprintln!("ur5 (dense): worst {worst:?}");
}

/// The derivatives are refused by name where they are not derived: `u_dot_derivatives` of a
/// `System` solved numerically or of a contact set, `manifold_derivatives` of anything but a
/// contact set.
#[test]
fn derivatives_are_refused_by_name_where_not_derived() {
    let file = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let tree = xtask::robot_import().tree_file(&file).expect("reads");
    let Err(err) = tree.derive(Form::Dense, &options()) else { panic!("the dense form refuses the derivatives") };
    let err = err.to_string();
    assert!(err.contains("u_dot_derivatives") && err.contains("solved numerically"), "{err}");
    // Form::Auto picks among the forms that have them.
    let auto = tree.derive(Form::Auto, &options()).expect("derives");
    assert!(auto.equations().outputs.iter().any(|o| o.name == "u_dot_derivatives"));
    // A contact set's derivatives are `manifold_derivatives`: refused on the free tree, and the
    // free tree's on the set, each error naming the other.
    let manifold = kane_sym::generate::Options { manifold_derivatives: true, ..Default::default() };
    for form in [Form::Auto, Form::Recursive, Form::Articulated, Form::Dense] {
        let Err(err) = tree.derive(form, &manifold) else { panic!("{form:?} refuses manifold_derivatives") };
        let err = err.to_string();
        assert!(err.contains("`manifold_derivatives`") && err.contains("derive_contacts"), "{form:?}: {err}");
    }
    let set = tree.contact_set("pinned", &[kane_sym::tree::Contact::point("tool0")]).unwrap();
    let Err(err) = tree.derive_contacts(&set, &options()) else { panic!("a contact set refuses u_dot_derivatives") };
    assert!(err.to_string().contains("manifold_derivatives"), "{err}");
}

/// A `System`'s `u_dot_derivatives` (the zoo's double pendulum on a cart, `u'` in closed form)
/// against central differences of its own `u'` on the graph, at random states. Bound: the
/// differences' truncation `h^2 |u'''| / 6` and rounding `ε |u'| / h` at `h = 1e-5` are each
/// about 1e-11 relative on O(1) terms; 1e-7 (norm-wise per matrix) is far above both and far
/// below the O(1) a wrong or missing term makes. And what a `System` cannot have is refused by
/// name before deriving: a constrained one (Example 3), one solved numerically.
#[test]
fn a_system_s_u_dot_derivatives_are_those_of_its_u_dot() {
    let system = kane_sym::models::by_name("pendulum_cart_2").unwrap().unwrap();
    let joint_space = kane_sym::JointSpace { u_dot_derivatives: true, ..Default::default() };
    let options = kane_sym::generate::Options { joint_space, ..Default::default() };
    let derived = kane_sym::generate::derive(&system, &options).expect("derives");
    let source = derived.emit(&options.codegen).expect("emits").source;
    assert!(source.contains("du_dq: &mut [f64; NU * NQ]"), "the module's signature");
    let eqs = derived.equations();
    let kane_codegen::Accelerations::Explicit(u_dot) = &eqs.u_dot else { panic!("closed form") };
    let d = &eqs.outputs.iter().find(|o| o.name == "u_dot_derivatives").expect("emitted").entries;
    let (nq, nu, np, nw) = (eqs.coordinates.len(), eqs.speeds.len(), eqs.parameters.len(), eqs.inputs.len());
    let mut seed = 7u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..20 {
        let mut x: Vec<f64> = (0..nq + nu + nw).map(|_| 2.0 * rnd() - 1.0).collect();
        let p: Vec<f64> = (0..np).map(|_| 0.5 + rnd()).collect();
        let value = |x: &[f64]| {
            let (x, p) = (x.to_vec(), p.clone());
            move |v: Var| match v.kind {
                VarKind::Coordinate => x[v.index],
                VarKind::Speed => x[nq + v.index],
                VarKind::Input => x[nq + nu + v.index],
                VarKind::Parameter => p[v.index],
                _ => 0.0,
            }
        };
        let exact = eqs.graph.eval(d, &value(&x));
        let h = 1e-5;
        let mut numeric = vec![0.0; exact.len()];
        let mut at = 0;
        for (offset, count) in [(0, nq), (nq, nu), (nq + nu, nw)] {
            for c in 0..count {
                let x0 = x[offset + c];
                x[offset + c] = x0 + h;
                let up = eqs.graph.eval(u_dot, &value(&x));
                x[offset + c] = x0 - h;
                let down = eqs.graph.eval(u_dot, &value(&x));
                x[offset + c] = x0;
                for r in 0..nu {
                    numeric[at + r * count + c] = (up[r] - down[r]) / (2.0 * h);
                }
            }
            let block = at..at + nu * count;
            let e = relative(&exact[block.clone()], &numeric[block]);
            assert!(e < 1e-7, "block at {offset}: {e:.2e}");
            at += nu * count;
        }
    }
    for (model, inversion, why) in [
        ("paper_ex3", kane_sym::Inversion::Auto, "has constraints"),
        ("pendulum_cart_5", kane_sym::Inversion::Auto, "solved numerically"),
    ] {
        let system = kane_sym::models::by_name(model).unwrap().unwrap();
        let Err(err) =
            kane_sym::generate::derive(&system, &kane_sym::generate::Options { inversion, ..options.clone() })
        else {
            panic!("{model}: refused");
        };
        assert!(err.to_string().contains(why), "{model}: {err}");
    }
}

/// A contact set's `manifold_derivatives` (the derivatives of `u'` and of the contact forces
/// along the set's constraint manifold) against Pinocchio's `computeConstraintDynamicsDerivatives`
/// (`tests/reference/manifold/<set>.json`, from `tests/reference/manifold_pinocchio.py`, which
/// checks them against central differences of `constraintDynamics` along the set first): solo12
/// floating on four feet and on a diagonal pair, the panda's hand held rigidly, the UR5's tool
/// pinned, two arms closed at their tips (a closed chain: Pinocchio's 6-D and 3-D constraints
/// between two frames), the delta robot (MJCF, ball joints, five point closures) and the planar
/// four-bar knee closed by a revolute closure (Pinocchio has none: its point closure, the
/// out-of-plane row left out as kane leaves it, the two moments zero). Pinocchio's
/// derivatives of a 3-D closure between two frames disagree with central differences of its own
/// `constraintDynamics` (2.6 relative), so for these closures the fixture holds the KKT
/// system differentiated instead (`"derivatives": "differentiated KKT"`: Pinocchio's RNEA
/// derivatives, the Jacobian's and the constraints' accelerations' by Richardson differences,
/// one KKT solve per direction), a formulation with multipliers where kane's has none.
///
/// Pinocchio's are the KKT solution's derivatives in `q` and `v` everywhere; kane's are along
/// its own directions on the manifold: column `k` of a position block is the tangent direction
/// `δ = [e_k; -J_D^{-1} J_I e_k]` (`J` Pinocchio's, kane's partition: the module's first
/// `N_INDEPENDENT` speeds), the speeds changing by `δv` (`δv_I = 0`, `J_D δv_D = -(∂(J v)/∂q) δ`,
/// Pinocchio's `v_partial_dq`) to keep the contacts at rest, so the reference is
/// `∂a/∂q δ + ∂a/∂v δv`; a speed direction is `∂a/∂v δ`; the inputs' block is `∂a/∂τ`.
///
/// Bound, norm-wise per matrix: `max(1e-10, 4 ε cond(KKT))`, as `tests/contacts.rs` holds the
/// set's `u'` and forces: each side solves the constrained system in `f64` (kane: `J_D^{-1}` in
/// closed form and the reduced solve, differentiated; Pinocchio: its KKT Cholesky), so each is
/// within about `ε cond` of the exact derivatives; a missed chain-rule term (the dependent
/// speeds not following `q`), a tangent convention other than Pinocchio's, or a wrong sign
/// shows as 1e-2 or more. Against a differentiated KKT the reference's right-hand side carries
/// the differences' rounding (`ε / h`, 2.2e-12 relative at `h = 1e-4`), which its solve
/// amplifies by up to `cond(KKT)`: the bound is `max(1e-10, KKT_ROUNDING cond)`, 4.5 times that
/// (the delta's condition is 3e5: 3e-6; measured 2.9e-9).
#[test]
fn contact_sets_derivatives_along_their_manifolds_match_pinocchio() {
    for (set, urdf, floating) in [
        ("solo12_four_feet", "robots/urdf/solo12", true),
        ("solo12_diagonal", "robots/urdf/solo12", true),
        ("panda_hand_held", "robots/urdf/panda", false),
        ("ur5_tool_pinned", "robots/urdf/ur5", false),
        ("two_arms_welded", "tests/reference/closed_chains/two_arms", false),
        ("two_arms_joined", "tests/reference/closed_chains/two_arms", false),
        ("delta", "tests/reference/mjcf/delta.xml", false),
        ("four_bar_knee", "tests/reference/closed_chains/four_bar_knee", false),
    ] {
        let tree = if urdf.ends_with(".xml") {
            let file = format!("{}/../{urdf}", env!("CARGO_MANIFEST_DIR"));
            kane_sym::mjcf::Import::new().ignore_passive(true).tree_file(&file).expect("reads")
        } else {
            let file = format!("{}/../{urdf}.urdf", env!("CARGO_MANIFEST_DIR"));
            xtask::robot_import().floating_base(floating).tree_file(&file).expect("reads")
        };
        let path = format!("{}/reference/manifold/{set}.json", env!("CARGO_MANIFEST_DIR"));
        let worst = manifold_matches_fixture(set, &tree, &fixture(std::path::Path::new(&path)));
        let worst: Vec<String> = worst.iter().map(|(w, e)| format!("{w} {e:.1e}")).collect();
        eprintln!("{set}: worst {}", worst.join(", "));
    }
}

/// The compiled function: kane-robots' `ur5_tool_pinned::manifold_derivatives` (the module
/// `cargo xtask refresh` commits) against the same fixture and bound as the graph above, so
/// what the emitter prints is checked too, not only what it was given.
#[test]
fn the_committed_manifold_derivatives_match_pinocchio() {
    use kane_robots::ur5_tool_pinned as m;
    let file = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let tree = xtask::robot_import().tree_file(&file).expect("reads");
    let tree_speeds = tree.derive(Form::Recursive, &Default::default()).unwrap().equations().speeds.clone();
    let order: Vec<usize> = m::SPEEDS.iter().map(|s| tree_speeds.iter().position(|t| t == s).unwrap()).collect();
    let path = format!("{}/reference/manifold/ur5_tool_pinned.json", env!("CARGO_MANIFEST_DIR"));
    let f = fixture(std::path::Path::new(&path));
    let mut worst = 0.0f64;
    let states = f["states"].as_array().unwrap();
    assert!(states.len() >= 20, "too few states");
    for (k, s) in states.iter().enumerate() {
        let (v, tau) = (numbers(s, "v"), numbers(s, "tau"));
        let q: [f64; m::NQ] = numbers(s, "q").try_into().unwrap();
        let u: [f64; m::NU] = std::array::from_fn(|i| v[order[i]]);
        let w: [f64; m::NW] = tau.try_into().unwrap();
        let (mut uq, mut uu, mut uw) =
            ([0.0; m::NU * m::N_INDEPENDENT], [0.0; m::NU * m::N_INDEPENDENT], [0.0; m::NU * m::NW]);
        let mut fq = [0.0; m::N_CONTACT_FORCES * m::N_INDEPENDENT];
        let (mut fu, mut fw) = ([0.0; m::N_CONTACT_FORCES * m::N_INDEPENDENT], [0.0; m::N_CONTACT_FORCES * m::NW]);
        m::manifold_derivatives(0.0, &q, &u, &[0.0; m::NP], &w, &mut uq, &mut uu, &mut uw, &mut fq, &mut fu, &mut fw)
            .unwrap();
        let bound = 1e-10f64.max(4.0 * f64::EPSILON * s["kkt_condition"].as_f64().unwrap());
        let got: [&[f64]; 6] = [&uq, &uu, &uw, &fq, &fu, &fw];
        for (b, expected) in manifold_reference(s, &order, m::N_INDEPENDENT, m::N_CONTACT_FORCES).iter().enumerate() {
            let e = relative(got[b], expected);
            assert!(e <= bound, "state {k}, block {b}: off by {e:e} (bound {bound:e})");
            worst = worst.max(e);
        }
    }
    eprintln!("ur5_tool_pinned, compiled: worst {worst:.1e}");
}

/// The same on robots kane has never seen: each set of `$KANE_MANIFOLD_FIXTURES/manifest.tsv`
/// (name, `fixed` or `floating`, the contacts, the URDF's path) with its `<name>.json`, both
/// written by `tests/reference/manifold_pinocchio.py --urdf` (`tests/reference/unseen_contacts.sh
/// --derivatives` makes them from example-robot-data's quadrupeds and humanoids). A robot or set
/// kane refuses with a named error is listed, not a failure.
#[test]
#[ignore = "needs $KANE_MANIFOLD_FIXTURES, fixtures made by manifold_pinocchio.py --urdf"]
fn unseen_manifold_derivatives_match_pinocchio() {
    let dir = std::env::var("KANE_MANIFOLD_FIXTURES").expect("KANE_MANIFOLD_FIXTURES: a directory of fixtures");
    let dir = std::path::Path::new(&dir);
    let manifest = std::fs::read_to_string(dir.join("manifest.tsv")).expect("the fixtures' manifest.tsv");
    let (mut checked, mut refused) = (vec![], vec![]);
    for line in manifest.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let [name, base, _, urdf] = line.split('\t').collect::<Vec<_>>()[..] else { panic!("manifest line {line:?}") };
        let tree = xtask::robot_import().floating_base(base == "floating").tree_file(urdf);
        match tree {
            Ok(tree) => {
                let worst = manifold_matches_fixture(name, &tree, &fixture(&dir.join(format!("{name}.json"))));
                let worst: Vec<String> = worst.iter().map(|(w, e)| format!("{w} {e:.1e}")).collect();
                eprintln!("{name}: worst {}", worst.join(", "));
                checked.push(name);
            }
            Err(e) => refused.push(format!("{name}: {e}")),
        }
    }
    eprintln!("matched Pinocchio: {checked:?}\nrefused by kane: {refused:#?}");
    assert!(!checked.is_empty(), "no set checked (refused: {refused:#?})");
}

/// The bound per unit of `cond(KKT)` against a differentiated KKT
/// (`contact_sets_derivatives_along_their_manifolds_match_pinocchio`).
const KKT_ROUNDING: f64 = 1e-11;

/// The worst relative error of each block of `manifold_derivatives` of `tree` held as fixture
/// `f` says, each state held to its bound.
fn manifold_matches_fixture(label: &str, tree: &Tree, f: &Value) -> Vec<(&'static str, f64)> {
    let contacts: Vec<kane_sym::tree::Contact> = f["contacts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            let kind = match c["rows"].as_u64() {
                Some(3) => kane_sym::tree::ContactKind::Point,
                Some(5) => kane_sym::tree::ContactKind::Revolute,
                Some(6) => kane_sym::tree::ContactKind::Rigid,
                rows => panic!("{label}: a contact of {rows:?} rows"),
            };
            match c["other"].as_str() {
                Some(other) => kane_sym::tree::Contact::closure(kind, c["frame"].as_str().unwrap(), other),
                None => kane_sym::tree::Contact::new(kind, c["frame"].as_str().unwrap()),
            }
        })
        .collect();
    let set = tree.contact_set("held", &contacts).expect("the set is accepted");
    let options = kane_sym::generate::Options { manifold_derivatives: true, ..Default::default() };
    let eqs = tree.derive_contacts(&set, &options).expect("derived").equations().clone();
    let tree_speeds = tree.derive(Form::Recursive, &Default::default()).unwrap().equations().speeds.clone();
    let order: Vec<usize> = eqs.speeds.iter().map(|s| tree_speeds.iter().position(|t| t == s).unwrap()).collect();
    let (n, p, m) = (order.len(), eqs.n_independent, set.rows());
    let mut worst: Vec<(&'static str, f64)> = vec![];
    let states = f["states"].as_array().unwrap();
    assert!(states.len() >= 20, "{label}: too few states");
    for (k, s) in states.iter().enumerate() {
        let (q, v, tau) = (numbers(s, "q"), numbers(s, "v"), numbers(s, "tau"));
        let u: Vec<f64> = order.iter().map(|&i| v[i]).collect();
        let state = kane_tests::State { q, u, a: vec![0.0; n], w: tau };
        let got = kane_tests::output(&eqs, "manifold_derivatives", &|x| state.value(x));
        let reference = manifold_reference(s, &order, p, m);
        let condition = s["kkt_condition"].as_f64().unwrap();
        let per_condition = if f["derivatives"] == "differentiated KKT" { KKT_ROUNDING } else { 4.0 * f64::EPSILON };
        let bound = 1e-10f64.max(per_condition * condition);
        let names = ["du_dq", "du_du", "du_dw", "dforce_dq", "dforce_du", "dforce_dw"];
        let mut at = 0;
        for (b, (name, expected)) in names.iter().zip(reference).enumerate() {
            let e = relative(&got[at..at + expected.len()], &expected);
            at += expected.len();
            assert!(e <= bound, "{label}, state {k}: {name} off by {e:e} (bound {bound:e})");
            match worst.get_mut(b) {
                Some((_, w)) => *w = w.max(e),
                None => worst.push((name, e)),
            }
        }
        assert_eq!(at, got.len(), "{label}: the blocks fill manifold_derivatives");
    }
    worst
}

/// Pinocchio's derivatives of state `s` along kane's directions (module doc of the test), as
/// `manifold_derivatives` lays them out: rows in the module's order of speeds (`order[i]`: the
/// tree speed at `i`), `p` independent directions, `m` constraint rows.
fn manifold_reference(s: &Value, order: &[usize], p: usize, m: usize) -> Vec<Vec<f64>> {
    use nalgebra::{DMatrix, DVector};
    let n = order.len();
    let matrix = |key: &str, rows: usize| DMatrix::from_row_slice(rows, n, &numbers(s, key));
    let (jac, vq) = (matrix("jac", m), matrix("vq", m));
    let jd = DMatrix::from_fn(m, m, |r, c| jac[(r, order[p + c])]).lu();
    // δ: unit independent speed k, the dependent ones as J δ = 0 makes them; δv: J δv = -vq δ.
    let followed = |rhs: DVector<f64>, k: Option<usize>| -> DVector<f64> {
        let dependent = jd.solve(&(-rhs)).expect("J_D is regular");
        let mut x = DVector::zeros(n);
        if let Some(k) = k {
            x[order[k]] = 1.0;
        }
        (0..m).for_each(|r| x[order[p + r]] = dependent[r]);
        x
    };
    let deltas: Vec<DVector<f64>> = (0..p).map(|k| followed(jac.column(order[k]).into_owned(), Some(k))).collect();
    let rates: Vec<DVector<f64>> = deltas.iter().map(|d| followed(&vq * d, None)).collect();
    let blocks = |by_q: &str, by_v: &str, by_tau: &str, rows: usize, reorder: bool| -> [Vec<f64>; 3] {
        let (dq, dv, dtau) = (matrix(by_q, rows), matrix(by_v, rows), matrix(by_tau, rows));
        let row = |i: usize| if reorder { order[i] } else { i };
        let position: Vec<DVector<f64>> = deltas.iter().zip(&rates).map(|(d, r)| &dq * d + &dv * r).collect();
        let speed: Vec<DVector<f64>> = deltas.iter().map(|d| &dv * d).collect();
        let laid = |cols: &[DVector<f64>]| (0..rows).flat_map(|i| cols.iter().map(move |c| c[row(i)])).collect();
        let inputs = (0..rows).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| dtau[(row(i), j)]).collect();
        [laid(&position), laid(&speed), inputs]
    };
    let [uq, uu, uw] = blocks("ddq_dq", "ddq_dv", "ddq_dtau", n, true);
    // The forces as `contact_forces` lays them out (a revolute closure's two moments too).
    let forces = numbers(s, "dlambda_dtau").len() / n;
    let [fq, fu, fw] = blocks("dlambda_dq", "dlambda_dv", "dlambda_dtau", forces, false);
    vec![uq, uu, uw, fq, fu, fw]
}
