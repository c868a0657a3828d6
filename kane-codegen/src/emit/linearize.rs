//! The generated linearization `x' = A x + B w` in the independent states `x = [q_I; u_I]`.
//!
//! Exact Jacobians of the full-order equations come from the graph ([`Graph::derivatives`]):
//! of `q'`, of `u'` (or, when `u'` is a numeric solve, of the residual `T u' - rhs`, whose
//! Jacobian is turned into that of `u'` by solving with `T`), of the configuration constraints
//! and of the velocity residuals. The generated code then eliminates the dependent states the
//! way the constraints do on the motion: `dq_D = -(df/dq_D)^{-1} (df/dq_I) dq_I` (a small LU
//! with pivoting), `du_D = A du_I + (du_D/dq) dq`, and chains them into the rows of `q_I'` and
//! `u_I'`.

use super::EmitError;
use super::counts::OpCounts;
use super::function::{Context, docs, lit};
use crate::equations::{Accelerations, Equations};
use crate::ir::{Graph, NodeId, Var, VarKind};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// The items of the linearization and the operation count of its Jacobian body.
pub(super) fn linearization(
    eqs: &Equations,
    dep_q: &[usize],
    ctx: &Context<'_>,
) -> Result<(TokenStream, OpCounts), EmitError> {
    let (nq, p) = (eqs.coordinates.len(), eqs.n_independent);
    let ind_q = independent_coordinates(dep_q, nq, eqs.residual_position.len())?;
    let mut g = eqs.graph.clone();
    let jac = jacobians(eqs, &mut g);
    let mut f = ctx.function(&g, &jac.roots)?;
    let (lets, assign) = (f.lets(ctx), f.assign("out", ctx));
    let state_names: Vec<String> =
        ind_q.iter().map(|&i| eqs.coordinates[i].clone()).chain(eqs.speeds[..p].iter().cloned()).collect();
    let state_names = state_names.iter().map(|s| s.as_str());
    let (dep_l, ind_l) = (dep_q.iter().map(|&i| lit(i)), ind_q.iter().map(|&i| lit(i)));
    let [n_jac, nx, o_u, o_g, o_r, o_t] = jac.offsets.map(lit);
    let ty = &ctx.ty;
    let numeric = !jac.t_entries.is_empty();
    let (jac_sig, jac_call) = if numeric {
        (
            quote!(u_dot: &[#ty; NU],),
            quote! {
                let mut acc = [0.0; NU];
                self::u_dot(t, q, u, p, w, &mut acc)?;
                linearize_jacobians(t, q, u, &acc, p, w, &mut jac);
            },
        )
    } else {
        (quote!(), quote!(linearize_jacobians(t, q, u, p, w, &mut jac);))
    };
    let doc_jac = docs(
        "Exact Jacobians of `q'`, `u'` (or `T u' - rhs`), the configuration constraints and the\nvelocity residuals, for [`linearize`]: derivatives of the emitted expressions themselves.",
    );
    let mut ts = quote! {
        /// Number of independent states `x = [q_I; u_I]` of [`linearize`].
        pub const N_STATES: usize = NQ - N_POSITION_CONSTRAINTS + N_INDEPENDENT;
        /// The states of [`linearize`], in order: independent coordinates, then independent speeds.
        pub const STATES: [&str; N_STATES] = [#(#state_names),*];
        /// The coordinates the configuration constraints eliminate (indices into `q`).
        pub const DEPENDENT_COORDINATES: [usize; N_POSITION_CONSTRAINTS] = [#(#dep_l),*];
        /// The coordinates that are states of [`linearize`] (indices into `q`).
        pub const INDEPENDENT_COORDINATES: [usize; NQ - N_POSITION_CONSTRAINTS] = [#(#ind_l),*];
        const N_JACOBIAN: usize = #n_jac;
        const NX: usize = #nx;
        const O_U: usize = #o_u;
        const O_G: usize = #o_g;
        const O_R: usize = #o_r;
        #[allow(dead_code)]
        const O_T: usize = #o_t;

        #doc_jac
        #[allow(unused_variables, non_snake_case, clippy::all)]
        fn linearize_jacobians(t: #ty, q: &[#ty; NQ], u: &[#ty; NU], #jac_sig p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; N_JACOBIAN]) {
            #lets
            #assign
        }
    };
    ts.extend(linearize_fn(ty, jac_call, numeric, f.body.counts.total()));
    Ok((ts, f.body.counts))
}

/// The coordinates not in `dep_q`, after checking that `dep_q` names `npos` distinct
/// coordinates of `nq`.
fn independent_coordinates(dep_q: &[usize], nq: usize, npos: usize) -> Result<Vec<usize>, EmitError> {
    if dep_q.len() != npos {
        return Err(EmitError::Shape(format!(
            "{} dependent coordinates for {npos} configuration constraints",
            dep_q.len()
        )));
    }
    let mut sorted = dep_q.to_vec();
    sorted.sort_unstable();
    sorted.dedup();
    if sorted.len() != dep_q.len() || sorted.iter().any(|&i| i >= nq) {
        return Err(EmitError::Shape(format!("dependent coordinates {dep_q:?} are not distinct coordinates of {nq}")));
    }
    Ok((0..nq).filter(|i| !dep_q.contains(i)).collect())
}

/// The entries `linearize_jacobians` computes and where its blocks start.
struct Jacobians {
    /// Row-major blocks, output by variable: `[dq'/dx (nq x nx) | du'/dx (nu x nx) | df/dq
    /// (npos x nq) | dr/dx (nvel x nx) | T]`, `x = [q; u; w]`.
    roots: Vec<NodeId>,
    /// `T`'s entries when `u'` is a numeric solve (its Jacobian is that of `T u' - rhs`).
    t_entries: Vec<NodeId>,
    /// `[N_JACOBIAN, NX, O_U, O_G, O_R, O_T]`.
    offsets: [usize; 6],
}

/// The derivatives of `q'`, `u'` (or `T u' - rhs`), `f(q)` and `u_D - A u_I - B`, added to `g`.
fn jacobians(eqs: &Equations, g: &mut Graph) -> Jacobians {
    let (nq, nu, nw) = (eqs.coordinates.len(), eqs.speeds.len(), eqs.inputs.len());
    let (npos, nvel) = (eqs.residual_position.len(), eqs.residual_velocity.len());
    let (outputs_u, t_entries): (Vec<NodeId>, Vec<NodeId>) = match &eqs.u_dot {
        Accelerations::Explicit(x) => (x.clone(), vec![]),
        Accelerations::Linear { t, rhs } => {
            let acc: Vec<NodeId> = (0..nu).map(|j| g.var(Var { kind: VarKind::Acceleration, index: j })).collect();
            let residual = (0..nu)
                .map(|i| {
                    let mut terms: Vec<NodeId> = (0..nu).map(|j| g.mul([t[i * nu + j], acc[j]])).collect();
                    terms.push(g.neg(rhs[i]));
                    g.add(terms)
                })
                .collect();
            (residual, t.clone())
        }
    };
    let mut outputs = eqs.q_dot.clone();
    outputs.extend(&outputs_u);
    outputs.extend(&eqs.residual_position);
    outputs.extend(&eqs.residual_velocity);
    let wrt: Vec<Var> = (0..nq)
        .map(|i| Var { kind: VarKind::Coordinate, index: i })
        .chain((0..nu).map(|i| Var { kind: VarKind::Speed, index: i }))
        .chain((0..nw).map(|i| Var { kind: VarKind::Input, index: i }))
        .collect();
    // d[k][m]: derivative of output m with respect to variable k.
    let d: Vec<Vec<NodeId>> = wrt.iter().map(|v| g.derivatives(&outputs, *v)).collect();
    let nx = nq + nu + nw;
    let mut roots = Vec::new();
    for m in 0..nq + nu {
        roots.extend(d.iter().map(|dk| dk[m]));
    }
    for m in nq + nu..nq + nu + npos {
        roots.extend(d[..nq].iter().map(|dk| dk[m]));
    }
    for m in nq + nu + npos..outputs.len() {
        roots.extend(d.iter().map(|dk| dk[m]));
    }
    roots.extend(&t_entries);
    let (o_u, o_g) = (nq * nx, (nq + nu) * nx);
    let o_r = o_g + npos * nq;
    let o_t = o_r + nvel * nx;
    let offsets = [roots.len(), nx, o_u, o_g, o_r, o_t];
    Jacobians { roots, t_entries, offsets }
}

/// `linearize`: the Jacobians (through `jac_call`), `du'/dx` (read off, or solved with `T`
/// when `numeric`), the dependent states eliminated, and the rows of `A` and `B`.
fn linearize_fn(ty: &Ident, jac_call: TokenStream, numeric: bool, jacobian_ops: usize) -> TokenStream {
    // Explicit u': its Jacobian is read off; numeric u': solve T (du'/dx) = -d(T u' - rhs)/dx.
    let du_dx = if numeric {
        quote! {
            for k in 0..NX {
                let mut tm = [[0.0; NU]; NU];
                let mut col = [0.0; NU];
                for i in 0..NU {
                    for j in 0..NU { tm[i][j] = jac[O_T + i * NU + j]; }
                    col[i] = -jac[O_U + i * NX + k];
                }
                solve(&mut tm, &mut col)?;
                for i in 0..NU { dud[i][k] = col[i]; }
            }
        }
    } else {
        quote! {
            for i in 0..NU {
                for k in 0..NX { dud[i][k] = jac[O_U + i * NX + k]; }
            }
        }
    };
    let doc_lin = docs(&format!(
        "The linearization `x' = A x + B w` about the operating point `(q, u, w)` at time `t`, in\nthe independent states `x` of [`STATES`] (`q_I`, then `u_I`).\n\nThe dependent coordinates [`DEPENDENT_COORDINATES`] and the dependent speeds are\neliminated through the constraints: `dq_D = -(df/dq_D)^-1 (df/dq_I) dq_I` and\n`du_D = A du_I + (du_D/dq) dq`. Derivatives are exact (differentiated expressions, not\nfinite differences).\n\n# Preconditions\n`q` and `u` satisfy the constraints (see [`residual_position`], [`residual_velocity`]); the\nresult is the linearization of the motion on the constraint manifold through that point.\n\n# Arguments\n- `t`, `q`, `u`, `p`, `w`: as for [`u_dot`]\n- `a_matrix`: `A`, row `i` is the rate of state `i`\n- `b_matrix`: `B`, column `j` is input `j`\n\n# Errors\n[`EvalError::Singular`] when `df/dq_D` (or `T`) is singular at the point: the dependent\ncoordinates do not suit this configuration; [`EvalError::NonFinite`] as for [`u_dot`].\nThe Jacobian body costs {} operations before the elimination.",
        jacobian_ops
    ));
    quote! {
        #doc_lin
        #[allow(clippy::all)]
        pub fn linearize(t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], a_matrix: &mut [[#ty; N_STATES]; N_STATES], b_matrix: &mut [[#ty; NW]; N_STATES]) -> Result<(), EvalError> {
            const NIQ: usize = NQ - N_POSITION_CONSTRAINTS;
            let mut jac = [0.0; N_JACOBIAN];
            #jac_call
            check_finite(&jac, "linearize")?;
            let mut dud = [[0.0; NX]; NU];
            #du_dx
            // dq / dq_I through the configuration constraints.
            let mut e = [[0.0; NIQ]; NQ];
            for k in 0..NIQ {
                e[INDEPENDENT_COORDINATES[k]][k] = 1.0;
                if N_POSITION_CONSTRAINTS > 0 {
                    let mut gd = [[0.0; N_POSITION_CONSTRAINTS]; N_POSITION_CONSTRAINTS];
                    let mut col = [0.0; N_POSITION_CONSTRAINTS];
                    for r in 0..N_POSITION_CONSTRAINTS {
                        for c in 0..N_POSITION_CONSTRAINTS { gd[r][c] = jac[O_G + r * NQ + DEPENDENT_COORDINATES[c]]; }
                        col[r] = -jac[O_G + r * NQ + INDEPENDENT_COORDINATES[k]];
                    }
                    solve(&mut gd, &mut col)?;
                    for c in 0..N_POSITION_CONSTRAINTS { e[DEPENDENT_COORDINATES[c]][k] = col[c]; }
                }
            }
            // du / d(q, u_I, w) through the velocity constraints (u_D - A u_I - B = 0).
            let mut duq = [[0.0; NQ]; NU];
            let mut duu = [[0.0; N_INDEPENDENT]; NU];
            let mut duw = [[0.0; NW]; NU];
            for s in 0..N_INDEPENDENT { duu[s][s] = 1.0; }
            for r in 0..N_VELOCITY_CONSTRAINTS {
                for k in 0..NQ { duq[N_INDEPENDENT + r][k] = -jac[O_R + r * NX + k]; }
                for s in 0..N_INDEPENDENT { duu[N_INDEPENDENT + r][s] = -jac[O_R + r * NX + NQ + s]; }
                for j in 0..NW { duw[N_INDEPENDENT + r][j] = -jac[O_R + r * NX + NQ + NU + j]; }
            }
            // One row of A and B from the full-order derivatives of one rate.
            let mut reduce = |row: usize, full: &[#ty; NX]| {
                for k in 0..NIQ {
                    let mut s = 0.0;
                    for i in 0..NQ {
                        let mut dfdq = full[i];
                        for j in 0..NU { dfdq += full[NQ + j] * duq[j][i]; }
                        s += dfdq * e[i][k];
                    }
                    a_matrix[row][k] = s;
                }
                for c in 0..N_INDEPENDENT {
                    let mut s = 0.0;
                    for j in 0..NU { s += full[NQ + j] * duu[j][c]; }
                    a_matrix[row][NIQ + c] = s;
                }
                for c in 0..NW {
                    let mut s = full[NQ + NU + c];
                    for j in 0..NU { s += full[NQ + j] * duw[j][c]; }
                    b_matrix[row][c] = s;
                }
            };
            let mut full = [0.0; NX];
            for k in 0..NIQ {
                for m in 0..NX { full[m] = jac[INDEPENDENT_COORDINATES[k] * NX + m]; }
                reduce(k, &full);
            }
            for s in 0..N_INDEPENDENT {
                reduce(NIQ + s, &dud[s]);
            }
            for row in a_matrix.iter() {
                check_finite(row, "linearize")?;
            }
            Ok(())
        }
    }
}
