//! How `u'` is obtained from `T u' = rhs`: a choice every form of the equations takes.

/// How to obtain `u'` from `T u' = rhs`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Inversion {
    /// Closed form by symbolic inversion when there are at most [`Inversion::AUTO_MAX_DOF`]
    /// degrees of freedom, else numeric (the generated reduced `p × p` LDLᵀ solve): the
    /// inverse of a dense `p × p` matrix has `p!`-term cofactors, so past three the closed
    /// form grows faster than it saves (BENCHMARKS.md, "Closed form or numeric solve").
    #[default]
    Auto,
    /// Always invert symbolically (closed-form `u'`).
    Symbolic,
    /// Keep `T` and the right-hand side; generated code solves numerically.
    Numeric,
}

impl Inversion {
    /// The largest number of degrees of freedom `Auto` inverts symbolically: up to `p = 3`
    /// the two forms run about level (which one leads changes between machines) and the
    /// closed form is the one people can read; from `p = 4` the solve is ahead (BENCHMARKS.md,
    /// "Closed form or numeric solve").
    pub const AUTO_MAX_DOF: usize = 3;
    /// The largest number of degrees of freedom `Symbolic` accepts under
    /// [`Simplification::Full`](crate::Simplification::Full): the fully substituted closed
    /// forms grow as `p!`, and a 6-link chain's do not fit in a build machine's memory.
    pub const SYMBOLIC_MAX_DOF: usize = 4;
}
