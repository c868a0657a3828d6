//! Scenes: fixing parameters and dropping inputs gives the same motion as the general model
//! with those values, with fewer arguments and fewer operations.

use kane_codegen::{Accelerations, Equations, VarKind};
use kane_sym::generate::{Options, derive_and_emit};
use kane_sym::{Inversion, Scene, kane::derive, lower, models};

fn equations(scene: &Scene) -> Equations {
    let s = scene.apply(&models::pendulum_cart(2).unwrap()).unwrap();
    let eqs = derive(&s).unwrap();
    let sol = eqs.solve(Inversion::Symbolic).unwrap();
    lower(&eqs, &sol).unwrap()
}

fn u_dot(eqs: &Equations, q: &[f64], u: &[f64], params: &[(&str, f64)], inputs: &[(&str, f64)]) -> Vec<f64> {
    let Accelerations::Explicit(roots) = &eqs.u_dot else { panic!("closed form expected") };
    let value = |v: kane_codegen::Var| match v.kind {
        VarKind::Coordinate => q[v.index],
        VarKind::Speed => u[v.index],
        VarKind::Parameter => params.iter().find(|(n, _)| *n == eqs.parameters[v.index]).unwrap().1,
        VarKind::Input => inputs.iter().find(|(n, _)| *n == eqs.inputs[v.index]).unwrap().1,
        _ => 0.0,
    };
    eqs.graph.eval(roots, &value)
}

#[test]
fn fixed_parameters_and_absent_inputs_change_nothing_but_the_arguments() {
    let scene = || -> kane_sym::Result<Scene> {
        // The same values as integers, fractions, decimal strings and f64s.
        Ok(Scene::new()
            .fix("m0", 2)?
            .fix("m1", (1, 2))?
            .fix("m2", "0.75")?
            .fix("l1", 1)?
            .fix("l2", 1.5)?
            .fix("g", 9.81)?
            .without_input("F"))
    };
    let scene = scene().unwrap();
    let general = equations(&Scene::new());
    let fixed = equations(&scene);
    assert!(fixed.parameters.is_empty() && fixed.inputs.is_empty(), "{:?} {:?}", fixed.parameters, fixed.inputs);
    let params = [("m0", 2.0), ("m1", 0.5), ("m2", 0.75), ("l1", 1.0), ("l2", 1.5), ("g", 9.81)];
    for k in 0..20 {
        let x = k as f64 * 0.37;
        let (q, u) = ([x.sin(), 1.0 + x, 2.0 - x], [0.3 * x.cos(), -0.4, x * 0.1]);
        let a = u_dot(&general, &q, &u, &params, &[("F", 0.0)]);
        let b = u_dot(&fixed, &q, &u, &[], &[]);
        for i in 0..3 {
            // The same expressions up to literal folding: a few ulps of O(10) values.
            assert!((a[i] - b[i]).abs() <= 1e-13 * a[i].abs().max(1.0), "u{i}': {} vs {}", a[i], b[i]);
        }
    }
}

#[test]
fn a_scene_names_what_does_not_exist() {
    let s = models::pendulum_cart(1).unwrap();
    assert!(
        Scene::new().fix("mass", 1).unwrap().apply(&s).unwrap_err().to_string().contains("`mass` is not a parameter")
    );
    // Values that are not finite exact numbers are refused when they are given.
    for err in [Scene::new().fix("g", f64::NAN), Scene::new().fix("g", "9,81"), Scene::new().fix("g", (1, 0))] {
        let err = err.unwrap_err();
        assert!(matches!(&err, kane_sym::KaneError::BadValue { name, .. } if name == "g"), "{err}");
    }
    assert!(matches!(Scene::new().fix("2g", 1).unwrap_err(), kane_sym::KaneError::BadName { .. }));
    assert!(Scene::new().without_input("G").apply(&s).unwrap_err().to_string().contains("`G` is not an input"));
}

#[test]
fn scenes_cost_less() {
    let mut scene = Scene::new().fix("g", (981, 100)).unwrap().without_input("F");
    for i in 0..=5 {
        scene = scene.fix(&format!("m{i}"), 1).unwrap();
    }
    for i in 1..=5 {
        scene = scene.fix(&format!("l{i}"), 1).unwrap();
    }
    let system = models::pendulum_cart(5).unwrap();
    let full = derive_and_emit(&system, &Options::default()).unwrap();
    let lean = derive_and_emit(&system, &Options { scene, constraint_forces: false, ..Options::default() }).unwrap();
    let ops =
        |g: &kane_sym::generate::Generated| g.counts.iter().find(|(n, _)| n.starts_with("u_dot")).unwrap().1.total();
    eprintln!(
        "pendulum_cart_5: u_dot ops {} -> {}, derive {:.1} ms -> {:.1} ms",
        ops(&full),
        ops(&lean),
        1e3 * full.derive_seconds,
        1e3 * lean.derive_seconds
    );
    assert!(ops(&lean) < ops(&full));
    assert!(!lean.source.contains("pub fn constraint_forces"));
}
