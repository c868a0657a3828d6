//! Emitting Rust source from [`Equations`].
//!
//! The output is one module of plain functions that read named inputs from caller-provided
//! arrays and write into caller-provided arrays: no allocation, no panics, only `core` plus
//! `libm` for elementary functions, so it builds inside `#![no_std]` crates. The file has no
//! inner attributes, so it can be `include!`d from `OUT_DIR` as well as used as a module file.

mod ast;
mod constants;
mod counts;
mod errors;
mod expr;
mod function;
mod linearize;
mod model_impl;
mod module;
mod parts;
mod solve;
mod table;
mod typed_impl;
mod unit_norm;

pub use counts::OpCounts;
pub use module::{Emitted, emit, emit_reporting, emit_with_counts};

use crate::rational::Precision;

/// How elementary functions are called.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum MathBackend {
    /// `::libm::sin(x)`: works under `#![no_std]`; the user crate depends on `libm`.
    #[default]
    Libm,
    /// `f64::sin(x)`: needs `std`.
    Std,
}

/// Options for [`emit`].
#[derive(Clone, Debug)]
pub struct Config {
    pub(crate) precision: Precision,
    pub(crate) math: MathBackend,
    pub(crate) runtime_path: Option<String>,
    pub(crate) command: String,
}

impl Default for Config {
    fn default() -> Self {
        Config {
            precision: Precision::F64,
            math: MathBackend::Libm,
            runtime_path: None,
            command: "kane-codegen".into(),
        }
    }
}

impl Config {
    /// Defaults: `f64`, `libm`, standalone (no `kane_runtime::Model` impl).
    pub fn new() -> Self {
        Self::default()
    }
    /// Floating-point type of the generated code.
    pub fn precision(&mut self, precision: Precision) -> &mut Self {
        self.precision = precision;
        self
    }
    /// How elementary functions are called.
    pub fn math(&mut self, math: MathBackend) -> &mut Self {
        self.math = math;
        self
    }
    /// Also implement kane-runtime's traits on a `struct Model`, reaching the runtime crate at
    /// `path` (`"::kane_runtime"`, or `"crate"` inside kane-runtime itself): the typed traits
    /// of `kane_runtime::typed` for the functions the module has (`Dynamics`, `MassMatrix`,
    /// ..., in `f64` or `f32`), and in `f64` the dynamic `kane_runtime::Model` (slices, `f64`
    /// only, so an `f32` module implements the typed traits alone).
    pub fn model_impl(&mut self, path: impl Into<String>) -> &mut Self {
        self.runtime_path = Some(path.into());
        self
    }
    /// The command named in the generated file's banner.
    pub fn command(&mut self, command: impl Into<String>) -> &mut Self {
        self.command = command.into();
        self
    }
}

/// Why emission failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EmitError {
    /// A model, variable or output name is not usable as a Rust identifier.
    BadName(String),
    /// Two names map to the same Rust identifier.
    NameClash(String),
    /// A literal cannot be represented.
    Literal(String),
    /// The requested combination is not supported (an internal limit the message names).
    Unsupported(String),
    /// Sizes do not agree (e.g. `T` is not `n × n`).
    Shape(String),
}

impl std::fmt::Display for EmitError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            EmitError::BadName(s) => write!(f, "not a usable name: {s}"),
            EmitError::NameClash(s) => write!(f, "names clash: {s}"),
            EmitError::Literal(s) => write!(f, "literal: {s}"),
            EmitError::Unsupported(s) => write!(f, "unsupported: {s}"),
            EmitError::Shape(s) => write!(f, "shape: {s}"),
        }
    }
}

impl std::error::Error for EmitError {}
