//! The `kane` command's contracts: `kane derive` (concurrent runs wait for Symbolica's
//! allowance and agree byte for byte), `kane eval` and `kane sim` (JSON in, JSON out, errors on
//! stderr only), `kane paper` (the README's main job), the exit codes, `--help` and the
//! completions, and no progress on a stderr that is not a terminal.

use serde_json::Value;
use std::io::Write;
use std::process::{Command, Output, Stdio};

/// The `kane` binary.
const KANE: &str = env!("CARGO_BIN_EXE_kane");

/// `kane <subcommand>`, to be given its arguments.
fn kane(subcommand: &str) -> Command {
    let mut command = Command::new(KANE);
    command.arg(subcommand);
    command
}

/// Run `kane <subcommand>` with `args`, feeding `stdin`.
fn run(subcommand: &str, args: &[&str], stdin: &str) -> Output {
    let mut child = kane(subcommand)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The command may exit before reading stdin (an unknown model): a broken pipe is fine.
    let _ = child.stdin.take().unwrap().write_all(stdin.as_bytes());
    child.wait_with_output().unwrap()
}

fn eval(args: &[&str], stdin: &str) -> Output {
    run("eval", args, stdin)
}

fn sim(args: &[&str], stdin: &str) -> Output {
    run("sim", args, stdin)
}

const EX3_CASE: &str = r#"{"cases":[{"t":0.0,"q":{"x":1.2,"y":0.5},"u":{"u1":0.3,"u2":-0.21},"params":{"m":1.0,"K":2.0,"a":1.0,"b":2.0,"c":1.0,"x0":0.5}}]}"#;

#[test]
fn two_derivations_at_once_both_succeed_identically() {
    let dir = std::env::temp_dir().join(format!("kane-derive-test-{}", std::process::id()));
    let spawn = |k: usize| {
        let out = dir.join(format!("run{k}"));
        kane("derive")
            .args(["paper_ex1", "--out"])
            .arg(&out)
            .arg("--report")
            .arg(out.join("report.json"))
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(0), spawn(1));
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success(), "first run: {}", String::from_utf8_lossy(&a.stderr));
    assert!(b.status.success(), "second run: {}", String::from_utf8_lossy(&b.stderr));
    let src0 = std::fs::read_to_string(dir.join("run0/paper_ex1.rs")).unwrap();
    let src1 = std::fs::read_to_string(dir.join("run1/paper_ex1.rs")).unwrap();
    assert_eq!(src0, src1);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run0/report.json")).unwrap()).unwrap();
    assert!(report["derive_seconds"].as_f64().unwrap() >= 0.0);
    assert!(report["op_counts"]["u_dot"]["total"].as_u64().unwrap() > 0);
    assert!(report["total_seconds"].as_f64().unwrap() >= report["derive_seconds"].as_f64().unwrap());
    // A process that ran Symbolica holds at least a megabyte.
    assert!(report["peak_memory_bytes"].as_u64().unwrap() > 1 << 20);
    std::fs::remove_dir_all(&dir).ok();
}

/// Six derivations at once on every path that reaches Symbolica (a zoo model, a URDF robot in
/// the dense form, the same robot in the recursive form), two of each, each pair under
/// different `TMPDIR`, `USER` and `HOME`: Symbolica's rule is one process per user on the
/// machine, whatever those say, and kane's lock must cover exactly that. Every process finishes
/// (none aborts with Symbolica's "another restricted thread"), those that waited said so once
/// on stderr, and each pair's modules agree byte for byte.
#[test]
fn derivations_on_every_path_at_once_all_finish_identically() {
    let dir = std::env::temp_dir().join(format!("kane-derive-mix-{}", std::process::id()));
    // Each takes a tenth of a second or more, so the six overlap and most must wait.
    let urdf = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let paths: [(&str, Vec<&str>); 3] = [
        ("zoo", vec!["four_bar"]),
        ("dense", vec!["--urdf", &urdf, "--outputs", "u_dot"]),
        ("recursive", vec!["--urdf", &urdf, "--recursive"]),
    ];
    let mut children = vec![];
    for (path, args) in &paths {
        for k in 0..2 {
            let out = dir.join(format!("{path}{k}"));
            let home = dir.join(format!("home-{path}{k}"));
            std::fs::create_dir_all(&home).unwrap();
            let child = kane("derive")
                .args(args)
                .arg("--out")
                .arg(&out)
                .env("TMPDIR", &home)
                .env("HOME", &home)
                .env("USER", format!("someone{k}"))
                .env("LOGNAME", format!("someone{k}"))
                .stdout(Stdio::piped())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap();
            children.push((format!("{path}{k}"), out, child));
        }
    }
    let (mut modules, mut waited) = (std::collections::BTreeMap::new(), 0);
    for (name, out, child) in children {
        let done = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&done.stderr);
        assert!(done.status.success(), "{name} failed ({:?}): {stderr}", done.status);
        let says = stderr.matches("waiting for another kane process").count();
        assert!(says <= 1, "{name} said it waits {says} times: {stderr}");
        waited += says;
        let file = std::fs::read_dir(&out).unwrap().next().expect("a module").unwrap().path();
        modules.entry(name[..name.len() - 1].to_string()).or_insert_with(Vec::new).push(std::fs::read(file).unwrap());
    }
    for (path, sources) in &modules {
        assert_eq!(sources.len(), 2);
        assert!(sources[0] == sources[1], "the two {path} runs emitted different modules");
    }
    // The runs did overlap: the test is not passing on processes that ran one after another.
    assert!(waited >= 1, "no process had to wait");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn eval_returns_every_speed_and_constraint_force() {
    let out = eval(&["paper_ex3"], EX3_CASE);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("stdout is pure JSON (no Symbolica notice)");
    let c = &v["cases"][0];
    for k in ["u1", "u2"] {
        assert!(c["u_dot"][k].is_f64() && c["constraint_forces"][k].is_f64(), "{c}");
    }
    assert!(c["q_dot"]["x"].is_f64() && c["q_dot"]["y"].is_f64());
}

#[test]
fn eval_fills_omitted_dependent_speeds_from_the_constraint() {
    let (x, y, u1) = (1.2f64, 0.5f64, 0.3f64);
    let u2 = -(x - 0.5) / (2.0 * y) * u1;
    let omitted = EX3_CASE.replace(r#","u2":-0.21"#, "");
    let part = eval(&["paper_ex3"], &omitted);
    assert!(part.status.success(), "{}", String::from_utf8_lossy(&part.stderr));
    let with_u2 = eval(&["paper_ex3"], &EX3_CASE.replace("-0.21", &format!("{u2:?}")));
    assert_eq!(part.stdout, with_u2.stdout);
    let off_constraint = eval(&["paper_ex3"], &EX3_CASE.replace("-0.21", "0.9"));
    assert_ne!(part.stdout, off_constraint.stdout, "the state matters: u2 is not simply ignored");
}

#[test]
fn eval_list_and_describe() {
    let out = eval(&["--list"], "");
    let listed = String::from_utf8(out.stdout).unwrap();
    let expected: String = xtask::RUNTIME_MODELS.iter().map(|m| format!("{m}\n")).collect();
    assert_eq!(listed, expected);
    let d: serde_json::Value = serde_json::from_slice(&eval(&["--describe", "paper_ex2"], "").stdout).unwrap();
    assert_eq!(d["u_dependent"], serde_json::json!(["u3"]));
    assert_eq!(d["inputs"], serde_json::json!(["F_x", "F_y", "F_z", "alpha", "alpha_dot"]));
}

#[test]
fn eval_time_reports_ns_per_call() {
    let out = eval(&["--time", "10000", "paper_ex3"], EX3_CASE);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["ns_per_call"].as_f64().unwrap() > 0.0);
    assert_eq!(v["iterations"], 10000);
}

#[test]
fn eval_errors_go_to_stderr_with_nothing_on_stdout() {
    let bad: &[(&[&str], &str, &str)] = &[
        (&["no_such_model"], EX3_CASE, "unknown model `no_such_model`"),
        (&["paper_ex3"], &EX3_CASE.replace(r#""y":0.5"#, r#""z":0.5"#), "unknown name `z` in `q`"),
        (&["paper_ex3"], &EX3_CASE.replace(r#","K":2.0"#, ""), "missing `params.K`"),
        (&["paper_ex3"], &EX3_CASE.replace("1.2", "\"NaN\""), "`q.x` must be a number"),
        (&["paper_ex3"], &EX3_CASE.replace("1.2", "1e999"), "malformed JSON"),
        (&["paper_ex3"], "{\"cases\": [", "malformed JSON"),
        (&["paper_ex3"], &EX3_CASE.replace("0.5}", "0.0}").replace(r#""y":0.5"#, r#""y":0.0"#), "not finite"),
    ];
    for (args, input, msg) in bad {
        let out = eval(args, input);
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(out.stdout.is_empty(), "{args:?}: stdout must be empty, got {}", String::from_utf8_lossy(&out.stdout));
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{args:?}: stderr `{err}` lacks `{msg}`");
    }
}

const SLEIGH_START: &str =
    r#"{"t0":0,"t_end":3,"q":{"x":0,"y":0,"theta":1.2},"u":{"u1":0.0725,"u3":2.0},"params":{"m":1.5,"I":0.4,"a":0.3}}"#;

#[test]
fn sim_passes_the_sleighs_toggle_position_and_fills_dependent_speeds() {
    let out = sim(&["chaplygin_sleigh", "--method", "dopri5", "--rtol", "1e-10", "--samples", "31"], SLEIGH_START);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let u2_0 = v["u"]["u2"][0].as_f64().unwrap();
    assert!((u2_0 - 1.2f64.tan() * 0.0725).abs() < 1e-15, "u2 filled from u2 = tan(theta) u1: {u2_0}");
    let theta_end = v["q"]["theta"].as_array().unwrap().last().unwrap().as_f64().unwrap();
    assert!(theta_end > std::f64::consts::FRAC_PI_2, "passed 90 degrees: {theta_end}");
    assert_eq!(v["t"].as_array().unwrap().len(), 31);
    assert!(v["rhs_calls"].as_u64().unwrap() > 0 && v["wall_seconds"].as_f64().unwrap() >= 0.0);
}

#[test]
fn sim_projection_holds_the_four_bar_and_reports_energy() {
    let start = r#"{"t0":0,"t_end":20,"q":{"q1":0.8,"q2":0.3,"q3":1.4},"u":{"u1":1.0},"params":{"la":1,"lb":2.2,"lc":1.8,"ln":2.5,"m1":1,"m2":1,"g":9.81}}"#;
    // The start is off the loop closure on purpose (q2, q3 guessed): projection puts it on.
    let out = sim(
        &[
            "four_bar",
            "--method",
            "dopri5",
            "--rtol",
            "1e-6",
            "--atol",
            "1e-8",
            "--stabilize",
            "projection",
            "--samples",
            "11",
        ],
        start,
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v["projections"].as_u64().unwrap() > 0);
    let total = v["energy"]["total"].as_array().unwrap();
    assert_eq!(total.len(), 11);
    // After the first step the state is on the constraints; loop closure is then held to the
    // projection's stopping rule plus one step of integration error (rtol 1e-6).
    for r in v["residual_position"].as_array().unwrap().iter().skip(1) {
        for x in r.as_array().unwrap() {
            assert!(x.as_f64().unwrap().abs() < 1e-5, "loop closure residual {x}");
        }
    }
}

/// Baumgarte's stabilization pulls the same off-closure start (residual 0.41) onto the loop
/// closure by itself, at the rate its gains set (10/s by default: e^-20 of the start within
/// the first sample interval of 2 s), and then holds it at the local-error level of rtol 1e-6
/// (bound 1e-5, as for projection), through the partition switches.
#[test]
fn sim_baumgarte_pulls_the_four_bar_onto_its_loop_closure() {
    let start = r#"{"t0":0,"t_end":20,"q":{"q1":0.8,"q2":0.3,"q3":1.4},"u":{"u1":1.0},"params":{"la":1,"lb":2.2,"lc":1.8,"ln":2.5,"m1":1,"m2":1,"g":9.81}}"#;
    let out = sim(
        &[
            "four_bar",
            "--method",
            "dopri5",
            "--rtol",
            "1e-6",
            "--atol",
            "1e-8",
            "--stabilize",
            "baumgarte",
            "--samples",
            "11",
        ],
        start,
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rp = v["residual_position"].as_array().unwrap();
    assert!(rp[0].as_array().unwrap().iter().any(|x| x.as_f64().unwrap().abs() > 0.1), "the start is off the closure");
    for r in rp.iter().skip(1).chain(v["residual_velocity"].as_array().unwrap().iter().skip(1)) {
        for x in r.as_array().unwrap() {
            assert!(x.as_f64().unwrap().abs() < 1e-5, "residual {x}");
        }
    }
}

#[test]
fn sim_errors_name_the_problem() {
    let cases: &[(&[&str], &str, &str)] = &[
        (&["chaplygin_sleigh"], SLEIGH_START, "required arguments were not provided: --method <METHOD>"),
        (&["chaplygin_sleigh", "--method", "euler"], SLEIGH_START, "invalid value 'euler' for '--method <METHOD>'"),
        (&["chaplygin_sleigh", "--method", "rk4"], SLEIGH_START, "needs --dt"),
        (&["chaplygin_sleigh", "--method", "dopri5"], &SLEIGH_START.replace(r#""t_end":3,"#, ""), "missing `t_end`"),
        (
            &["chaplygin_sleigh", "--method", "dopri5", "--stabilize", "baumgarte", "--alpha", "-3"],
            SLEIGH_START,
            "'--alpha <ALPHA>': needs a positive number, got `-3`",
        ),
        (
            &["chaplygin_sleigh", "--method", "dopri5", "--stabilize", "yes"],
            SLEIGH_START,
            "invalid value 'yes' for '--stabilize <STABILIZE>'",
        ),
        (&["chaplygin_sleigh", "--method", "dopri5", "--rtol", "-1"], SLEIGH_START, "positive number"),
        (
            &["paper_ex3", "--method", "dopri5"],
            r#"{"t0":0,"t_end":1,"q":{"x":0.5,"y":0.0},"u":{"u1":0.3},"params":{"m":1,"K":2,"a":1,"b":2,"c":1,"x0":0.5}}"#,
            "not finite",
        ),
    ];
    for (args, input, msg) in cases {
        let out = sim(args, input);
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(out.stdout.is_empty(), "{args:?}: stdout must be empty");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(msg), "{args:?}: stderr `{err}` lacks `{msg}`");
    }
}

/// The README's main command: the paper end to end (derive, simulate, plot, compare).
#[test]
fn the_main_job_runs_end_to_end() {
    let dir = std::env::temp_dir().join(format!("kane-paper-test-{}", std::process::id()));
    let out = kane("paper").arg("--out").arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report = std::fs::read_to_string(dir.join("ex3_report.txt")).unwrap();
    assert!(report.contains("Eq.123 - Eq.139"), "{report}");
    for f in [
        "ex3_coordinates.svg",
        "ex3_speeds.svg",
        "ex3_constraint_forces.svg",
        "paper_ex1.rs",
        "paper_ex2.rs",
        "paper_ex3.rs",
    ] {
        assert!(dir.join(f).exists(), "{f} missing");
    }
    std::fs::remove_dir_all(&dir).ok();
}

// Failing cleanly on the environment: a closed stdout, a full disk, and sizes or steps that
// cannot be run end the commands with one line and an exit code of `kane_cli::exit`,
// never a panic or an allocation abort.

/// Run `bin` with `args` and `stdin`, its stdout being `stdout`; stdin is written and closed
/// only after the spawn, and the commands read all of it before they write anything.
fn run_to(subcommand: &str, args: &[&str], stdin: &str, stdout: Stdio) -> Output {
    let mut child =
        kane(subcommand).args(args).stdin(Stdio::piped()).stdout(stdout).stderr(Stdio::piped()).spawn().unwrap();
    child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    child.wait_with_output().unwrap()
}

/// Run `bin` with its stdout a pipe whose reader has gone: the read end is dropped before
/// stdin is written, so every write the command makes fails with `EPIPE`.
fn with_closed_stdout(subcommand: &str, args: &[&str], stdin: &str) -> Output {
    let mut child = kane(subcommand)
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    child.stdin.take().unwrap().write_all(stdin.as_bytes()).unwrap();
    child.wait_with_output().unwrap()
}

/// A status code as `ExitStatus::code` gives it.
fn exit_code(code: u8) -> Option<i32> {
    Some(i32::from(code))
}

const SIM_SLEIGH: &[&str] = &["chaplygin_sleigh", "--method", "dopri5", "--samples", "31"];

#[test]
fn a_closed_stdout_ends_the_commands_quietly_with_the_broken_pipe_code() {
    for (subcommand, args, input) in [("eval", &["paper_ex3"][..], EX3_CASE), ("sim", SIM_SLEIGH, SLEIGH_START)] {
        let out = with_closed_stdout(subcommand, args, input);
        let err = String::from_utf8_lossy(&out.stderr);
        // A panic would exit 101 with "failed printing to stdout"; a SIGPIPE death has no code.
        assert_eq!(out.status.code(), exit_code(kane_cli::exit::BROKEN_PIPE), "{subcommand}: {err}");
        assert!(err.is_empty(), "{subcommand}: nothing on stderr for a reader that left, got `{err}`");
    }
}

#[test]
fn a_full_disk_is_one_line_and_the_output_code() {
    for (subcommand, name, args, input) in [
        ("eval", "kane eval", &["paper_ex3"][..], EX3_CASE),
        ("eval", "kane eval", &["--list"][..], ""),
        ("sim", "kane sim", SIM_SLEIGH, SLEIGH_START),
        ("completions", "kane completions", &["bash"][..], ""),
    ] {
        // Every write to /dev/full fails with ENOSPC, as on a full disk.
        let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        let out = run_to(subcommand, args, input, Stdio::from(full));
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), exit_code(kane_cli::exit::OUTPUT), "{args:?}: {err}");
        assert_eq!(err, format!("{name}: writing the output: No space left on device\n"), "{args:?}");
    }
}

#[test]
fn sim_refuses_sizes_and_steps_it_cannot_run_before_running() {
    let cases: &[(&[&str], &str)] = &[
        // usize::MAX samples: refused by arithmetic, where allocating would abort the process.
        (&["--method", "dopri5", "--samples", "18446744073709551615"], "more than the bound of 1073741824"),
        // 1e8 samples of the sleigh: tens of GB of record (over 200 bytes a sample), past 1 GiB.
        (&["--method", "dopri5", "--samples", "100000000"], "--samples 100000000: recording"),
        // At t = 3 f64 resolves steps above 6.7e-16: 1e-17 would leave the state frozen.
        (&["--method", "rk4", "--dt", "1e-17"], "--dt: the RK4 step 1e-17 cannot advance time at t = 3"),
        // 3 s at 1e-9 is 3e9 steps, thirty times the bound.
        (&["--method", "rk4", "--dt", "1e-9"], "needs 3.000e9 steps from t = 0, more than the bound of 100000000"),
    ];
    for (args, msg) in cases {
        let out = sim(&[&["chaplygin_sleigh"], *args].concat(), SLEIGH_START);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), exit_code(kane_cli::exit::INPUT), "{args:?}: {err}");
        assert!(out.stdout.is_empty(), "{args:?}: stdout must be empty");
        assert!(err.contains(msg) && err.lines().count() == 1, "{args:?}: stderr `{err}` lacks `{msg}`");
    }
}

#[test]
fn usage_errors_have_their_code_and_help_lists_the_codes() {
    for (out, what) in [
        (eval(&[], ""), "kane eval with no model"),
        (eval(&["--time", "many", "paper_ex3"], EX3_CASE), "kane eval --time many"),
        (sim(&["chaplygin_sleigh", "--method", "dopri5", "--bogus"], SLEIGH_START), "kane sim --bogus"),
        (sim(&["no_such_model", "--method", "dopri5"], SLEIGH_START), "kane sim no_such_model"),
    ] {
        assert_eq!(
            out.status.code(),
            exit_code(kane_cli::exit::USAGE),
            "{what}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for (out, what) in [
        (eval(&["--help"], ""), "eval"),
        (sim(&["--help"], ""), "sim"),
        (run("derive", &["--help"], ""), "derive"),
        (run("paper", &["--help"], ""), "paper"),
        (run("--help", &[], ""), "kane"),
    ] {
        assert!(out.status.success(), "{what}");
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(help.contains("Usage: kane") && help.contains("Examples:"), "{what}: {help}");
        assert!(help.contains(kane_cli::commands::EXIT_CODES), "{what}: {help}");
    }
    // kane derive's forms: one, by a known name, and only for a robot.
    let urdf = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let mjcf = format!("{}/../tests/reference/mjcf/walker.xml", env!("CARGO_MANIFEST_DIR"));
    for (args, says) in [
        (vec!["--urdf", &urdf, "--out", "/nonexistent", "--recursive", "--form", "articulated"], "two forms"),
        (
            vec!["--urdf", &urdf, "--out", "/nonexistent", "--form", "fastest"],
            "invalid value 'fastest' for '--form <FORM>'",
        ),
        (vec!["paper_ex1", "--out", "/nonexistent", "--form", "dense"], "apply to --urdf and --mjcf robots"),
        // Contact sets: for a robot, without a form of their own to choose, outputs they have.
        (vec!["paper_ex1", "--out", "/nonexistent", "--contacts", "tool0"], "--contacts applies to --urdf and --mjcf"),
        // MJCF: what only URDF reads, and the other way round.
        (vec!["--mjcf", &mjcf, "--out", "/nonexistent", "--floating"], "--floating does not apply to --mjcf"),
        (vec!["--mjcf", &mjcf, "--out", "/nonexistent", "--mimic", "independent"], "does not apply to --mjcf"),
        (vec!["--urdf", &urdf, "--out", "/nonexistent", "--ignore-passive"], "--ignore-passive applies to --mjcf"),
        (vec!["--urdf", &urdf, "--mjcf", &mjcf, "--out", "/nonexistent"], "cannot be used with"),
        (vec!["--urdf", &urdf, "--out", "/nonexistent", "--contact-set", "held"], "give --contacts too"),
        (vec!["--urdf", &urdf, "--out", "/nonexistent", "--spare", "tool0"], "give --contacts too"),
        (vec!["--urdf", &urdf, "--out", "/nonexistent", "--actuated", "shoulder_pan_joint"], "give --contacts too"),
        (
            vec!["--urdf", &urdf, "--out", "/nonexistent", "--contacts", "tool0", "--form", "dense"],
            "do not apply with --contacts",
        ),
        (
            vec!["--urdf", &urdf, "--out", "/nonexistent", "--contacts", "tool0", "--outputs", "mass_matrix"],
            "`mass_matrix` does not apply",
        ),
    ] {
        let out = kane("derive").args(&args).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), exit_code(kane_cli::exit::USAGE), "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
    }
    // `--quiet` is accepted, after the subcommand or before it; with stderr not a terminal
    // there is no progress to silence.
    let quiet = sim(&[SIM_SLEIGH, &["--quiet"]].concat(), SLEIGH_START);
    assert!(quiet.status.success() && quiet.stderr.is_empty(), "{}", String::from_utf8_lossy(&quiet.stderr));
    let quiet = run("-q", &[&["sim"], SIM_SLEIGH].concat(), SLEIGH_START);
    assert!(quiet.status.success() && quiet.stderr.is_empty(), "{}", String::from_utf8_lossy(&quiet.stderr));
}

/// What clap refuses (an unknown subcommand or flag, a value not among a flag's) is one line
/// on stderr, `kane: ...`, exit 2 and nothing on stdout, as the commands' own usage errors.
#[test]
fn a_command_line_clap_refuses_is_one_line_and_the_usage_code() {
    for (args, says) in [
        (&["frobnicate"][..], "unrecognized subcommand 'frobnicate'"),
        (&["sim", "chaplygin_sleigh", "--method", "euler"], "invalid value 'euler' for '--method <METHOD>'"),
        (&["sim", "chaplygin_sleigh", "--method", "rk4", "--dt", "-1"], "--dt"),
        (&["eval", "paper_ex3", "--list"], "cannot be used with"),
        (&["work-precision", "no_such_scenario"], "invalid value 'no_such_scenario'"),
        (&["drift", "soon"], "needs a positive number, got `soon`"),
        (&["completions", "cmd.exe"], "invalid value 'cmd.exe'"),
    ] {
        let out = Command::new(KANE).args(args).stdin(Stdio::null()).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), exit_code(kane_cli::exit::USAGE), "{args:?}: {stderr}");
        assert!(out.stdout.is_empty(), "{args:?}: stdout must be empty");
        let signed = if args[0].starts_with('f') { "kane: ".to_string() } else { format!("kane {}: ", args[0]) };
        assert!(stderr.starts_with(&signed) && stderr.lines().count() == 1, "{args:?}: {stderr}");
        assert!(stderr.contains(says), "{args:?}: `{stderr}` lacks `{says}`");
    }
    // `kane` alone: the help, on stderr, and the usage code.
    let out = Command::new(KANE).output().unwrap();
    assert_eq!(out.status.code(), exit_code(kane_cli::exit::USAGE));
    assert!(out.stdout.is_empty() && String::from_utf8_lossy(&out.stderr).contains("Usage: kane [OPTIONS] <COMMAND>"));
}

/// `kane completions <shell>` prints a script that knows every subcommand.
#[test]
fn completions_know_every_subcommand() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let out = run("completions", &[shell], "");
        assert!(out.status.success(), "{shell}: {}", String::from_utf8_lossy(&out.stderr));
        let script = String::from_utf8_lossy(&out.stdout);
        for sub in ["derive", "eval", "sim", "work-precision", "drift", "paper", "completions"] {
            assert!(script.contains(sub), "{shell}: no `{sub}` in the script");
        }
    }
}

/// A derivation whose stderr is not a terminal draws no progress there: its stderr is empty
/// (nothing else was running, so it did not wait for Symbolica's allowance either), or says
/// only that it waited.
#[test]
fn no_progress_on_a_stderr_that_is_not_a_terminal() {
    let dir = write_scratch("no-progress");
    let out = kane("derive").args(["paper_ex2", "--out"]).arg(&dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let rest: Vec<&str> = stderr.lines().filter(|l| !l.contains("waiting for another kane process")).collect();
    assert!(rest.is_empty(), "progress on a pipe: {stderr:?}");
    assert!(!stderr.contains('\r') && !stderr.contains('\x1b'), "{stderr:?}");
    std::fs::remove_dir_all(&dir).ok();
}

// Writes that lose nothing (kane_sym::write): every output of kane derive is checked before
// the derivation where its path is known, computed before the first is written, and written
// as one batch.

/// A fresh, empty scratch directory for one test (not created: `dir` itself is an output).
fn write_scratch(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("kane-writes-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Run `command` to its end, killed (and the test failed) after `minutes`; its stdout and
/// stderr go to files beside `dir`, so that nothing waits on a pipe. Returns the status,
/// stdout and stderr. (A run that derives may first wait for another's Symbolica allowance.)
fn finished(mut command: Command, dir: &std::path::Path, minutes: u64) -> (std::process::ExitStatus, String, String) {
    let logs = [dir.with_extension("stdout"), dir.with_extension("stderr")];
    command.stdin(Stdio::null());
    command.stdout(std::fs::File::create(&logs[0]).unwrap()).stderr(std::fs::File::create(&logs[1]).unwrap());
    let mut child = command.spawn().unwrap();
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > std::time::Duration::from_secs(60 * minutes) {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("{command:?} did not finish in {minutes} minutes");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    };
    let [stdout, stderr] = logs.map(|log| {
        let text = std::fs::read_to_string(&log).unwrap();
        std::fs::remove_file(log).unwrap();
        text
    });
    (status, stdout, stderr)
}

/// `kane derive args` (logs beside `dir`), failed after `minutes`.
fn kane_derive(
    dir: &std::path::Path,
    args: &[&std::ffi::OsStr],
    minutes: u64,
) -> (std::process::ExitStatus, String, String) {
    let mut command = kane("derive");
    command.args(args);
    finished(command, dir, minutes)
}

/// The run failed with exit code 1 (not a signal), before deriving (Symbolica, which prints
/// its notice on stdout, never ran), saying all of `words` on stderr.
fn refused_before_deriving(run: &(std::process::ExitStatus, String, String), words: &[&str]) {
    let (status, stdout, stderr) = run;
    assert_eq!(status.code(), exit_code(kane_cli::exit::OUTPUT), "{status:?}: {stderr}");
    assert!(stdout.is_empty(), "refused after deriving: stdout {stdout:?}");
    for w in words {
        assert!(stderr.contains(w), "stderr does not say `{w}`: {stderr}");
    }
}

/// Every `.kane-*` temporary under `dir`, at any depth.
fn kane_temporaries(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().map(Result::unwrap) {
        if entry.file_name().to_string_lossy().starts_with(".kane-") {
            found.push(entry.path());
        } else if entry.file_type().unwrap().is_dir() {
            found.extend(kane_temporaries(&entry.path()));
        }
    }
    found
}

#[test]
fn kane_derive_refuses_a_symbolic_link_and_leaves_its_target_untouched() {
    let dir = write_scratch("symlink");
    std::fs::create_dir_all(&dir).unwrap();
    let (target, link) = (dir.join("target.txt"), dir.join("page.md"));
    std::fs::write(&target, "keep").unwrap();
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let run = kane_derive(&dir, &["paper_ex1".as_ref(), "--markdown".as_ref(), link.as_os_str()], 2);
    refused_before_deriving(&run, &["page.md", "symbolic link"]);
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep");
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
    assert!(kane_temporaries(&dir).is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn kane_derive_refuses_a_fifo_without_blocking() {
    use std::os::unix::fs::FileTypeExt;
    let dir = write_scratch("fifo");
    std::fs::create_dir_all(&dir).unwrap();
    let fifo = dir.join("page.md");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    // Reading or opening the FIFO would wait for a writer for ever: `finished` fails the test
    // after two minutes.
    let run = kane_derive(&dir, &["paper_ex1".as_ref(), "--markdown".as_ref(), fifo.as_os_str()], 2);
    refused_before_deriving(&run, &["page.md", "FIFO"]);
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    assert!(kane_temporaries(&dir).is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn kane_derive_refuses_a_directory_where_the_module_goes() {
    let dir = write_scratch("directory");
    std::fs::create_dir_all(dir.join("paper_ex1.rs")).unwrap();
    let run = kane_derive(&dir, &["paper_ex1".as_ref(), "--out".as_ref(), dir.as_os_str()], 2);
    refused_before_deriving(&run, &["paper_ex1.rs", "directory"]);
    assert!(std::fs::read_dir(dir.join("paper_ex1.rs")).unwrap().next().is_none());
    assert!(kane_temporaries(&dir).is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn kane_derive_refuses_a_device_as_markdown() {
    use std::os::unix::fs::FileTypeExt;
    let dir = write_scratch("device");
    for device in ["/dev/null", "/dev/full", "/dev/stdout"] {
        let path = std::path::Path::new(device);
        if !path.exists() {
            continue;
        }
        // `/dev/stdout` is a link (to the stdout log file here): refused as one, not followed.
        let kind = if device == "/dev/stdout" { "symbolic link" } else { "character device" };
        let run = kane_derive(&dir, &["paper_ex1".as_ref(), "--markdown".as_ref(), path.as_os_str()], 2);
        refused_before_deriving(&run, &[device, kind]);
    }
    assert!(std::fs::metadata("/dev/null").unwrap().file_type().is_char_device());
}

#[test]
fn kane_derive_refuses_a_report_naming_another_output() {
    let dir = write_scratch("report");
    let out = dir.join("out");
    let module = dir.join("out/../out/paper_ex1.rs");
    let run = kane_derive(
        &dir,
        &["paper_ex1".as_ref(), "--out".as_ref(), out.as_os_str(), "--report".as_ref(), module.as_os_str()],
        2,
    );
    refused_before_deriving(&run, &["paper_ex1.rs", "same file"]);
    let page = dir.join("page.md");
    let run = kane_derive(
        &dir,
        &[
            "paper_ex1".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
            "--markdown".as_ref(),
            page.as_os_str(),
            "--report".as_ref(),
            page.as_os_str(),
        ],
        2,
    );
    refused_before_deriving(&run, &["page.md", "two outputs"]);
    assert!(!dir.exists(), "a refused run wrote something");
}

#[test]
fn kane_derive_refuses_a_robots_report_naming_its_module_after_deriving_writing_nothing() {
    // The module is named after the robot, known once its file is read: the batch refuses.
    let dir = write_scratch("urdf-report");
    let urdf = dir.with_extension("urdf");
    std::fs::write(
        &urdf,
        r#"<robot name="swing">
  <link name="base"/>
  <link name="arm"><inertial><origin xyz="0.3 0 0"/><mass value="2"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.07"/></inertial></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 1 0"/></joint>
</robot>"#,
    )
    .unwrap();
    let (report, page) = (dir.join("swing.rs"), dir.join("swing.md"));
    let args = ["--urdf".as_ref(), urdf.as_os_str(), "--outputs".as_ref(), "u_dot".as_ref(), "--out".as_ref()];
    let tail = [dir.as_os_str(), "--report".as_ref(), report.as_os_str(), "--markdown".as_ref(), page.as_os_str()];
    let (status, _, stderr) = kane_derive(&dir, &[&args[..], &tail[..]].concat(), 20);
    assert_eq!(status.code(), exit_code(kane_cli::exit::OUTPUT), "{status:?}: {stderr}");
    assert!(stderr.contains("swing.rs") && stderr.contains("two outputs"), "{stderr}");
    assert!(!dir.exists(), "a refused run wrote something");
    std::fs::remove_file(urdf).ok();
}

#[test]
fn kane_derive_writes_nothing_when_one_output_cannot_be_written() {
    // The module's directory is a file: refused before deriving, the page left as it was.
    let dir = write_scratch("not-a-dir");
    std::fs::create_dir_all(&dir).unwrap();
    let (page, out) = (dir.join("page.md"), dir.join("out"));
    std::fs::write(&page, "old").unwrap();
    std::fs::write(&out, "a file").unwrap();
    let run = kane_derive(
        &dir,
        &["paper_ex1".as_ref(), "--markdown".as_ref(), page.as_os_str(), "--out".as_ref(), out.as_os_str()],
        2,
    );
    refused_before_deriving(&run, &["paper_ex1.rs"]);
    assert_eq!(std::fs::read_to_string(&page).unwrap(), "old");
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "a file");
    assert!(kane_temporaries(&dir).is_empty());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn kane_derive_under_a_file_size_limit_fails_cleanly_and_changes_nothing() {
    // 16 blocks of 512 bytes (1024 in some shells): the page (about 2 KB) fits, the module
    // (about 24 KB) does not. Its temporary is then written after the page's: both go.
    let dir = write_scratch("fsize");
    std::fs::create_dir_all(&dir).unwrap();
    let (page, module) = (dir.join("page.md"), dir.join("paper_ex1.rs"));
    std::fs::write(&page, "old").unwrap();
    std::fs::write(&module, "old").unwrap();
    let mut command = Command::new("sh");
    command.args(["-c", r#"ulimit -f 16 && exec "$0" "$@""#, KANE, "derive", "paper_ex1"]);
    command.arg("--markdown").arg(&page).arg("--out").arg(&dir);
    let (status, _, stderr) = finished(command, &dir, 20);
    // An output error's exit, not SIGXFSZ.
    assert_eq!(status.code(), exit_code(kane_cli::exit::OUTPUT), "{status:?}: {stderr}");
    assert!(stderr.contains("paper_ex1.rs"), "{stderr}");
    assert_eq!(std::fs::read_to_string(&page).unwrap(), "old");
    assert_eq!(std::fs::read_to_string(&module).unwrap(), "old");
    assert!(kane_temporaries(&dir).is_empty(), "{:?}", kane_temporaries(&dir));
    std::fs::remove_dir_all(&dir).ok();
}

/// On a terminal (`script` gives the command one), a derivation shows its stages on stderr,
/// and `--quiet` hides them. Skipped where `script` (util-linux) is not installed.
#[test]
fn a_terminal_shows_the_derivations_stages_unless_quiet() {
    let dir = write_scratch("terminal");
    let on_a_terminal = |quiet: &str| -> Option<String> {
        let line = format!("{KANE} {quiet} derive pendulum_cart_4 --out {}", dir.display());
        let out = Command::new("script").args(["-qec", &line, "/dev/null"]).stdin(Stdio::null()).output().ok()?;
        assert!(out.status.success(), "{line}: {}", String::from_utf8_lossy(&out.stdout));
        Some(String::from_utf8_lossy(&out.stdout).into_owned())
    };
    let Some(shown) = on_a_terminal("") else { return };
    for stage in ["kane derive: ", "pendulum_cart_4: ", "kinematics", "emitting"] {
        assert!(shown.contains(stage), "no `{stage}` on the terminal: {shown:?}");
    }
    let quiet = on_a_terminal("--quiet").unwrap();
    assert!(!quiet.contains("kane derive: "), "progress despite --quiet: {quiet:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `kane derive --mjcf`: a MuJoCo model read into the tree and derived like a URDF robot, the
/// module named after the model, its banner naming the command; `--check` reads it and
/// writes nothing; passive forces kane does not model (dm_control's walker has armature) are
/// refused by name (exit 1) unless `--ignore-passive`.
#[test]
fn derive_reads_a_mujoco_model() {
    let walker = format!("{}/../tests/reference/mjcf/walker.xml", env!("CARGO_MANIFEST_DIR"));
    let refused = kane("derive").args(["--mjcf", &walker, "--check"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), exit_code(kane_cli::exit::INPUT), "{stderr}");
    assert!(stderr.contains("walker.xml") && stderr.contains("armature"), "the error names the file and why: {stderr}");
    let check = kane("derive").args(["--mjcf", &walker, "--check", "--ignore-passive"]).output().unwrap();
    assert!(check.status.success(), "{}", String::from_utf8_lossy(&check.stderr));

    let dir = std::env::temp_dir().join(format!("kane-derive-mjcf-{}", std::process::id()));
    let args = ["--mjcf", &walker, "--ignore-passive", "--outputs", "u_dot,mass_matrix", "--out"];
    let out = kane("derive").args(args).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let modules: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    assert_eq!(modules.len(), 1, "{modules:?}");
    let source = std::fs::read_to_string(&modules[0]).unwrap();
    assert!(source.contains("pub fn mass_matrix("), "the outputs asked for");
    assert!(source.contains(&format!("kane derive --mjcf {walker}")), "the banner names the command");
    std::fs::remove_dir_all(&dir).ok();
}

/// `kane derive --contacts ... --actuated`: a closed chain driven by some of its joints gets
/// `actuator_efforts`, and the banner gives the whole command; a joint the set cannot drive
/// is refused by name, as an input error, with nothing written.
#[test]
fn derive_drives_a_closed_chain_by_its_actuated_joints() {
    let knee = format!("{}/../tests/reference/closed_chains/four_bar_knee.urdf", env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("kane-derive-actuated-{}", std::process::id()));
    let closure = ["--urdf", &knee, "--contacts", "coupler_end=rocker_end:5d"];
    let out = kane("derive").args(closure).args(["--actuated", "crank", "--out"]).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let source = std::fs::read_to_string(dir.join("four_bar_knee_contacts.rs")).unwrap();
    assert!(source.contains("pub fn actuator_efforts("), "actuator_efforts");
    assert!(source.contains("--contacts coupler_end=rocker_end:5d --actuated crank"), "the banner names the command");
    std::fs::remove_dir_all(&dir).ok();
    let out = kane("derive").args(closure).args(["--actuated", "crank,rocker", "--out"]).arg(&dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), exit_code(kane_cli::exit::INPUT), "{stderr}");
    assert!(stderr.contains("cannot all be driven independently"), "{stderr}");
    assert!(!dir.exists(), "nothing written");
}

/// `kane derive --contacts ... --outputs manifold_derivatives`: the set's derivatives along its
/// constraints, in its independent directions; without `--contacts` refused by name, with
/// nothing written.
#[test]
fn derive_emits_a_contact_set_s_derivatives_along_its_constraints() {
    let ur5 = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("kane-derive-manifold-{}", std::process::id()));
    let args = ["--urdf", &ur5, "--contacts", "tool0", "--outputs", "u_dot,manifold_derivatives", "--out"];
    let out = kane("derive").args(args).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let source = std::fs::read_to_string(dir.join("ur5_contacts.rs")).unwrap();
    assert!(source.contains("pub fn manifold_derivatives("), "manifold_derivatives");
    assert!(source.contains("du_dq: &mut [f64; NU * N_INDEPENDENT]"), "its position block's shape");
    assert!(source.contains("dforce_dw: &mut [f64; N_CONTACT_FORCES * NW]"), "its forces' input block's shape");
    std::fs::remove_dir_all(&dir).ok();
    let out =
        kane("derive").args(["--urdf", &ur5, "--outputs", "manifold_derivatives", "--out"]).arg(&dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "refused");
    assert!(stderr.contains("`manifold_derivatives`") && stderr.contains("contact set"), "{stderr}");
    assert!(!dir.exists(), "nothing written");
}

/// `kane derive --symbolic-inertia-of`: only the links named keep their ten inertial
/// parameters named (the module's `PARAMETERS`), the rest folded in; a link the robot does
/// not have is refused by name, with nothing written.
#[test]
fn derive_names_the_inertia_of_the_links_asked_for() {
    let ur5 = format!("{}/../robots/urdf/ur5.urdf", env!("CARGO_MANIFEST_DIR"));
    let dir = std::env::temp_dir().join(format!("kane-derive-named-{}", std::process::id()));
    let args = ["--urdf", &ur5, "--symbolic-inertia-of", "wrist_3_link", "--outputs", "u_dot", "--out"];
    let out = kane("derive").args(args).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let source = std::fs::read_to_string(dir.join("ur5.rs")).unwrap();
    assert!(source.contains("pub const NP: usize = 10;"), "ten parameters");
    assert!(source.contains("\"wrist_3_link_m\""), "named after the link");
    std::fs::remove_dir_all(&dir).ok();
    let args = ["--urdf", &ur5, "--symbolic-inertia-of", "no_such_link", "--out"];
    let out = kane("derive").args(args).arg(&dir).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), exit_code(kane_cli::exit::INPUT), "{stderr}");
    assert!(stderr.contains("`no_such_link` is no link of the robot"), "{stderr}");
    assert!(!dir.exists(), "nothing written");
}
