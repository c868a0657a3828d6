//! Names an engineer picks never clash with the generated code, and a generated module is
//! quiet and minimal where a user includes it.
//!
//! A two-mass oscillator whose every name collides with something: coordinates `q` and `type`
//! (an argument and a keyword), speeds `u` and `self`, parameters `k1` and `K1` (a temporary's
//! old name, and one differing only in case), `w`, `p`, `out`, `rhs`, `shift`, `NQ`, `Ok` and
//! `Model` (arguments, module items, prelude constructors), input `t_matrix`. It goes through
//! the public `Generator` (one derivation, f64 and f32 files), then the f64 module is compiled
//! with `rustc -D warnings` into a binary that calls only `u_dot` and `q_dot`, and run. Its
//! `u'` is compared with Newton's second law written by hand.

use kane_sym::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;

fn nasty() -> kane_sym::Result<System> {
    let mut s = System::new("nasty")?;
    let (x1, x2) = (s.coordinate("q")?, s.coordinate("type")?);
    let (v1, v2) = (s.speed("u")?, s.speed("self")?);
    s.kinematic(&x1, v1.clone())?;
    s.kinematic(&x2, v2.clone())?;
    let [k1, big_k1, w, m1, m2, rhs, shift, nq, ok, model] =
        ["k1", "K1", "w", "p", "out", "rhs", "shift", "NQ", "Ok", "Model"]
            .map(|n| s.parameter(n).expect("a valid name"));
    let push = s.input("t_matrix")?;
    let n = s.inertial_frame();
    let ex = Vector::unit(n, Axis::X);
    let p1 = s.point_at("P1", s.origin(), ex.clone() * &x1)?;
    let p2 = s.point_at("P2", s.origin(), ex.clone() * &x2)?;
    s.particle("first", p1, m1)?;
    s.particle("second", p2, m2)?;
    let stretch = &x2 - &x1;
    // First mass: spring k1 to the wall, damper w, coupling spring rhs, a push; second mass:
    // spring K1, the coupling, constant forces NQ and shift, a damper Ok * Model.
    s.force(p1, ex.clone() * &(&push - &(&k1 * &x1) - &(&w * &v1) + &(&rhs * &stretch)))?;
    s.force(p2, ex * &(-(&big_k1 * &x2) - &(&rhs * &stretch) + &nq + &shift - &(&(&ok * &model) * &v2)))?;
    Ok(s)
}

/// `[q, type]`, `[u, self]`, parameters in declaration order, the input.
const Q: [f64; 2] = [0.3, -0.7];
const U: [f64; 2] = [1.1, -0.4];
const P: [f64; 10] = [2.0, 3.0, 0.5, 1.5, 0.75, 0.9, 0.2, 0.1, 0.6, 1.7];
const W: [f64; 1] = [0.25];

/// Newton's second law for each mass, by hand.
fn by_hand() -> [f64; 2] {
    let [k1, big_k1, w, m1, m2, rhs, shift, nq, ok, model] = P;
    let stretch = Q[1] - Q[0];
    [
        (W[0] - k1 * Q[0] - w * U[0] + rhs * stretch) / m1,
        (-big_k1 * Q[1] - rhs * stretch + nq + shift - ok * model * U[1]) / m2,
    ]
}

fn scratch() -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kane-names-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const MAIN: &str = r#"
mod nasty {
    include!("nasty.rs");
}

fn main() {
    let (q, u, p, w) = (QQ, UU, PP, WW);
    let mut u_dot = [0.0; nasty::NU];
    nasty::u_dot(0.0, &q, &u, &p, &w, &mut u_dot).unwrap();
    println!("{:e} {:e}", u_dot[0], u_dot[1]);
    // A non-finite result is an error that says what, and `out` keeps what it held.
    let mut held = [7.0; nasty::NQ];
    let err = nasty::q_dot(0.0, &q, &[f64::NAN, 0.0], &p, &w, &mut held).unwrap_err();
    println!("{err}");
    println!("{:?}", held);
}
"#;

fn compile_and_run(dir: &Path) -> String {
    let main = MAIN
        .replace("QQ", &format!("{Q:?}"))
        .replace("UU", &format!("{U:?}"))
        .replace("PP", &format!("{P:?}"))
        .replace("WW", &format!("{W:?}"));
    std::fs::write(dir.join("main.rs"), main).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let exe = dir.join("nasty_main");
    let out = Command::new(rustc)
        .args(["--edition", "2024", "-D", "warnings", "-O", "-o"])
        .arg(&exe)
        .arg(dir.join("main.rs"))
        .output()
        .expect("rustc runs");
    assert!(
        out.status.success(),
        "the generated module does not compile quietly:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let run = Command::new(&exe).output().expect("the program runs");
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    String::from_utf8(run.stdout).unwrap()
}

#[test]
fn clashing_names_compile_quietly_and_compute_newtons_law() {
    let dir = scratch();
    let mut f64_code = Config::new();
    f64_code.math(MathBackend::Std);
    let mut f32_code = Config::new();
    f32_code.math(MathBackend::Std).precision(Precision::F32);
    let written = Generator::new()
        .system(nasty().unwrap())
        .codegen(f64_code)
        .variant("f32", f32_code)
        .out_dir(&dir)
        .generate()
        .unwrap();
    let files: Vec<String> =
        written.iter().map(|g| g.path.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(files, ["nasty.rs", "nasty_f32.rs"]);
    let source = &written[0].source;
    // Unconstrained: no constraint functions at all.
    for absent in [
        "fn constraint_forces",
        "fn constraint_matrix",
        "fn residual_position",
        "fn residual_velocity",
        "fn position_jacobian",
    ] {
        assert!(!source.contains(absent), "{absent} emitted for a model without constraints");
    }
    // The renamed locals, and the user's names kept where people read them.
    assert!(
        source.contains("let r#type = q[1];")
            && source.contains("let self_ = u[1];")
            && source.contains("let k1 = p[0];")
    );
    let parameters = source.split("pub const PARAMETERS: [&str; NP] = [").nth(1).unwrap().split("];").next().unwrap();
    let parameters: String = parameters.chars().filter(|c| !c.is_whitespace()).collect();
    assert_eq!(parameters, r#""k1","K1","w","p","out","rhs","shift","NQ","Ok","Model","#);
    assert!(written[1].source.contains("f32"), "the f32 variant is f32 code");

    let stdout = compile_and_run(&dir);
    let mut lines = stdout.lines();
    let got: Vec<f64> = lines.next().unwrap().split(' ').map(|v| v.parse().unwrap()).collect();
    let want = by_hand();
    for i in 0..2 {
        // A dozen rounded operations on O(1) values: 1e-14 relative is ~50 ulps of room.
        assert!(
            (got[i] - want[i]).abs() <= 1e-14 * want[i].abs().max(1.0),
            "u'[{i}] = {} by kane, {} by hand",
            got[i],
            want[i]
        );
    }
    assert!(lines.next().unwrap().contains("q_dot[0] is not finite"), "{stdout}");
    assert_eq!(lines.next().unwrap(), "[7.0, 7.0]", "out was written although the call failed");
    let _ = std::fs::remove_dir_all(&dir);
}
