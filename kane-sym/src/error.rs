//! Errors that name what is wrong with a model, and where.
//!
//! Every variant carries the names it is about (symbol, point, frame, file) as data, and its
//! `Display` is one sentence a user can act on. Errors from below (the code generator, the file
//! system) are kept as [`std::error::Error::source`].

use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

/// Everything that can go wrong while building, deriving, emitting or writing a model.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum KaneError {
    /// A name does not follow the rule ([`kane_codegen::NAME_RULE`]).
    BadName {
        /// The name as given.
        name: String,
        /// What was being named (`parameter`, `model`, ...).
        what: &'static str,
    },
    /// A name that means something already (`t` is every model's time).
    ReservedName {
        /// The name.
        name: String,
        /// What it already means.
        meaning: &'static str,
    },
    /// A name was declared twice (two speeds called `u1`, a coordinate and a parameter both `m`).
    DuplicateName {
        /// The name.
        name: String,
    },
    /// A name that the model does not declare with the role it is used in.
    NotDeclared {
        /// The name (or the expression) used.
        name: String,
        /// The role it was looked up as (`parameter`, `input`, `coordinate`, `speed`).
        role: &'static str,
        /// The model.
        model: String,
    },
    /// An expression uses a symbol the model does not know.
    UnknownSymbol {
        /// The symbol's name.
        symbol: String,
        /// Where it was found.
        context: String,
    },
    /// A point, frame or body was used before it was defined, or from another system.
    Undefined {
        /// What it is (`point #3`, `frame #2`, ...).
        what: String,
    },
    /// A velocity or angular velocity is not linear in the generalized speeds.
    NotLinearInSpeeds {
        /// Where.
        context: String,
    },
    /// A coordinate has no kinematic differential equation.
    MissingKinematics {
        /// The coordinate.
        coordinate: String,
    },
    /// Kinematic equations cannot be solved for `q'` (singular or not linear in `q'`).
    BadKinematics {
        /// What is wrong.
        detail: String,
    },
    /// The constraints do not fit the dependent speeds (count, or not solvable for them).
    ConstraintMismatch {
        /// What is wrong.
        detail: String,
    },
    /// A speed moves nothing: it appears in no velocity, angular velocity or constraint.
    UnusedSpeed {
        /// The speed.
        speed: String,
    },
    /// `Q` (or `A2 Q A2^T`) is singular at every configuration: some combination of speeds
    /// carries no mass.
    StructurallySingular {
        /// Which matrix (`Q`, `A2 Q A2^T`).
        matrix: &'static str,
        /// A combination of the independent speeds that the matrix maps to zero, written out
        /// (`u3 - u4`), found numerically at random configurations.
        null_combination: String,
    },
    /// A prescribed function needs a derivative of higher order than was declared.
    MissingDerivative {
        /// The input whose derivative is needed.
        input: String,
        /// The order needed.
        order: usize,
    },
    /// A value given for a parameter (or a constant) is not a finite exact number.
    BadValue {
        /// The parameter (empty for a constant).
        name: String,
        /// The value as given.
        value: String,
        /// Why it is refused.
        why: &'static str,
    },
    /// No model of this name in the zoo.
    UnknownModel {
        /// The name asked for.
        name: String,
        /// The zoo's names.
        known: Vec<&'static str>,
    },
    /// A robot description (URDF) that cannot be read as a mechanism.
    Urdf {
        /// The file (or `<text>` for a string).
        source_name: String,
        /// Where in it: `joint \`elbow\``, `link \`base\``, `line 3, column 7`.
        at: String,
        /// What is wrong there.
        problem: String,
    },
    /// A MuJoCo model (MJCF, [`crate::mjcf`]) that cannot be read as a mechanism, or asks for
    /// what kane does not model.
    Mjcf {
        /// The file (or the name given for a string).
        source_name: String,
        /// Where in it: a body, a joint or an element, by name (`body torso, joint knee`).
        at: String,
        /// What is wrong there.
        problem: String,
    },
    /// A kinematic tree ([`crate::tree::Tree`]) built in Rust that is not a mechanism.
    Tree {
        /// The model.
        model: String,
        /// Where in it: `joint \`elbow\``, `link \`base\``.
        at: String,
        /// What is wrong there.
        problem: String,
    },
    /// Something the model asks for that kane does not do (yet).
    Unsupported {
        /// What.
        what: String,
    },
    /// Emitting code failed.
    Emit {
        /// The model.
        model: String,
        /// The code generator's error.
        source: kane_codegen::EmitError,
    },
    /// Writing generated files failed.
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done (`creating`, `writing`, `renaming onto`, ...).
        action: &'static str,
        /// The operating system's error.
        source: Arc<std::io::Error>,
    },
    /// An output's destination exists and is not a regular file (a symbolic link, a directory,
    /// a FIFO, a socket, a device): it is refused rather than followed, replaced or read
    /// ([`crate::write`]).
    NotARegularFile {
        /// The destination as given.
        path: PathBuf,
        /// What it is (`symbolic link`, `directory`, `FIFO`, `character device`, ...).
        kind: &'static str,
    },
    /// Two outputs of one command name the same file (`out/a.rs` and `out/../out/a.rs`), so
    /// one would silently replace the other ([`crate::write`]).
    SameOutput {
        /// The first output's path as given.
        first: PathBuf,
        /// The second output's path as given.
        second: PathBuf,
    },
    /// `OUT_DIR` is not set (not inside a build script) and no output directory was given.
    NoOutDir,
    /// The symbolic engine failed inside a kane stage (a bug in kane or in the engine): the
    /// stage and the engine's message.
    Internal {
        /// The stage of the pipeline (`deriving`, `solving for u'`, ...).
        stage: &'static str,
        /// The engine's panic message.
        message: String,
    },
}

impl KaneError {
    pub(crate) fn io(action: &'static str, path: impl Into<PathBuf>, e: std::io::Error) -> Self {
        KaneError::Io { path: path.into(), action, source: Arc::new(e) }
    }

    pub(crate) fn unsupported(what: impl Into<String>) -> Self {
        KaneError::Unsupported { what: what.into() }
    }

    #[cfg(feature = "cas")]
    pub(crate) fn undefined(what: impl Into<String>) -> Self {
        KaneError::Undefined { what: what.into() }
    }
}

impl fmt::Display for KaneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KaneError::BadName { name, what } => {
                write!(f, "`{name}` is not a valid {what} name: use {}", kane_codegen::NAME_RULE)
            }
            KaneError::ReservedName { name, meaning } => write!(f, "`{name}` cannot be declared: it is {meaning}"),
            KaneError::DuplicateName { name } => write!(f, "`{name}` is declared twice"),
            KaneError::NotDeclared { name, role, model } => {
                let article = if role.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
                write!(f, "`{name}` is not {article} {role} of `{model}`")
            }
            KaneError::UnknownSymbol { symbol, context } => {
                write!(
                    f,
                    "unknown symbol `{symbol}` in {context}: declare it as a coordinate, speed, parameter or input"
                )
            }
            KaneError::Undefined { what } => write!(f, "{what} is not defined in this system"),
            KaneError::NotLinearInSpeeds { context } => write!(f, "{context} is not linear in the generalized speeds"),
            KaneError::MissingKinematics { coordinate } => {
                write!(f, "coordinate `{coordinate}` has no kinematic differential equation")
            }
            KaneError::BadKinematics { detail } => write!(f, "kinematic equations: {detail}"),
            KaneError::ConstraintMismatch { detail } => write!(f, "constraints: {detail}"),
            KaneError::UnusedSpeed { speed } => {
                write!(f, "speed `{speed}` appears in no velocity, angular velocity or constraint: it moves nothing")
            }
            KaneError::StructurallySingular { matrix, null_combination } => write!(
                f,
                "{matrix} is singular at every configuration: the speeds `{null_combination}` carry no mass \
                 (a speed too many, or a body without mass or inertia)"
            ),
            KaneError::MissingDerivative { input, order } => write!(
                f,
                "`{input}` needs its derivative of order {order}: declare more derivatives of the prescribed function"
            ),
            KaneError::BadValue { name, value, why } if name.is_empty() => write!(f, "constant `{value}`: {why}"),
            KaneError::BadValue { name, value, why } => write!(f, "parameter `{name}` = `{value}`: {why}"),
            KaneError::UnknownModel { name, known } => {
                write!(f, "no model `{name}` in the zoo (known: {})", known.join(", "))
            }
            KaneError::Urdf { source_name, at, problem } | KaneError::Mjcf { source_name, at, problem } => {
                // Names and messages quote the file, which may hold line breaks or a terminal's
                // control sequences: the message stays one line of plain text.
                let [source_name, at, problem] = [source_name, at, problem].map(|t| kane_codegen::comment_text(t));
                write!(f, "{source_name}: {at}: {problem}")
            }
            KaneError::Tree { model, at, problem } => {
                let [model, at, problem] = [model, at, problem].map(|t| kane_codegen::comment_text(t));
                write!(f, "tree `{model}`: {at}: {problem}")
            }
            KaneError::Unsupported { what } => write!(f, "unsupported: {what}"),
            KaneError::Emit { model, source } => write!(f, "generating code for `{model}`: {source}"),
            KaneError::Io { path, action, source } => write!(f, "{action} {}: {source}", path.display()),
            KaneError::NotARegularFile { path, kind } => {
                write!(f, "refusing to write {}: it is a {kind}, not a regular file", path.display())
            }
            KaneError::SameOutput { first, second } if first == second => {
                write!(f, "{} is named as two outputs of one command", first.display())
            }
            KaneError::SameOutput { first, second } => write!(
                f,
                "{} and {} are the same file: two outputs of one command cannot share it",
                first.display(),
                second.display()
            ),
            KaneError::NoOutDir => write!(f, "OUT_DIR is not set (not in a build script): call out_dir()"),
            KaneError::Internal { stage, message } => {
                write!(f, "internal error while {stage}: {message} (please report it with the model)")
            }
        }
    }
}

impl std::error::Error for KaneError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            KaneError::Emit { source, .. } => Some(source),
            KaneError::Io { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
}

/// Result with [`KaneError`].
pub type Result<T> = std::result::Result<T, KaneError>;

#[cfg(feature = "cas")]
/// Run `f`, turning a panic inside the symbolic engine into [`KaneError::Internal`] naming
/// `stage`, so that no panic escapes a kane entry point.
pub(crate) fn guarded<T>(stage: &'static str, f: impl FnOnce() -> Result<T>) -> Result<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let message = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".into());
        Err(KaneError::Internal { stage, message })
    })
}
