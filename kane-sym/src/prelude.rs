//! What writing a model and its build script takes: `use kane_sym::prelude::*;`.
//!
//! ```
//! use kane_sym::prelude::*;
//! let mut s = System::new("pendulum")?;
//! let theta = s.coordinate("theta")?;
//! let l = s.parameter("l")?;
//! let height = -(&l * &theta.cos()); // `cos` comes from `AtomCore`
//! assert!(height.to_string().contains("cos"));
//! let g = number(9.80665)?; // an exact constant
//! assert_eq!(g, number("9.80665")?);
//! # Ok::<(), KaneError>(())
//! ```

pub use crate::generate::{Derived, Generated, Generator, Options};
pub use crate::{
    Atom, AtomCore, Axis, Config, Frame, Inertia, Inversion, KaneError, MathBackend, Point, Precision, Scene,
    Simplification, System, Vector, number,
};
