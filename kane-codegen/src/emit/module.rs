//! The generated module's layout: constants, functions, the optional `Model` impl.

use super::ast::{self, Splices};
use super::counts::OpCounts;
use super::expr::{Body, body};
use super::{Config, EmitError, MathBackend};
use crate::equations::{Accelerations, Corrected, Equations};
use crate::ir::{NodeId, Var, VarKind};
use crate::rational::Precision;
use proc_macro2::TokenStream;
use quote::{ToTokens, format_ident, quote};
use std::collections::HashMap;
use std::fmt::Write as _;

const TEMP_PREFIX: &str = "_k";

fn check_model_name(name: &str) -> Result<(), EmitError> {
    if !crate::names::is_valid_name(name) || crate::names::is_keyword(name) {
        return Err(EmitError::BadName(format!(
            "model name `{name}`: use {} (not a Rust keyword)",
            crate::names::NAME_RULE
        )));
    }
    Ok(())
}

/// An unsuffixed integer literal (`3`, not `3usize`).
pub(super) fn lit(n: usize) -> proc_macro2::Literal {
    proc_macro2::Literal::usize_unsuffixed(n)
}

/// Blank lines between top-level items (prettyplease packs them).
fn space_items(src: &str) -> String {
    let mut out = String::with_capacity(src.len() + src.len() / 20);
    let mut prev = "";
    for line in src.lines() {
        let starts_item = !line.starts_with(' ')
            && (line.starts_with("///")
                || line.starts_with("#[")
                || line.starts_with("pub ")
                || line.starts_with("fn ")
                || line.starts_with("impl "));
        let prev_ends_item = prev == "}" || (!prev.starts_with(' ') && prev.ends_with(';'));
        if starts_item && prev_ends_item {
            out.push('\n');
        }
        out.push_str(line);
        out.push('\n');
        prev = line;
    }
    out
}

/// Everything about one function body the template needs.
pub(super) struct Function {
    pub(super) body: Body,
}

impl Function {
    /// The body's bindings: its variables read from the argument arrays, then its temporaries
    /// (held in `splices`, see [`Splices`]).
    pub(super) fn lets(&mut self, idents: &HashMap<Var, String>, splices: &Splices) -> TokenStream {
        let mut ts = TokenStream::new();
        for v in &self.body.vars {
            let name = format_ident!("{}", idents[v]);
            let idx = lit(v.index);
            ts.extend(match v.kind {
                VarKind::Time => quote!(),
                VarKind::Coordinate => quote!(let #name = q[#idx];),
                VarKind::Speed => quote!(let #name = u[#idx];),
                VarKind::Acceleration => quote!(let #name = u_dot[#idx];),
                VarKind::Parameter => quote!(let #name = p[#idx];),
                VarKind::Input => quote!(let #name = w[#idx];),
                VarKind::Correction => quote!(let #name = shift[#idx];),
            });
        }
        if self.body.array {
            let arr = format_ident!("{}", super::expr::TEMP_ARRAY);
            let n = lit(self.body.n_temps);
            ts.extend(quote!(let mut #arr = [0.0; #n];));
        }
        ts.extend(splices.hold(std::mem::take(&mut self.body.lets)));
        ts
    }

    /// `target[i] = root_i;` for every root, in order (held in `splices`).
    pub(super) fn assign(&mut self, target: &str, splices: &Splices) -> TokenStream {
        let roots = std::mem::take(&mut self.body.roots);
        splices.hold(
            roots
                .into_iter()
                .enumerate()
                .map(|(i, e)| ast::assign_stmt(ast::index(ast::ident(target), i), e))
                .collect(),
        )
    }

    fn uses(&self, kind: VarKind) -> Vec<usize> {
        self.body.vars.iter().filter(|v| v.kind == kind).map(|v| v.index).collect()
    }
}

/// The closed forms of one function's outputs for its docs: the named program
/// ([`crate::ClosedForms`]'s lines for these outputs), or, past [`crate::print::DOC_LINES`]
/// lines, each output by its first levels.
fn doc_list(eqs: &Equations, roots: &[NodeId], names: &[String]) -> String {
    let mut s = String::new();
    if roots.is_empty() {
        s.push_str("(none)\n");
    }
    let outputs: Vec<_> =
        names.iter().map(|n| crate::print::Label::Name(n.clone())).zip(roots.iter().copied()).collect();
    let program = crate::print::Program::new(
        &eqs.graph,
        &eqs.intermediates,
        vec![crate::print::Section { title: String::new(), outputs }],
    );
    let lines = &program.sections[0].1;
    if lines.len() <= crate::print::DOC_LINES {
        for line in lines {
            let (f, elided) = program.formula(line, crate::print::Style::Plain);
            let note = if elided { format!(" ({} ops)", program.ops(line)) } else { String::new() };
            writeln!(s, "- `{} = {f}`{note}", crate::print::Style::Plain.label(&line.label)).unwrap();
        }
    } else {
        writeln!(s, "First levels ({} named quantities left out; `ClosedForms` prints them all):\n", program.n_names())
            .unwrap();
        for (r, n) in roots.iter().zip(names) {
            writeln!(s, "- `{n} = {}`", crate::print::first_levels(&eqs.graph, *r)).unwrap();
        }
    }
    s
}

pub(super) fn docs(text: &str) -> TokenStream {
    let mut ts = TokenStream::new();
    for line in text.lines() {
        let line = format!(" {line}");
        let line = line.trim_end();
        ts.extend(quote!(#[doc = #line]));
    }
    ts
}

/// Identifiers for every variable: the user's names, renamed where Rust or the module needs
/// the identifier (`names.rs`); the shifts are the module's own, so they start with `_`.
/// Refuses invalid names and a name declared twice.
fn identifiers(eqs: &Equations) -> Result<HashMap<Var, String>, EmitError> {
    let nu = eqs.speeds.len();
    let mut idents: HashMap<Var, String> = HashMap::new();
    let mut taken = std::collections::HashSet::new();
    let mut add = |var: Var, name: &str, what: &str| -> Result<(), EmitError> {
        if !crate::names::is_valid_name(name) {
            return Err(EmitError::BadName(format!("{what} `{name}`: use {}", crate::names::NAME_RULE)));
        }
        idents.insert(var, crate::names::local_ident(name, &mut taken));
        Ok(())
    };
    let declared = [
        (VarKind::Coordinate, &eqs.coordinates, "coordinate"),
        (VarKind::Speed, &eqs.speeds, "speed"),
        (VarKind::Parameter, &eqs.parameters, "parameter"),
        (VarKind::Input, &eqs.inputs, "input"),
    ];
    let mut seen: HashMap<&str, &str> = HashMap::new();
    for (kind, names, what) in declared {
        for (i, n) in names.iter().enumerate() {
            if let Some(prev) = seen.insert(n, what) {
                return Err(EmitError::NameClash(format!("{what} and {prev} are both `{n}`")));
            }
            add(Var { kind, index: i }, n, what)?;
        }
    }
    for (i, n) in eqs.speeds.iter().enumerate() {
        add(Var { kind: VarKind::Acceleration, index: i }, &format!("{n}_dot"), "acceleration")?;
    }
    idents.insert(Var { kind: VarKind::Time, index: 0 }, "t".into());
    if eqs.u_dot_corrected.is_some() {
        for k in 0..nu - eqs.n_independent {
            idents.insert(Var { kind: VarKind::Correction, index: k }, format!("_shift_{k}"));
        }
    }

    Ok(idents)
}

/// The module's names and sizes: `NAME`, `NQ`, `NU`, ..., `COORDINATES`, ..., `FRAMES`.
fn constants(eqs: &Equations) -> TokenStream {
    let mut items = TokenStream::new();
    let (nq, nu, np, nw) = (eqs.coordinates.len(), eqs.speeds.len(), eqs.parameters.len(), eqs.inputs.len());
    let strs = |v: &[String]| {
        let v = v.iter().map(|s| s.as_str());
        quote!([#(#v),*])
    };
    let (qn, un, pn, wn) = (strs(&eqs.coordinates), strs(&eqs.speeds), strs(&eqs.parameters), strs(&eqs.inputs));
    let (n_ind, npos, nvel) =
        (lit(eqs.n_independent), lit(eqs.residual_position.len()), lit(eqs.residual_velocity.len()));
    let (nq_l, nu_l, np_l, nw_l) = (lit(nq), lit(nu), lit(np), lit(nw));
    let name = &eqs.name;
    items.extend(quote! {
        /// Model name.
        pub const NAME: &str = #name;
        /// Number of generalized coordinates.
        pub const NQ: usize = #nq_l;
        /// Number of generalized speeds (independent first).
        pub const NU: usize = #nu_l;
        /// Number of independent speeds (degrees of freedom).
        pub const N_INDEPENDENT: usize = #n_ind;
        /// Number of constant parameters.
        pub const NP: usize = #np_l;
        /// Number of specified inputs.
        pub const NW: usize = #nw_l;
        /// Number of configuration-constraint residuals.
        pub const N_POSITION_CONSTRAINTS: usize = #npos;
        /// Number of velocity-constraint residuals (dependent speeds).
        pub const N_VELOCITY_CONSTRAINTS: usize = #nvel;
        /// Coordinate names, in `q` order.
        pub const COORDINATES: [&str; NQ] = #qn;
        /// Speed names, in `u` order.
        pub const SPEEDS: [&str; NU] = #un;
        /// Parameter names, in `p` order.
        pub const PARAMETERS: [&str; NP] = #pn;
        /// Input names, in `w` order.
        pub const INPUTS: [&str; NW] = #wn;
    });
    if !eqs.frames.is_empty() {
        let (nf, names) = (lit(eqs.frames.len()), strs(&eqs.frames));
        items.extend(quote! {
            /// Number of frames the kinematic functions report.
            pub const NF: usize = #nf;
            /// Frame names, in the order of the kinematic functions' blocks.
            pub const FRAMES: [&str; NF] = #names;
        });
    }
    items
}

/// `EvalError` (the runtime's, or a module-local copy), `commit` and `check_finite`.
fn error_items(ty: &proc_macro2::Ident, rt: Option<&TokenStream>) -> TokenStream {
    let mut items = TokenStream::new();
    match rt {
        Some(rt) => items.extend(quote! {
            /// Errors a generated function reports.
            pub use #rt::EvalError;
        }),
        None => items.extend(quote! {
            /// Errors a generated function reports.
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub enum EvalError {
                /// An output came out NaN or infinite (a singular configuration, or bad inputs).
                NonFinite { output: &'static str, index: usize },
                /// The numeric solve of `T u' = rhs` met a (numerically) zero pivot.
                Singular { pivot: usize },
                /// A slice argument has the wrong length.
                Dimension { argument: &'static str, expected: usize, found: usize },
                /// The model was generated without this output.
                NotGenerated { output: &'static str },
            }

            impl core::fmt::Display for EvalError {
                fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                    match self {
                        EvalError::NonFinite { output, index } => write!(f, "{output}[{index}] is not finite (singular configuration or non-finite input)"),
                        EvalError::Singular { pivot } => write!(f, "T is singular at this state (zero pivot at step {pivot}): a toggle position?"),
                        EvalError::Dimension { argument, expected, found } => write!(f, "`{argument}` has length {found}, the model needs {expected}"),
                        EvalError::NotGenerated { output } => write!(f, "the model was generated without `{output}`"),
                    }
                }
            }

            impl core::error::Error for EvalError {}
        }),
    }
    items.extend(quote! {
        /// Hand the computed `values` out if every one is finite; on `Err`, `out` keeps what it held.
        #[inline]
        fn commit<const N: usize>(values: [#ty; N], out: &mut [#ty; N], output: &'static str) -> Result<(), EvalError> {
            check_finite(&values, output)?;
            *out = values;
            Ok(())
        }
    });
    if let Some(rt) = rt {
        items.extend(quote! {
            use #rt::support::{check_finite, fixed, fixed_mut};
        });
    } else {
        items.extend(quote! {
        #[inline]
        fn check_finite(values: &[#ty], output: &'static str) -> Result<(), EvalError> {
            let mut index = 0;
            while index < values.len() {
                if !values[index].is_finite() {
                    return Err(EvalError::NonFinite { output, index });
                }
                index += 1;
            }
            Ok(())
        }
        });
    }

    items
}

/// What every function body needs: the variables' identifiers, the splices that hold the
/// bodies until the module is parsed, and the float type.
type BodyContext<'a> = (&'a HashMap<Var, String>, &'a Splices, &'a proc_macro2::Ident);

/// `pub fn name(t, q, <args> out: &mut [ty; len]) -> Result<(), EvalError>`: `f`'s roots
/// computed into a scratch array and handed out through `commit` (so `out` keeps what it held
/// when an entry is not finite). `args` are the arguments between `q` and `out`, each with its
/// trailing comma.
fn committed_fn(
    f: &mut Function,
    (idents, splices, ty): BodyContext<'_>,
    name: &str,
    doc: TokenStream,
    args: TokenStream,
    len: TokenStream,
) -> TokenStream {
    let (lets, assign) = (f.lets(idents, splices), f.assign("_out", splices));
    let ident = format_ident!("{name}");
    quote! {
        #doc
        #[allow(unused_variables, unused_mut, non_snake_case, clippy::all)]
        pub fn #ident(t: #ty, q: &[#ty; NQ], #args out: &mut [#ty; #len]) -> Result<(), EvalError> {
            let mut _out = [0.0; #len];
            #lets
            #assign
            commit(_out, out, #name)
        }
    }
}

/// Emit the Rust module for `eqs`.
///
/// ```
/// use kane_codegen::{Accelerations, Config, Equations, Graph, Var, VarKind};
/// let mut g = Graph::new();
/// let x = Var { kind: VarKind::Coordinate, index: 0 };
/// let v = Var { kind: VarKind::Speed, index: 0 };
/// let k = Var { kind: VarKind::Parameter, index: 0 };
/// g.name_var(x, "x");
/// g.name_var(v, "v");
/// g.name_var(k, "k");
/// let (xn, vn, kn) = (g.var(x), g.var(v), g.var(k));
/// let kx = g.mul([kn, xn]);
/// let acc = g.neg(kx);
/// let eqs = Equations {
///     name: "oscillator".into(), title: "x'' = -k x".into(),
///     coordinates: vec!["x".into()], speeds: vec!["v".into()], n_independent: 1,
///     parameters: vec!["k".into()], inputs: vec![], graph: g,
///     q_dot: vec![vn], u_dot: Accelerations::Explicit(vec![acc]), u_dot_corrected: None,
///     constraint_forces: None, constraint_matrix: vec![], constraint_offset: vec![], intermediates: vec![], patterns: vec![],
///     residual_position: vec![], residual_velocity: vec![],
///     linearization: None, energy: None, unit_norm: vec![], frames: vec![], outputs: vec![],
/// };
/// let src = kane_codegen::emit(&eqs, &Config::new()).unwrap();
/// assert!(src.contains("out[0] = -(k * x);"));
/// assert!(src.contains("/// - `v' = -k*x`"));
/// ```
pub fn emit(eqs: &Equations, cfg: &Config) -> Result<String, EmitError> {
    emit_with_counts(eqs, cfg).map(|e| e.source)
}

/// An emitted module with the operation counts of each of its functions.
#[derive(Clone, Debug)]
pub struct Emitted {
    /// The Rust source.
    pub source: String,
    /// `(function, counts)`, in the order the functions appear.
    pub counts: Vec<(String, OpCounts)>,
}

/// [`emit`], also returning operation counts.
pub fn emit_with_counts(eqs: &Equations, cfg: &Config) -> Result<Emitted, EmitError> {
    check_model_name(&eqs.name)?;
    if cfg.runtime_path.is_some() && cfg.precision != Precision::F64 {
        return Err(EmitError::Unsupported("a kane_runtime::Model impl needs f64 code".into()));
    }
    let (nq, nu) = (eqs.coordinates.len(), eqs.speeds.len());
    if eqs.q_dot.len() != nq {
        return Err(EmitError::Shape(format!("{} kinematic equations for {nq} coordinates", eqs.q_dot.len())));
    }
    if eqs.n_independent > nu {
        return Err(EmitError::Shape(format!("{} independent speeds out of {nu}", eqs.n_independent)));
    }

    let idents = identifiers(eqs)?;

    let g = &eqs.graph;
    let func_in = |g: &crate::ir::Graph, roots: &[NodeId]| -> Result<Function, EmitError> {
        Ok(Function { body: body(g, roots, cfg, &idents, TEMP_PREFIX)? })
    };
    let func = |roots: &[NodeId]| func_in(g, roots);
    let ty = format_ident!("{}", cfg.precision.type_name());
    let rt = match cfg.runtime_path.as_deref() {
        Some(path) => {
            let p: syn::Path = syn::parse_str(path)
                .map_err(|e| EmitError::BadName(format!("runtime path `{path}` is not a Rust path: {e}")))?;
            Some(quote!(#p))
        }
        None => None,
    };
    // Function bodies, built as syntax trees and put in place after the rest is parsed.
    let splices = Splices::default();
    let mut items = TokenStream::new();
    let mut counts: Vec<(&str, OpCounts)> = Vec::new();

    items.extend(constants(eqs));
    items.extend(error_items(&ty, rt.as_ref()));

    let args_doc = "\n# Arguments\n- `t`: time\n- `q`: coordinates, in the order of [`COORDINATES`]\n- `u`: speeds, in the order of [`SPEEDS`]\n- `p`: parameters, in the order of [`PARAMETERS`]\n- `w`: inputs, in the order of [`INPUTS`]\n";
    let errors_doc = "\n# Errors\n[`EvalError::NonFinite`] when an output is NaN or infinite, which happens at singular\nconfigurations (a toggle position, a division by a coordinate that is zero) or when an\ninput is not finite. Inputs are not otherwise checked: pass finite values.\n";

    // q' = C u + D
    let mut f = func(&eqs.q_dot)?;
    let d = docs(&format!(
        "Kinematic differential equations `q' = C(q, t) u + D(q, t)`.\n\n{}{args_doc}{errors_doc}",
        doc_list(eqs, &eqs.q_dot, &eqs.coordinates.iter().map(|c| format!("{c}'")).collect::<Vec<_>>())
    ));
    let state = quote!(u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW],);
    items.extend(committed_fn(&mut f, (&idents, &splices, &ty), "q_dot", d, state.clone(), quote!(NQ)));
    counts.push(("q_dot", f.body.counts.clone()));
    let mut uses: Vec<(&str, Vec<usize>, Vec<usize>)> =
        vec![("q_dot", f.uses(VarKind::Parameter), f.uses(VarKind::Input))];

    // u'
    let udot_names: Vec<String> = eqs.speeds.iter().map(|s| format!("{s}'")).collect();
    match &eqs.u_dot {
        Accelerations::Explicit(roots) => {
            if roots.len() != nu {
                return Err(EmitError::Shape(format!("{} accelerations for {nu} speeds", roots.len())));
            }
            let mut f = func(roots)?;
            let d = docs(&format!(
                "Generalized accelerations `u'` in closed form (`T` of Eq. 19 inverted symbolically).\n\n{}{args_doc}{errors_doc}",
                doc_list(eqs, roots, &udot_names)
            ));
            items.extend(committed_fn(&mut f, (&idents, &splices, &ty), "u_dot", d, state.clone(), quote!(NU)));
            counts.push(("u_dot", f.body.counts.clone()));
            uses.push(("u_dot", f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
        }
        Accelerations::Linear { t, rhs } => {
            if t.len() != nu * nu || rhs.len() != nu {
                return Err(EmitError::Shape(format!(
                    "T has {} entries and rhs {} for {nu} speeds",
                    t.len(),
                    rhs.len()
                )));
            }
            let mut roots = t.clone();
            roots.extend(rhs);
            let mut f = func(&roots)?;
            let lets = f.lets(&idents, &splices);
            let sets = std::mem::take(&mut f.body.roots).into_iter().enumerate().map(|(k, e)| {
                let target = if k < nu * nu {
                    ast::index(ast::index(ast::ident("t_matrix"), k / nu), k % nu)
                } else {
                    ast::index(ast::ident("rhs"), k - nu * nu)
                };
                ast::assign_stmt(target, e)
            });
            let assign = splices.hold(sets.collect());
            let d = docs(&format!(
                "The linear system `T u' = rhs` of Eq. (19): `T = [A1; A2 Q]`, `rhs = [A' u_I + B'; A2 (F - L)]`.\n{args_doc}"
            ));
            items.extend(quote! {
                #d
                #[allow(unused_variables, unused_mut, non_snake_case, clippy::all)]
                pub fn linear_system(t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], t_matrix: &mut [[#ty; NU]; NU], rhs: &mut [#ty; NU]) {
                    #lets
                    #assign
                }

            });
            // Without constraints T = Q, a Gram matrix of partial velocities: symmetric positive
            // definite, so an LDL^T factorization (no pivoting, no square roots, half the work
            // of LU) solves it. With constraints T = [A1; A2 Q] is not symmetric, but its
            // structure reduces it: A1 = [-A I] gives u_D' = A u_I' + b1 from the first rows,
            // and the rest becomes the p x p symmetric positive definite A2 Q A2^T, solved by
            // LDL^T (`solve_reduced`), instead of an n x n LU.
            let spd = eqs.n_independent == nu;
            let (how, solver) = if spd {
                (
                    "LDL^T factorization of the symmetric positive definite `T = Q`",
                    quote!(solve_spd(&mut t_matrix, &mut _out)?;),
                )
            } else {
                (
                    "the `p x p` symmetric positive definite `A2 Q A2^T` by LDL^T, then `u_D' = A u_I' + A' u_I + B'`",
                    quote! {
                        let rhs = _out;
                        solve_reduced::<NU, N_INDEPENDENT>(&t_matrix, &rhs, &mut _out)?;
                    },
                )
            };
            let d = docs(&format!(
                "Generalized accelerations `u'`: [`linear_system`] solved numerically ({how}).\n{args_doc}\n# Errors\n[`EvalError::Singular`] when `T` is numerically singular (a toggle position, or a\nspeed that moves no mass); [`EvalError::NonFinite`] as for the other functions.\n"
            ));
            items.extend(quote! {
                #d
                pub fn u_dot(t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; NU]) -> Result<(), EvalError> {
                    let mut _out = [0.0; NU];
                    let mut t_matrix = [[0.0; NU]; NU];
                    linear_system(t, q, u, p, w, &mut t_matrix, &mut _out);
                    #solver
                    commit(_out, out, "u_dot")
                }
            });
            let mut c = f.body.counts.clone();
            // LDL^T of size n as emitted: per column j, j products l*d, j multiply-adds for the
            // pivot, one reciprocal of it, (n-1-j) * j multiply-adds and one product by the
            // reciprocal per subdiagonal entry; solves: n(n-1)/2 multiply-adds forward and
            // back, n products by the reciprocals.
            let ldlt = |n: usize| {
                let (mut muls, mut adds) = (0, 0);
                for j in 0..n {
                    muls += j + j + (n - 1 - j) * j + (n - 1 - j);
                    adds += j + (n - 1 - j) * j;
                }
                (muls + n * (n - 1) + n, adds + n * (n - 1), n)
            };
            items.extend(spd_solve_fn(&ty));
            if spd {
                let (muls, adds, divs) = ldlt(nu);
                c.muls += muls;
                c.adds += adds;
                c.divs += divs;
                counts.push(("u_dot (incl. LDL^T solve)", c));
            } else {
                items.extend(reduced_solve_fn(&ty));
                // The reduction as emitted (d = n - p): p*d multiply-adds for r, p*p*d for
                // A2 Q A2^T, the p x p LDL^T, d*p multiply-adds for u_D'.
                let (p, d) = (eqs.n_independent, nu - eqs.n_independent);
                let (muls, adds, divs) = ldlt(p);
                let fma = p * d + p * p * d + d * p;
                c.muls += muls + fma;
                c.adds += adds + fma;
                c.divs += divs;
                counts.push(("u_dot (incl. reduced p x p LDL^T solve)", c));
            }
            uses.push(("u_dot", f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
        }
    }

    // u' with the acceleration-level constraints shifted (Baumgarte stabilization).
    if let Some(corrected) = &eqs.u_dot_corrected {
        let d = docs(&format!(
            "Generalized accelerations `u'` with the acceleration-level constraints shifted: `u_D' - A u_I' - A' u_I - B' = shift`\ninstead of `= 0` ([`u_dot`] is `shift = 0`). Baumgarte stabilization chooses `shift` from the\nconstraint residuals so that drift decays instead of growing; `u'` is affine in `shift`.\n{args_doc}- `shift`: one per dependent speed, in the order of the dependent [`SPEEDS`]\n{errors_doc}"
        ));
        let (body, c) = match (corrected, &eqs.u_dot) {
            (Corrected::Explicit(roots), Accelerations::Explicit(_)) => {
                if roots.len() != nu {
                    return Err(EmitError::Shape(format!("{} corrected accelerations for {nu} speeds", roots.len())));
                }
                let mut f = func(roots)?;
                let (lets, assign) = (f.lets(&idents, &splices), f.assign("_out", &splices));
                (quote! { let mut _out = [0.0; NU]; #lets #assign }, f.body.counts.clone())
            }
            (Corrected::ShiftedRhs, Accelerations::Linear { .. }) => {
                let solver = if eqs.n_independent == nu {
                    quote!(solve_spd(&mut t_matrix, &mut _out)?;)
                } else {
                    quote! {
                        let rhs = _out;
                        solve_reduced::<NU, N_INDEPENDENT>(&t_matrix, &rhs, &mut _out)?;
                    }
                };
                let mut c =
                    counts.iter().find(|(n, _)| n.starts_with("u_dot")).map(|(_, c)| c.clone()).unwrap_or_default();
                c.adds += nu - eqs.n_independent;
                (
                    quote! {
                        let mut _out = [0.0; NU];
                        let mut t_matrix = [[0.0; NU]; NU];
                        linear_system(t, q, u, p, w, &mut t_matrix, &mut _out);
                        for k in 0..N_VELOCITY_CONSTRAINTS {
                            _out[k] += shift[k];
                        }
                        #solver
                    },
                    c,
                )
            }
            _ => {
                return Err(EmitError::Shape(
                    "u_dot_corrected must take the form of u_dot (closed form, or the shifted linear system)".into(),
                ));
            }
        };
        items.extend(quote! {
            #d
            #[allow(unused_variables, unused_mut, non_snake_case, clippy::all)]
            pub fn u_dot_corrected(t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], shift: &[#ty; N_VELOCITY_CONSTRAINTS], out: &mut [#ty; NU]) -> Result<(), EvalError> {
                #body
                commit(_out, out, "u_dot_corrected")
            }
        });
        counts.push(("u_dot_corrected", c));
    }

    // Constraint forces.
    if let Some(fc) = &eqs.constraint_forces {
        if fc.len() != nu {
            return Err(EmitError::Shape(format!("{} constraint forces for {nu} speeds", fc.len())));
        }
        let mut f = func(fc)?;
        let names: Vec<String> = eqs.speeds.iter().map(|s| format!("F^c_{s}")).collect();
        let d = docs(&format!(
            "Generalized constraint forces `F^c = -F + Q u' + L` (Eq. 96), one per speed. Where `u'` has\na closed form it is already substituted and `u_dot` is not read; otherwise pass the\naccelerations from [`u_dot`].\n\n{}{args_doc}- `u_dot`: accelerations, in the order of [`SPEEDS`]\n{errors_doc}",
            doc_list(eqs, fc, &names)
        ));
        let args = quote!(u: &[#ty; NU], u_dot: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW],);
        items.extend(committed_fn(&mut f, (&idents, &splices, &ty), "constraint_forces", d, args, quote!(NU)));
        counts.push(("constraint_forces", f.body.counts.clone()));
        uses.push(("constraint_forces", f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
    }

    // Without constraints there is nothing to constrain: no A, residuals or Jacobian.
    let constrained = eqs.n_independent < nu;
    // The constraint matrix A (partition conditioning).
    if constrained {
        let (nd, ni) = (nu - eqs.n_independent, eqs.n_independent);
        if eqs.constraint_matrix.len() != nd * ni {
            return Err(EmitError::Shape(format!("A has {} entries for {nd} x {ni}", eqs.constraint_matrix.len())));
        }
        let mut f = func(&eqs.constraint_matrix)?;
        let names: Vec<String> =
            (0..nd * ni).map(|k| format!("A_{}_{}", k / ni.max(1) + 1, k % ni.max(1) + 1)).collect();
        let d = docs(&format!(
            "The constraint matrix `A` of `u_D = A u_I + B`, row-major (dependent speed, independent\nspeed): `A_i_j` below is `out[(i - 1) * N_INDEPENDENT + j - 1]`. Its entries grow without bound near a\ntoggle position of this choice of independent speeds; a runtime can switch to a\nbetter-conditioned partition.\n\n{}{args_doc}",
            doc_list(eqs, &eqs.constraint_matrix, &names)
        ));
        let (args, len) = (quote!(p: &[#ty; NP], w: &[#ty; NW],), quote!(N_VELOCITY_CONSTRAINTS * N_INDEPENDENT));
        items.extend(committed_fn(&mut f, (&idents, &splices, &ty), "constraint_matrix", d, args, len));
        counts.push(("constraint_matrix", f.body.counts.clone()));
        uses.push(("constraint_matrix", f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
    }

    // Residuals.
    for (fname, roots, what, sig) in [
        (
            "residual_position",
            &eqs.residual_position,
            "Configuration-constraint residuals `f(q, t)`: zero on an exact motion.",
            false,
        ),
        (
            "residual_velocity",
            &eqs.residual_velocity,
            "Velocity-constraint residuals `u_D - A u_I - B`: zero on an exact motion.",
            true,
        ),
    ]
    .into_iter()
    .filter(|_| constrained)
    {
        let n = roots.len();
        let mut f = func(roots)?;
        let names: Vec<String> = (0..n).map(|i| format!("{fname}[{i}]")).collect();
        let d = docs(&format!("{what}\n\n{}{args_doc}", doc_list(eqs, roots, &names)));
        let sig = if sig { quote!(u: &[#ty; NU],) } else { quote!() };
        let constn = format_ident!(
            "{}",
            if fname == "residual_position" { "N_POSITION_CONSTRAINTS" } else { "N_VELOCITY_CONSTRAINTS" }
        );
        let args = quote!(#sig p: &[#ty; NP], w: &[#ty; NW],);
        items.extend(committed_fn(&mut f, (&idents, &splices, &ty), fname, d, args, quote!(#constn)));
        counts.push((fname, f.body.counts.clone()));
        uses.push((fname, f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
    }

    // The configuration constraints' Jacobian (for projection onto the manifold).
    if constrained {
        let mut g = eqs.graph.clone();
        let mut roots = Vec::with_capacity(eqs.residual_position.len() * nq);
        let d: Vec<Vec<NodeId>> = (0..nq)
            .map(|i| g.derivatives(&eqs.residual_position, Var { kind: VarKind::Coordinate, index: i }))
            .collect();
        for r in 0..eqs.residual_position.len() {
            roots.extend(d.iter().map(|di| di[r]));
        }
        let mut f = func_in(&g, &roots)?;
        let d = docs(&format!(
            "`df/dq` of the configuration constraints, row-major (constraint, coordinate): exact\nderivatives of [`residual_position`], for projecting a state back onto the constraints.\n{args_doc}"
        ));
        let (args, len) = (quote!(p: &[#ty; NP], w: &[#ty; NW],), quote!(N_POSITION_CONSTRAINTS * NQ));
        items.extend(committed_fn(&mut f, (&idents, &splices, &ty), "position_jacobian", d, args, len));
        counts.push(("position_jacobian", f.body.counts.clone()));
        uses.push(("position_jacobian", f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
    }

    // Energies.
    if let Some(e) = &eqs.energy {
        let mut f = func(e)?;
        let d = docs(&format!(
            "Kinetic and potential energy `[T, V]`. With the inputs zero, `T + V` is conserved on an\nexact motion (every other load vanishes then), so its drift measures integration error.\n\n{}{args_doc}{errors_doc}",
            doc_list(eqs, e, &["T".to_string(), "V".to_string()])
        ));
        items.extend(committed_fn(&mut f, (&idents, &splices, &ty), "energy", d, state.clone(), quote!(2)));
        counts.push(("energy", f.body.counts.clone()));
        uses.push(("energy", f.uses(VarKind::Parameter), f.uses(VarKind::Input)));
    }

    if !eqs.unit_norm.is_empty() {
        items.extend(unit_norm_fns(eqs, cfg)?);
    }

    // Further functions of the state, each from its table entry.
    for o in &eqs.outputs {
        let (item, c, ps, ws) = output_fn(eqs, o, &func, &idents, &splices, &ty)?;
        items.extend(item);
        counts.push((o.name.as_str(), c));
        uses.push((o.name.as_str(), ps, ws));
    }

    // The general LU, for the linearization's eliminations.
    if eqs.linearization.is_some() {
        items.extend(solve_fn(&ty));
    }
    if let Some(dep_q) = &eqs.linearization {
        let (f, c) = super::linearize::linearization(eqs, dep_q, &func_in, &idents, &splices, &ty)?;
        items.extend(f);
        counts.push(("linearize (Jacobians, before the elimination)", c));
    }

    // Which parameters and inputs each output reads.
    let mut uses_items = TokenStream::new();
    for (fname, ps, ws) in &uses {
        let pc = format_ident!("{}_PARAMETERS", fname.to_uppercase());
        let wc = format_ident!("{}_INPUTS", fname.to_uppercase());
        let (pl, wl) = (lit(ps.len()), lit(ws.len()));
        let (ps, ws): (Vec<_>, Vec<_>) = (ps.iter().map(|i| lit(*i)).collect(), ws.iter().map(|i| lit(*i)).collect());
        let dp = format!(" Indices of the parameters [`{fname}`] reads.");
        let dw = format!(" Indices of the inputs [`{fname}`] reads.");
        uses_items.extend(quote! {
            #[doc = #dp]
            pub const #pc: [usize; #pl] = [#(#ps),*];
            #[doc = #dw]
            pub const #wc: [usize; #wl] = [#(#ws),*];
        });
    }
    items.extend(uses_items);
    if let Some((_, c)) = counts.iter().find(|(n, _)| n.starts_with("u_dot")) {
        let total = lit(c.total());
        items.extend(quote! {
            /// Floating-point operations of one [`u_dot`] call (adds, muls, divisions and elementary
            /// function calls, the numeric solve included): the work a benchmark's floor is set by.
            pub const U_DOT_OPS: usize = #total;
        });
    }

    if let Some(rt) = &rt {
        // The `Model` trait knows the outputs every model has; the further functions are the
        // module's own.
        let model_uses: Vec<_> =
            uses.iter().filter(|(n, _, _)| !eqs.outputs.iter().any(|o| o.name == *n)).cloned().collect();
        items.extend(model_impl(eqs, rt, &model_uses));
    }

    let mut file: syn::File =
        syn::parse2(items).map_err(|e| EmitError::Unsupported(format!("emitted tokens do not parse: {e}")))?;
    splices.fill(&mut file).map_err(EmitError::Unsupported)?;
    quiet(&mut file);
    let mut out = String::new();
    writeln!(
        out,
        "// @generated by `{}` (kane-codegen {}). Do not edit by hand.",
        cfg.command,
        env!("CARGO_PKG_VERSION")
    )
    .unwrap();
    writeln!(out, "// Model `{}`: {}", eqs.name, eqs.title).unwrap();
    writeln!(out, "// Operation counts per call:").unwrap();
    for (n, c) in &counts {
        writeln!(out, "//   {n}: {c}").unwrap();
    }
    writeln!(out).unwrap();
    out.push_str(&space_items(&prettyplease::unparse(&file)));
    Ok(Emitted { source: out, counts: counts.into_iter().map(|(n, c)| (n.to_string(), c)).collect() })
}

/// `normalize_coordinates` and `unit_norm_residuals` for the unit-norm groups of coordinates.
fn unit_norm_fns(eqs: &Equations, cfg: &Config) -> Result<TokenStream, EmitError> {
    let nq = eqs.coordinates.len();
    if eqs.unit_norm.iter().flatten().any(|&i| i >= nq) {
        return Err(EmitError::Shape(format!("a unit-norm group names a coordinate beyond {nq}")));
    }
    let ty = format_ident!("{}", cfg.precision.type_name());
    let sqrt = match (cfg.math, cfg.precision) {
        (MathBackend::Libm, Precision::F64) => quote!(::libm::sqrt),
        (MathBackend::Libm, Precision::F32) => quote!(::libm::sqrtf),
        (MathBackend::Std, _) => quote!(#ty::sqrt),
    };
    let n = lit(eqs.unit_norm.len());
    let groups = eqs.unit_norm.iter().map(|g| {
        let idx = g.iter().map(|i| lit(*i));
        quote!(&[#(#idx),*])
    });
    let names: Vec<String> = eqs
        .unit_norm
        .iter()
        .map(|g| g.iter().map(|&i| eqs.coordinates[i].as_str()).collect::<Vec<_>>().join(", "))
        .collect();
    let doc_groups = format!(" Groups of coordinates of unit norm (indices into `q`): {}.", names.join("; "));
    Ok(quote! {
        #[doc = #doc_groups]
        pub const UNIT_NORM: [&[usize]; #n] = [#(#groups),*];
        /// Divide each unit-norm group of `q` by its norm, removing an integrator's drift from it
        /// (the kinematic equations keep the norm; a numerical integration does not, exactly).
        /// Returns whether anything moved; a group of zero norm is left as it is.
        pub fn normalize_coordinates(q: &mut [#ty; NQ]) -> bool {
            let mut moved = false;
            for group in UNIT_NORM {
                let norm2: #ty = group.iter().map(|&i| q[i] * q[i]).sum();
                if norm2 > 0.0 && norm2 != 1.0 {
                    let norm = #sqrt(norm2);
                    group.iter().for_each(|&i| q[i] /= norm);
                    moved = true;
                }
            }
            moved
        }
        /// `|q_group|^2 - 1` per unit-norm group: zero on an exact motion, the drift otherwise.
        pub fn unit_norm_residuals(q: &[#ty; NQ], out: &mut [#ty; #n]) {
            for (r, group) in out.iter_mut().zip(UNIT_NORM) {
                *r = group.iter().map(|&i| q[i] * q[i]).sum::<#ty>() - 1.0;
            }
        }
    })
}

/// One [`Output`](crate::Output): its function, op counts, and the parameters and inputs it
/// reads.
fn output_fn(
    eqs: &Equations,
    o: &crate::Output,
    func: &dyn Fn(&[NodeId]) -> Result<Function, EmitError>,
    idents: &HashMap<Var, String>,
    splices: &Splices,
    ty: &proc_macro2::Ident,
) -> Result<(TokenStream, OpCounts, Vec<usize>, Vec<usize>), EmitError> {
    if o.entries.len() != o.entry_names.len() {
        return Err(EmitError::Shape(format!(
            "`{}`: {} entries, {} names",
            o.name,
            o.entries.len(),
            o.entry_names.len()
        )));
    }
    let mut f = func(&o.entries)?;
    let (ps, ws) = (f.uses(VarKind::Parameter), f.uses(VarKind::Input));
    if !o.reads.w && !ws.is_empty() {
        return Err(EmitError::Shape(format!("`{}` reads inputs but takes no `w`", o.name)));
    }
    let (lets, assign) = (f.lets(idents, splices), f.assign("_out", splices));
    let mut args = String::from("\n# Arguments\n- `t`: time\n- `q`: coordinates, in the order of [`COORDINATES`]\n");
    if o.reads.u {
        args.push_str("- `u`: speeds, in the order of [`SPEEDS`]\n");
    }
    if o.reads.u_dot {
        args.push_str("- `u_dot`: accelerations `u'`, in the order of [`SPEEDS`]\n");
    }
    args.push_str("- `p`: parameters, in the order of [`PARAMETERS`]\n");
    if o.reads.w {
        args.push_str("- `w`: inputs, in the order of [`INPUTS`]\n");
    }
    let d = docs(&format!(
        "{}\n\n{}{args}\n# Errors\n[`EvalError::NonFinite`] when an entry is NaN or infinite.\n",
        o.doc,
        doc_list(eqs, &o.entries, &o.entry_names)
    ));
    let ident = format_ident!("{}", o.name);
    let len: syn::Expr =
        syn::parse_str(&o.len).map_err(|e| EmitError::Shape(format!("`{}`: length `{}`: {e}", o.name, o.len)))?;
    let u = if o.reads.u { quote!(u: &[#ty; NU],) } else { quote!() };
    let u_dot = if o.reads.u_dot { quote!(u_dot: &[#ty; NU],) } else { quote!() };
    let w = if o.reads.w { quote!(w: &[#ty; NW],) } else { quote!() };
    let name = &o.name;
    let item = quote! {
        #d
        #[allow(unused_variables, unused_mut, non_snake_case, clippy::all)]
        pub fn #ident(t: #ty, q: &[#ty; NQ], #u #u_dot p: &[#ty; NP], #w out: &mut [#ty; #len]) -> Result<(), EvalError> {
            let mut _out = [0.0; #len];
            #lets
            #assign
            commit(_out, out, #name)
        }
    };
    Ok((item, f.body.counts.clone(), ps, ws))
}

/// `#[allow(dead_code)]` on every item (`unused_imports` on imports): a binary crate that
/// includes the module and calls one function gets no warnings about the rest.
fn quiet(file: &mut syn::File) {
    for item in &mut file.items {
        let (attrs, lint): (&mut Vec<syn::Attribute>, &str) = match item {
            syn::Item::Use(u) => (&mut u.attrs, "unused_imports"),
            syn::Item::Const(c) => (&mut c.attrs, "dead_code"),
            syn::Item::Fn(f) => (&mut f.attrs, "dead_code"),
            syn::Item::Enum(e) => (&mut e.attrs, "dead_code"),
            syn::Item::Struct(s) => (&mut s.attrs, "dead_code"),
            _ => continue,
        };
        let has =
            |a: &syn::Attribute| a.path().is_ident("allow") && a.meta.to_token_stream().to_string().contains(lint);
        if !attrs.iter().any(has) {
            let lint = format_ident!("{lint}");
            attrs.push(syn::parse_quote!(#[allow(#lint)]));
        }
    }
}

/// The LDL^T solve of a symmetric positive definite `T` (unconstrained systems, `T = Q`).
fn spd_solve_fn(ty: &proc_macro2::Ident) -> TokenStream {
    quote! {
        /// Solve `a x = b` in place for symmetric positive definite `a` by `L D L^T` (reading
        /// the lower triangle); `b` becomes `x`. A pivot `d_j` below `n * eps` times the largest
        /// diagonal entry means `a` is not (numerically) positive definite.
        #[allow(clippy::all)]
        fn solve_spd<const N: usize>(a: &mut [[#ty; N]; N], b: &mut [#ty; N]) -> Result<(), EvalError> {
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
            Ok(())
        }
    }
}

/// The reduced solve of a constrained system's `T u' = rhs`: `u_I'` from the `p × p`
/// symmetric positive definite `A2 Q A2ᵀ` by LDLᵀ, then `u_D' = A u_I' + A' u_I + B'`.
fn reduced_solve_fn(ty: &proc_macro2::Ident) -> TokenStream {
    quote! {
        /// Solve `T u' = rhs` for `T = [A1; A2 Q]` with `A1 = [-A I]` (Eq. 19): the first
        /// `N - P` rows give `u_D' = A u_I' + b1` (`b1` their right-hand side), which turns the
        /// last `P` rows into `(A2 Q A2^T) u_I' = A2 (F - L) - (A2 Q)_D b1`, a `P x P` symmetric
        /// positive definite system solved by `L D L^T` ([`solve_spd`]).
        #[allow(clippy::all)]
        fn solve_reduced<const N: usize, const P: usize>(t: &[[#ty; N]; N], rhs: &[#ty; N], out: &mut [#ty; N]) -> Result<(), EvalError> {
            let d = N - P;
            let mut m = [[0.0; P]; P];
            let mut r = [0.0; P];
            for i in 0..P {
                let row = &t[d + i];
                let mut s = rhs[d + i];
                for k in 0..d {
                    s -= row[P + k] * rhs[k];
                }
                r[i] = s;
                for j in 0..P {
                    // (A2 Q)_I + (A2 Q)_D A, with A = -T[k][j] for the constraint rows.
                    let mut s = row[j];
                    for k in 0..d {
                        s -= row[P + k] * t[k][j];
                    }
                    m[i][j] = s;
                }
            }
            solve_spd(&mut m, &mut r)?;
            for k in 0..d {
                let mut s = rhs[k];
                for j in 0..P {
                    s -= t[k][j] * r[j];
                }
                out[P + k] = s;
            }
            out[..P].copy_from_slice(&r);
            Ok(())
        }
    }
}

/// The general LU solve with partial pivoting, for the linearization's eliminations.
fn solve_fn(ty: &proc_macro2::Ident) -> TokenStream {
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

fn model_impl(eqs: &Equations, rt: &TokenStream, uses: &[(&str, Vec<usize>, Vec<usize>)]) -> TokenStream {
    let has_fc = eqs.constraint_forces.is_some();
    // Without constraints the constraint functions are not emitted; the outputs are empty.
    let constraint_items = if eqs.n_independent < eqs.speeds.len() {
        quote! {
            fn constraint_matrix(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                constraint_matrix(t, fixed(q, "q")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
            fn residual_position(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                residual_position(t, fixed(q, "q")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
            fn residual_velocity(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                residual_velocity(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
            fn position_jacobian(&self, t: f64, q: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                position_jacobian(t, fixed(q, "q")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
        }
    } else {
        quote! {
            fn constraint_matrix(&self, _t: f64, _q: &[f64], _p: &[f64], _w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                fixed_mut::<0>(out, "out").map(|_| ())
            }
            fn residual_position(&self, _t: f64, _q: &[f64], _p: &[f64], _w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                fixed_mut::<0>(out, "out").map(|_| ())
            }
            fn residual_velocity(&self, _t: f64, _q: &[f64], _u: &[f64], _p: &[f64], _w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                fixed_mut::<0>(out, "out").map(|_| ())
            }
            fn position_jacobian(&self, _t: f64, _q: &[f64], _p: &[f64], _w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                fixed_mut::<0>(out, "out").map(|_| ())
            }
        }
    };
    let fc_body = if has_fc {
        quote! {
            constraint_forces(t, fixed(q, "q")?, fixed(u, "u")?, fixed(u_dot, "u_dot")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
        }
    } else {
        quote!(Err(EvalError::NotGenerated { output: "constraint_forces" }))
    };
    let arms = uses.iter().map(|(fname, _, _)| {
        let variant = format_ident!(
            "{}",
            fname
                .split('_')
                .map(|w| {
                    let mut c = w.chars();
                    c.next().map(|f| f.to_ascii_uppercase().to_string() + c.as_str()).unwrap_or_default()
                })
                .collect::<String>()
        );
        let pc = format_ident!("{}_PARAMETERS", fname.to_uppercase());
        let wc = format_ident!("{}_INPUTS", fname.to_uppercase());
        quote!(#rt::Output::#variant => #rt::Uses { parameters: &#pc, inputs: &#wc },)
    });
    // Not generated: the arguments go unread.
    let fc_attr = if has_fc { quote!() } else { quote!(#[allow(unused_variables)]) };
    let fc_arm = if has_fc {
        quote!()
    } else {
        quote!(#rt::Output::ConstraintForces => #rt::Uses { parameters: &[], inputs: &[] },)
    };
    let emitted: Vec<&str> = uses.iter().map(|(f, _, _)| *f).collect();
    let empty_arms = [
        ("constraint_matrix", quote!(ConstraintMatrix)),
        ("residual_position", quote!(ResidualPosition)),
        ("residual_velocity", quote!(ResidualVelocity)),
        ("position_jacobian", quote!(PositionJacobian)),
    ]
    .into_iter()
    .filter(|(f, _)| !emitted.contains(f))
    .map(|(_, v)| quote!(#rt::Output::#v => #rt::Uses { parameters: &[], inputs: &[] },));
    let energy_items = if eqs.energy.is_some() {
        quote! {
            fn has_energy(&self) -> bool { true }
            fn energy(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                energy(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
        }
    } else {
        quote!()
    };
    let normalize_item = if eqs.unit_norm.is_empty() {
        quote!()
    } else {
        quote! {
            fn normalize(&self, q: &mut [f64]) -> bool {
                fixed_mut(q, "q").is_ok_and(normalize_coordinates)
            }
        }
    };
    let energy_arm = if eqs.energy.is_some() {
        quote!()
    } else {
        quote!(#rt::Output::Energy => #rt::Uses { parameters: &[], inputs: &[] },)
    };
    let corrected_items = if eqs.u_dot_corrected.is_some() {
        quote! {
            fn u_dot_corrected(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], shift: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                u_dot_corrected(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, fixed(shift, "shift")?, fixed_mut(out, "out")?)
            }
        }
    } else {
        quote!()
    };
    let lin_items = if eqs.linearization.is_some() {
        quote! {
            fn states(&self) -> &'static [&'static str] { &STATES }
            fn linearize(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], a: &mut [f64], b: &mut [f64]) -> Result<(), EvalError> {
                let (mut am, mut bm) = ([[0.0; N_STATES]; N_STATES], [[0.0; NW]; N_STATES]);
                if a.len() != N_STATES * N_STATES {
                    return Err(EvalError::Dimension { argument: "a", expected: N_STATES * N_STATES, found: a.len() });
                }
                if b.len() != N_STATES * NW {
                    return Err(EvalError::Dimension { argument: "b", expected: N_STATES * NW, found: b.len() });
                }
                linearize(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, &mut am, &mut bm)?;
                for i in 0..N_STATES {
                    a[i * N_STATES..(i + 1) * N_STATES].copy_from_slice(&am[i]);
                    b[i * NW..(i + 1) * NW].copy_from_slice(&bm[i]);
                }
                Ok(())
            }
        }
    } else {
        quote!()
    };
    quote! {
        /// This model as a [`kane_runtime::Model`](#rt::Model).
        #[derive(Clone, Copy, Debug, Default)]
        pub struct Model;

        impl #rt::Model for Model {
            fn name(&self) -> &'static str { NAME }
            fn coordinates(&self) -> &'static [&'static str] { &COORDINATES }
            fn speeds(&self) -> &'static [&'static str] { &SPEEDS }
            fn n_independent(&self) -> usize { N_INDEPENDENT }
            fn u_dot_ops(&self) -> Option<usize> { Some(U_DOT_OPS) }
            fn parameters(&self) -> &'static [&'static str] { &PARAMETERS }
            fn inputs(&self) -> &'static [&'static str] { &INPUTS }
            fn n_position_constraints(&self) -> usize { N_POSITION_CONSTRAINTS }
            fn has_constraint_forces(&self) -> bool { #has_fc }
            fn uses(&self, output: #rt::Output) -> #rt::Uses {
                match output {
                    #(#arms)*
                    #(#empty_arms)*
                    #fc_arm
                    #energy_arm
                }
            }
            fn q_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                q_dot(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
            fn u_dot(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                u_dot(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, fixed_mut(out, "out")?)
            }
            #fc_attr
            fn constraint_forces(&self, t: f64, q: &[f64], u: &[f64], u_dot: &[f64], p: &[f64], w: &[f64], out: &mut [f64]) -> Result<(), EvalError> {
                #fc_body
            }
            #constraint_items
            #lin_items
            #energy_items
            #normalize_item
            #corrected_items
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Graph;

    /// `x'' = -k x`, the smallest module.
    fn oscillator() -> Equations {
        let mut g = Graph::new();
        let (x, v, k) = (
            Var { kind: VarKind::Coordinate, index: 0 },
            Var { kind: VarKind::Speed, index: 0 },
            Var { kind: VarKind::Parameter, index: 0 },
        );
        g.name_var(x, "x");
        g.name_var(v, "v");
        g.name_var(k, "k");
        let (xn, vn, kn) = (g.var(x), g.var(v), g.var(k));
        let kx = g.mul([kn, xn]);
        let acc = g.neg(kx);
        Equations {
            name: "oscillator".into(),
            title: "x'' = -k x".into(),
            coordinates: vec!["x".into()],
            speeds: vec!["v".into()],
            n_independent: 1,
            parameters: vec!["k".into()],
            inputs: vec![],
            graph: g,
            q_dot: vec![vn],
            u_dot: Accelerations::Explicit(vec![acc]),
            u_dot_corrected: None,
            constraint_forces: None,
            constraint_matrix: vec![],
            constraint_offset: vec![],
            intermediates: vec![],
            patterns: vec![],
            residual_position: vec![],
            residual_velocity: vec![],
            linearization: None,
            energy: None,
            unit_norm: vec![],
            frames: vec![],
            outputs: vec![],
        }
    }

    /// A runtime path that is not a Rust path is an error naming it, not a panic.
    #[test]
    fn a_bad_runtime_path_is_an_error() {
        let eqs = oscillator();
        let err = emit(&eqs, Config::new().model_impl("kane runtime(")).unwrap_err();
        assert!(matches!(&err, EmitError::BadName(m) if m.contains("`kane runtime(`")), "{err}");
        let src = emit(&eqs, Config::new().model_impl("::kane_runtime")).unwrap();
        assert!(src.contains("impl ::kane_runtime::Model for Model"), "{src}");
    }
}
