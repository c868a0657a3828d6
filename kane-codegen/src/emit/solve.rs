//! `u'` when it is not in closed form: the generated `linear_system` (`T` and the right-hand
//! side of Eq. 19), the fixed-size solvers the module carries, and what they cost.
//!
//! Without constraints `T = Q`, a Gram matrix of partial velocities: symmetric positive
//! definite, so an LDLᵀ factorization (no pivoting, no square roots, half the work of LU)
//! solves it. With constraints `T = [A1; A2 Q]` is not symmetric, but its structure reduces
//! it: `A1 = [-A I]` gives `u_D' = A u_I' + b1` from the first rows, and the rest becomes the
//! `p × p` symmetric positive definite `A2 Q A2ᵀ`, solved by LDLᵀ, instead of an `n × n` LU.

use super::EmitError;
use super::ast;
use super::counts::OpCounts;
use super::function::{Context, docs};
use super::table::{Compute, Method, StateFn};
use crate::equations::Equations;
use crate::ir::{NodeId, VarKind};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// The numeric solve of `T u' = rhs`: the `linear_system` item and what `u_dot` (and the
/// shifted `u_dot_corrected`) are built from.
pub(super) struct Numeric {
    /// `linear_system` and the solvers it needs.
    items: TokenStream,
    /// `T` is `Q` (no constraints): LDLᵀ of `T` itself.
    spd: bool,
    /// One `u_dot` call: `linear_system` and the solve.
    counts: OpCounts,
    /// The parameters and inputs `linear_system` reads.
    reads: (Vec<usize>, Vec<usize>),
    /// Dependent speeds.
    n_dependent: usize,
}

impl Numeric {
    /// `linear_system` for the `n × n` row-major `t` and `rhs` of `eqs`.
    pub(super) fn new(eqs: &Equations, ctx: &Context<'_>, t: &[NodeId], rhs: &[NodeId]) -> Result<Numeric, EmitError> {
        let nu = eqs.speeds.len();
        if t.len() != nu * nu || rhs.len() != nu {
            let (nt, nr) = (t.len(), rhs.len());
            return Err(EmitError::Shape(format!("T has {nt} entries and rhs {nr} for {nu} speeds")));
        }
        let mut f = ctx.function(&eqs.graph, &[t, rhs].concat())?;
        let reads = (f.uses(VarKind::Parameter), f.uses(VarKind::Input));
        let lets = f.lets(ctx);
        let assign = f.assign_each(ctx, |k| {
            if k < nu * nu {
                ast::index(ast::index(ast::ident("t_matrix"), k / nu), k % nu)
            } else {
                ast::index(ast::ident("rhs"), k - nu * nu)
            }
        });
        let d = docs(
            "The linear system `T u' = rhs` of Eq. (19): `T = [A1; A2 Q]`, `rhs = [A' u_I + B'; A2 (F - L)]`.\n\n# Arguments\n- `t`: time\n- `q`: coordinates, in the order of [`COORDINATES`]\n- `u`: speeds, in the order of [`SPEEDS`]\n- `p`: parameters, in the order of [`PARAMETERS`]\n- `w`: inputs, in the order of [`INPUTS`]\n",
        );
        let ty = &ctx.ty;
        let mut items = quote! {
            #d
            #[allow(unused_variables, unused_mut, non_snake_case, clippy::all)]
            pub fn linear_system(t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], t_matrix: &mut [[#ty; NU]; NU], rhs: &mut [#ty; NU]) {
                #lets
                #assign
            }
        };
        let spd = eqs.n_independent == nu;
        items.extend(spd_solve_fn(ty));
        if !spd {
            items.extend(reduced_solve_fn(ty));
        }
        let mut counts = f.body.counts;
        counts += &solve_counts(nu, eqs.n_independent);
        Ok(Numeric { items, spd, counts, reads, n_dependent: nu - eqs.n_independent })
    }

    /// `linear_system` and the solvers.
    pub(super) fn items(&self) -> TokenStream {
        self.items.clone()
    }

    /// The doc's `# Errors` section of a function that solves.
    pub(super) fn errors(&self) -> &'static str {
        "\n# Errors\n[`EvalError::Singular`] when `T` is numerically singular (a toggle position, or a\nspeed that moves no mass); [`EvalError::NonFinite`] as for the other functions.\n"
    }

    /// `T u' = rhs` solved in place of `_out` (which holds `rhs`).
    fn solver(&self) -> TokenStream {
        if self.spd {
            quote!(solve_spd(&mut t_matrix, &mut _out)?;)
        } else {
            quote! {
                let rhs = _out;
                solve_reduced::<NU, N_INDEPENDENT>(&t_matrix, &rhs, &mut _out)?;
            }
        }
    }

    /// `u_dot`: `linear_system`, then the solve.
    pub(super) fn u_dot(&self) -> StateFn {
        let how = if self.spd {
            "LDL^T factorization of the symmetric positive definite `T = Q`"
        } else {
            "the `p x p` symmetric positive definite `A2 Q A2^T` by LDL^T, then `u_D' = A u_I' + A' u_I + B'`"
        };
        let solver = self.solver();
        let body = quote! {
            let mut t_matrix = [[0.0; NU]; NU];
            linear_system(t, q, u, p, w, &mut t_matrix, &mut _out);
            #solver
        };
        let summary = format!("Generalized accelerations `u'`: [`linear_system`] solved numerically ({how}).");
        let compute = Compute::Solve { body, counts: self.counts.clone(), reads: self.reads.clone() };
        let mut f = StateFn::backing(Method::UDot, summary, quote!(NU), compute);
        f.errors = self.errors();
        f.counts_label =
            if self.spd { "u_dot (incl. LDL^T solve)" } else { "u_dot (incl. reduced p x p LDL^T solve)" }.into();
        f
    }

    /// `u_dot_corrected`'s computation: `linear_system` with `shift` added to the constraint
    /// rows' right-hand side, then the solve.
    pub(super) fn shifted(&self) -> Compute {
        let solver = self.solver();
        let body = quote! {
            let mut t_matrix = [[0.0; NU]; NU];
            linear_system(t, q, u, p, w, &mut t_matrix, &mut _out);
            for k in 0..N_VELOCITY_CONSTRAINTS {
                _out[k] += shift[k];
            }
            #solver
        };
        let mut counts = self.counts.clone();
        counts.adds += self.n_dependent;
        Compute::Solve { body, counts, reads: self.reads.clone() }
    }
}

/// The operations of the emitted solve of an `n × n` `T` with `p` independent speeds.
fn solve_counts(n: usize, p: usize) -> OpCounts {
    // LDL^T of size n as emitted: per column j, j products l*d, j multiply-adds for the
    // pivot, one reciprocal of it, (n-1-j) * j multiply-adds and one product by the
    // reciprocal per subdiagonal entry; solves: n(n-1)/2 multiply-adds forward and back, n
    // products by the reciprocals.
    let ldlt = |n: usize| {
        let (mut muls, mut adds) = (0, 0);
        for j in 0..n {
            muls += j + j + (n - 1 - j) * j + (n - 1 - j);
            adds += j + (n - 1 - j) * j;
        }
        let pairs = n * n.saturating_sub(1);
        OpCounts { muls: muls + pairs + n, adds: adds + pairs, divs: n, ..OpCounts::default() }
    };
    if n == p {
        return ldlt(n);
    }
    // The reduction as emitted (d = n - p): p*p*d multiply-adds for A2 Q A2^T and the p x p
    // LDL^T once; twice (the solve, then the refinement's) p*d multiply-adds for r and d*p for
    // u_D' and the p x p triangular solves (counted in ldlt once); n*n for the residual, n
    // additions of the correction.
    let d = n - p;
    let fma = 2 * (p * d + d * p) + p * p * d + n * n + p * p.saturating_sub(1);
    let mut c = ldlt(p);
    c.muls += fma + p;
    c.adds += fma + n;
    c
}

/// The LDLᵀ solve of a symmetric positive definite `T` (unconstrained systems, `T = Q`), as
/// a factorization and a solve with the factors (the reduced solve uses both twice over).
fn spd_solve_fn(ty: &Ident) -> TokenStream {
    quote! {
        /// Solve `a x = b` in place for symmetric positive definite `a` by `L D L^T` (reading
        /// the lower triangle); `b` becomes `x`, `a` its factors.
        #[allow(clippy::all)]
        fn solve_spd<const N: usize>(a: &mut [[#ty; N]; N], b: &mut [#ty; N]) -> Result<(), EvalError> {
            let inv = factor_spd(a)?;
            solve_factored(a, &inv, b);
            Ok(())
        }

        /// Factor the symmetric positive definite `a` in place as `L D L^T` (reading the lower
        /// triangle; `L` below the diagonal, `D` on it) and return the pivots' reciprocals. A
        /// pivot `d_j` below `n * eps` times the largest diagonal entry means `a` is not
        /// (numerically) positive definite.
        #[allow(clippy::all)]
        fn factor_spd<const N: usize>(a: &mut [[#ty; N]; N]) -> Result<[#ty; N], EvalError> {
            let mut scale: #ty = 0.0;
            for i in 0..N {
                if !(a[i][i] <= scale) { scale = a[i][i]; }
            }
            if !scale.is_finite() {
                return Err(EvalError::NonFinite { output: "T", index: 0 });
            }
            let tiny = scale * (N as #ty) * #ty::EPSILON;
            let mut ld = [0.0; N];
            // One division per pivot: the column and the solve multiply by its reciprocal.
            let mut inv = [0.0; N];
            for j in 0..N {
                // l[j][k] d[k] for k < j, then the pivot d[j].
                let mut d = a[j][j];
                for k in 0..j {
                    ld[k] = a[j][k] * a[k][k];
                    d -= a[j][k] * ld[k];
                }
                if !(d > tiny) {
                    return Err(EvalError::Singular { pivot: j });
                }
                a[j][j] = d;
                inv[j] = 1.0 / d;
                for i in (j + 1)..N {
                    let mut s = a[i][j];
                    for k in 0..j { s -= a[i][k] * ld[k]; }
                    a[i][j] = s * inv[j];
                }
            }
            Ok(inv)
        }

        /// Solve `L D L^T x = b` in place with the factors of [`factor_spd`].
        #[allow(clippy::all)]
        fn solve_factored<const N: usize>(a: &[[#ty; N]; N], inv: &[#ty; N], b: &mut [#ty; N]) {
            for i in 0..N {
                let mut s = b[i];
                for k in 0..i { s -= a[i][k] * b[k]; }
                b[i] = s;
            }
            for i in 0..N { b[i] *= inv[i]; }
            for i in (0..N).rev() {
                let mut s = b[i];
                for k in (i + 1)..N { s -= a[k][i] * b[k]; }
                b[i] = s;
            }
        }
    }
}

/// The reduced solve of a constrained system's `T u' = rhs`: `u_I'` from the `p × p`
/// symmetric positive definite `A2 Q A2ᵀ` by LDLᵀ, then `u_D' = A u_I' + A' u_I + B'`, then
/// one step of iterative refinement against `T` itself.
fn reduced_solve_fn(ty: &Ident) -> TokenStream {
    quote! {
        /// Solve `T u' = rhs` for `T = [A1; A2 Q]` with `A1 = [-A I]` (Eq. 19): the first
        /// `N - P` rows give `u_D' = A u_I' + b1` (`b1` their right-hand side), which turns the
        /// last `P` rows into `(A2 Q A2^T) u_I' = A2 (F - L) - (A2 Q)_D b1`, a `P x P` symmetric
        /// positive definite system solved by `L D L^T` ([`factor_spd`]). Near a toggle
        /// position of the partition `A` is large and `A2 Q A2^T` holds it squared, which costs
        /// the reduced solve accuracy that `T` itself does not lose: one step of iterative
        /// refinement (the residual `rhs - T u'`, solved again with the same factors) wins it
        /// back while the reduced system's condition number times `eps` is well below 1.
        #[allow(clippy::all)]
        fn solve_reduced<const N: usize, const P: usize>(t: &[[#ty; N]; N], rhs: &[#ty; N], out: &mut [#ty; N]) -> Result<(), EvalError> {
            let d = N - P;
            let mut m = [[0.0; P]; P];
            for i in 0..P {
                let row = &t[d + i];
                for j in 0..P {
                    // (A2 Q)_I + (A2 Q)_D A, with A = -T[k][j] for the constraint rows.
                    let mut s = row[j];
                    for k in 0..d {
                        s -= row[P + k] * t[k][j];
                    }
                    m[i][j] = s;
                }
            }
            let inv = factor_spd(&mut m)?;
            reduced_apply::<N, P>(t, &m, &inv, rhs, out);
            let mut residual = [0.0; N];
            for i in 0..N {
                let mut s = rhs[i];
                for j in 0..N { s -= t[i][j] * out[j]; }
                residual[i] = s;
            }
            let mut correction = [0.0; N];
            reduced_apply::<N, P>(t, &m, &inv, &residual, &mut correction);
            for i in 0..N { out[i] += correction[i]; }
            Ok(())
        }

        /// `T x = b` with `A2 Q A2^T` factored ([`solve_reduced`]).
        #[allow(clippy::all)]
        fn reduced_apply<const N: usize, const P: usize>(t: &[[#ty; N]; N], m: &[[#ty; P]; P], inv: &[#ty; P], b: &[#ty; N], out: &mut [#ty; N]) {
            let d = N - P;
            let mut r = [0.0; P];
            for i in 0..P {
                let row = &t[d + i];
                let mut s = b[d + i];
                for k in 0..d {
                    s -= row[P + k] * b[k];
                }
                r[i] = s;
            }
            solve_factored(m, inv, &mut r);
            for k in 0..d {
                let mut s = b[k];
                for j in 0..P {
                    s -= t[k][j] * r[j];
                }
                out[P + k] = s;
            }
            out[..P].copy_from_slice(&r);
        }
    }
}

/// The general LU solve with partial pivoting, for the linearization's eliminations.
pub(super) fn lu_solve_fn(ty: &Ident) -> TokenStream {
    quote! {
        /// Solve `a x = b` in place by LU with partial pivoting; `b` becomes `x`.
        /// A pivot below `n * eps` times the largest entry of `a` counts as singular.
        #[allow(clippy::all)]
        fn solve<const N: usize>(a: &mut [[#ty; N]; N], b: &mut [#ty; N]) -> Result<(), EvalError> {
            let abs = |x: #ty| if x < 0.0 { -x } else { x };
            let mut scale: #ty = 0.0;
            for row in a.iter() {
                for x in row.iter() {
                    if !(abs(*x) <= scale) { scale = abs(*x); }
                }
            }
            if !scale.is_finite() {
                return Err(EvalError::NonFinite { output: "T", index: 0 });
            }
            let tiny = scale * (N as #ty) * #ty::EPSILON;
            for k in 0..N {
                let mut piv = k;
                for i in (k + 1)..N {
                    if abs(a[i][k]) > abs(a[piv][k]) { piv = i; }
                }
                if !(abs(a[piv][k]) > tiny) {
                    return Err(EvalError::Singular { pivot: k });
                }
                a.swap(k, piv);
                b.swap(k, piv);
                for i in (k + 1)..N {
                    let f = a[i][k] / a[k][k];
                    for j in (k + 1)..N { a[i][j] -= f * a[k][j]; }
                    b[i] -= f * b[k];
                }
            }
            for k in (0..N).rev() {
                let mut s = b[k];
                for j in (k + 1)..N { s -= a[k][j] * b[j]; }
                b[k] = s / a[k][k];
            }
            Ok(())
        }
    }
}
