//! Solving `T u' = rhs` (Eq. 19) for `u'`, and the constraint forces of Eq. 96.
//!
//! Two forms. The numeric one keeps `T` and the right-hand side (factored) for the generated
//! code's solve. The closed form is a straight-line program in stages:
//! 1. [`Names`]: every compound entry of `A`, `b1 = A' u_I + B'`, `Q` and `F - L` gets a name
//!    (the paper's, counted from 1; or the user's, [`crate::System::define`]);
//! 2. [`KaneEquations::reduced`]: the `p × p` system `A2 Q A2^T u_I' = A2 (F - L) - A2 Q [0; b1]`
//!    over those names;
//! 3. its coupled blocks, each solved by its adjugate over one determinant
//!    ([`KaneEquations::by_adjugates`]) or, past two speeds, by elimination on the diagonal
//!    with every new entry named ([`KaneEquations::by_elimination`]);
//! 4. `u_D' = A u_I' + b1` and `F^c = Q u' - (F - L)`;
//! 5. the expansion of the names, for people and for comparisons with published equations
//!    ([`KaneEquations::expanded`]).

use crate::arith::batch;
use crate::error::{KaneError, Result};
use crate::kane::{Accelerations, Compact, Inversion, KaneEquations, Solution, matmul};
use crate::linsolve;
use crate::simplify::{is_zero, simplify};
use crate::substitute::substitute;
use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

/// The named intermediates of a closed form, in dependency order.
struct Names<'a> {
    eqs: &'a KaneEquations,
    structural: bool,
    defs: Vec<(String, Symbol, Atom)>,
}

impl Names<'_> {
    /// `e` simplified and factored, under a new name `label` when it is compound; a number or
    /// a symbol stays as it is, and a quantity equal to `±` a user's definition is that name.
    fn name(&mut self, label: String, e: &Atom) -> Atom {
        let e = if self.structural { e.clone() } else { factored(&simplify(e)) };
        if matches!(e.as_view(), AtomView::Num(_) | AtomView::Var(_)) {
            return e;
        }
        if let Some(x) = self.user_definition(&e) {
            return x;
        }
        let sym = self.eqs.symbols.intermediate(&label);
        self.defs.push((label, sym, e));
        Atom::var(sym)
    }

    /// `Some(±name)` when `e` equals a quantity the user named, or its negative (checked on the
    /// values); the definition joins `defs` the first time.
    fn user_definition(&mut self, e: &Atom) -> Option<Atom> {
        for (label, sym, expr) in &self.eqs.symbols.definitions {
            let sign = if is_zero(&(e - expr)) {
                1
            } else if is_zero(&(e + expr)) {
                -1
            } else {
                continue;
            };
            if !self.defs.iter().any(|d| d.1 == *sym) {
                let value = if self.structural { expr.clone() } else { factored(&simplify(expr)) };
                self.defs.push((label.clone(), *sym, value));
            }
            return Some(Atom::var(*sym) * Atom::num(sign));
        }
        None
    }
}

/// The `p × p` reduced system over the names, and what the later stages need of the full one.
struct Reduced {
    /// `A` over the names, `(n - p) × p`.
    a: Vec<Vec<Atom>>,
    /// `b1 = A' u_I + B'` over the names.
    b1: Vec<Atom>,
    /// `Q` over the names (one name per symmetric pair).
    q: Vec<Vec<Atom>>,
    /// `F - L` over the names.
    fl: Vec<Atom>,
    /// `A2 Q A2^T`.
    m: Vec<Vec<Atom>>,
    /// `A2 (F - L) - A2 Q [0; b1]`.
    r: Vec<Atom>,
    /// The same with `b1` shifted by the correction symbols (when asked for).
    rc: Vec<Atom>,
    /// The correction symbols, one per dependent speed (when asked for).
    shift: Vec<Atom>,
}

impl KaneEquations {
    pub(crate) fn solve_at_level(&self, how: Inversion, constraint_forces: bool, corrected: bool) -> Result<Solution> {
        let structural = self.simplification == crate::Simplification::Structural;
        let (n, p) = (self.n_speeds(), self.n_independent);
        let corrected = corrected && n > p;
        let symbolic = match how {
            Inversion::Auto => p <= Inversion::AUTO_MAX_DOF,
            Inversion::Symbolic => true,
            Inversion::Numeric => false,
        };
        if symbolic && !structural && p > Inversion::SYMBOLIC_MAX_DOF {
            return Err(KaneError::unsupported(format!(
                "symbolic inversion of {p} degrees of freedom: fully simplified closed forms past {} grow beyond memory; use Inversion::Auto or Inversion::Numeric (or Simplification::Structural)",
                Inversion::SYMBOLIC_MAX_DOF
            )));
        }
        if !symbolic {
            return Ok(self.numeric(constraint_forces, corrected));
        }
        self.closed_form(constraint_forces, corrected)
    }

    /// `T` and the right-hand side, factored, for the generated solve; `F^c` over the
    /// acceleration symbols.
    fn numeric(&self, want_fc: bool, corrected: bool) -> Solution {
        let n = self.n_speeds();
        // Without constraints Q u' = F - L holds exactly, so F^c = 0 identically (Eq. 96).
        let unconstrained = n == self.n_independent;
        let constraint_forces: Vec<Atom> = (0..if want_fc && !unconstrained { n } else { 0 })
            .map(|r| {
                let mut e = &self.l[r] - &self.f[r];
                for s in 0..n {
                    e += &self.q_matrix[r][s] * &self.u_dot_symbol(s);
                }
                simplify(&e)
            })
            .collect();
        // Factored entries share their common parts (sums of masses, lengths) in the DAG.
        // Entries that repeat (the two halves of a symmetric T) are factored once.
        let mut memo: HashMap<Atom, Atom> = HashMap::new();
        let mut collect = |e: &Atom| memo.entry(e.clone()).or_insert_with(|| e.collect_factors()).clone();
        let t = self.t_matrix().iter().map(|r| r.iter().map(&mut collect).collect()).collect();
        let rhs = self.rhs().iter().map(|e| self.by_speeds(e, &mut collect)).collect();
        let constraint_forces = if !want_fc {
            vec![]
        } else if unconstrained {
            vec![Atom::num(0); n]
        } else {
            constraint_forces.iter().map(factored).collect()
        };
        Solution { u_dot: Accelerations::Linear { t, rhs }, constraint_forces, compact: None, corrected }
    }

    /// The closed form over named intermediates (the stages of the module docs).
    fn closed_form(&self, want_fc: bool, corrected: bool) -> Result<Solution> {
        let structural = self.simplification == crate::Simplification::Structural;
        let (n, p) = (self.n_speeds(), self.n_independent);
        let mut names = Names { eqs: self, structural, defs: Vec::new() };
        let red = self.reduced(&mut names, corrected);
        let m = self.checked(red.m, structural)?;
        let blocks = linsolve::coupled_blocks(&m);
        let (ud_i, udc_i) = if blocks.iter().all(|b| b.len() <= linsolve::ADJUGATE_MAX) {
            self.by_adjugates(&mut names, &blocks, &m, &red.r, &red.rc, corrected)
        } else {
            self.by_elimination(&mut names, m, red.r, red.rc, corrected)
        };
        let ud = with_dependent(&red.a, ud_i, &red.b1);
        let u_dot_corrected = udc_i.map(|udc| {
            let b1c: Vec<Atom> = red.b1.iter().zip(&red.shift).map(|(b, d)| b + d).collect();
            with_dependent(&red.a, udc, &b1c)
        });
        // F^c = Q u' - (F - L) with the closed-form u': forces on unconstrained speeds cancel
        // to exact zeros.
        let fc: Vec<Atom> = (0..if want_fc { n } else { 0 })
            .map(|r| {
                if n == p {
                    return Atom::num(0);
                }
                let mut e = -&red.fl[r];
                for s in 0..n {
                    e += &red.q[r][s] * &ud[s];
                }
                simplify(&e)
            })
            .collect();
        let compact =
            Compact { defs: names.defs, a: red.a.concat(), u_dot: ud, constraint_forces: fc, u_dot_corrected };
        Ok(if structural {
            // Substituting the intermediates back would unshare the whole program; the closed
            // forms stay over the intermediates.
            Solution {
                u_dot: Accelerations::Explicit(compact.u_dot.clone()),
                constraint_forces: compact.constraint_forces.clone(),
                compact: Some(compact),
                corrected,
            }
        } else {
            self.expanded(compact, corrected)
        })
    }

    /// Stage 2: `A`, `b1`, `Q` and `F - L` named, and the reduced system over them.
    fn reduced(&self, names: &mut Names<'_>, corrected: bool) -> Reduced {
        let (n, p) = (self.n_speeds(), self.n_independent);
        let rhs = self.rhs();
        let a: Vec<Vec<Atom>> = (0..n - p)
            .map(|k| (0..p).map(|s| names.name(format!("A_{}_{}", k + 1, s + 1), &self.a[k][s])).collect())
            .collect();
        let b1: Vec<Atom> = (0..n - p).map(|k| names.name(format!("e_{}", k + 1), &rhs[k])).collect();
        // Q is symmetric by construction: one name per pair, so `A2 Q A2^T` cancels what it
        // should (two names for one value would hide `x - x` from the simplifier).
        let mut q: Vec<Vec<Atom>> = vec![Vec::with_capacity(n); n];
        for r in 0..n {
            for s in 0..n {
                let e = if s < r && self.q_matrix[r][s] == self.q_matrix[s][r] {
                    q[s][r].clone()
                } else {
                    names.name(format!("Q_{}_{}", r + 1, s + 1), &self.q_matrix[r][s])
                };
                q[r].push(e);
            }
        }
        let fl: Vec<Atom> = (0..n).map(|r| names.name(format!("FL_{}", r + 1), &(&self.f[r] - &self.l[r]))).collect();
        // A2 = [I A^T] over the names.
        let a2: Vec<Vec<Atom>> = (0..p)
            .map(|r| {
                (0..n)
                    .map(|j| if j < p { Atom::num(if j == r { 1 } else { 0 }) } else { a[j - p][r].clone() })
                    .collect()
            })
            .collect();
        let a2t: Vec<Vec<Atom>> = (0..n).map(|j| (0..p).map(|r| a2[r][j].clone()).collect()).collect();
        let a2q = matmul(&a2, &q);
        let m: Vec<Vec<Atom>> = matmul(&a2q, &a2t).iter().map(|r| r.iter().map(simplify).collect()).collect();
        // `A2 Q` applied to a vector that is zero on the independent speeds.
        let on_dependent = |v: &[Atom]| -> Vec<Atom> {
            let mut e = vec![vec![Atom::num(0)]; n];
            for k in 0..n - p {
                e[p + k][0] = v[k].clone();
            }
            matmul(&a2q, &e).into_iter().map(|r| r[0].clone()).collect()
        };
        let corr = on_dependent(&b1);
        let a2fl = matmul(&a2, &fl.iter().map(|x| vec![x.clone()]).collect::<Vec<_>>());
        let r: Vec<Atom> = (0..p).map(|i| simplify(&(&a2fl[i][0] - &corr[i]))).collect();
        // With shifted constraints b1 becomes b1 + shift: the same elimination on a second
        // right-hand side, r - (A2 Q)_D shift.
        let shift: Vec<Atom> =
            (0..if corrected { n - p } else { 0 }).map(|k| Atom::var(self.correction_symbol(k))).collect();
        let rc: Vec<Atom> = if corrected {
            let cd = on_dependent(&shift);
            (0..p).map(|i| simplify(&(&r[i] - &cd[i]))).collect()
        } else {
            vec![]
        };
        Reduced { a, b1, q, fl, m, r, rc, shift }
    }

    /// `A2 Q A2^T` checked for speeds that move no mass, with its off-diagonal entries that
    /// vanish on the values made exact zeros.
    fn checked(&self, mut m: Vec<Vec<Atom>>, structural: bool) -> Result<Vec<Vec<Atom>>> {
        let (n, p) = (self.n_speeds(), self.n_independent);
        // A2 Q A2^T is symmetric positive definite (Q is a Gram matrix of partial velocities),
        // so a zero diagonal entry means a speed that moves no mass.
        if let Some(k) = (0..p).find(|&k| m[k][k].is_zero()) {
            return Err(KaneError::StructurallySingular {
                matrix: "the reduced mass matrix A2 Q A2^T",
                null_combination: self.speed_names()[k].clone(),
            });
        }
        // An off-diagonal entry can be zero only once the names are expanded (the sleigh's,
        // where `A` is a tangent): tested on the values, it decouples the blocks exactly
        // instead of to rounding.
        if !structural && p > 1 {
            let a2 = self.a2();
            let a2q = matmul(&a2, &self.q_matrix);
            for i in 0..p {
                for j in i + 1..p {
                    if m[i][j].is_zero() {
                        continue;
                    }
                    let value = batch(|ar| ar.sum(&(0..n).map(|l| ar.mul(&a2q[i][l], &a2[j][l])).collect::<Vec<_>>()));
                    if is_zero(&value) {
                        m[i][j] = Atom::num(0);
                        m[j][i] = Atom::num(0);
                    }
                }
            }
        }
        Ok(m)
    }

    /// Stage 3, small blocks: each coupled block (of at most `ADJUGATE_MAX` speeds) by its
    /// adjugate over one determinant, `u_I' = adj(M) r / det(M)` (the paper's Eq. 61 and its
    /// `1/a`): one division per output, none on another's path, and a closed form with one
    /// denominator. Returns `u_I'` and, when `corrected`, the shifted `u_I'`.
    fn by_adjugates(
        &self,
        names: &mut Names<'_>,
        blocks: &[Vec<usize>],
        m: &[Vec<Atom>],
        r: &[Atom],
        rc: &[Atom],
        corrected: bool,
    ) -> (Vec<Atom>, Option<Vec<Atom>>) {
        let p = self.n_independent;
        let mut adj: Vec<Vec<Atom>> = vec![vec![Atom::num(0); p]; p];
        let mut det: Vec<Atom> = vec![Atom::num(1); p];
        for block in blocks {
            // The upper triangle, mirrored (the matrix and its adjugate are symmetric). In a
            // coupled block every entry is named, so the cofactors are short products of names
            // and the determinant reuses the cofactors.
            let single = block.len() == 1;
            let mb = linsolve::mirrored(block.len(), |a, b| {
                let (i, j) = (block[a], block[b]);
                if single { m[i][j].clone() } else { names.name(format!("M_{}_{}", i + 1, j + 1), &m[i][j]) }
            });
            let (c, d) = linsolve::adjugate(&mb);
            let named = linsolve::mirrored(block.len(), |a, b| {
                if single {
                    c[a][b].clone()
                } else {
                    names.name(format!("adj_{}_{}", block[a] + 1, block[b] + 1), &c[a][b])
                }
            });
            let d = if single {
                d
            } else {
                names.name(format!("d_{}", block[0] + 1), &linsolve::laplace_first_row(&mb, &named))
            };
            for (a, &i) in block.iter().enumerate() {
                det[i] = d.clone();
                for (b, &j) in block.iter().enumerate() {
                    adj[i][j] = named[a][b].clone();
                }
            }
        }
        let solve = |r: &[Atom]| -> Vec<Atom> {
            (0..p)
                .map(|i| {
                    let num = batch(|ar| {
                        let products: Vec<Atom> = (0..p)
                            .filter(|&j| !adj[i][j].is_zero() && !r[j].is_zero())
                            .map(|j| ar.mul(&adj[i][j], &r[j]))
                            .collect();
                        ar.sum(&products)
                    });
                    simplify(&(&num / &det[i]))
                })
                .collect()
        };
        // A right-hand side entry of a coupled block feeds every output of the block: named,
        // its terms are not multiplied out once per cofactor. Alone in its block it stays as it
        // is, so `u_D' = A u_I' + b1` can still cancel across it.
        let shared = |j: usize| blocks.iter().any(|b| b.len() > 1 && b.contains(&j));
        let mut named_rhs = |prefix: &str, r: &[Atom]| -> Vec<Atom> {
            let mut out = Vec::with_capacity(r.len());
            for (j, e) in r.iter().enumerate() {
                out.push(if shared(j) { names.name(format!("{prefix}_{}", j + 1), e) } else { e.clone() });
            }
            out
        };
        let r = named_rhs("r", r);
        let rc = named_rhs("rc", rc);
        (solve(&r), corrected.then(|| solve(&rc)))
    }

    /// Stage 3, a larger block (the double pendulum's, the bicycle's): eliminated on its
    /// diagonal, which needs no pivoting for a positive definite matrix and skips the zero
    /// blocks; every new entry gets a name, so the closed form is a short straight-line program
    /// instead of an expanded quotient.
    fn by_elimination(
        &self,
        names: &mut Names<'_>,
        mut m: Vec<Vec<Atom>>,
        mut r: Vec<Atom>,
        mut rc: Vec<Atom>,
        corrected: bool,
    ) -> (Vec<Atom>, Option<Vec<Atom>>) {
        let p = self.n_independent;
        for k in 0..p {
            for i in k + 1..p {
                if m[i][k].is_zero() {
                    continue;
                }
                let f = names.name(format!("f_{}_{}", i + 1, k + 1), &(&m[i][k] / &m[k][k]));
                for j in k + 1..p {
                    if !m[k][j].is_zero() {
                        m[i][j] =
                            names.name(format!("M_{}_{}_{}", i + 1, j + 1, k + 1), &(&m[i][j] - &(&f * &m[k][j])));
                    }
                }
                if !r[k].is_zero() {
                    r[i] = names.name(format!("r_{}_{}", i + 1, k + 1), &(&r[i] - &(&f * &r[k])));
                }
                if corrected && !rc[k].is_zero() {
                    rc[i] = names.name(format!("rc_{}_{}", i + 1, k + 1), &(&rc[i] - &(&f * &rc[k])));
                }
                m[i][k] = Atom::num(0);
            }
        }
        let back_substitute = |r: &[Atom]| -> Vec<Atom> {
            let mut ud: Vec<Atom> = vec![Atom::num(0); p];
            for k in (0..p).rev() {
                let mut e = r[k].clone();
                for j in k + 1..p {
                    e -= &m[k][j] * &ud[j];
                }
                ud[k] = simplify(&(&e / &m[k][k]));
            }
            ud
        };
        (back_substitute(&r), corrected.then(|| back_substitute(&rc)))
    }

    /// Stage 5: the closed forms with every name expanded, beside the compact ones.
    fn expanded(&self, compact: Compact, corrected: bool) -> Solution {
        let mut def_map: HashMap<Symbol, Atom> = HashMap::new();
        for (_, sym, e) in &compact.defs {
            let v = substitute(e, &def_map);
            def_map.insert(*sym, v);
        }
        let full = |e: &Atom| simplify(&substitute(e, &def_map));
        let u_dot = Accelerations::Explicit(compact.u_dot.iter().map(full).collect());
        let constraint_forces: Vec<Atom> = compact.constraint_forces.iter().map(full).collect();
        // A force that is identically zero (the knife edge does no work on the heading speed)
        // is emitted as an exact zero, not as a sum that cancels to rounding.
        let fc = compact
            .constraint_forces
            .iter()
            .zip(&constraint_forces)
            .map(|(c, f)| if is_zero(f) { Atom::num(0) } else { c.clone() })
            .collect();
        Solution { u_dot, constraint_forces, compact: Some(Compact { constraint_forces: fc, ..compact }), corrected }
    }

    /// `e` (an expanded polynomial in the speeds, such as an entry of the rhs) as
    /// `sum over speed monomials m of m * collect(c_m)`.
    ///
    /// Why: the velocity-squared terms of `L` repeat one coefficient pattern per pair of
    /// speeds; grouped by that pair, each coefficient is a short sum whose common factors are
    /// cheap to find, where collecting the whole entry at once is slow and shares less
    /// (BENCHMARKS.md, "The rhs grouped by speed monomial"). An entry not in that form is
    /// collected whole.
    fn by_speeds(&self, e: &Atom, collect: &mut impl FnMut(&Atom) -> Atom) -> Atom {
        if crate::simplify::level() == crate::Simplification::Structural {
            return collect(e);
        }
        let index: HashMap<Symbol, usize> =
            (0..self.n_speeds()).map(|k| (self.symbols.speeds[self.order[k]].1, k)).collect();
        batch(|ar| match crate::coefficients::monomial_coefficients(ar, e, &index) {
            Some(groups) => {
                let terms: Vec<Atom> = groups.iter().map(|(m, c)| ar.mul(m, &collect(c))).collect();
                Atom::add_many(terms.iter())
            }
            None => collect(e),
        })
    }
}

/// `u_D' = A u_I' + b1` (the acceleration form of the constraints, Eq. 12) appended to `u_I'`.
fn with_dependent(a: &[Vec<Atom>], mut ud: Vec<Atom>, b1: &[Atom]) -> Vec<Atom> {
    let p = ud.len();
    for (row, b) in a.iter().zip(b1) {
        let mut e = b.clone();
        for s in 0..p {
            e += &row[s] * &ud[s];
        }
        ud.push(simplify(&e));
    }
    ud
}

/// `e` with common factors pulled out of its sums (for code size, not for equality tests).
fn factored(e: &Atom) -> Atom {
    if crate::simplify::level() == crate::Simplification::Structural {
        return e.clone();
    }
    if matches!(e.as_view(), AtomView::Add(_) | AtomView::Mul(_)) { e.factor() } else { e.clone() }
}

#[cfg(test)]
mod tests {
    use crate::frame::Axis;
    use crate::kane::{Accelerations, Inversion, derive};
    use crate::simplify::assert_same;
    use crate::{System, Vector};
    use symbolica::atom::Atom;

    /// Two particles on a line joined so that `u2 = u1`, a force `F` on the first. By hand:
    /// both accelerate at `F/(m1 + m2)`; the constraint forces are `-m2 F/(m1 + m2)` on `u1`
    /// and `+m2 F/(m1 + m2)` on `u2` (Eq. 96, `F^c = -F + Q u' + L`); `T = [[-1, 1], [m1, m2]]`
    /// with the right-hand side `[0, F]` (Eq. 19 with `A = 1`, `B = 0`).
    fn joined() -> (System, [Atom; 3]) {
        let mut s = System::new("joined").unwrap();
        let (x1, x2) = (s.coordinate("x1").unwrap(), s.coordinate("x2").unwrap());
        let u1 = s.speed("u1").unwrap();
        let u2 = s.dependent_speed("u2").unwrap();
        let (m1, m2, f) = (s.parameter("m1").unwrap(), s.parameter("m2").unwrap(), s.input("F").unwrap());
        s.kinematic(&x1, u1.clone()).unwrap();
        s.kinematic(&x2, u2.clone()).unwrap();
        s.dependent_speed_equals(&u2, u1).unwrap();
        let (n, o) = (s.inertial_frame(), s.origin());
        let p1 = s.point_at("P1", o, Vector::unit(n, Axis::X) * &x1).unwrap();
        let p2 = s.point_at("P2", o, Vector::unit(n, Axis::X) * &x2).unwrap();
        s.particle("P1", p1, m1.clone()).unwrap();
        s.particle("P2", p2, m2.clone()).unwrap();
        s.force(p1, Vector::unit(n, Axis::X) * &f).unwrap();
        (s, [m1, m2, f])
    }

    #[test]
    fn the_closed_form_moves_joined_particles_as_one() {
        let (s, [m1, m2, f]) = joined();
        let eqs = derive(&s).unwrap();
        let sol = eqs.solve(Inversion::Symbolic).unwrap();
        let Accelerations::Explicit(u_dot) = &sol.u_dot else { panic!("a closed form") };
        let a = &f / (&m1 + &m2);
        assert_same(&u_dot[0], &a, "u1'");
        assert_same(&u_dot[1], &a, "u2'");
        let share = &m2 * &f / (&m1 + &m2);
        assert_same(&sol.constraint_forces[0], &(-&share), "F^c on u1");
        assert_same(&sol.constraint_forces[1], &share, "F^c on u2");
        // Every entry of `A`, `Q` and `F - L` is a symbol or a number here (`1`, `m1`, `m2`, `F`,
        // `0`): nothing needs a name.
        let compact = sol.compact.as_ref().unwrap();
        assert!(compact.defs.is_empty(), "{:?}", compact.defs);
    }

    #[test]
    fn the_numeric_form_keeps_t_and_the_rhs() {
        let (s, [m1, m2, f]) = joined();
        let eqs = derive(&s).unwrap();
        let sol = eqs.solve(Inversion::Numeric).unwrap();
        let Accelerations::Linear { t, rhs } = &sol.u_dot else { panic!("the linear system") };
        let by_hand = [[Atom::num(-1), Atom::num(1)], [m1, m2]];
        for (i, row) in by_hand.iter().enumerate() {
            for (j, e) in row.iter().enumerate() {
                assert_same(&t[i][j], e, &format!("T[{i}][{j}]"));
            }
        }
        assert_same(&rhs[0], &Atom::num(0), "rhs[0]");
        assert_same(&rhs[1], &f, "rhs[1]");
    }
}
