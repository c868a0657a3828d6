//! The project's own machinery, kept out of the library: regenerating the models committed in
//! `kane-runtime/src/models` (and their index) and the benchmark-only variants in
//! `examples/benches/models`, through kane-sym's public `Generator`, the same path a user's
//! `build.rs` takes. Run it as `cargo xtask refresh`; `cargo test` fails when a committed file is
//! stale and names that command.

use kane_sym::generate::{Generator, Options, write_atomic};
use kane_sym::{Inversion, Result};
use std::path::{Path, PathBuf};

/// The workspace root (the parent of this crate).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask lives in the workspace").to_path_buf()
}

/// Where kane-runtime's generated models live, relative to the workspace root.
pub const RUNTIME_MODELS_DIR: &str = "kane-runtime/src/models";

fn io_error(action: &'static str, path: &Path, source: std::io::Error) -> kane_sym::KaneError {
    kane_sym::KaneError::Io { path: path.to_path_buf(), action, source: std::sync::Arc::new(source) }
}

/// Regenerate everything committed; returns the paths whose contents changed.
pub fn refresh() -> Result<Vec<PathBuf>> {
    let root = workspace_root();
    let mut changed = refresh_runtime_models(&root.join(RUNTIME_MODELS_DIR))?;
    changed.extend(refresh_bench_models(&root.join(BENCH_MODELS_DIR))?);
    changed.extend(refresh_robots(&root)?);
    Ok(changed)
}

/// The robots whose URDF files are in `robots/urdf` and whose generated modules kane-robots
/// commits (`robots/src/<name>.rs`).
pub const ROBOTS: &[&str] = &["panda", "ur5", "solo12"];

/// The robots kane-robots also commits with a floating base, as `<name>_floating`.
pub const FLOATING_ROBOTS: &[&str] = &["solo12"];

/// Where kane-robots keeps the URDF files and the generated modules, relative to the root.
pub const ROBOTS_DIR: &str = "robots";

/// Options for a committed robot: forward dynamics by the numeric solve (no closed form of a
/// 6- to 12-joint inverse), the joint-space functions, libm (no_std) and a `Model` impl.
pub fn robot_options() -> Options {
    let mut o =
        Options { inversion: Inversion::Numeric, joint_space: kane_sym::JointSpace::all(), ..Options::default() };
    o.codegen.model_impl("kane_runtime").command(REFRESH_COMMAND);
    o
}

/// The robot `name` read from its committed URDF file.
pub fn robot_system(root: &Path, name: &str) -> Result<kane_sym::System> {
    kane_sym::urdf::Import::new().name(name).file(root.join(ROBOTS_DIR).join("urdf").join(format!("{name}.urdf")))
}

/// Regenerate kane-robots' modules from the URDF files; returns the paths that changed.
pub fn refresh_robots(root: &Path) -> Result<Vec<PathBuf>> {
    let mut generator = Generator::new();
    generator.out_dir(root.join(ROBOTS_DIR).join("src"));
    for name in ROBOTS {
        generator.system_with(robot_system(root, name)?, robot_options());
    }
    for name in FLOATING_ROBOTS {
        let file = root.join(ROBOTS_DIR).join("urdf").join(format!("{name}.urdf"));
        let system = kane_sym::urdf::Import::new().floating_base(true).name(&format!("{name}_floating")).file(file)?;
        generator.system_with(system, robot_options());
    }
    written(generator)
}

/// The command that regenerates the models committed in `kane-runtime/src/models`.
pub const REFRESH_COMMAND: &str = "cargo xtask refresh";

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

/// Regenerate the zoo models that kane-runtime compiles in, and their index `mod.rs`, into
/// `dir`; returns the paths whose contents changed. Needs kane-sym only, so it works even when
/// kane-runtime does not compile (after a change of the `Model` trait made the files stale).
pub fn refresh_runtime_models(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut generator = Generator::new();
    generator.out_dir(dir);
    let mut titles = Vec::new();
    for name in RUNTIME_MODELS {
        let system = kane_sym::models::by_module_name(name).expect("runtime models are zoo models")?;
        titles.push(system.title().to_string());
        generator.system_with(system, runtime_model_options(name));
    }
    let mut changed = written(generator)?;
    let index = dir.join("mod.rs");
    if write_atomic(&index, &runtime_index(&titles))? {
        changed.push(index);
    }
    Ok(changed)
}

/// Run `generator`, returning the files whose contents it changed.
fn written(generator: Generator) -> Result<Vec<PathBuf>> {
    Ok(generator.generate()?.into_iter().filter(|g| g.changed).map(|g| g.path).collect())
}

/// The runtime models that come in several partitions of their speeds.
const PARTITIONED: [&str; 2] = ["four_bar", "chaplygin_sleigh"];

/// kane-runtime's `models/mod.rs`: one module per runtime model, documented by its title,
/// `ALL`, the partitions of the models that have several (for `Partitioned`), and `by_name`.
fn runtime_index(titles: &[String]) -> String {
    let mut s = format!(
        "// @generated by `{REFRESH_COMMAND}`. Do not edit by hand.\n\
         //! Models compiled into the runtime: the paper's examples and the zoo's classics.\n\
         //!\n\
         //! Every file here is generated by `{REFRESH_COMMAND}` (see each one's first line) and\n\
         //! committed; `cargo test` fails when one is stale. Do not edit them by hand.\n\n\
         use crate::Model;\n\n"
    );
    for (name, title) in RUNTIME_MODELS.iter().zip(titles) {
        // A partition says which speeds it makes dependent (its title is the base model's).
        let partition = PARTITIONED.iter().flat_map(|base| kane_sym::models::partitions(base)).find(|(m, _)| m == name);
        let deps = partition.map(|(_, d)| format!("; dependent speeds `{}`", d.join("`, `"))).unwrap_or_default();
        s.push_str(&format!("/// {title}{deps}.\n#[rustfmt::skip]\npub mod {name};\n"));
    }
    s.push_str("\n/// Every compiled-in model.\npub const ALL: &[&dyn Model] = &[\n");
    for name in RUNTIME_MODELS {
        s.push_str(&format!("    &{name}::Model,\n"));
    }
    s.push_str("];\n");
    for base in PARTITIONED {
        let members: Vec<String> =
            kane_sym::models::partitions(base).into_iter().map(|(m, _)| format!("&{m}::Model")).collect();
        s.push_str(&format!(
            "\n/// The partitions of `{base}`, for [`crate::Partitioned`].\npub const {}_PARTITIONS: &[&dyn Model] = &[{}];\n",
            base.to_uppercase(),
            members.join(", ")
        ));
    }
    s.push_str("\n/// The compiled-in model called `name`.\npub fn by_name(name: &str) -> Option<&'static dyn Model> {\n    ALL.iter().copied().find(|m| m.name() == name)\n}\n");
    s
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
pub fn bench_scene(name: &str) -> Option<kane_sym::Scene> {
    if let Some(n) = name.strip_prefix("pendulum_cart_").and_then(|n| n.parse::<usize>().ok()) {
        let mut scene = kane_sym::Scene::new().fix("g", (981, 100)).expect("a valid value").without_input("F");
        for i in 0..=n {
            scene = scene.fix(&format!("m{i}"), 1).expect("a valid value");
        }
        for i in 1..=n {
            scene = scene.fix(&format!("l{i}"), 1).expect("a valid value");
        }
        return Some(scene);
    }
    if name == "whipple_bicycle" {
        let mut scene = kane_sym::Scene::new().without_input("T_thetaR");
        for (n, num, den) in kane_sym::models::BENCHMARK_PARAMETERS {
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
        let system = kane_sym::models::by_name(zoo).expect("zoo").expect("builds");
        let p = system.n_independent();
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
            what: format!("`{zoo}` under its benchmark scene (xtask::bench_scene)."),
            options: Options { scene, ..base() },
        });
    }
    out
}

/// Regenerate the benchmark-only variants into `dir` (and their `mod.rs`); returns the paths
/// whose contents changed.
pub fn refresh_bench_models(dir: &Path) -> Result<Vec<PathBuf>> {
    let models = bench_models();
    let mut index = format!(
        "// @generated by `{REFRESH_COMMAND}`. Do not edit by hand.\n//! Model variants compiled only into the `u_dot` benchmark (see `xtask::bench_models`).\n#![allow(dead_code, clippy::all)]\n\n"
    );
    let mut generator = Generator::new();
    generator.out_dir(dir);
    for m in &models {
        let mut system = kane_sym::models::by_module_name(&m.zoo).expect("bench models are zoo models")?;
        system.rename(&m.module)?;
        generator.system_with(system, m.options.clone());
        index.push_str(&format!("/// {}\n#[rustfmt::skip]\npub mod {};\n", m.what, m.module));
    }
    let mut changed = written(generator)?;
    index.push_str("\n/// Every variant.\npub const ALL: &[&dyn kane_runtime::Model] = &[\n");
    for m in &models {
        index.push_str(&format!("    &{}::Model,\n", m.module));
    }
    index.push_str("];\n");
    let path = dir.join("mod.rs");
    if write_atomic(&path, &index)? {
        changed.push(path);
    }
    // A variant no longer in the list (a renamed one: `Inversion::AUTO_MAX_DOF` decides
    // which inversion is the "other" one) would stay behind, unreferenced: remove the
    // generated files that `mod.rs` no longer names, and only those.
    let kept: std::collections::BTreeSet<String> =
        models.iter().map(|m| format!("{}.rs", m.module)).chain(["mod.rs".to_string()]).collect();
    for entry in std::fs::read_dir(dir).map_err(|e| io_error("listing", dir, e))? {
        let path = entry.map_err(|e| io_error("listing", dir, e))?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default().to_string();
        let generated = std::fs::read_to_string(&path).is_ok_and(|text| text.starts_with("// @generated"));
        if name.ends_with(".rs") && !kept.contains(&name) && generated {
            std::fs::remove_file(&path).map_err(|e| io_error("removing", &path, e))?;
            changed.push(path);
        }
    }
    Ok(changed)
}
