//! Deriving and emitting a model in one call, for `build.rs` scripts and the `kane-derive`
//! command.
//!
//! A user's own system in a `build.rs` (kane-sym is the only build-dependency):
//!
//! ```no_run
//! // build.rs
//! use kane_sym::prelude::*;
//!
//! fn main() -> Result<(), KaneError> {
//!     // A mass on a spring and a damper, pushed by a force.
//!     let mut s = System::new("oscillator")?;
//!     let x = s.coordinate("x")?;
//!     let v = s.speed("v")?;
//!     let [m, k1, c1] = [s.parameter("m")?, s.parameter("k1")?, s.parameter("c1")?];
//!     let force = s.input("F")?;
//!     s.kinematic(&x, v.clone())?;
//!     let n = s.inertial_frame();
//!     let p = s.point_at("P", s.origin(), Vector::unit(n, Axis::X) * &x)?;
//!     s.particle("mass", p, m)?;
//!     s.force(p, Vector::unit(n, Axis::X) * &(force - &k1 * &x - &c1 * &v))?;
//!
//!     let mut f32_code = Config::new();
//!     f32_code.precision(Precision::F32);
//!     Generator::new()
//!         .system(s)                // writes $OUT_DIR/oscillator.rs
//!         .variant("f32", f32_code) // and oscillator_f32.rs, from the same derivation
//!         .generate()?;
//!     println!("cargo::rerun-if-changed=build.rs");
//!     Ok(())
//! }
//! // src/lib.rs:  mod oscillator { include!(concat!(env!("OUT_DIR"), "/oscillator.rs")); }
//! ```
//!
//! Files are written atomically (a temporary file in the same directory, then a rename), and
//! only when their contents change, so a failed or concurrent run never leaves a half-written
//! module and unchanged models do not trigger rebuilds. Every model is derived and emitted
//! before the first file is written: an error in one leaves all files as they were.

use crate::error::{KaneError, Result};
use crate::kane::{self, Inversion};
use crate::system::System;
use kane_codegen::{Config, Equations, OpCounts};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What to derive and emit for one model.
#[derive(Clone, Debug)]
pub struct Options {
    /// What this use of the model needs (fixed parameters, absent inputs).
    pub scene: crate::Scene,
    /// How `u'` is obtained.
    pub inversion: Inversion,
    /// Emit the generalized constraint forces (models with constraints only).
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
        Options {
            scene: crate::Scene::default(),
            inversion: Inversion::Auto,
            constraint_forces: true,
            linearization: false,
            energy: false,
            stabilization: false,
            codegen: Config::new(),
        }
    }
}

/// The emitted module and what it cost.
#[derive(Clone, Debug)]
pub struct Generated {
    /// Model name (and file stem, before a variant's suffix).
    pub name: String,
    /// Where [`Generator::generate`] wrote it (empty from [`derive_and_emit`]).
    pub path: PathBuf,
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

/// A model derived, solved and lowered: ready to be emitted any number of times (f64 and
/// f32, with and without a `Model` impl) without deriving it again.
#[derive(Clone, Debug)]
pub struct Derived {
    equations: Equations,
    derive_seconds: f64,
    lower_seconds: f64,
    closed_form: bool,
}

/// Derive `system` under `options` (its scene, inversion and outputs; not its `codegen`).
pub fn derive(system: &System, options: &Options) -> Result<Derived> {
    let t0 = Instant::now();
    let scened;
    let system = if options.scene.fixed.is_empty() && options.scene.absent_inputs.is_empty() {
        system
    } else {
        scened = options.scene.apply(system)?;
        &scened
    };
    let eqs = kane::derive_with(system, options.energy)?;
    let constraint_forces = options.constraint_forces && eqs.n_independent < eqs.n_speeds();
    let sol = eqs.solve_outputs(options.inversion, constraint_forces, options.stabilization)?;
    let derive_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut equations = crate::lower::lower_with_energy(&eqs, &sol, constraint_forces, options.energy)?;
    if options.linearization {
        equations.linearization = Some(eqs.dependent_coordinates()?);
    }
    let closed_form = matches!(sol.u_dot, kane::Accelerations::Explicit(_));
    Ok(Derived { equations, derive_seconds, lower_seconds: t1.elapsed().as_secs_f64(), closed_form })
}

impl Derived {
    /// The code generator's view of the model.
    pub fn equations(&self) -> &Equations {
        &self.equations
    }

    /// Emit the module with `config`.
    pub fn emit(&self, config: &Config) -> Result<Generated> {
        let t = Instant::now();
        let emitted = kane_codegen::emit_with_counts(&self.equations, config)
            .map_err(|source| KaneError::Emit { model: self.equations.name.clone(), source })?;
        Ok(Generated {
            name: self.equations.name.clone(),
            path: PathBuf::new(),
            source: emitted.source,
            derive_seconds: self.derive_seconds,
            emit_seconds: self.lower_seconds + t.elapsed().as_secs_f64(),
            counts: emitted.counts,
            closed_form: self.closed_form,
        })
    }
}

/// Derive `system` and emit its module with `options.codegen`.
pub fn derive_and_emit(system: &System, options: &Options) -> Result<Generated> {
    derive(system, options)?.emit(&options.codegen)
}

/// Write `contents` to `path` atomically, leaving the file untouched if it already matches;
/// returns whether the file changed.
pub fn write_atomic(path: &Path, contents: &str) -> Result<bool> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == contents) {
        return Ok(false);
    }
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| KaneError::io("creating", dir, e))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("kane"),
        std::process::id()
    ));
    std::fs::write(&tmp, contents).map_err(|e| KaneError::io("writing", &tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        KaneError::io("renaming onto", path, e)
    })?;
    Ok(true)
}

/// Where a model comes from.
#[derive(Clone, Debug)]
enum Source {
    /// A zoo model by name ([`crate::models::by_module_name`]).
    Zoo(String),
    /// The user's own.
    System(Box<System>),
}

/// A `build.rs`-friendly builder, in the style of `prost-build`: add systems (or zoo models
/// by name), set options, then [`Generator::generate`] writes `<name>.rs` for each into
/// `$OUT_DIR` (or [`Generator::out_dir`]).
#[derive(Clone, Debug, Default)]
pub struct Generator {
    models: Vec<(Source, Option<Options>)>,
    variants: Vec<(String, Config)>,
    out_dir: Option<PathBuf>,
    options: Options,
}

impl Generator {
    /// No models yet; defaults from [`Options::default`].
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a system of your own, written to `<its name>.rs` under the generator's options.
    pub fn system(&mut self, system: System) -> &mut Self {
        self.models.push((Source::System(Box::new(system)), None));
        self
    }
    /// Add a system with options of its own (its scene, outputs and code generation),
    /// ignoring the generator's.
    pub fn system_with(&mut self, system: System, options: Options) -> &mut Self {
        self.models.push((Source::System(Box::new(system)), Some(options)));
        self
    }
    /// Add a model of the zoo by name (see [`crate::models::NAMES`]).
    pub fn model(&mut self, name: &str) -> &mut Self {
        self.models.push((Source::Zoo(name.into()), None));
        self
    }
    /// Also emit every model as `<name>_<suffix>.rs` with `config`, from the same derivation
    /// (`.variant("f32", f32_config)`).
    pub fn variant(&mut self, suffix: &str, config: Config) -> &mut Self {
        self.variants.push((suffix.into(), config));
        self
    }
    /// Where to write the files (default: `$OUT_DIR`).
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
    /// Whether to emit constraint forces (default: yes, for models with constraints).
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
    /// Code generation settings of `<name>.rs`.
    pub fn codegen(&mut self, config: Config) -> &mut Self {
        self.options.codegen = config;
        self
    }

    /// Derive and emit every model and variant, then write them all; returns what was
    /// written, in order. Nothing is written unless everything derived and emitted.
    pub fn generate(&self) -> Result<Vec<Generated>> {
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => PathBuf::from(std::env::var_os("OUT_DIR").ok_or(KaneError::NoOutDir)?),
        };
        // Names first: an unknown zoo model or two files of one name are refused before any
        // derivation.
        let mut stems = std::collections::BTreeSet::new();
        for (source, _) in &self.models {
            let name = match source {
                Source::Zoo(name) if crate::models::by_module_name(name).is_none() => {
                    return Err(KaneError::UnknownModel { name: name.clone(), known: crate::models::NAMES.to_vec() });
                }
                Source::Zoo(name) => name.clone(),
                Source::System(system) => system.name().to_string(),
            };
            for stem in
                std::iter::once(name.clone()).chain(self.variants.iter().map(|(suffix, _)| format!("{name}_{suffix}")))
            {
                if !stems.insert(stem.clone()) {
                    return Err(KaneError::DuplicateName { name: format!("{stem}.rs") });
                }
            }
        }
        let mut out = Vec::new();
        for (source, options) in &self.models {
            let built;
            let system = match source {
                Source::Zoo(name) => {
                    built = crate::models::by_module_name(name).expect("checked above")?;
                    &built
                }
                Source::System(system) => system.as_ref(),
            };
            let options = options.as_ref().unwrap_or(&self.options);
            let derived = derive(system, options)?;
            let mut g = derived.emit(&options.codegen)?;
            g.path = dir.join(format!("{}.rs", system.name()));
            out.push(g);
            for (suffix, config) in &self.variants {
                let mut g = derived.emit(config)?;
                g.path = dir.join(format!("{}_{suffix}.rs", system.name()));
                out.push(g);
            }
        }
        for g in &out {
            write_atomic(&g.path, &g.source)?;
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
pub const LINEARIZED_MODELS: &[&str] = &[
    "paper_ex3",
    "four_bar",
    "chaplygin_sleigh",
    "rolling_disc",
    "pendulum_cart_1",
    "pendulum_cart_2",
    "whipple_bicycle",
];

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
        if write_atomic(&path, &g.source)? {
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
        let mut scene = crate::Scene::new().fix("g", (981, 100)).expect("a valid value").without_input("F");
        for i in 0..=n {
            scene = scene.fix(&format!("m{i}"), 1).expect("a valid value");
        }
        for i in 1..=n {
            scene = scene.fix(&format!("l{i}"), 1).expect("a valid value");
        }
        return Some(scene);
    }
    if name == "whipple_bicycle" {
        let mut scene = crate::Scene::new().without_input("T_thetaR");
        for (n, num, den) in crate::models::BENCHMARK_PARAMETERS {
            scene = scene.fix(n, (*num, *den)).expect("the published values are valid");
        }
        return Some(scene);
    }
    None
}

/// The zoo models whose other inversion the benchmark also compiles.
pub const INVERSION_PAIRS: &[&str] = &[
    "paper_ex1",
    "paper_ex2",
    "paper_ex3",
    "four_bar",
    "chaplygin_sleigh",
    "rolling_disc",
    "pendulum_cart_1",
    "pendulum_cart_2",
    "pendulum_cart_3",
    "whipple_bicycle",
];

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
        out.push(BenchModel {
            module: zoo.clone(),
            what: format!("Cart with a {n}-link pendulum."),
            zoo,
            options: base(),
        });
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
        out.push(BenchModel {
            module: format!("{zoo}_{suffix}"),
            zoo: zoo.to_string(),
            what: format!("`{zoo}` with {what}."),
            options: Options { inversion, stabilization: true, ..base() },
        });
    }
    for zoo in ["pendulum_cart_10", "whipple_bicycle"] {
        let scene = bench_scene(zoo).expect("defined above");
        out.push(BenchModel {
            module: format!("{zoo}_scene"),
            zoo: zoo.to_string(),
            what: format!("`{zoo}` under its benchmark scene (kane_sym::generate::bench_scene)."),
            options: Options { scene, ..base() },
        });
    }
    out
}

/// Regenerate the benchmark-only variants into `dir` (and their `mod.rs`); returns the paths
/// whose contents changed.
pub fn refresh_bench_models(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut changed = Vec::new();
    let mut write = |path: PathBuf, text: &str| -> Result<()> {
        if write_atomic(&path, text)? {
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
    let kept: std::collections::BTreeSet<String> =
        models.iter().map(|m| format!("{}.rs", m.module)).chain(["mod.rs".to_string()]).collect();
    for entry in std::fs::read_dir(dir).map_err(|e| KaneError::io("listing", dir, e))? {
        let path = entry.map_err(|e| KaneError::io("listing", dir, e))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        let generated = std::fs::read_to_string(&path).is_ok_and(|text| text.starts_with("// @generated"));
        if name.ends_with(".rs") && !kept.contains(&name) && generated {
            std::fs::remove_file(&path).map_err(|e| KaneError::io("removing", &path, e))?;
            changed.push(path);
        }
    }
    Ok(changed)
}
