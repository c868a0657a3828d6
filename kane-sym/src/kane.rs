//! Kane's method in the acceleration form of the paper.
//!
//! With speeds ordered `u = [u_I; u_D]` and constraints `u_D = A u_I + B`, the holonomic
//! generalized inertia forces are split as `F* = -Q u' - L`, and the equations of motion are
//!
//! ```text
//! T u' = [ A' u_I + B' ; A2 (F - L) ],   T = [ A1 ; A2 Q ],   A1 = [-A  I],   A2 = [I  A^T]
//! ```
//!
//! (Eq. 19): full order, one `u'` per equation after inverting `T`, no Lagrange multipliers.
//! Constraint forces follow as `F^c = -F + Q u' + L` (Eq. 96).
//!
//! The stages: kinematic equations `q' = C u + D` ([`derive`] solves them from the speed
//! definitions), velocities and partial velocities (coefficients of the speeds), constraint
//! matrices, generalized active forces `F`, `Q` and `L` from accelerations (as the paper
//! recommends, not from kinetic energy), then [`KaneEquations::solve`].

use crate::arith::batch;
use crate::error::{KaneError, Result};
use crate::linsolve;
use crate::motion::Motion;
use crate::simplify::simplify;
use crate::substitute::substitute;
use crate::symbols::Symbols;
use crate::system::{Kinematic, System};
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, Symbol};

/// The derived equations of motion, before choosing how to solve for `u'`.
#[derive(Clone, Debug)]
pub struct KaneEquations {
    pub(crate) name: String,
    pub(crate) title: String,
    pub(crate) symbols: Symbols,
    pub(crate) simplification: crate::Simplification,
    pub(crate) declared_dependent_coordinates: Option<Vec<usize>>,
    /// `order[k]`: the declared index of the speed at position `k` of `u = [u_I; u_D]`.
    pub(crate) order: Vec<usize>,
    pub(crate) n_independent: usize,
    /// `q'` per coordinate, in terms of `q`, `u`, `t`.
    pub q_dot: Vec<Atom>,
    /// `A`, `(n - p) × p`.
    pub a: Vec<Vec<Atom>>,
    /// `B`, `n - p`.
    pub b: Vec<Atom>,
    /// `A'` along the motion.
    pub a_dot: Vec<Vec<Atom>>,
    /// `B'` along the motion.
    pub b_dot: Vec<Atom>,
    /// Holonomic generalized active forces `F`, one per speed in `u` order.
    pub f: Vec<Atom>,
    /// `Q` of `F* = -Q u' - L`, the generalized inertia matrix (`n × n`, symmetric).
    pub q_matrix: Vec<Vec<Atom>>,
    /// `L` of `F* = -Q u' - L`.
    pub l: Vec<Atom>,
    /// Configuration constraints `f(q, t)`.
    pub position_residuals: Vec<Atom>,
    /// `u_D - A u_I - B`.
    pub velocity_residuals: Vec<Atom>,
    /// Kinetic and potential energy `[T, V]` (derived only on request, [`Outputs::energy`]), when every load other than uniform gravity
    /// vanishes with the inputs (so `T + V` is conserved in unforced motion with workless,
    /// scleronomic constraints) and every weighed point has a position from the origin.
    pub energy: Option<[Atom; 2]>,
}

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

/// `u'`, solved.
#[derive(Clone, Debug)]
pub enum Accelerations {
    /// Closed form, one expression per speed in `u` order.
    Explicit(Vec<Atom>),
    /// `T` and the right-hand side of Eq. (19).
    Linear {
        /// `T`, `n × n`.
        t: Vec<Vec<Atom>>,
        /// The right-hand side.
        rhs: Vec<Atom>,
    },
}

/// The solved equations.
#[derive(Clone, Debug)]
pub struct Solution {
    /// `u'`.
    pub u_dot: Accelerations,
    /// `F^c = -F + Q u' + L`: in closed form when `u'` is (the accelerations substituted), else
    /// in terms of the acceleration symbols ([`KaneEquations::u_dot_symbol`]).
    pub constraint_forces: Vec<Atom>,
    /// The same closed forms written over named intermediates (entries of `A`, `A' u_I + B'`,
    /// `Q`, `F - L`), which the code generator computes once and shares: the compact form.
    pub(crate) compact: Option<Compact>,
    /// `u_dot_corrected` was asked for (and there are constraints to shift): in closed form in
    /// [`Compact::u_dot_corrected`], or generated by shifting the linear system's right-hand side.
    pub(crate) corrected: bool,
}

/// Closed forms over intermediates: `defs` in dependency order, then the outputs.
#[derive(Clone, Debug)]
pub(crate) struct Compact {
    /// `(label, symbol, expression)`: the paper's names (`A_1_1`, `e_1`, `FL_2`, ...) and the
    /// user's ([`System::define`]).
    pub(crate) defs: Vec<(String, Symbol, Atom)>,
    /// `A` over the names, row-major.
    pub(crate) a: Vec<Atom>,
    pub(crate) u_dot: Vec<Atom>,
    pub(crate) constraint_forces: Vec<Atom>,
    /// `u'` with the acceleration-level constraints shifted by the correction symbols
    /// ([`KaneEquations::correction_symbol`]), when asked for.
    pub(crate) u_dot_corrected: Option<Vec<Atom>>,
}

/// What a use of a model derives besides `u'`: the step-by-step API's one description of its
/// outputs ([`derive_for`], [`KaneEquations::solve_for`]; [`crate::lower()`] lowers what
/// was derived). A use that does not ask for an output does not pay for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Outputs {
    /// The generalized constraint forces `F^c` (Eq. 96); models without constraints get
    /// exact zeros.
    pub constraint_forces: bool,
    /// Kinetic and potential energy `[T, V]` ([`KaneEquations::energy`]; their simplification
    /// is a large part of a long chain's derivation).
    pub energy: bool,
    /// `u'` also for shifted acceleration-level constraints, `u_D' - A u_I' - A' u_I - B' =
    /// shift`, `shift` the symbols [`KaneEquations::correction_symbol`] (what Baumgarte
    /// stabilization needs; the generated `u_dot_corrected`). Ignored without constraints.
    pub corrected: bool,
}

impl Default for Outputs {
    /// The constraint forces, nothing else.
    fn default() -> Self {
        Outputs { constraint_forces: true, energy: false, corrected: false }
    }
}

/// Derive the equations of motion of `system` (no energies).
pub fn derive(system: &System) -> Result<KaneEquations> {
    derive_for(system, Outputs::default())
}

/// [`derive`], with the energies when `outputs` asks for them.
pub fn derive_for(system: &System, outputs: Outputs) -> Result<KaneEquations> {
    crate::error::guarded("deriving the equations of motion", || {
        crate::simplify::with_level(system.simplification, || derive_at_level(system, outputs.energy))
    })
}

/// The stages in order: kinematic equations, velocities and partial velocities
/// ([`Motion`]), `F`, `Q`, `L` ([`crate::forces`]), `A`, `B`, `A'`, `B'`
/// ([`crate::constraints`]), the energies on request ([`crate::energy`]).
fn derive_at_level(system: &System, want_energy: bool) -> Result<KaneEquations> {
    let n = system.symbols.speeds.len();
    let mut order: Vec<usize> = (0..n).filter(|i| !system.dependent.contains(i)).collect();
    let n_independent = order.len();
    order.extend(system.dependent.iter().copied());
    use crate::progress::{Stage, stage};
    stage(Stage::Kinematics);
    let q_dot = solve_kinematics(system)?;
    stage(Stage::PartialVelocities);
    let mut motion = Motion::new(system, q_dot, order)?;
    stage(Stage::Forces);
    let forces = crate::forces::generalized_forces(&mut motion)?;
    stage(Stage::Constraints);
    let c = crate::constraints::constraint_matrices(&mut motion, n_independent)?;
    if want_energy {
        stage(Stage::Energy);
    }
    let energy = if want_energy { crate::energy::energies(&mut motion)? } else { None };
    let eqs = KaneEquations {
        energy,
        name: system.name.clone(),
        title: system.title.clone(),
        symbols: system.symbols.clone(),
        simplification: system.simplification,
        declared_dependent_coordinates: system.dependent_coordinates.clone(),
        order: motion.order,
        n_independent,
        q_dot: motion.q_dot,
        a: c.a,
        b: c.b,
        a_dot: c.a_dot,
        b_dot: c.b_dot,
        f: forces.f,
        q_matrix: forces.q,
        l: forces.l,
        position_residuals: c.position_residuals,
        velocity_residuals: c.velocity_residuals,
    };
    crate::regularity::check(&eqs)?;
    Ok(eqs)
}

/// Every coordinate at zero: the configuration pivots of symbolic solves should not vanish at.
pub(crate) fn reference_configuration(sy: &Symbols) -> HashMap<Symbol, Atom> {
    sy.coordinates.iter().map(|(_, s)| (*s, Atom::num(0))).collect()
}

/// `q'` for every coordinate, from direct rates and speed definitions.
fn solve_kinematics(system: &System) -> Result<Vec<Atom>> {
    let sy = &system.symbols;
    let nq = sy.coordinates.len();
    let mut q_dot: Vec<Option<Atom>> = vec![None; nq];
    for k in &system.kinematics {
        if let Kinematic::CoordinateRate { q, rate } = k {
            if q_dot[*q].is_some() {
                return Err(KaneError::BadKinematics {
                    detail: format!("coordinate `{}` has two kinematic equations", sy.coordinates[*q].0),
                });
            }
            q_dot[*q] = Some(rate.clone());
        }
    }
    let known: HashMap<Symbol, Atom> =
        q_dot.iter().enumerate().filter_map(|(i, r)| r.as_ref().map(|r| (sy.coordinate_rates[i], r.clone()))).collect();
    let unknown: Vec<usize> = (0..nq).filter(|i| q_dot[*i].is_none()).collect();
    let defs: Vec<(usize, Atom)> = system
        .kinematics
        .iter()
        .filter_map(|k| match k {
            Kinematic::SpeedDefinition { u, expr } => Some((*u, substitute(expr, &known))),
            _ => None,
        })
        .collect();
    if defs.len() > unknown.len() {
        return Err(KaneError::BadKinematics {
            detail: format!("{} speed definitions for {} coordinates without a rate", defs.len(), unknown.len()),
        });
    }
    if defs.len() < unknown.len() {
        return Err(KaneError::MissingKinematics { coordinate: sy.coordinates[unknown[defs.len()]].0.clone() });
    }
    if !defs.is_empty() {
        // u_i = Y q' + Z  =>  Y q' = u - Z.
        let zero_rates: HashMap<Symbol, Atom> =
            unknown.iter().map(|i| (sy.coordinate_rates[*i], Atom::num(0))).collect();
        let mut y = Vec::new();
        let mut rhs = Vec::new();
        for (u, e) in &defs {
            let mut row = Vec::new();
            for &i in &unknown {
                let c = simplify(&e.derivative(sy.coordinate_rates[i]));
                if unknown.iter().any(|&j| c.contains_symbol(sy.coordinate_rates[j])) {
                    return Err(KaneError::BadKinematics {
                        detail: format!(
                            "the definition of `{}` is not linear in the coordinate rates",
                            sy.speeds[*u].0
                        ),
                    });
                }
                row.push(c);
            }
            y.push(row);
            rhs.push(vec![Atom::var(sy.speeds[*u].1) - &substitute(e, &zero_rates)]);
        }
        let x = linsolve::solve(y, rhs, &reference_configuration(sy)).ok_or_else(|| KaneError::BadKinematics {
            detail: "the speed definitions cannot be solved for the coordinate rates (C is singular)".into(),
        })?;
        for (k, &i) in unknown.iter().enumerate() {
            q_dot[i] = Some(x[k][0].clone());
        }
    }
    let mut out = Vec::with_capacity(nq);
    for (i, r) in q_dot.into_iter().enumerate() {
        let r = r.ok_or_else(|| KaneError::MissingKinematics { coordinate: sy.coordinates[i].0.clone() })?;
        if sy.coordinate_rates.iter().any(|s| r.contains_symbol(*s)) {
            return Err(KaneError::BadKinematics {
                detail: format!("the rate of `{}` refers to coordinate rates", sy.coordinates[i].0),
            });
        }
        out.push(simplify(&r));
    }
    Ok(out)
}

impl KaneEquations {
    /// Number of generalized speeds `n`.
    pub fn n_speeds(&self) -> usize {
        self.order.len()
    }

    /// Number of independent speeds `p`.
    pub fn n_independent(&self) -> usize {
        self.n_independent
    }

    /// The speed at position `k` of `u = [u_I; u_D]`.
    pub fn speed(&self, k: usize) -> Atom {
        Atom::var(self.symbols.speeds[self.order[k]].1)
    }

    /// Speed names in `u` order.
    pub fn speed_names(&self) -> Vec<String> {
        self.order.iter().map(|&i| self.symbols.speeds[i].0.clone()).collect()
    }

    /// The symbol standing for `u_k'` (position `k` of `u`).
    pub fn u_dot_symbol(&self, k: usize) -> Atom {
        Atom::var(self.symbols.speed_rates[self.order[k]])
    }

    /// A symbol of the model by name (coordinates, speeds, parameters, inputs, `t`).
    pub fn symbol(&self, name: &str) -> Option<Atom> {
        self.symbols.atom(name)
    }

    /// The coordinates a linearization eliminates through the configuration constraints
    /// (indices into `q`): the declared ones ([`System::set_dependent_coordinates`]), else the
    /// coordinates whose rates are dependent speeds and that the constraints read, if there are
    /// exactly as many as constraints.
    pub fn dependent_coordinates(&self) -> Result<Vec<usize>> {
        let npos = self.position_residuals.len();
        let chosen = match &self.declared_dependent_coordinates {
            Some(d) => d.clone(),
            None if npos == 0 => vec![],
            None => {
                let dep_speeds: Vec<Atom> = (self.n_independent..self.n_speeds()).map(|k| self.speed(k)).collect();
                (0..self.symbols.coordinates.len())
                    .filter(|&i| {
                        let q = self.symbols.coordinates[i].1;
                        dep_speeds.contains(&self.q_dot[i])
                            && self.position_residuals.iter().any(|f| f.contains_symbol(q))
                    })
                    .collect()
            }
        };
        if chosen.len() != npos {
            return Err(KaneError::ConstraintMismatch {
                detail: format!(
                    "{} dependent coordinate(s) for {npos} configuration constraint(s) of `{}`; choose them with System::set_dependent_coordinates",
                    chosen.len(),
                    self.name
                ),
            });
        }
        Ok(chosen)
    }

    /// `A1 = [-A I]`.
    pub fn a1(&self) -> Vec<Vec<Atom>> {
        let (n, p) = (self.n_speeds(), self.n_independent);
        (0..n - p)
            .map(|k| {
                (0..n).map(|j| if j < p { -&self.a[k][j] } else { Atom::num(if j - p == k { 1 } else { 0 }) }).collect()
            })
            .collect()
    }

    /// `A2 = [I A^T]`.
    pub fn a2(&self) -> Vec<Vec<Atom>> {
        let (n, p) = (self.n_speeds(), self.n_independent);
        (0..p)
            .map(|r| {
                (0..n)
                    .map(|j| if j < p { Atom::num(if j == r { 1 } else { 0 }) } else { self.a[j - p][r].clone() })
                    .collect()
            })
            .collect()
    }

    /// `T = [A1; A2 Q]` (Eq. 19).
    pub fn t_matrix(&self) -> Vec<Vec<Atom>> {
        let mut t = self.a1();
        let p = self.n_independent;
        // Row r of A2 = [I A^T] is the unit row e_r when A has no column r (no constraints):
        // that row of A2 Q is row r of Q, already simplified.
        let a2 = self.a2();
        t.extend(matmul(&a2, &self.q_matrix).into_iter().enumerate().map(|(r, row)| {
            if (p..a2[r].len()).all(|j| a2[r][j].is_zero()) {
                row
            } else {
                row.iter().map(simplify).collect::<Vec<_>>()
            }
        }));
        t
    }

    /// `[A' u_I + B'; A2 (F - L)]` (Eq. 19).
    pub fn rhs(&self) -> Vec<Atom> {
        let p = self.n_independent;
        let mut out: Vec<Atom> = (0..self.n_speeds() - p)
            .map(|k| {
                let mut e = self.b_dot[k].clone();
                for s in 0..p {
                    e += &self.a_dot[k][s] * &self.speed(s);
                }
                simplify(&e)
            })
            .collect();
        let fl: Vec<Vec<Atom>> = self.f.iter().zip(&self.l).map(|(f, l)| vec![f - l]).collect();
        out.extend(matmul(&self.a2(), &fl).into_iter().map(|r| simplify(&r[0])));
        out
    }

    /// Solve for `u'` and the constraint forces.
    ///
    /// The closed form uses the block structure of `T`: with `b1 = A' u_I + B'`,
    /// `u_I' = (A2 Q A2^T)^{-1} (A2 (F - L) - A2 Q [0; b1])` and `u_D' = A u_I' + b1`, which is
    /// `T^{-1}` applied to the right-hand side with only a `p × p` symbolic inversion.
    pub fn solve(&self, how: Inversion) -> Result<Solution> {
        self.solve_for(how, Outputs::default())
    }

    /// [`KaneEquations::solve`], with the constraint forces only when `outputs` asks for them
    /// (otherwise they are left empty) and the shifted `u'` when it asks for `corrected`.
    pub fn solve_for(&self, how: Inversion, outputs: Outputs) -> Result<Solution> {
        let (fc, corrected) = (outputs.constraint_forces, outputs.corrected);
        crate::error::guarded("solving for u'", || {
            crate::simplify::with_level(self.simplification, || self.solve_at_level(how, fc, corrected))
        })
    }

    /// The shift `shift_k` of the `k`-th acceleration-level constraint in
    /// [`KaneEquations::solve_for`] with [`Outputs::corrected`].
    pub fn correction_symbol(&self, k: usize) -> Symbol {
        self.symbols.intermediate(&format!("shift_{k}"))
    }
}

pub(crate) fn matmul(a: &[Vec<Atom>], b: &[Vec<Atom>]) -> Vec<Vec<Atom>> {
    let m = b.first().map_or(0, |r| r.len());
    a.iter()
        .map(|row| {
            (0..m)
                .map(|j| {
                    batch(|ar| {
                        let products: Vec<Atom> =
                            row.iter().zip(b).map(|(x, b_row)| ar.mul(x, &b_row[j])).filter(|p| !p.is_zero()).collect();
                        ar.sum(&products)
                    })
                })
                .collect()
        })
        .collect()
}
