//! Fuzzing the URDF and MJCF importers on the stable toolchain: thousands of mutated files, each of which
//! must end in `Ok` or a named error, quickly, in both forms, without a panic or an abort (an
//! abort ends this binary, which fails the test run).
//!
//! The files are built from seeds (a committed robot, a small arm) by mutations that aim where
//! parsers break: bytes flipped, spans cut or repeated, and tokens spliced in (hostile names,
//! numbers of extreme magnitude or length, entities, markup, `<mimic>`, a second `<robot>`).
//! Every file goes through [`Import::check_text`] (the verdict every form runs); one in four
//! of those it accepts is derived in the recursive form and emitted, one in sixteen in the dense
//! form too. The case count is `PROPTEST_CASES` (default 3000; `PROPTEST_CASES=20000 cargo test
//! -p kane-tests --test fuzz` for a longer run); proptest's seed is fixed, so a run is
//! reproducible, and a failure is shrunk to a small mutation list.

use kane_sym::generate::{Options, derive};
use kane_sym::urdf::{Import, Mimic};
use proptest::prelude::*;
use std::time::{Duration, Instant};

fn config() -> ProptestConfig {
    ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(3000),
        failure_persistence: None,
        // A fixed seed: a failure in CI is reproduced by the same command on any machine.
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x6b61_6e65),
        ..ProptestConfig::default()
    }
}

/// The seeds: the double pendulum of example-robot-data and a three-joint arm with a fixed tip.
fn seeds() -> [String; 2] {
    let pendulum =
        std::fs::read_to_string(format!("{}/../robots/urdf/double_pendulum.urdf", env!("CARGO_MANIFEST_DIR")))
            .expect("the committed double pendulum");
    let arm = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="0.1 0 0.05" rpy="0 0.3 0"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.2 0 0"/><mass value="0.8"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.005"/></inertial></link>
  <link name="tip"><inertial><mass value="0.1"/>
    <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 1.5707963267948966"/><axis xyz="0 0 1"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><dynamics damping="0.1"/></joint>
  <joint name="wrist" type="prismatic"><parent link="fore"/><child link="tip"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/></joint>
</robot>"#;
    [pendulum, arm.to_string()]
}

/// What parsers choke on, and some values they do not.
const TOKENS: &[&str] = &[
    "&#10;",
    "&#x202E;",
    "&#0;",
    "&amp;",
    "&unknown;",
    "\"",
    "'",
    "<",
    ">",
    "</robot>",
    "<robot name=\"two\">",
    "<link name=\"upper\"/>",
    "<link name=\"x\"/>",
    "<joint name=\"j\" type=\"fixed\"><parent link=\"tip\"/><child link=\"base\"/></joint>",
    "<mimic joint=\"elbow\"/>",
    "<!DOCTYPE r [<!ENTITY e \"x\">]>",
    "1e-1000000",
    "1e308",
    "-1e308",
    "1e-320",
    "nan",
    "inf",
    "-0",
    "0.70710678118654757",
    "99999999999999999999999999999999999999999999999999",
    " ",
    "0",
    "-",
    "type",
    "self",
    "floating",
    "planar",
    // Harmless values, so that edits also make robots the checks accept and the forms derive.
    "0.5",
    "2",
    "-0.3 0.2 0.1",
    "0 0 1",
    "1 0 0",
    "0 1 0",
    "3.14159",
    "1e-9",
    "0.01",
];

/// One edit of the text (positions are fractions of its length, so they survive shrinking).
#[derive(Clone, Debug)]
enum Mutation {
    Flip(f64, u8),
    Cut(f64, f64),
    Repeat(f64, f64),
    Splice(f64, usize),
    DigitRun(f64, usize),
    Value(f64, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let at = 0.0..1.0f64;
    // Weighted towards edits that keep the XML well formed, so most files reach the checks
    // behind the parser.
    prop_oneof![
        1 => (at.clone(), any::<u8>()).prop_map(|(a, b)| Mutation::Flip(a, b)),
        1 => (at.clone(), 0.0..0.05f64).prop_map(|(a, l)| Mutation::Cut(a, l)),
        2 => (at.clone(), 0.0..0.1f64).prop_map(|(a, l)| Mutation::Repeat(a, l)),
        2 => (at.clone(), 0..TOKENS.len()).prop_map(|(a, t)| Mutation::Splice(a, t)),
        1 => (at.clone(), 1..3000usize).prop_map(|(a, n)| Mutation::DigitRun(a, n)),
        8 => (at, 0..TOKENS.len()).prop_map(|(a, t)| Mutation::Value(a, t)),
    ]
}

/// `text` with `m` applied (on bytes; the result need not be UTF-8, and is then read lossily,
/// as a file reader that refuses non-UTF-8 would have refused it).
fn apply(text: &[u8], m: &Mutation) -> Vec<u8> {
    let len = text.len().max(1);
    let pos = |f: f64| ((f * len as f64) as usize).min(text.len());
    let mut out = text.to_vec();
    match *m {
        Mutation::Flip(a, b) if !out.is_empty() => {
            let k = pos(a).min(out.len() - 1);
            out[k] = b;
        }
        Mutation::Flip(..) => {}
        Mutation::Cut(a, l) => {
            let (s, e) = (pos(a), pos(a + l));
            out.drain(s..e.max(s));
        }
        Mutation::Repeat(a, l) => {
            let (s, e) = (pos(a), pos(a + l));
            let span = out[s..e.max(s)].to_vec();
            out.splice(e.max(s)..e.max(s), span);
        }
        Mutation::Splice(a, t) => {
            let k = pos(a);
            out.splice(k..k, TOKENS[t].bytes());
        }
        Mutation::DigitRun(a, n) => {
            let k = pos(a);
            out.splice(k..k, std::iter::repeat_n(b'7', n));
        }
        Mutation::Value(a, t) => {
            // An attribute's value (what lies between `="` and the next `"`) replaced whole,
            // which keeps the XML well formed more often than a blind splice does.
            let starts: Vec<usize> =
                out.windows(2).enumerate().filter(|(_, w)| w == b"=\"").map(|(k, _)| k + 2).collect();
            if let Some(&s) = starts.get(((a * starts.len() as f64) as usize).min(starts.len().saturating_sub(1))) {
                let e = out[s..].iter().position(|&b| b == b'"').map_or(out.len(), |k| s + k);
                out.splice(s..e, TOKENS[t].bytes());
            }
        }
    }
    out
}

/// Work this small takes milliseconds; a case past this bound is a hang, not a slow case.
const HANG: Duration = Duration::from_secs(20);

/// Check one file, and derive it if the verdict accepts it (`derive_every` 1 in n).
fn exercise(xml: &str, case: u64) -> Result<(), TestCaseError> {
    let t0 = Instant::now();
    let mut import = Import::new();
    import
        .mimic(if case.is_multiple_of(2) { Mimic::Refuse } else { Mimic::Independent })
        .floating_base(case.is_multiple_of(3));
    let verdict = import.check_text("fuzz.urdf", xml);
    if verdict.is_ok() && case.is_multiple_of(4) {
        let options = Options::default();
        let recursive = import.derive_text("fuzz.urdf", xml, &options);
        let emitted = recursive.and_then(|d| d.emit(&options.codegen));
        prop_assert!(emitted.is_ok(), "accepted by the verdict, refused by the recursive form: {emitted:?}\n{xml}");
        if case.is_multiple_of(16) {
            let dense = import.text("fuzz.urdf", xml).and_then(|s| derive(&s, &options));
            prop_assert!(dense.is_ok(), "accepted by the verdict, refused by the dense form: {dense:?}\n{xml}");
        }
    }
    if let Err(e) = &verdict {
        // A named error: the file's problem (not kane's internal one), on one line.
        let text = e.to_string();
        prop_assert!(matches!(e, kane_sym::KaneError::Urdf { .. }), "not a URDF error: {text}");
        prop_assert!(text.starts_with("fuzz.urdf: ") && !text.contains('\n'), "an error that names nothing: {text:?}");
    }
    prop_assert!(t0.elapsed() < HANG, "{:?} on one case", t0.elapsed());
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_urdf_files_end_in_ok_or_a_named_error(
        seed in 0..2usize,
        mutations in prop::collection::vec(mutation(), 1..4),
        case in any::<u64>(),
    ) {
        let mut text = seeds()[seed].clone().into_bytes();
        for m in &mutations {
            text = apply(&text, m);
        }
        exercise(&String::from_utf8_lossy(&text), case)?;
    }
}

/// The MJCF seeds: dm_control's walker (classes, `childclass`, several joints per body,
/// explicit inertials) and humanoid as it is (a free joint, skew axes, masses from geoms), as
/// committed for tests/mjcf.rs.
fn mjcf_seeds() -> [String; 2] {
    ["walker", "humanoid_geoms"].map(|m| {
        std::fs::read_to_string(format!("{}/reference/mjcf/{m}.xml", env!("CARGO_MANIFEST_DIR"))).expect("committed")
    })
}

/// [`exercise`] for an MJCF file: `Ok` or a `KaneError::Mjcf` naming the file, on one line;
/// one in four accepted files derived in the recursive form and emitted.
fn exercise_mjcf(xml: &str, case: u64) -> Result<(), TestCaseError> {
    let t0 = Instant::now();
    let mut import = kane_sym::mjcf::Import::new();
    import.ignore_passive(!case.is_multiple_of(5)).damping(case.is_multiple_of(3));
    let tree = import.tree_text("fuzz.xml", xml);
    let verdict = tree.as_ref().map_err(Clone::clone).and_then(|t| t.check());
    if let (Ok(tree), Ok(())) = (&tree, &verdict)
        && case.is_multiple_of(4)
    {
        let options = Options::default();
        let derived = tree.derive(kane_sym::tree::Form::Recursive, &options).and_then(|d| d.emit(&options.codegen));
        prop_assert!(derived.is_ok(), "accepted by the verdict, refused by the recursive form: {derived:?}\n{xml}");
    }
    if let Err(e) = &verdict {
        let text = e.to_string();
        prop_assert!(matches!(e, kane_sym::KaneError::Mjcf { .. }), "not an MJCF error: {text}");
        prop_assert!(text.starts_with("fuzz.xml: ") && !text.contains('\n'), "an error that names nothing: {text:?}");
    }
    prop_assert!(t0.elapsed() < HANG, "{:?} on one case", t0.elapsed());
    Ok(())
}

proptest! {
    // A sixth of the URDF cases: the MJCF seeds are larger (a case takes longer), the parser smaller.
    #![proptest_config(ProptestConfig { cases: config().cases / 6, ..config() })]

    #[test]
    fn mutated_mjcf_files_end_in_ok_or_a_named_error(
        seed in 0..2usize,
        mutations in prop::collection::vec(mutation(), 1..4),
        case in any::<u64>(),
    ) {
        let mut text = mjcf_seeds()[seed].clone().into_bytes();
        for m in &mutations {
            text = apply(&text, m);
        }
        exercise_mjcf(&String::from_utf8_lossy(&text), case)?;
    }
}

/// The cases of issue 24 that once hung, aborted or were accepted by one form only, kept as
/// regressions: each must end in a named error (or `Ok`) at once.
#[test]
fn the_reported_cases_end_at_once() {
    let [_, arm] = seeds();
    let cases = [
        arm.replace("value=\"1.5\"", "value=\"1e-1000000\""),
        arm.replace("value=\"1.5\"", &format!("value=\"{}\"", "9".repeat(100_000))),
        arm.replace("izz=\"0.015\"", "izz=\"1e-1000000\""),
        arm.replace("value=\"1.5\"", "value=\"1e308\""),
        arm.replace("name=\"arm\"", "name=\"arm&#10;pub fn injected() {}\""),
        arm.replace("<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0.7071067811865476 0 0.7071067811865475\"/>"),
        arm.replace("<dynamics damping=\"0.1\"/>", "<mimic joint=\"shoulder\"/>"),
    ];
    for (k, xml) in cases.iter().enumerate() {
        let t0 = Instant::now();
        let verdict = Import::new().check_text("case.urdf", xml);
        assert!(t0.elapsed() < HANG, "case {k} took {:?}", t0.elapsed());
        if let Err(e) = verdict {
            assert!(matches!(e, kane_sym::KaneError::Urdf { .. }), "case {k}: not named: {e}");
        }
    }
}
