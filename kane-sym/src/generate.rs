//! Deriving and emitting a model in one call, for `build.rs` scripts and the `kane derive`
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
//! Files are written as one batch by [`crate::write`] (each through an exclusive temporary in
//! its directory, then a rename), and only when their contents change, so a failed or
//! concurrent run never leaves a half-written module and unchanged models do not trigger
//! rebuilds. Every model is derived and emitted, and every destination checked, before the
//! first file is written: an error in one leaves all files as they were.

use crate::error::{KaneError, Result};
use crate::inversion::Inversion;
#[cfg(feature = "cas")]
use crate::kane;
use crate::progress::{Progress, Stage, stage};
#[cfg(feature = "cas")]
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
    /// Emit `manifold_derivatives`: a contact set's derivatives of `u'` and of the contact
    /// forces along its constraint manifold ([`crate::tree::Tree::derive_contacts`]; refused
    /// by name elsewhere, where `JointSpace::u_dot_derivatives` is the derivatives' form).
    pub manifold_derivatives: bool,
    /// Emit kinetic and potential energy, where the model defines them.
    pub energy: bool,
    /// Emit `u_dot_corrected` (u' with the acceleration-level constraints shifted by a
    /// caller's `shift`), which Baumgarte stabilization integrates; models without constraints
    /// have nothing to shift and skip it.
    pub stabilization: bool,
    /// The joint-space functions a controller calls (mass matrix, bias, gravity, inverse
    /// dynamics); none by default.
    pub joint_space: crate::JointSpace,
    /// Code generation settings.
    pub codegen: Config,
    /// Who is told the derivation's stages ([`crate::progress`]); nobody by default.
    pub progress: crate::progress::Progress,
}

#[cfg(feature = "cas")]
impl Options {
    /// What the symbolic stages derive for these options.
    pub fn outputs(&self) -> kane::Outputs {
        kane::Outputs { constraint_forces: self.constraint_forces, energy: self.energy, corrected: self.stabilization }
    }
}

impl Default for Options {
    fn default() -> Self {
        Options {
            scene: crate::Scene::default(),
            inversion: Inversion::Auto,
            constraint_forces: true,
            linearization: false,
            manifold_derivatives: false,
            energy: false,
            stabilization: false,
            joint_space: crate::JointSpace::default(),
            codegen: Config::new(),
            progress: crate::progress::Progress::none(),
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
    /// Whether [`Generator::generate`] changed the file (an identical file is left untouched,
    /// so Cargo does not rebuild what includes it).
    pub changed: bool,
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
    /// Where [`Generator::markdown_dir`] wrote the model's equations, if it was asked to.
    pub markdown: Option<PathBuf>,
    /// Whether that page changed.
    pub markdown_changed: bool,
}

/// A model derived, solved and lowered: ready to be emitted any number of times (f64 and
/// f32, with and without a `Model` impl) without deriving it again.
#[derive(Clone, Debug)]
pub struct Derived {
    equations: Equations,
    derive_seconds: f64,
    lower_seconds: f64,
    closed_form: bool,
    progress: Progress,
}

/// Derive `system` under `options` (its scene, inversion and outputs; not its `codegen`).
#[cfg(feature = "cas")]
pub fn derive(system: &System, options: &Options) -> Result<Derived> {
    options.progress.scope(|| derive_observed(system, options)).map(|d| d.observed(&options.progress))
}

/// [`derive`], its stages reported to the observer in scope.
#[cfg(feature = "cas")]
fn derive_observed(system: &System, options: &Options) -> Result<Derived> {
    let t0 = Instant::now();
    stage(Stage::Checking);
    let scened;
    let system = if options.scene.fixed.is_empty() && options.scene.absent_inputs.is_empty() {
        system
    } else {
        scened = options.scene.apply(system)?;
        &scened
    };
    crate::joint_space::check(system, options.joint_space)?;
    check_derivatives(system, options)?;
    if options.manifold_derivatives {
        let what = format!(
            "`manifold_derivatives` of `{}`: they are a tree's contact set's (`Tree::derive_contacts`); a `System`'s derivatives along its constraints are its linearization (`Options::linearization`)",
            system.name()
        );
        return Err(KaneError::Unsupported { what });
    }
    let eqs = kane::derive_for(system, options.outputs())?;
    let constraint_forces = options.constraint_forces && eqs.n_independent < eqs.n_speeds();
    stage(Stage::Solving);
    let sol = eqs.solve_for(options.inversion, kane::Outputs { constraint_forces, ..options.outputs() })?;
    if options.joint_space.any() {
        stage(Stage::JointSpace);
    }
    // The derivatives are formed from the mass matrix and the inverse dynamics: derived for
    // them, emitted only if asked for.
    let wanted = options.joint_space;
    let with_helpers = crate::JointSpace {
        mass_matrix: wanted.mass_matrix || wanted.mass_matrix_inverse,
        inverse_dynamics: wanted.inverse_dynamics || wanted.inverse_dynamics_derivatives,
        ..wanted
    };
    let joint_space = crate::joint_space::derive(system, &eqs, with_helpers)?;
    let derive_seconds = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let frames: Vec<String> = if options.joint_space.kinematics() {
        system.kinematic_frame_names().into_iter().map(String::from).collect()
    } else {
        vec![]
    };
    stage(Stage::Lowering);
    let mut equations = crate::lower::lower_all(&eqs, &sol, &joint_space, &frames)?;
    if options.linearization {
        equations.linearization = Some(eqs.dependent_coordinates()?);
    }
    equations.unit_norm = system.unit_norm.clone();
    system_derivatives(&mut equations, wanted)?;
    let closed_form = matches!(sol.u_dot, kane::Accelerations::Explicit(_));
    let lower_seconds = t1.elapsed().as_secs_f64();
    Ok(Derived { equations, derive_seconds, lower_seconds, closed_form, progress: Progress::none() })
}

/// A `System`'s derivatives that `wanted` asks for, after its other outputs; the mass matrix
/// and inverse dynamics they were formed from are dropped unless asked for too.
#[cfg(feature = "cas")]
fn system_derivatives(equations: &mut Equations, wanted: crate::JointSpace) -> Result<()> {
    if !wanted.any_derivative() {
        return Ok(());
    }
    stage(Stage::Derivatives);
    let mut derived = vec![];
    if wanted.mass_matrix_inverse {
        derived.push(crate::derivatives::system_mass_matrix_inverse(equations));
    }
    if wanted.inverse_dynamics_derivatives {
        derived.push(crate::derivatives::system_inverse_dynamics_derivatives(equations));
    }
    if wanted.u_dot_derivatives {
        derived.push(crate::derivatives::system_u_dot_derivatives(equations)?);
    }
    equations.outputs.retain(|o| match o.name.as_str() {
        "mass_matrix" => wanted.mass_matrix,
        "inverse_dynamics" => wanted.inverse_dynamics,
        _ => true,
    });
    equations.outputs.extend(derived);
    Ok(())
}

/// Refuse `u_dot_derivatives` of `system` before deriving where they would not be defined:
/// without `u'` in closed form (they differentiate it), or with coordinates of unit norm (a
/// quaternion's four partials are not the tangent space's three; a tree's recursive forms
/// have those).
#[cfg(feature = "cas")]
fn check_derivatives(system: &System, options: &Options) -> Result<()> {
    if !options.joint_space.u_dot_derivatives {
        return Ok(());
    }
    let n = system.symbols.speeds.len();
    let closed = match options.inversion {
        Inversion::Symbolic => true,
        Inversion::Numeric => false,
        Inversion::Auto => n <= Inversion::AUTO_MAX_DOF,
    };
    let why = if !closed {
        format!("its u' is solved numerically ({n} speeds, `{:?}`); they need `Inversion::Symbolic`", options.inversion)
    } else if !system.unit_norm.is_empty() {
        "it has coordinates of unit norm (a quaternion), whose tangent space a `System` does not know; derive the tree's recursive form".into()
    } else {
        return Ok(());
    };
    Err(KaneError::Unsupported { what: format!("`u_dot_derivatives` of `{}`: {why}", system.name()) })
}

impl Derived {
    /// Equations formed without the dense derivation (a robot's recursive form), in
    /// `derive_seconds`.
    pub(crate) fn of(equations: Equations, derive_seconds: f64) -> Derived {
        Derived { equations, derive_seconds, lower_seconds: 0.0, closed_form: false, progress: Progress::none() }
    }

    /// This derivation, its emission reported to `progress`.
    pub(crate) fn observed(mut self, progress: &Progress) -> Derived {
        self.progress = progress.clone();
        self
    }

    /// The code generator's view of the model.
    pub fn equations(&self) -> &Equations {
        &self.equations
    }

    /// The model's closed forms for people: [`kane_codegen::ClosedForms`] (`.text()` for a
    /// console or a snapshot, `.markdown()` for a page with LaTeX).
    pub fn closed_forms(&self) -> kane_codegen::ClosedForms<'_> {
        kane_codegen::ClosedForms::of(&self.equations)
    }

    /// Emit the module with `config`.
    pub fn emit(&self, config: &Config) -> Result<Generated> {
        let t = Instant::now();
        let emitted = self
            .progress
            .scope(|| {
                stage(Stage::Emitting);
                kane_codegen::emit_reporting(&self.equations, config, &mut crate::progress::items)
            })
            .map_err(|source| KaneError::Emit { model: self.equations.name.clone(), source })?;
        Ok(Generated {
            name: self.equations.name.clone(),
            path: PathBuf::new(),
            changed: false,
            source: emitted.source,
            derive_seconds: self.derive_seconds,
            emit_seconds: self.lower_seconds + t.elapsed().as_secs_f64(),
            counts: emitted.counts,
            closed_form: self.closed_form,
            markdown: None,
            markdown_changed: false,
        })
    }
}

/// Derive `system` and emit its module with `options.codegen`.
#[cfg(feature = "cas")]
pub fn derive_and_emit(system: &System, options: &Options) -> Result<Generated> {
    derive(system, options)?.emit(&options.codegen)
}

/// Write `contents` to `path` as a batch of one ([`crate::write::write_all`]: an exclusive
/// temporary beside it, synced, renamed over it; a destination that is not a regular file is
/// refused), leaving the file untouched if it already matches; returns whether it changed.
pub fn write_atomic(path: &Path, contents: &str) -> Result<bool> {
    Ok(crate::write::write_all(&[(path, contents)])?[0])
}

/// Where a model comes from.
#[derive(Clone, Debug)]
enum Source {
    /// A zoo model by name ([`crate::models::by_module_name`]).
    #[cfg(feature = "cas")]
    Zoo(String),
    /// The user's own.
    #[cfg(feature = "cas")]
    System(Box<System>),
    /// Derived already (a robot's recursive form, [`crate::urdf::Import::derive_file`]).
    Derived(Box<Derived>),
    /// A kinematic tree, derived in its form.
    Tree(Box<crate::tree::Tree>, crate::tree::Form),
}

/// A model to emit: a system still to derive, or one derived already.
enum Resolved<'a> {
    #[cfg(feature = "cas")]
    System(Box<std::borrow::Cow<'a, System>>),
    Derived(&'a Derived),
    Tree(&'a crate::tree::Tree, crate::tree::Form),
}

impl Resolved<'_> {
    fn name(&self) -> &str {
        match self {
            #[cfg(feature = "cas")]
            Resolved::System(s) => s.name(),
            Resolved::Derived(d) => &d.equations.name,
            Resolved::Tree(t, _) => t.name(),
        }
    }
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
    markdown_dir: Option<PathBuf>,
}

impl Generator {
    /// No models yet; defaults from [`Options::default`].
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a system of your own, written to `<its name>.rs` under the generator's options.
    #[cfg(feature = "cas")]
    pub fn system(&mut self, system: System) -> &mut Self {
        self.models.push((Source::System(Box::new(system)), None));
        self
    }
    /// Add a system with options of its own (its scene, outputs and code generation),
    /// ignoring the generator's.
    #[cfg(feature = "cas")]
    pub fn system_with(&mut self, system: System, options: Options) -> &mut Self {
        self.models.push((Source::System(Box::new(system)), Some(options)));
        self
    }
    /// Add a model derived already (a robot's recursive form from
    /// [`crate::urdf::Import::derive_file`]), emitted under `options`' code generation.
    pub fn derived(&mut self, derived: Derived, options: Options) -> &mut Self {
        self.models.push((Source::Derived(Box::new(derived)), Some(options)));
        self
    }
    /// Add a kinematic tree of your own (an arm built in a `build.rs`, a robot read with
    /// [`crate::urdf::Import::tree_file`]), derived in `form` under the generator's options.
    pub fn tree(&mut self, tree: crate::tree::Tree, form: crate::tree::Form) -> &mut Self {
        self.models.push((Source::Tree(Box::new(tree), form), None));
        self
    }
    /// Add a tree with options of its own, ignoring the generator's.
    pub fn tree_with(&mut self, tree: crate::tree::Tree, form: crate::tree::Form, options: Options) -> &mut Self {
        self.models.push((Source::Tree(Box::new(tree), form), Some(options)));
        self
    }
    /// Add a model of the zoo by name (see [`crate::models::NAMES`]).
    #[cfg(feature = "cas")]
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
    /// The joint-space functions to emit ([`Options::joint_space`]).
    pub fn joint_space(&mut self, wanted: crate::JointSpace) -> &mut Self {
        self.options.joint_space = wanted;
        self
    }
    /// Also write each model's equations as Markdown with LaTeX to `<dir>/<name>.md`
    /// ([`Derived::closed_forms`]), for people to read beside the code.
    pub fn markdown_dir(&mut self, dir: impl Into<PathBuf>) -> &mut Self {
        self.markdown_dir = Some(dir.into());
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
        // Systems and file names first: an unknown zoo model or two files of one name are
        // refused before any derivation.
        let mut models: Vec<(Resolved<'_>, &Options)> = Vec::new();
        let mut stems = std::collections::BTreeSet::new();
        for (source, options) in &self.models {
            let model = match source {
                #[cfg(feature = "cas")]
                Source::Zoo(name) => {
                    let unknown =
                        || KaneError::UnknownModel { name: name.clone(), known: crate::models::NAMES.to_vec() };
                    let system = crate::models::by_module_name(name).ok_or_else(unknown)??;
                    Resolved::System(Box::new(std::borrow::Cow::Owned(system)))
                }
                #[cfg(feature = "cas")]
                Source::System(system) => Resolved::System(Box::new(std::borrow::Cow::Borrowed(system.as_ref()))),
                Source::Derived(derived) => Resolved::Derived(derived),
                Source::Tree(tree, form) => Resolved::Tree(tree, *form),
            };
            let name = model.name().to_string();
            let variants = self.variants.iter().map(|(suffix, _)| format!("{name}_{suffix}"));
            for stem in std::iter::once(name.clone()).chain(variants) {
                if !stems.insert(stem.clone()) {
                    return Err(KaneError::DuplicateName { name: format!("{stem}.rs") });
                }
            }
            models.push((model, options.as_ref().unwrap_or(&self.options)));
        }
        let mut out = Vec::new();
        let mut pages = Vec::new();
        for (model, options) in &models {
            let derived = match model {
                #[cfg(feature = "cas")]
                Resolved::System(system) => std::borrow::Cow::Owned(derive(system, options)?),
                Resolved::Derived(derived) => std::borrow::Cow::Borrowed(*derived),
                Resolved::Tree(tree, form) => std::borrow::Cow::Owned(tree.derive(*form, options)?),
            };
            let name = model.name();
            let mut g = derived.emit(&options.codegen)?;
            g.path = dir.join(format!("{name}.rs"));
            if let Some(md) = &self.markdown_dir {
                pages.push((out.len(), md.join(format!("{name}.md")), derived.closed_forms().markdown()));
            }
            out.push(g);
            for (suffix, config) in &self.variants {
                let mut g = derived.emit(config)?;
                g.path = dir.join(format!("{name}_{suffix}.rs"));
                out.push(g);
            }
        }
        write_batch(&mut out, pages)?;
        Ok(out)
    }
}

/// Write the modules of `out` and the `pages` (`(index in out, path, text)`) as one batch
/// ([`crate::write::write_all`]), noting in `out` what changed.
fn write_batch(out: &mut [Generated], pages: Vec<(usize, PathBuf, String)>) -> Result<()> {
    let modules = out.iter().map(|g| (g.path.as_path(), g.source.as_str()));
    let files: Vec<(&Path, &str)> =
        modules.chain(pages.iter().map(|(_, p, text)| (p.as_path(), text.as_str()))).collect();
    let changed = crate::write::write_all(&files)?;
    let (modules, pages_changed) = changed.split_at(out.len());
    for (g, changed) in out.iter_mut().zip(modules) {
        g.changed = *changed;
    }
    for ((k, path, _), changed) in pages.into_iter().zip(pages_changed) {
        out[k].markdown_changed = *changed;
        out[k].markdown = Some(path);
    }
    Ok(())
}
