//! The generated models committed in kane-runtime are what the generator produces now, and the
//! generator is deterministic. When stale, this test rewrites the files (as rust-analyzer's
//! codegen tests do) and fails, naming the refresh command: re-run and commit.

use kane_sym::generate::derive_and_emit;
use xtask::{REFRESH_COMMAND, RUNTIME_MODELS, refresh_runtime_models, runtime_model_options};

#[test]
fn committed_runtime_models_are_fresh() {
    let dir = xtask::workspace_root().join(xtask::RUNTIME_MODELS_DIR);
    let changed = refresh_runtime_models(&dir).unwrap();
    assert!(
        changed.is_empty(),
        "generated models were stale and have been rewritten: {changed:?}\nre-run the tests and commit them (or run `{REFRESH_COMMAND}`)"
    );
}

/// The benchmark-only variants (examples/benches/models) are fresh too.
#[test]
fn committed_bench_models_are_fresh() {
    let dir = xtask::workspace_root().join(xtask::BENCH_MODELS_DIR);
    let changed = xtask::refresh_bench_models(&dir).unwrap();
    assert!(
        changed.is_empty(),
        "benchmark models were stale and have been rewritten: {changed:?}\nre-run the tests and commit them (or run `{REFRESH_COMMAND}`)"
    );
}

/// kane-robots' modules are what the URDF files give now.
#[test]
fn committed_robots_are_fresh() {
    let changed = xtask::refresh_robots(&xtask::workspace_root()).unwrap();
    assert!(
        changed.is_empty(),
        "robot modules were stale and have been rewritten: {changed:?}\nre-run the tests and commit them (or run `{REFRESH_COMMAND}`)"
    );
}

/// `docs/paper.md` (the paper's examples beside kane's printed forms) is what kane prints now.
#[test]
fn committed_paper_page_is_fresh() {
    let changed = xtask::refresh_paper_page(&xtask::workspace_root()).unwrap();
    assert!(
        changed.is_empty(),
        "docs/paper.md was stale and has been rewritten\nre-run the tests and commit it (or run `{REFRESH_COMMAND}`)"
    );
}

/// Deriving the same model twice in one process, after other models, gives the same bytes.
#[test]
fn generation_is_deterministic_within_a_process() {
    let gen_all = || -> Vec<String> {
        RUNTIME_MODELS
            .iter()
            .rev()
            .map(|n| {
                derive_and_emit(&kane_sym::models::by_module_name(n).unwrap().unwrap(), &runtime_model_options(n))
                    .unwrap()
                    .source
            })
            .collect()
    };
    assert_eq!(gen_all(), gen_all());
}

/// Snapshots of the printed closed forms (the named program of `ClosedForms`, nothing else)
/// and of the whole generated source.
#[test]
fn snapshots_of_generated_source() {
    for name in RUNTIME_MODELS {
        let system = kane_sym::models::by_module_name(name).unwrap().unwrap();
        let options = runtime_model_options(name);
        let derived = kane_sym::generate::derive(&system, &options).unwrap();
        insta::assert_snapshot!(format!("{name}_closed_forms"), derived.closed_forms().text());
        // Whole sources for the models people read; the large pendulum chains and the bicycle are covered by
        // their committed files and the freshness test above.
        if !matches!(*name, "pendulum_cart_10" | "pendulum_cart_20" | "whipple_bicycle") {
            insta::assert_snapshot!(format!("{name}_source"), derived.emit(&options.codegen).unwrap().source);
        }
    }
}
