//! [`Equations`]: everything the code generator needs to know about one derived model.
//!
//! This is the contract between `kane-sym` (which derives) and `kane-codegen` (which emits). It
//! names the model's inputs in order and holds each output as a node of one shared [`Graph`],
//! so subexpressions shared between outputs (between `u'` and the constraint forces, say) are
//! computed once per function.

use crate::ir::{Graph, NodeId};

/// How the generalized accelerations `u'` are given.
#[derive(Clone, Debug)]
pub enum Accelerations {
    /// `u'` in closed form, one expression per speed (T inverted symbolically).
    Explicit(Vec<NodeId>),
    /// The linear system `T u' = rhs` (row-major `T`, `n × n`), solved numerically by the
    /// generated code (LDLᵀ of `T = Q` without constraints, the reduced `p × p` LDLᵀ with them;
    /// fixed sizes, no allocation).
    Linear {
        /// `T`, row-major.
        t: Vec<NodeId>,
        /// The right-hand side of Eq. (19).
        rhs: Vec<NodeId>,
    },
}

/// How `u_dot_corrected` (u' with the acceleration-level constraints shifted by `shift`) is
/// given, when it is wanted.
#[derive(Clone, Debug)]
pub enum Corrected {
    /// Closed forms over the [`VarKind::Correction`](crate::VarKind::Correction) variables, one
    /// per speed (for an [`Accelerations::Explicit`] `u'`).
    Explicit(Vec<NodeId>),
    /// `T u' = rhs + [shift; 0]`: the generated code shifts the first `n - p` entries of the
    /// right-hand side of `linear_system` (for an [`Accelerations::Linear`] `u'`).
    ShiftedRhs,
}

/// A function of the state emitted entry by entry: `name(t, q, [u,] [u_dot,] p, [w,] out)`,
/// always reading `t`, `q` and `p`, the rest as [`Output::reads`] says (mass matrix, bias,
/// inverse dynamics, ...).
#[derive(Clone, Debug)]
pub struct Output {
    /// Function name, a Rust identifier.
    pub name: String,
    /// Its documentation: what it computes, units and conventions (Markdown).
    pub doc: String,
    /// Which arguments besides `t`, `q` and `p` it takes.
    pub reads: Reads,
    /// The length of `out`, as a constant expression of the module (`"NU * NU"`, `"NW"`).
    pub len: String,
    /// The entries, in `out` order.
    pub entries: Vec<NodeId>,
    /// Each entry's name, for the doc's list of closed forms.
    pub entry_names: Vec<String>,
    /// The arrays the function writes when there are more than one (`u_dot_derivatives`'s
    /// `du_dq`, `du_du`, `du_dw`), in signature order: `entries` holds them one after another
    /// and `len` is their total. Empty: one array, `out`.
    pub arrays: Vec<OutArray>,
}

/// One of the arrays an [`Output`] writes (see [`Output::arrays`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct OutArray {
    /// The argument's name, a Rust identifier (`du_dq`).
    pub name: String,
    /// Its length, as a constant expression of the module (`"NU * NU"`).
    pub len: String,
    /// Its length's value: how many of the output's entries it takes.
    pub count: usize,
    /// What it holds, for the doc's `# Arguments` (shape and convention).
    pub doc: String,
}

/// The optional arguments of an [`Output`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Reads {
    /// `u: &[_; NU]`.
    pub u: bool,
    /// `u_dot: &[_; NU]` (the acceleration variables).
    pub u_dot: bool,
    /// `w: &[_; NW]`.
    pub w: bool,
}

/// The sparsity of one matrix of the model.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Pattern {
    /// The matrix (`"Q"`, `"A2 Q A2^T"`).
    pub matrix: String,
    /// `nonzero[i][j]`: entry `(i, j)` is not identically zero.
    pub nonzero: Vec<Vec<bool>>,
}

/// A derived model, ready to emit.
#[derive(Clone, Debug)]
pub struct Equations {
    /// Model name, a Rust identifier (`paper_ex3`).
    pub name: String,
    /// One-line summary for the generated docs.
    pub title: String,
    /// Generalized coordinate names, in `q` order.
    pub coordinates: Vec<String>,
    /// Generalized speed names, in `u` order: the first `n_independent` are independent.
    pub speeds: Vec<String>,
    /// Number of independent speeds `p`.
    pub n_independent: usize,
    /// Constant parameter names, in `p` order.
    pub parameters: Vec<String>,
    /// Specified input names, in `w` order.
    pub inputs: Vec<String>,
    /// The shared expression graph.
    pub graph: Graph,
    /// `q' = C u + D`, one per coordinate.
    pub q_dot: Vec<NodeId>,
    /// `u'`.
    pub u_dot: Accelerations,
    /// Emit `u_dot_corrected(.., shift, out)`: `u'` with the acceleration-level constraints
    /// `u_D' - A u_I' - A' u_I - B' = shift` instead of `= 0`. Baumgarte stabilization drives
    /// `shift` from the constraint residuals; `None` where it is not wanted (or there are no
    /// constraints).
    pub u_dot_corrected: Option<Corrected>,
    /// Generalized constraint forces `F^c = -F + Q u' + L` (Eq. 96), one per speed, written in
    /// terms of the accelerations (`VarKind::Acceleration`) so `u'` is never recomputed.
    pub constraint_forces: Option<Vec<NodeId>>,
    /// `A` of `u_D = A u_I + B`, row-major `(n - p) × p`: its size tells how well the
    /// partition into independent and dependent speeds suits the configuration (it grows
    /// without bound at a toggle position).
    pub constraint_matrix: Vec<NodeId>,
    /// `B` of `u_D = A u_I + B`, `n - p` entries (for printed forms: the code computes it
    /// inside `residual_velocity`).
    pub constraint_offset: Vec<NodeId>,
    /// Named quantities of the closed forms, in dependency order: the entries of `A`, of
    /// `A' u_I + B'` (`e_k`), of `Q` and `F - L`, the reduced matrix and its determinant (`d_k`),
    /// and the quantities the user named. Printed forms ([`crate::ClosedForms`]) write each
    /// once and use it by name; the code binds each once anyway.
    pub intermediates: Vec<(String, NodeId)>,
    /// Which entries of `Q` (and of `A2 Q A2^T` with constraints) are not identically zero:
    /// which speeds couple, for printed forms.
    pub patterns: Vec<Pattern>,
    /// Configuration constraints `f(q, t)` (zero on the motion).
    pub residual_position: Vec<NodeId>,
    /// Velocity-level residuals `u_D - A u_I - B` (zero on the motion).
    pub residual_velocity: Vec<NodeId>,
    /// Emit the linearization `x' = A x + B w` in the independent states
    /// `x = [q_I; u_I]`; the value lists the dependent coordinates `q_D` (indices into `q`), one
    /// per configuration constraint, which are eliminated along with the dependent speeds.
    /// `None`: not wanted (a scene that does not linearize does not pay for it).
    pub linearization: Option<Vec<usize>>,
    /// Kinetic and potential energy `[T, V]` (emitted as `energy`), when wanted and defined.
    pub energy: Option<[NodeId; 2]>,
    /// Groups of coordinates (indices into `q`) of unit norm: emitted as
    /// `normalize_coordinates` and `unit_norm_residuals` when not empty.
    pub unit_norm: Vec<Vec<usize>>,
    /// Names of the frames the kinematic outputs report, in their order (emitted as `NF` and
    /// `FRAMES` when not empty).
    pub frames: Vec<String>,
    /// Further functions of the state (the joint-space functions a controller calls), in
    /// the order they are emitted.
    pub outputs: Vec<Output>,
    /// A contact set's forces (emitted as `CONTACTS`, `N_CONTACT_FORCES`, `contact_forces`
    /// and, with point contacts, `friction_cone_ratios`); `None` without contacts.
    pub contacts: Option<ContactForces>,
}

/// The forces of a model's contacts: what holds each contact frame, from the generalized
/// constraint forces of Eq. 96.
#[derive(Clone, Debug)]
pub struct ContactForces {
    /// Each contact's name and how many components its force has: 3 (a point contact's
    /// force), 5 (a revolute closure's force and its moment about two axes) or 6 (a rigid
    /// contact's force, then its moment about the frame's origin).
    pub contacts: Vec<(String, usize)>,
    /// The components, contact by contact, in world axes, in closed form (`u'` substituted,
    /// no [`VarKind::Acceleration`](crate::VarKind::Acceleration) variable: the emitter
    /// refuses one).
    pub forces: Vec<NodeId>,
    /// The friction-cone ratio `|f_t| / f_n` (tangential over normal force) of each point
    /// contact with the ground, by its name, in closed form too.
    pub friction_cone_ratios: Vec<(String, NodeId)>,
    /// The efforts of the set's actuated joints, by name (`tau_<speed>`, emitted as
    /// `N_ACTUATED` and `ACTUATED` when not empty): a closed chain's motors, whose efforts
    /// its `actuator_efforts` output returns.
    pub actuated: Vec<String>,
}
