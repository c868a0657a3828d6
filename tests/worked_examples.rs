//! The worked examples' contracts: each binary runs and prints what it promises (JSON on
//! stdout, plots beside it). The `kane` command's are in tests/commands.rs (kane-cli).

use serde_json::Value;
use std::process::{Command, Output};

/// Run a worked example's binary with `args`.
fn run(bin: &str, args: &[&str], _stdin: &str) -> Output {
    Command::new(bin).args(args).output().unwrap()
}

#[test]
fn whipple_benchmark_prints_the_published_form() {
    let out = run(env!("CARGO_BIN_EXE_whipple-benchmark"), &[], "");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("stdout is pure JSON");
    for key in ["M", "C1", "K0", "K2"] {
        let m = v[key].as_array().unwrap_or_else(|| panic!("{key} is a matrix"));
        assert!(
            m.len() == 2
                && m.iter().all(|r| r.as_array().is_some_and(|r| r.len() == 2 && r.iter().all(|x| x.is_f64()))),
            "{key}: {m:?}"
        );
    }
    // The values themselves are checked against the paper in tests/bicycle_benchmark.rs.
    assert!(v["v_weave"].as_f64().unwrap() < v["v_capsize"].as_f64().unwrap());
    let eig = v["eigenvalues"].as_array().unwrap();
    assert_eq!(eig.len(), 21);
    for (k, e) in eig.iter().enumerate() {
        assert_eq!(e["v"].as_f64().unwrap(), 0.5 * k as f64);
        assert_eq!(e["re"].as_array().unwrap().len(), 4);
        assert_eq!(e["im"].as_array().unwrap().len(), 4);
    }
    let bad = run(env!("CARGO_BIN_EXE_whipple-benchmark"), &["--bogus"], "");
    assert!(!bad.status.success() && bad.stdout.is_empty());
}

#[test]
fn cart_pole_lqr_recovers_the_upright() {
    let dir = std::env::temp_dir().join(format!("kane-lqr-{}", std::process::id()));
    let out = run(env!("CARGO_BIN_EXE_cart-pole-lqr"), &["--out", dir.to_str().unwrap()], "");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    // From 0.4 rad off upright, the closed loop (discrete poles inside radius ~0.99 at 100 Hz,
    // time constants below ~1 s) is within 1e-3 rad of upright over the last second of 8 s.
    assert!(v["closed_loop_spectral_radius"].as_f64().unwrap() < 1.0);
    assert!((v["initial_angle_error"].as_f64().unwrap() - 0.4).abs() < 1e-12);
    assert!(v["final_second_max_angle_error"].as_f64().unwrap() < 1e-3, "{v}");
    assert!(dir.join("cart_pole_lqr.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn panda_ilqr_reaches_the_target_under_its_torque_limits() {
    let dir = std::env::temp_dir().join(format!("kane-ilqr-{}", std::process::id()));
    let args = ["--out", dir.to_str().unwrap(), "--iterations", "12"];
    let out = run(env!("CARGO_BIN_EXE_panda-ilqr"), &args, "");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let costs = |key: &str| -> Vec<f64> { v[key].as_array().unwrap().iter().map(|c| c.as_f64().unwrap()).collect() };
    for key in ["cost_per_iteration_f64", "cost_per_iteration_f32"] {
        let c = costs(key);
        // Every accepted iterate lowers the cost (the line search takes no other); from the
        // gravity-compensated start (1.66 rad from the target: a terminal cost of 1.4e3) the
        // iterations bring it below 1 % of that (to 0.07 in eight), which wrong Jacobians (a
        // sign, a transposed block) do not: their steps fail the line search or stall.
        assert!(c.windows(2).all(|w| w[1] < w[0]), "{key}: {c:?}");
        assert!(c.last().unwrap() < &(1e-2 * c[0]), "{key}: {c:?}");
    }
    // The f32 Jacobians plan the same motion: the costs agree to 1 % (an f32 Jacobian is good
    // to ~1e-4, examples/embedded-f32; the optimum is the f64 plant's either way, only the
    // steps towards it differ). Measured: 3e-11 relative.
    let (c64, c32) =
        (*costs("cost_per_iteration_f64").last().unwrap(), *costs("cost_per_iteration_f32").last().unwrap());
    assert!((c64 - c32).abs() < 1e-2 * c64, "f64 {c64} vs f32 {c32}");
    // The limits bind (the motion is fast enough) and are kept.
    assert!((v["peak_torque_over_limit"].as_f64().unwrap() - 1.0).abs() < 1e-12, "{v}");
    assert!(dir.join("panda_ilqr_cost.svg").exists() && dir.join("panda_ilqr_motion.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// The binaries of the old command names are aliases of the `kane` subcommands: the same
/// parser, the same output.
#[test]
fn the_old_command_names_run_the_kane_subcommands() {
    let list = run(env!("CARGO_BIN_EXE_kane-eval"), &["--list"], "");
    assert!(list.status.success(), "{}", String::from_utf8_lossy(&list.stderr));
    assert!(String::from_utf8_lossy(&list.stdout).lines().any(|m| m == "paper_ex3"));
    for (bin, sub) in [
        (env!("CARGO_BIN_EXE_kane-derive"), "derive"),
        (env!("CARGO_BIN_EXE_kane-sim"), "sim"),
        (env!("CARGO_BIN_EXE_work-precision"), "work-precision"),
        (env!("CARGO_BIN_EXE_drift"), "drift"),
        (env!("CARGO_BIN_EXE_paper"), "paper"),
    ] {
        let help = run(bin, &["--help"], "");
        let text = String::from_utf8_lossy(&help.stdout);
        assert!(help.status.success() && text.contains(&format!("Usage: kane {sub}")), "{bin}: {text}");
    }
    let bad = run(env!("CARGO_BIN_EXE_kane-sim"), &["--bogus"], "");
    assert_eq!(bad.status.code(), Some(2), "{}", String::from_utf8_lossy(&bad.stderr));
}

#[test]
fn solo12_drop_lands_stands_and_trots_with_the_feet_pushing() {
    let dir = std::env::temp_dir().join(format!("kane-solo12-drop-{}", std::process::id()));
    let out = run(env!("CARGO_BIN_EXE_solo12-drop"), &["--out", dir.to_str().unwrap()], "");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // The landing is the first event, on all four feet together; each trot step lifts a pair.
    let first = stderr.lines().find(|l| l.starts_with("t = ")).unwrap_or_default();
    assert!(first.contains("flight -> four_feet"), "{stderr}");
    assert!(stderr.contains("-> diagonal_fr_hl") && stderr.contains("-> diagonal "), "{stderr}");
    for plot in ["base_height.svg", "normal_forces.svg", "energy.svg"] {
        assert!(std::fs::metadata(dir.join(plot)).is_ok_and(|m| m.len() > 1000), "{plot}");
    }
    let csv = std::fs::read_to_string(dir.join("solo12_drop.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().skip(1).map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 2001);
    // No foot pulls the ground (to the CSV's 1e-5 N), and the robot ends standing on four feet.
    for r in &rows {
        assert!(r[3..7].iter().all(|f| f.parse::<f64>().unwrap() >= 0.0), "{r:?}");
    }
    assert_eq!(rows.last().unwrap()[1], "four_feet");
    std::fs::remove_dir_all(&dir).unwrap();
}
