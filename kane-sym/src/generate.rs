//! Deriving and emitting in one call, for `build.rs` scripts and the `kane-derive` command.
//!
//! ```no_run
//! // build.rs
//! fn main() {
//!     kane_sym::generate::Generator::new()
//!         .model("paper_ex3")
//!         .out_dir(std::env::var("OUT_DIR").unwrap())
//!         .generate()
//!         .unwrap();
//! }
//! // src/lib.rs:  mod paper_ex3 { include!(concat!(env!("OUT_DIR"), "/paper_ex3.rs")); }
//! ```
//!
//! Files are written atomically (a temporary file in the same directory, then a rename), and
//! only when their contents change, so a failed or concurrent run never leaves a half-written
//! module and unchanged models do not trigger rebuilds.

use crate::error::{KaneError, Result};
use crate::kane::{self, Inversion};
use crate::system::System;
use kane_codegen::{Config, OpCounts};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to derive and emit for one model.
#[derive(Clone, Debug)]
pub struct Options {
    /// What this use of the model needs (fixed parameters, absent inputs).
    pub scene: crate::Scene,
    /// How `u'` is obtained.
    pub inversion: Inversion,
    /// Emit the generalized constraint forces.
    pub constraint_forces: bool,
    /// Emit the linearization `x' = A x + B w` in the independent states.
    pub linearization: bool,
    /// Emit kinetic and potential energy, where the model defines them.
    pub energy: bool,
    /// Emit `u_dot_corrected` (u' with the acceleration-level constraints shifted by a
    /// caller's `shift`), which Baumgarte stabilization integrates; models without constraints
    /// have nothing to shift and skip it.
    pub stabilization: bool,
    /// Code generation settings.
    pub codegen: Config,
}

impl Default for Options {
    fn default() -> Self {
        Options { scene: crate::Scene::default(), inversion: Inversion::Auto, constraint_forces: true, linearization: false, energy: false, stabilization: false, codegen: Config::new() }
    }
}

/// The emitted module and what it cost.
#[derive(Clone, Debug)]
pub struct Generated {
    /// Model name (and file stem).
    pub name: String,
    /// The Rust source.
    pub source: String,
    /// Seconds spent deriving (Kane's method and solving for `u'`).
    pub derive_seconds: f64,
    /// Seconds spent lowering and emitting.
    pub emit_seconds: f64,
    /// Operation counts per generated function.
    pub counts: Vec<(String, OpCounts)>,
    /// Whether `u'` is in closed form.
    pub closed_form: bool,
}

/// Derive `system` and emit its module.
pub fn derive_and_emit(system: &System, options: &Options) -> Result<Generated> {
    let t0 = Instant::now();
    let scened;
    let system = if options.scene.fixed.is_empty() && options.scene.absent_inputs.is_empty() {
        system
    } else {
        scened = options.scene.apply(system)?;
        &scened
    };
    let eqs = kane::derive_with(system, options.energy)?;
    let sol = eqs.solve_outputs(options.inversion, options.constraint_forces, options.stabilization)?;
    let derive_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut ir = crate::lower::lower_with_energy(&eqs, &sol, options.constraint_forces, options.energy)?;
    if options.linearization {
        ir.linearization = Some(eqs.dependent_coordinates()?);
    }
    let emitted = kane_codegen::emit_with_counts(&ir, &options.codegen).map_err(|e| KaneError::Emit(e.to_string()))?;
    Ok(Generated {
        name: system.name().to_string(),
        source: emitted.source,
        derive_seconds,
        emit_seconds: t1.elapsed().as_secs_f64(),
        counts: emitted.counts,
        closed_form: matches!(sol.u_dot, kane::Accelerations::Explicit(_)),
    })
}

/// Write `contents` to `path` atomically, leaving the file untouched if it already matches.
pub fn write_atomic(path: &Path, contents: &str) -> Result<()> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == contents) {
        return Ok(());
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| KaneError::Io(format!("creating {}: {e}", dir.display())))?;
    let tmp = dir.join(format!(".{}.{}.tmp", path.file_name().and_then(|n| n.to_str()).unwrap_or("kane"), std::process::id()));
    std::fs::write(&tmp, contents).map_err(|e| KaneError::Io(format!("writing {}: {e}", tmp.display())))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        KaneError::Io(format!("renaming onto {}: {e}", path.display()))
    })
}

/// A `build.rs`-friendly builder, in the style of `prost-build`.
#[derive(Clone, Debug, Default)]
pub struct Generator {
    models: Vec<String>,
    out_dir: Option<PathBuf>,
    options: Options,
}

impl Generator {
    /// No models yet; defaults from [`Options::default`].
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a model of the zoo by name (see [`crate::models::NAMES`]).
    pub fn model(&mut self, name: &str) -> &mut Self {
        self.models.push(name.into());
        self
    }
    /// Where to write `<model>.rs` (default: `$OUT_DIR`).
    pub fn out_dir(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.out_dir = Some(dir.into());
        self
    }
    /// How `u'` is obtained.
    pub fn inversion(&mut self, inversion: Inversion) -> &mut Self {
        self.options.inversion = inversion;
        self
    }
    /// The scene: parameters fixed to numbers, inputs that are absent.
    pub fn scene(&mut self, scene: crate::Scene) -> &mut Self {
        self.options.scene = scene;
        self
    }
    /// Whether to emit constraint forces.
    pub fn constraint_forces(&mut self, yes: bool) -> &mut Self {
        self.options.constraint_forces = yes;
        self
    }
    /// Emit the energies (`energy`) where the model defines them.
    pub fn energy(&mut self, yes: bool) -> &mut Self {
        self.options.energy = yes;
        self
    }

    /// Emit `u_dot_corrected` for Baumgarte stabilization ([`Options::stabilization`]).
    pub fn stabilization(&mut self, yes: bool) -> &mut Self {
        self.options.stabilization = yes;
        self
    }

    /// Emit the linearization (`linearize`) as well.
    pub fn linearization(&mut self, yes: bool) -> &mut Self {
        self.options.linearization = yes;
        self
    }

    /// Code generation settings.
    pub fn codegen(&mut self, config: Config) -> &mut Self {
        self.options.codegen = config;
        self
    }
    /// Derive, emit and write every model; returns what was generated.
    pub fn generate(&self) -> Result<Vec<Generated>> {
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => PathBuf::from(std::env::var_os("OUT_DIR").ok_or_else(|| KaneError::Io("OUT_DIR is not set; call out_dir()".into()))?),
        };
        let mut out = Vec::new();
        for name in &self.models {
            let system = crate::models::by_module_name(name)
                .ok_or_else(|| KaneError::Undefined(format!("no model `{name}` in the zoo (known: {})", crate::models::NAMES.join(", "))))??;
            let g = derive_and_emit(&system, &self.options)?;
            write_atomic(&dir.join(format!("{name}.rs")), &g.source)?;
            out.push(g);
        }
        Ok(out)
    }
}

/// The command that regenerates the models committed in `kane-runtime/src/models`.
pub const REFRESH_COMMAND: &str = "cargo run --release -p kane-examples --bin kane-derive -- --refresh";

/// Options for the model `name` committed in kane-runtime: closed forms where the size rule
/// allows, constraint forces, libm (no_std), a `Model` impl reached as `crate`, and the
/// linearization for the models in [`LINEARIZED_MODELS`].
pub fn runtime_model_options(name: &str) -> Options {
    let mut o = Options::default();
    o.codegen.model_impl("crate").command(REFRESH_COMMAND);
    o.linearization = LINEARIZED_MODELS.contains(&name);
    o.energy = true;
    o.stabilization = true;
    o
}

/// The committed models that carry a generated linearization (controllers and the bicycle
/// benchmark use them; the large pendulums do not pay for it).
pub const LINEARIZED_MODELS: &[&str] = &["paper_ex3", "four_bar", "chaplygin_sleigh", "rolling_disc", "pendulum_cart_1", "pendulum_cart_2", "whipple_bicycle"];

/// Regenerate the zoo models that kane-runtime compiles in, into `dir`; returns the paths
/// whose contents changed. Works even when kane-runtime itself does not compile (for example
/// after a change of the `Model` trait made the committed files stale): if `kane-derive`
/// cannot build, run `cargo run -p kane-sym --example refresh_runtime_models`.
pub fn refresh_runtime_models(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut changed = Vec::new();
    for name in RUNTIME_MODELS {
        let system = crate::models::by_module_name(name).expect("runtime models are zoo models")?;
        let g = derive_and_emit(&system, &runtime_model_options(name))?;
        let path = dir.join(format!("{name}.rs"));
        if std::fs::read_to_string(&path).ok().as_deref() != Some(g.source.as_str()) {
            write_atomic(&path, &g.source)?;
            changed.push(path);
        }
    }
    Ok(changed)
}

/// The zoo models kane-runtime compiles in.
pub const RUNTIME_MODELS: &[&str] = &[
    "paper_ex1",
    "paper_ex2",
    "paper_ex3",
    "four_bar",
    "four_bar_dep_u1_u3",
    "four_bar_dep_u1_u2",
    "chaplygin_sleigh",
    "chaplygin_sleigh_dep_u1",
    "rolling_disc",
    "pendulum_cart_1",
    "pendulum_cart_2",
    "pendulum_cart_3",
    "pendulum_cart_5",
    "pendulum_cart_10",
    "pendulum_cart_20",
    "whipple_bicycle",
];

/// Where the benchmark-only variants live, relative to the workspace root.
pub const BENCH_MODELS_DIR: &str = "examples/benches/models";

/// A model variant compiled only into the `u_dot` benchmark (not into kane-runtime): the
/// pendulum chains kane-runtime does not carry, the other inversion of each small model (to
/// measure where the closed form pays), and the scenes of [`bench_scene`].
#[derive(Clone, Debug)]
pub struct BenchModel {
    /// Module and model name.
    pub module: String,
    /// The zoo model it is derived from.
    pub zoo: String,
    /// One line saying what it is.
    pub what: String,
    /// How it is derived and emitted.
    pub options: Options,
}

/// The scene the benchmarks use for `name` (`pendulum_cart_<n>`: every parameter fixed at
/// one, `g = 9.81`, the cart force absent; `whipple_bicycle`: the published parameters fixed
/// except the head angle, no rear-wheel torque). Constraint forces are not asked for.
pub fn bench_scene(name: &str) -> Option<crate::Scene> {
    if let Some(n) = name.strip_prefix("pendulum_cart_").and_then(|n| n.parse::<usize>().ok()) {
        let mut scene = crate::Scene::new().fix("g", 981, 100).without_input("F");
        for i in 0..=n {
            scene = scene.fix(&format!("m{i}"), 1, 1);
        }
        for i in 1..=n {
            scene = scene.fix(&format!("l{i}"), 1, 1);
        }
        return Some(scene);
    }
    if name == "whipple_bicycle" {
        let mut scene = crate::Scene::new().without_input("T_thetaR");
        for (n, num, den) in crate::models::BENCHMARK_PARAMETERS {
            scene = scene.fix(n, *num, *den);
        }
        return Some(scene);
    }
    None
}

/// The zoo models whose other inversion the benchmark also compiles.
pub const INVERSION_PAIRS: &[&str] =
    &["paper_ex1", "paper_ex2", "paper_ex3", "four_bar", "chaplygin_sleigh", "rolling_disc", "pendulum_cart_1", "pendulum_cart_2", "pendulum_cart_3", "whipple_bicycle"];

/// Every benchmark-only variant, in a stable order.
pub fn bench_models() -> Vec<BenchModel> {
    let base = || {
        let mut o = Options { constraint_forces: false, ..Options::default() };
        o.codegen.model_impl("kane_runtime").command(REFRESH_COMMAND);
        o
    };
    let mut out = Vec::new();
    for n in (1..=20).filter(|n| !RUNTIME_MODELS.contains(&format!("pendulum_cart_{n}").as_str())) {
        let zoo = format!("pendulum_cart_{n}");
        out.push(BenchModel { module: zoo.clone(), what: format!("Cart with a {n}-link pendulum."), zoo, options: base() });
    }
    for zoo in INVERSION_PAIRS {
        let system = crate::models::by_name(zoo).expect("zoo").expect("builds");
        let p = system.symbols().speeds.len() - system.dependent.len();
        let closed_by_default = p <= Inversion::AUTO_MAX_DOF;
        let (inversion, suffix, what) = if closed_by_default {
            (Inversion::Numeric, "numeric", "`T u' = rhs` solved numerically, not in closed form")
        } else {
            (Inversion::Symbolic, "symbolic", "`u'` in closed form (symbolic inversion), not solved numerically")
        };
        // With `u_dot_corrected`, as in kane-runtime: the numeric variants are where its
        // shifted-right-hand-side form is emitted, and the tests include them.
        out.push(BenchModel { module: format!("{zoo}_{suffix}"), zoo: zoo.to_string(), what: format!("`{zoo}` with {what}."), options: Options { inversion, stabilization: true, ..base() } });
    }
    for zoo in ["pendulum_cart_10", "whipple_bicycle"] {
        let scene = bench_scene(zoo).expect("defined above");
        out.push(BenchModel { module: format!("{zoo}_scene"), zoo: zoo.to_string(), what: format!("`{zoo}` under its benchmark scene (kane_sym::generate::bench_scene)."), options: Options { scene, ..base() } });
    }
    out
}

/// Regenerate the benchmark-only variants into `dir` (and their `mod.rs`); returns the paths
/// whose contents changed.
pub fn refresh_bench_models(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut changed = Vec::new();
    let mut write = |path: PathBuf, text: &str| -> Result<()> {
        if std::fs::read_to_string(&path).ok().as_deref() != Some(text) {
            write_atomic(&path, text)?;
            changed.push(path);
        }
        Ok(())
    };
    let models = bench_models();
    let mut index = format!(
        "// @generated by `{REFRESH_COMMAND}`. Do not edit by hand.\n//! Model variants compiled only into the `u_dot` benchmark (see `kane_sym::generate::bench_models`).\n#![allow(dead_code, clippy::all)]\n\n"
    );
    for m in &models {
        let mut system = crate::models::by_module_name(&m.zoo).expect("bench models are zoo models")?;
        system.rename(&m.module)?;
        let g = derive_and_emit(&system, &m.options)?;
        write(dir.join(format!("{}.rs", m.module)), &g.source)?;
        index.push_str(&format!("/// {}\npub mod {};\n", m.what, m.module));
    }
    index.push_str("\n/// Every variant.\npub const ALL: &[&dyn kane_runtime::Model] = &[\n");
    for m in &models {
        index.push_str(&format!("    &{}::Model,\n", m.module));
    }
    index.push_str("];\n");
    write(dir.join("mod.rs"), &index)?;
    // A variant no longer in the list (a renamed one: `Inversion::AUTO_MAX_DOF` decides
    // which inversion is the "other" one) would stay behind, unreferenced: remove the
    // generated files that `mod.rs` no longer names, and only those.
    let kept: std::collections::BTreeSet<String> = models.iter().map(|m| format!("{}.rs", m.module)).chain(["mod.rs".to_string()]).collect();
    for entry in std::fs::read_dir(dir).map_err(|e| KaneError::Io(format!("{}: {e}", dir.display())))? {
        let path = entry.map_err(|e| KaneError::Io(format!("{}: {e}", dir.display())))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        let generated = std::fs::read_to_string(&path).is_ok_and(|text| text.starts_with("// @generated"));
        if name.ends_with(".rs") && !kept.contains(&name) && generated {
            std::fs::remove_file(&path).map_err(|e| KaneError::Io(format!("{}: {e}", path.display())))?;
            changed.push(path);
        }
    }
    Ok(changed)
}
