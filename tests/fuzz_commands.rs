//! Fuzzing the commands: mutated command lines and JSON states for `kane eval` and `kane sim`,
//! mutated command lines for `kane derive` on a small robot. Every run must end with one of the
//! documented exit codes (0, 1, 2, 3; `examples/src/exit.rs`), within a time bound, with no
//! panic on stderr, with stdout either empty or one JSON document, and with no temporary file
//! left where `kane derive` writes. `PROPTEST_CASES` sets the count (default 1000 for
//! `kane eval` and `kane sim`, a tenth of that for `kane derive`, which runs Symbolica).

use proptest::prelude::*;
use std::io::{Read, Write};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn cases(scale: u32) -> ProptestConfig {
    let n: u32 = std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1000);
    // A fixed seed: a failure in CI is reproduced by the same command on any machine.
    ProptestConfig {
        cases: (n / scale).max(1),
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x6b61_6e65),
        ..ProptestConfig::default()
    }
}

/// A run past this is a hang: every case here takes milliseconds, or seconds for a derivation
/// that waits for Symbolica's lock behind another test binary.
const HANG: Duration = Duration::from_secs(300);

/// Run `kane <subcommand>` with `args` and `stdin` in the directory `cwd` (so that a stray
/// word taken for a path writes there), killing it past [`HANG`]: its exit code, stdout, stderr.
fn run(subcommand: &str, args: &[String], stdin: &[u8], cwd: &std::path::Path) -> (Option<i32>, Vec<u8>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_kane"))
        .arg(subcommand)
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut input = child.stdin.take().unwrap();
    let data = stdin.to_vec();
    let feeder = std::thread::spawn(move || {
        // The command may exit before reading: a broken pipe is fine.
        let _ = input.write_all(&data);
    });
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut v = Vec::new();
        out.read_to_end(&mut v).unwrap();
        v
    });
    let t0 = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed() > HANG {
            child.kill().unwrap();
            panic!("kane {subcommand} {args:?} ran past {HANG:?}");
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    let mut stderr = String::new();
    err.read_to_string(&mut stderr).unwrap();
    feeder.join().unwrap();
    (status.code(), reader.join().unwrap(), stderr)
}

/// The contract every run keeps, whatever it was given. `what` is the command line; one that
/// asks for text (`--help`, `--list`, `--describe`, `--time`) may print text, any other prints
/// JSON or nothing.
fn contract(what: &str, code: Option<i32>, stdout: &[u8], stderr: &str) -> Result<(), TestCaseError> {
    let text = ["--help", "-h", "--version", "-V", "--list", "--describe", "--time"]
        .iter()
        .any(|flag| what.contains(&format!("\"{flag}\"")));
    prop_assert!(matches!(code, Some(0..=3)), "{what}: exit {code:?} (a signal or an undocumented code)\n{stderr}");
    prop_assert!(!stderr.contains("panicked") && !stderr.contains("RUST_BACKTRACE"), "{what}: a panic\n{stderr}");
    if code != Some(0) {
        prop_assert!(stdout.is_empty(), "{what}: output on stdout from a failed run");
        prop_assert!(!stderr.trim().is_empty(), "{what}: failed without a word");
    } else if !stdout.is_empty() && !text {
        prop_assert!(
            serde_json::from_slice::<serde_json::Value>(stdout).is_ok(),
            "{what}: stdout is not one JSON document"
        );
    }
    Ok(())
}

const EX3_CASES: &str = r#"{"cases":[{"t":0.0,"q":{"x":1.2,"y":0.5},"u":{"u1":0.3,"u2":-0.21},"params":{"m":1.0,"K":2.0,"a":1.0,"b":2.0,"c":1.0,"x0":0.5}}]}"#;
const EX3_START: &str =
    r#"{"t0":0,"t_end":1,"q":{"x":0.5,"y":0.0},"u":{"u1":0.3},"params":{"m":1,"K":2,"a":1,"b":2,"c":1,"x0":0.5}}"#;

/// JSON pieces that parsers and validators trip on.
const JSON_TOKENS: &[&str] = &[
    "null",
    "1e999",
    "-1e999",
    "1e-999",
    "NaN",
    "\"x\"",
    "[]",
    "{}",
    "[1,2,3]",
    "-0",
    "18446744073709551616",
    "0.5",
    "\"\\u0000\"",
    "\"\\ud800\"",
    "{\"q\":1}",
    ",",
    ":",
    "\"",
    "99999999999999999999999",
];

/// `text` with the `k`-th number or string replaced by a token (a valid-looking edit), or with
/// a byte changed (an invalid one).
fn mutate_json(text: &str, edits: &[(f64, usize, bool)]) -> Vec<u8> {
    let mut out = text.as_bytes().to_vec();
    for &(at, token, blind) in edits {
        let k = ((at * out.len() as f64) as usize).min(out.len().saturating_sub(1));
        if blind {
            out[k] = JSON_TOKENS[token].as_bytes()[0];
            continue;
        }
        // Replace the value after the k-th-or-next colon.
        if let Some(c) = out[k..].iter().position(|&b| b == b':').map(|c| k + c + 1) {
            let end = out[c..].iter().position(|&b| b == b',' || b == b'}').map_or(out.len(), |e| c + e);
            out.splice(c..end, JSON_TOKENS[token].bytes());
        }
    }
    out
}

/// Command-line words for `kane eval` and `kane sim`.
const SIM_WORDS: &[&str] = &[
    "paper_ex3",
    "chaplygin_sleigh",
    "nosuch",
    "--method",
    "rk4",
    "dopri5",
    "euler",
    "--dt",
    "1e-17",
    "0.01",
    "1e-300",
    "--rtol",
    "--atol",
    "1e-8",
    "-1",
    "nan",
    "inf",
    "0",
    "--samples",
    "3",
    "18446744073709551615",
    "--stabilize",
    "projection",
    "baumgarte",
    "none",
    "--alpha",
    "--beta",
    "--quiet",
    "-q",
    "-h",
    "--version",
    "--list",
    "--describe",
    "--time",
    "10",
    "--help",
    "--",
    "-",
    "",
];

fn words(picks: &[usize], table: &[&str]) -> Vec<String> {
    picks.iter().map(|&k| table[k % table.len()].to_string()).collect()
}

proptest! {
    #![proptest_config(cases(1))]

    #[test]
    fn kane_eval_keeps_its_contract(
        picks in prop::collection::vec(0..SIM_WORDS.len(), 0..5),
        edits in prop::collection::vec((0.0..1.0f64, 0..JSON_TOKENS.len(), any::<bool>()), 0..4),
        known in any::<bool>(),
    ) {
        let mut args = words(&picks, SIM_WORDS);
        if known { args.insert(0, "paper_ex3".into()); }
        let (code, out, err) = run("eval", &args, &mutate_json(EX3_CASES, &edits), &std::env::temp_dir());
        contract(&format!("kane eval {args:?}"), code, &out, &err)?;
    }

    #[test]
    fn kane_sim_keeps_its_contract(
        picks in prop::collection::vec(0..SIM_WORDS.len(), 0..7),
        edits in prop::collection::vec((0.0..1.0f64, 0..JSON_TOKENS.len(), any::<bool>()), 0..4),
        known in any::<bool>(),
    ) {
        let mut args = words(&picks, SIM_WORDS);
        if known { args.splice(0..0, ["paper_ex3".to_string(), "--method".into(), "rk4".into(), "--dt".into(), "0.01".into()]); }
        let (code, out, err) = run("sim", &args, &mutate_json(EX3_START, &edits), &std::env::temp_dir());
        contract(&format!("kane sim {args:?}"), code, &out, &err)?;
    }
}

/// Command-line words for `kane derive`; `@` stands for the case's output directory.
const DERIVE_WORDS: &[&str] = &[
    "--urdf",
    "--out",
    "@",
    "@/m.md",
    "@/r.json",
    "--markdown",
    "--report",
    "--outputs",
    "u_dot",
    "mass_matrix,bias",
    "nosuch",
    "--floating",
    "--recursive",
    "--form",
    "articulated",
    "--symbolic-inertia",
    "--mimic",
    "independent",
    "refuse",
    "--check",
    "paper_ex1",
    "-x",
    "",
];

proptest! {
    #![proptest_config(cases(10))]

    #[test]
    fn kane_derive_keeps_its_contract_and_leaves_no_temporary(
        picks in prop::collection::vec(0..DERIVE_WORDS.len(), 0..8),
        robot in any::<bool>(),
    ) {
        let dir = std::env::temp_dir().join(format!("kane-fuzz-derive-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let urdf = format!("{}/../robots/urdf/double_pendulum.urdf", env!("CARGO_MANIFEST_DIR"));
        let mut args: Vec<String> =
            words(&picks, DERIVE_WORDS).into_iter().map(|w| w.replace('@', &dir.to_string_lossy())).collect();
        if robot { args.splice(0..0, ["--urdf".to_string(), urdf.clone()]); }
        let (code, out, err) = run("derive", &args, b"", &dir);
        // kane derive writes nothing to stdout but Symbolica's licence notice.
        contract(&format!("kane derive {args:?}"), code, &[], &err)?;
        prop_assert!(code == Some(0) || !String::from_utf8_lossy(&out).contains('{'), "JSON on stdout");
        let left: Vec<_> = walk(&dir).into_iter().filter(|p| p.file_name().is_some_and(|n| n.to_string_lossy().starts_with(".kane-"))).collect();
        prop_assert!(left.is_empty(), "temporaries left behind: {left:?}");
        std::fs::remove_dir_all(&dir).ok();
    }
}

/// Every file below `dir`.
fn walk(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut files = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let path = e.path();
            if path.is_dir() { stack.push(path) } else { files.push(path) }
        }
    }
    files
}
