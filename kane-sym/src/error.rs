//! Errors that name what is wrong with a model.

use std::fmt;

/// Everything that can go wrong while building or deriving a model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum KaneError {
    /// A name was declared twice (two speeds called `u1`, a coordinate and a parameter both `m`).
    DuplicateName(String),
    /// A name is not usable (empty, or not an identifier).
    BadName(String),
    /// An expression uses a symbol the model does not know.
    UnknownSymbol {
        /// The symbol's name.
        symbol: String,
        /// Where it was found.
        context: String,
    },
    /// A velocity or angular velocity is not linear in the generalized speeds.
    NotLinearInSpeeds {
        /// Where.
        context: String,
    },
    /// A coordinate has no kinematic differential equation.
    MissingKinematics(String),
    /// Kinematic equations cannot be solved for `q'` (singular or not linear in `q'`).
    BadKinematics(String),
    /// The constraints do not fit the dependent speeds (count, or not solvable for them).
    ConstraintMismatch(String),
    /// `T` (equivalently `A2 Q A2^T`) is singular for every configuration.
    StructurallySingular(String),
    /// A frame, point or body was used before it was defined, or from another system.
    Undefined(String),
    /// A prescribed function needs a derivative of higher order than was declared.
    MissingDerivative(String),
    /// Something the symbolic engine returned could not be turned into code.
    Unsupported(String),
    /// Emitting code failed.
    Emit(String),
    /// Writing generated files failed.
    Io(String),
}

impl fmt::Display for KaneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KaneError::DuplicateName(n) => write!(f, "`{n}` is declared twice"),
            KaneError::BadName(n) => write!(f, "`{n}` is not a valid name (use letters, digits and `_`, starting with a letter)"),
            KaneError::UnknownSymbol { symbol, context } => {
                write!(f, "unknown symbol `{symbol}` in {context}: declare it as a coordinate, speed, parameter or input")
            }
            KaneError::NotLinearInSpeeds { context } => write!(f, "{context} is not linear in the generalized speeds"),
            KaneError::MissingKinematics(q) => write!(f, "coordinate `{q}` has no kinematic differential equation"),
            KaneError::BadKinematics(s) => write!(f, "kinematic equations: {s}"),
            KaneError::ConstraintMismatch(s) => write!(f, "constraints: {s}"),
            KaneError::StructurallySingular(s) => write!(f, "T is structurally singular: {s}"),
            KaneError::Undefined(s) => write!(f, "undefined: {s}"),
            KaneError::MissingDerivative(s) => write!(f, "{s}"),
            KaneError::Unsupported(s) => write!(f, "unsupported: {s}"),
            KaneError::Emit(s) => write!(f, "code generation: {s}"),
            KaneError::Io(s) => write!(f, "i/o: {s}"),
        }
    }
}

impl std::error::Error for KaneError {}

/// Result with [`KaneError`].
pub type Result<T> = std::result::Result<T, KaneError>;
