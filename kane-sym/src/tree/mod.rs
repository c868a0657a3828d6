//! Kinematic trees: the model a robot is, and the engine that derives it.
//!
//! A [`Tree`] is links joined by revolute, prismatic, fixed and spherical joints from a root that is the
//! ground or floats free, each link's inertial element exact (or its ten inertial parameters
//! named), under gravity. A user builds one in Rust (a `build.rs` deriving an arm); the URDF
//! importer ([`crate::urdf`]) is a parser that translates a file into one. A tree has two
//! back-ends, in four forms ([`Form`]: recursive, articulated-body, dense, and the cheapest
//! of them by default):
//!
//! - **recursive** ([`Tree::derive`]): Kane's equations with their sums over bodies grouped
//!   by subtree, built straight on the code generator's graph, one file per algorithm:
//!   `local.rs` (each joint's place and motion, each body's inertia, in its own axes),
//!   `kinematics.rs` (the forward pass: twists, accelerations, poses, frame Jacobians and
//!   `J' u`), `rnea.rs` (the subtree wrenches: inverse
//!   dynamics, bias, gravity), `crba.rs` (the composite inertias: the mass matrix), `ltdl.rs`
//!   (the tree's `L^T D L` solve of `M u' = w - bias`), `aba.rs` (the articulated-body
//!   algorithm, the other way to `u'`: O(n) for long chains), `energy.rs`; `recursive.rs`
//!   assembles them. A bounded amount of work per body, no symbolic expansion.
//! - **dense** ([`Tree::system`]): the tree as a [`System`](crate::System), Kane's method in
//!   the paper's form, with all that path offers (closed forms a person reads,
//!   linearization, the paper's constraints added by hand).
//!
//! Both run the same checks first ([`Tree::check`], `verdict.rs`) and share one welded-link
//! merge (`bodies.rs`), one spatial algebra (`spatial.rs`, over a ring: the graph, or `f64`
//! for the checks), one set of exact mass properties (`mass.rs`).

mod aba;
mod actuation;
mod axis;
mod bodies;
mod closure;
mod constrained;
mod contact;
mod crba;
#[cfg(feature = "cas")]
mod dense;
mod derivatives;
mod energy;
mod inverse;
mod kinematics;
mod local;
mod ltdl;
mod manifold;
pub(crate) mod mass;
mod model;
mod partition;
mod quaternion;
mod recursive;
mod reduced;
mod rnea;
mod rnea_derivatives;
pub(crate) mod spatial;
mod verdict;

pub use contact::{Contact, ContactKind, ContactSet};
pub(crate) use ltdl::{tree_factor, tree_solve_factored};
pub(crate) use model::Value;
pub use model::{Inertial, JointType, LinkId, MAX_DEPTH, MAX_LINKS, Origin, Tree, coordinate_name};

use crate::error::{KaneError, Result};
use crate::generate::{Derived, Options};
use crate::inversion::Inversion;

/// How much more an operation of the articulated-body form's `u'` costs than one of the
/// recursive form's, as [`Form::Auto`] weighs them: 1.3. Measured on the pendulum on a cart
/// (BENCHMARKS.md, "Trees: which form"): at n = 4–6 the articulated form has 2–21 % fewer
/// operations yet runs 15–30 % slower (its operations depend on each other down the chain,
/// the solve's less so); from n = 8, where it has 38 % fewer, it is the faster. With the
/// weight the rule picks the faster of the two at every n measured, 1 to 40.
pub const ARTICULATED_WEIGHT: (usize, usize) = (13, 10);

/// How a tree's equations are formed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Form {
    /// The form whose `u'` is expected to run fastest for this tree: the one with the fewest
    /// operations ([`Graph::cost`](kane_codegen::Graph::cost) of each form's `u'`), the
    /// articulated-body form's counted [`ARTICULATED_WEIGHT`] times; among the recursive and
    /// the articulated-body forms, and the dense one where it has a closed form (at most
    /// [`Inversion::AUTO_MAX_DOF`] speeds, no named inertial parameters). BENCHMARKS.md,
    /// "Trees: which form", has the sweep the rule rests on.
    #[default]
    Auto,
    /// The recursive form: Kane's sums by subtree, `u'` by the tree's `L^T D L` solve of
    /// `M u' = w - bias` (`M` from the composite inertias).
    Recursive,
    /// The articulated-body form: the same functions, `u'` by the articulated-body algorithm
    /// (a bounded amount of work per body, where the `L^T D L` of a long chain's dense mass
    /// matrix grows as the cube of its length).
    Articulated,
    /// The dense form: the tree as a [`System`](crate::System), through Kane's method.
    Dense,
}

impl Tree {
    /// Derive the tree in `form` with `options`, ready to emit. Every option takes effect in
    /// the form chosen or is refused by name: the recursive forms have no scene (the numbers
    /// are folded in) and solve `u'` in the generated code, by the tree's `L^T D L`
    /// factorization or the articulated-body algorithm, so they take `Inversion::Auto` and
    /// `Inversion::Numeric` (a numeric solve is what they are) and refuse
    /// [`Inversion::Symbolic`]; they emit the joint-space functions, the energies (defined,
    /// as in the dense form, when no joint is damped) and the linearization asked for.
    /// `constraint_forces` and `stabilization` have nothing to act on in a tree, in any form.
    /// [`Form::Auto`] with a scene or `Inversion::Symbolic` is the dense form.
    ///
    /// ```
    /// use kane_sym::tree::{Form, Inertial, JointType, Origin, Tree};
    /// let mut tree = Tree::new("pendulum", "ground").unwrap();
    /// let arm = tree.joint("swing", JointType::Revolute, tree.root(), Origin::identity(), [0, 1, 0], "arm").unwrap();
    /// tree.inertial(arm, Inertial::point(2, Origin::xyz([0.0, 0.0, -0.5]).unwrap()).unwrap()).unwrap();
    /// let options = kane_sym::generate::Options::default();
    /// let module = tree.derive(Form::Recursive, &options).unwrap().emit(&options.codegen).unwrap();
    /// assert!(module.source.contains("pub fn u_dot("));
    /// ```
    pub fn derive(&self, form: Form, options: &Options) -> Result<Derived> {
        options.progress.scope(|| self.derive_form(form, options)).map(|d| d.observed(&options.progress))
    }

    /// [`Tree::derive`], its stages reported to the observer in scope.
    fn derive_form(&self, form: Form, options: &Options) -> Result<Derived> {
        if options.manifold_derivatives {
            return Err(KaneError::Unsupported {
                what: format!(
                    "`manifold_derivatives` of `{}`: they are a contact set's (`Tree::derive_contacts`); a free tree's derivatives are `JointSpace::u_dot_derivatives`",
                    self.name
                ),
            });
        }
        match form {
            Form::Dense => self.derive_dense(options),
            Form::Auto => self.cheapest(options),
            Form::Recursive | Form::Articulated => self.derive_recursive(form, options),
        }
    }

    /// [`Form::Auto`]: each candidate derived, the one whose `u'` costs least kept. Options
    /// only the dense form honours (a scene, `Inversion::Symbolic`) make it the only
    /// candidate; the checks run once.
    fn cheapest(&self, options: &Options) -> Result<Derived> {
        if !recursive_options(options) {
            return self.derive_form(Form::Dense, options);
        }
        crate::progress::stage(crate::progress::Stage::Checking);
        self.check()?;
        let speeds = self.speed_count();
        let closed = options.inversion != Inversion::Numeric && speeds <= Inversion::AUTO_MAX_DOF;
        let dense = cfg!(feature = "cas") && closed && !self.any_named() && !options.joint_space.any_derivative();
        let mut best: Option<(usize, Derived)> = None;
        let candidates = if dense { 3 } else { 2 };
        for (k, (form, name)) in
            [(Form::Recursive, "recursive form"), (Form::Articulated, "articulated form"), (Form::Dense, "dense form")]
                .into_iter()
                .take(candidates)
                .enumerate()
        {
            crate::progress::stage(crate::progress::Stage::Candidate(name));
            crate::progress::items(k, candidates);
            let derived = match form {
                Form::Dense => self.derive_form(form, options)?,
                _ => self.derive_checked(form, options)?,
            };
            let (num, den) = if form == Form::Articulated { ARTICULATED_WEIGHT } else { (1, 1) };
            let cost = u_dot_cost(derived.equations()) * num / den;
            if best.as_ref().is_none_or(|(c, _)| cost < *c) {
                best = Some((cost, derived));
            }
        }
        Ok(best.expect("the recursive form is a candidate").1)
    }

    /// The dense form: the tree as a `System`, through Kane's method (the CAS's work).
    #[cfg(feature = "cas")]
    fn derive_dense(&self, options: &Options) -> Result<Derived> {
        crate::generate::derive(&self.system()?, options)
    }

    /// The dense form needs the CAS: refused by name without it.
    #[cfg(not(feature = "cas"))]
    fn derive_dense(&self, _: &Options) -> Result<Derived> {
        Err(KaneError::Unsupported {
            what: format!(
                "the dense form of `{}` (a scene, `Inversion::Symbolic` or `Form::Dense`): it needs kane-sym's `cas` feature",
                self.name
            ),
        })
    }

    fn derive_recursive(&self, form: Form, options: &Options) -> Result<Derived> {
        let refuse =
            |what: &str| Err(KaneError::Unsupported { what: format!("the recursive form of `{}`: {what}", self.name) });
        if !options.scene.fixed.is_empty() || !options.scene.absent_inputs.is_empty() {
            return refuse("a scene is not supported (the tree's numbers are already folded in)");
        }
        if options.inversion == Inversion::Symbolic {
            return refuse(
                "`Inversion::Symbolic`: u' is solved by the tree's L^T D L factorization (the dense form inverts symbolically)",
            );
        }
        self.check()?;
        self.derive_checked(form, options)
    }

    /// A recursive form, the checks passed and the options its own.
    fn derive_checked(&self, form: Form, options: &Options) -> Result<Derived> {
        let t0 = std::time::Instant::now();
        let equations = self.recursive(form, options.joint_space, options.energy, options.linearization)?;
        Ok(Derived::of(equations, t0.elapsed().as_secs_f64()))
    }

    /// The generated module's title: the tree's, with where it came from and how it is formed.
    pub(crate) fn title_for(&self, form: Option<&str>) -> String {
        let mut notes: Vec<&str> = vec![];
        if self.source.is_some() {
            notes.push(if self.mjcf { "from MJCF" } else { "from URDF" });
        }
        if self.floating {
            notes.push("floating base");
        }
        notes.extend(form);
        if notes.is_empty() { self.title.clone() } else { format!("{} ({})", self.title, notes.join(", ")) }
    }
}

/// Whether the recursive forms honour `options` (no scene, no symbolic inversion).
fn recursive_options(options: &Options) -> bool {
    options.scene.fixed.is_empty() && options.scene.absent_inputs.is_empty() && options.inversion != Inversion::Symbolic
}

/// The operations of `u'` in `equations` ([`kane_codegen::Graph::cost`]; a numeric solve's
/// `T` and right-hand side and the solve's own `n³ / 3`).
fn u_dot_cost(equations: &kane_codegen::Equations) -> usize {
    use kane_codegen::Accelerations;
    match &equations.u_dot {
        Accelerations::Explicit(x) => equations.graph.cost(x),
        Accelerations::Linear { t, rhs } => {
            let n = rhs.len();
            let roots: Vec<_> = t.iter().chain(rhs).copied().collect();
            equations.graph.cost(&roots) + n * n * n / 3 + n * n
        }
    }
}
