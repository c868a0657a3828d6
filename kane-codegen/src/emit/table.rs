//! The module's functions of the state, one description each, and the one function that emits
//! any of them.
//!
//! Every such function has the shape `name(t, q, [u,] [u_dot,] p, [w,] [shift,] out) ->
//! Result<(), EvalError>`: it computes its entries into a scratch array and hands them out
//! through `commit`, so `out` keeps what it held when an entry is not finite. A [`StateFn`]
//! says what differs: the name, the arguments ([`Args`]), the length of `out`, the doc, how the
//! entries are computed ([`Compute`]) and which `kane_runtime::Model` method it backs
//! ([`Method`]). [`builtin`] lists the outputs every model may have, in the order the module
//! shows them; [`further`] turns the model's further outputs into the same description.

use super::EmitError;
use super::counts::OpCounts;
use super::function::{Context, doc_list, docs};
use super::solve::Numeric;
use crate::equations::{Accelerations, Corrected, Equations, OutArray, Output};
use crate::ir::{Graph, NodeId, Var, VarKind};
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The arguments a function of the state takes besides `t`, `q`, `p` (always) and `out`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(super) struct Args {
    pub(super) u: bool,
    pub(super) u_dot: bool,
    pub(super) w: bool,
    pub(super) shift: bool,
}

/// `(name, length constant, its line in the docs)` of every argument, in signature order.
const ARGUMENTS: [(&str, &str, &str); 7] = [
    ("t", "", "time"),
    ("q", "NQ", "coordinates, in the order of [`COORDINATES`]"),
    ("u", "NU", "speeds, in the order of [`SPEEDS`]"),
    ("u_dot", "NU", "accelerations `u'`, in the order of [`SPEEDS`]"),
    ("p", "NP", "parameters, in the order of [`PARAMETERS`]"),
    ("w", "NW", "inputs, in the order of [`INPUTS`]"),
    ("shift", "N_VELOCITY_CONSTRAINTS", "one per dependent speed, in the order of the dependent [`SPEEDS`]"),
];

impl Args {
    /// `u` and `w`: what `q_dot`, `u_dot` and `energy` read.
    pub(super) const STATE: Args = Args { u: true, u_dot: false, w: true, shift: false };
    /// `w` only: what the functions of the configuration read.
    pub(super) const CONFIGURATION: Args = Args { u: false, u_dot: false, w: true, shift: false };

    /// The names of the arguments taken, `t` first, in signature order (`out` not included).
    pub(super) fn names(self) -> impl Iterator<Item = &'static str> {
        let taken = [true, true, self.u, self.u_dot, true, self.w, self.shift];
        ARGUMENTS.into_iter().zip(taken).filter(|(_, t)| *t).map(|((name, _, _), _)| name)
    }

    /// The arrays after `t`, as parameters: `q: &[f64; NQ], u: &[f64; NU], ...,`.
    fn signature(self, ty: &proc_macro2::Ident) -> TokenStream {
        let mut ts = TokenStream::new();
        for name in self.names().skip(1) {
            let (_, len, _) = ARGUMENTS.iter().find(|a| a.0 == name).expect("every argument is in ARGUMENTS");
            let (name, len) = (format_ident!("{name}"), format_ident!("{len}"));
            ts.extend(quote!(#name: &[#ty; #len],));
        }
        ts
    }

    /// The doc's `# Arguments` section.
    fn doc(self) -> String {
        let mut s = String::from("\n# Arguments\n");
        for name in self.names() {
            let (_, _, what) = ARGUMENTS.iter().find(|a| a.0 == name).expect("every argument is in ARGUMENTS");
            s.push_str(&format!("- `{name}`: {what}\n"));
        }
        s
    }
}

impl From<crate::equations::Reads> for Args {
    fn from(r: crate::equations::Reads) -> Args {
        Args { u: r.u, u_dot: r.u_dot, w: r.w, shift: false }
    }
}

/// A `kane_runtime::Model` method a generated function backs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Method {
    QDot,
    UDot,
    ConstraintForces,
    ConstraintMatrix,
    ResidualPosition,
    ResidualVelocity,
    PositionJacobian,
    Energy,
    UDotCorrected,
}

/// What a `Model` impl says for a method the module has no function for.
pub(super) enum Absent {
    /// The model has no such quantity (no constraints): the output is empty.
    Empty,
    /// The quantity exists but was not generated.
    NotGenerated,
    /// The trait's default says so.
    TraitDefault,
}

impl Method {
    /// Every method, in the order the `Model` impl lists them.
    pub(super) const ALL: [Method; 9] = [
        Method::QDot,
        Method::UDot,
        Method::ConstraintForces,
        Method::ConstraintMatrix,
        Method::ResidualPosition,
        Method::ResidualVelocity,
        Method::PositionJacobian,
        Method::Energy,
        Method::UDotCorrected,
    ];

    /// The method's name, which is also its generated function's.
    pub(super) fn name(self) -> &'static str {
        match self {
            Method::QDot => "q_dot",
            Method::UDot => "u_dot",
            Method::ConstraintForces => "constraint_forces",
            Method::ConstraintMatrix => "constraint_matrix",
            Method::ResidualPosition => "residual_position",
            Method::ResidualVelocity => "residual_velocity",
            Method::PositionJacobian => "position_jacobian",
            Method::Energy => "energy",
            Method::UDotCorrected => "u_dot_corrected",
        }
    }

    /// The method's arguments (the trait's signature, slices in place of arrays).
    pub(super) fn args(self) -> Args {
        match self {
            Method::QDot | Method::UDot | Method::Energy => Args::STATE,
            Method::ConstraintForces => Args { u_dot: true, ..Args::STATE },
            Method::ConstraintMatrix | Method::ResidualPosition | Method::PositionJacobian => Args::CONFIGURATION,
            Method::ResidualVelocity => Args::STATE,
            Method::UDotCorrected => Args { shift: true, ..Args::STATE },
        }
    }

    /// The `kane_runtime::Output` variant `Model::uses` answers for, if any.
    pub(super) fn variant(self) -> Option<&'static str> {
        Some(match self {
            Method::QDot => "QDot",
            Method::UDot => "UDot",
            Method::ConstraintForces => "ConstraintForces",
            Method::ConstraintMatrix => "ConstraintMatrix",
            Method::ResidualPosition => "ResidualPosition",
            Method::ResidualVelocity => "ResidualVelocity",
            Method::PositionJacobian => "PositionJacobian",
            Method::Energy => "Energy",
            Method::UDotCorrected => return None,
        })
    }

    /// What the impl says when the module has no function for the method.
    pub(super) fn absent(self) -> Absent {
        match self {
            Method::ConstraintMatrix
            | Method::ResidualPosition
            | Method::ResidualVelocity
            | Method::PositionJacobian => Absent::Empty,
            Method::ConstraintForces => Absent::NotGenerated,
            Method::QDot | Method::UDot | Method::Energy | Method::UDotCorrected => Absent::TraitDefault,
        }
    }
}

/// How a function's entries are computed.
pub(super) enum Compute {
    /// Entries of the model's graph.
    Roots(Vec<NodeId>),
    /// The Jacobian of these entries of the model's graph by its coordinates, row-major
    /// (entry, coordinate), differentiated on a copy of the graph as the function is emitted
    /// (an emission reports its functions one by one: the work belongs to this one).
    Jacobian(Vec<NodeId>),
    /// A numeric solve of `linear_system` into `_out` ([`super::solve`]): its statements, its
    /// operation count and the parameters and inputs it reads.
    Solve { body: TokenStream, counts: OpCounts, reads: (Vec<usize>, Vec<usize>) },
}

/// One function of the state, as the module shows it.
pub(super) struct StateFn {
    /// The function's name.
    pub(super) name: String,
    /// What it computes: the doc's first paragraph.
    pub(super) summary: String,
    /// The names of its entries for the doc's list of closed forms (none: no list).
    pub(super) entry_names: Option<Vec<String>>,
    /// The doc's `# Errors` section.
    pub(super) errors: &'static str,
    pub(super) args: Args,
    /// The length of `out`, a constant expression of the module.
    pub(super) len: TokenStream,
    pub(super) compute: Compute,
    /// The `Model` method it backs.
    pub(super) backs: Option<Method>,
    /// Its line in the file header's operation counts (its name unless the count needs a note).
    pub(super) counts_label: String,
    /// The arrays it writes in place of `out` ([`Output::arrays`]; empty: `out` alone).
    pub(super) arrays: Vec<OutArray>,
}

/// The doc's `# Errors` section of a function that only checks its entries.
pub(super) const NON_FINITE: &str = "\n# Errors\n[`EvalError::NonFinite`] when an output is NaN or infinite, which happens at singular\nconfigurations (a toggle position, a division by a coordinate that is zero) or when an\ninput is not finite. Inputs are not otherwise checked: pass finite values.\n";

/// A function emitted: its item, its operation count, and which parameters and inputs it reads.
pub(super) struct EmittedFn {
    pub(super) name: String,
    pub(super) item: TokenStream,
    pub(super) counts_label: String,
    pub(super) counts: OpCounts,
    pub(super) parameters: Vec<usize>,
    pub(super) inputs: Vec<usize>,
    pub(super) backs: Option<Method>,
}

impl StateFn {
    /// A function backing `method`, named as it is, reading what it reads.
    pub(super) fn backing(method: Method, summary: impl Into<String>, len: TokenStream, compute: Compute) -> StateFn {
        StateFn {
            name: method.name().into(),
            summary: summary.into(),
            entry_names: None,
            errors: NON_FINITE,
            args: method.args(),
            len,
            compute,
            backs: Some(method),
            counts_label: method.name().into(),
            arrays: vec![],
        }
    }

    fn listing(mut self, names: Vec<String>) -> StateFn {
        self.entry_names = Some(names);
        self
    }

    /// The function's item, counts and what it reads.
    pub(super) fn emit(self, eqs: &Equations, ctx: &Context<'_>) -> Result<EmittedFn, EmitError> {
        let mut doc = format!("{}\n", self.summary);
        if let (Some(names), Compute::Roots(roots)) = (&self.entry_names, &self.compute) {
            doc.push('\n');
            doc.push_str(&doc_list(eqs, roots, names));
        }
        doc.push_str(&self.args.doc());
        for a in &self.arrays {
            doc.push_str(&format!("- `{}`: {}\n", a.name, a.doc));
        }
        doc.push_str(self.errors);
        let (doc, ty, len) = (docs(&doc), &ctx.ty, &self.len);
        let (ident, name, sig) = (format_ident!("{}", self.name), &self.name, self.args.signature(ty));
        let (allow, body, counts, (parameters, inputs)) = match self.compute {
            Compute::Roots(roots) => roots_body(ctx, &eqs.graph, &roots, &self.name, self.args)?,
            Compute::Jacobian(of) => {
                let (graph, roots) = jacobian(&eqs.graph, &of, eqs.coordinates.len());
                roots_body(ctx, &graph, &roots, &self.name, self.args)?
            }
            Compute::Solve { body, counts, reads } => (quote!(), body, counts, reads),
        };
        let (outs, hand_out) = hand_out(&self.arrays, name, ty, len)?;
        let item = quote! {
            #doc
            #allow
            pub fn #ident(t: #ty, #sig #outs) -> Result<(), EvalError> {
                let mut _out = [0.0; #len];
                #body
                #hand_out
            }
        };
        Ok(EmittedFn {
            name: self.name,
            item,
            counts_label: self.counts_label,
            counts,
            parameters,
            inputs,
            backs: self.backs,
        })
    }
}

/// The output arguments and how `_out` is handed out to them: `out` through `commit`, or, for
/// several arrays, every entry checked finite first and then each array copied its part.
fn hand_out(
    arrays: &[OutArray],
    name: &str,
    ty: &proc_macro2::Ident,
    len: &TokenStream,
) -> Result<(TokenStream, TokenStream), EmitError> {
    if arrays.is_empty() {
        return Ok((quote!(out: &mut [#ty; #len]), quote!(commit(_out, out, #name))));
    }
    let (mut args, mut copies, mut at) = (TokenStream::new(), TokenStream::new(), 0usize);
    for a in arrays {
        let ident = format_ident!("{}", a.name);
        let n: syn::Expr =
            syn::parse_str(&a.len).map_err(|e| EmitError::Shape(format!("`{name}`: length `{}`: {e}", a.len)))?;
        let (from, to) = (super::function::lit(at), super::function::lit(at + a.count));
        args.extend(quote!(#ident: &mut [#ty; #n],));
        copies.extend(quote!(#ident.copy_from_slice(&_out[#from..#to]);));
        at += a.count;
    }
    let hand = quote! {
        check_finite(&_out, #name)?;
        #copies
        Ok(())
    };
    Ok((args, hand))
}

/// A body computing `roots` into `_out`, the lints its bindings need quieted, its count and
/// what it reads.
type RootsBody = (TokenStream, TokenStream, OpCounts, (Vec<usize>, Vec<usize>));

fn roots_body(
    ctx: &Context<'_>,
    graph: &Graph,
    roots: &[NodeId],
    name: &str,
    args: Args,
) -> Result<RootsBody, EmitError> {
    let mut f = ctx.function(graph, roots)?;
    let missing = [
        (VarKind::Speed, args.u, "u"),
        (VarKind::Acceleration, args.u_dot, "u_dot"),
        (VarKind::Input, args.w, "w"),
        (VarKind::Correction, args.shift, "shift"),
    ];
    if let Some((_, _, arg)) = missing.iter().find(|(kind, taken, _)| !taken && !f.uses(*kind).is_empty()) {
        return Err(EmitError::Shape(format!("`{name}` reads `{arg}` but does not take it")));
    }
    let reads = (f.uses(VarKind::Parameter), f.uses(VarKind::Input));
    let (lets, assign) = (f.lets(ctx), f.assign("_out", ctx));
    let allow = quote!(#[allow(unused_variables, unused_mut, non_snake_case, clippy::all)]);
    Ok((allow, quote!(#lets #assign), f.body.counts, reads))
}

/// Fails unless `what` has `expected` entries.
fn check_len(what: &str, found: usize, expected: usize, of: &str) -> Result<(), EmitError> {
    if found == expected {
        return Ok(());
    }
    Err(EmitError::Shape(format!("{found} {what} for {of}")))
}

/// The functions every model may have, in the order the module shows them: `q_dot`, `u_dot`,
/// `u_dot_corrected`, `constraint_forces`, and with constraints `constraint_matrix`, the
/// residuals and `position_jacobian`, then `energy`. `numeric` is the solve of `u'` when it
/// is not in closed form.
pub(super) fn builtin(eqs: &Equations, numeric: Option<&Numeric>) -> Result<Vec<StateFn>, EmitError> {
    let nu = eqs.speeds.len();
    let primes = |names: &[String]| names.iter().map(|c| format!("{c}'")).collect::<Vec<_>>();
    let mut fns = vec![
        StateFn::backing(
            Method::QDot,
            "Kinematic differential equations `q' = C(q, t) u + D(q, t)`.",
            quote!(NQ),
            Compute::Roots(eqs.q_dot.clone()),
        )
        .listing(primes(&eqs.coordinates)),
    ];
    fns.push(match (&eqs.u_dot, numeric) {
        (Accelerations::Explicit(roots), _) => {
            check_len("accelerations", roots.len(), nu, &format!("{nu} speeds"))?;
            StateFn::backing(
                Method::UDot,
                "Generalized accelerations `u'` in closed form: `T u' = rhs` of Eq. (19) solved symbolically (`T` inverted, or a tree's `L^T D L` factorization of `M`).",
                quote!(NU),
                Compute::Roots(roots.clone()),
            )
            .listing(primes(&eqs.speeds))
        }
        (Accelerations::Linear { .. }, Some(n)) => n.u_dot(),
        (Accelerations::Linear { .. }, None) => unreachable!("a linear u' is solved numerically"),
    });
    if let Some(corrected) = &eqs.u_dot_corrected {
        fns.push(corrected_fn(eqs, corrected, numeric)?);
    }
    if let Some(fc) = &eqs.constraint_forces {
        check_len("constraint forces", fc.len(), nu, &format!("{nu} speeds"))?;
        let summary = "Generalized constraint forces `F^c = -F + Q u' + L` (Eq. 96), one per speed. Where `u'` has\na closed form it is already substituted and `u_dot` is not read; otherwise pass the\naccelerations from [`u_dot`].";
        let names = eqs.speeds.iter().map(|s| format!("F^c_{s}")).collect();
        fns.push(
            StateFn::backing(Method::ConstraintForces, summary, quote!(NU), Compute::Roots(fc.clone())).listing(names),
        );
    }
    // Without constraints there is nothing to constrain: no A, residuals or Jacobian.
    if eqs.n_independent < nu {
        fns.extend(constraint_fns(eqs)?);
    }
    if let Some(c) = &eqs.contacts {
        fns.extend(contact_fns(c, &eqs.graph)?);
    }
    if let Some(e) = &eqs.energy {
        let summary = "Kinetic and potential energy `[T, V]`. With the inputs zero, `T + V` is conserved on an\nexact motion (every other load vanishes then), so its drift measures integration error.";
        let names = vec!["T".to_string(), "V".to_string()];
        fns.push(StateFn::backing(Method::Energy, summary, quote!(2), Compute::Roots(e.to_vec())).listing(names));
    }
    Ok(fns)
}

/// `u_dot_corrected`: `u'` with the acceleration-level constraints shifted.
fn corrected_fn(eqs: &Equations, corrected: &Corrected, numeric: Option<&Numeric>) -> Result<StateFn, EmitError> {
    let nu = eqs.speeds.len();
    let summary = "Generalized accelerations `u'` with the acceleration-level constraints shifted: `u_D' - A u_I' - A' u_I - B' = shift`\ninstead of `= 0` ([`u_dot`] is `shift = 0`). Baumgarte stabilization chooses `shift` from the\nconstraint residuals so that drift decays instead of growing; `u'` is affine in `shift`.";
    let compute = match (corrected, &eqs.u_dot, numeric) {
        (Corrected::Explicit(roots), Accelerations::Explicit(_), _) => {
            check_len("corrected accelerations", roots.len(), nu, &format!("{nu} speeds"))?;
            Compute::Roots(roots.clone())
        }
        (Corrected::ShiftedRhs, Accelerations::Linear { .. }, Some(n)) => n.shifted(),
        _ => {
            return Err(EmitError::Shape(
                "u_dot_corrected must take the form of u_dot (closed form, or the shifted linear system)".into(),
            ));
        }
    };
    let mut f = StateFn::backing(Method::UDotCorrected, summary, quote!(NU), compute);
    if let Some(n) = numeric {
        f.errors = n.errors();
    }
    Ok(f)
}

/// `constraint_matrix`, the residuals and `position_jacobian` of a constrained model.
fn constraint_fns(eqs: &Equations) -> Result<Vec<StateFn>, EmitError> {
    let (nu, ni) = (eqs.speeds.len(), eqs.n_independent);
    let nd = nu - ni;
    check_len("entries of A", eqs.constraint_matrix.len(), nd * ni, &format!("{nd} x {ni}"))?;
    let a_names = (0..nd * ni).map(|k| format!("A_{}_{}", k / ni.max(1) + 1, k % ni.max(1) + 1)).collect();
    let residual_names = |name: &str, n: usize| -> Vec<String> { (0..n).map(|i| format!("{name}[{i}]")).collect() };
    Ok(vec![
        StateFn::backing(
            Method::ConstraintMatrix,
            "The constraint matrix `A` of `u_D = A u_I + B`, row-major (dependent speed, independent\nspeed): `A_i_j` below is `out[(i - 1) * N_INDEPENDENT + j - 1]`. Its entries grow without bound near a\ntoggle position of this choice of independent speeds; a runtime can switch to a\nbetter-conditioned partition.",
            quote!(N_VELOCITY_CONSTRAINTS * N_INDEPENDENT),
            Compute::Roots(eqs.constraint_matrix.clone()),
        )
        .listing(a_names),
        StateFn::backing(
            Method::ResidualPosition,
            "Configuration-constraint residuals `f(q, t)`: zero on an exact motion.",
            quote!(N_POSITION_CONSTRAINTS),
            Compute::Roots(eqs.residual_position.clone()),
        )
        .listing(residual_names("residual_position", eqs.residual_position.len())),
        StateFn::backing(
            Method::ResidualVelocity,
            "Velocity-constraint residuals `u_D - A u_I - B`: zero on an exact motion.",
            quote!(N_VELOCITY_CONSTRAINTS),
            Compute::Roots(eqs.residual_velocity.clone()),
        )
        .listing(residual_names("residual_velocity", eqs.residual_velocity.len())),
        StateFn::backing(
            Method::PositionJacobian,
            "`df/dq` of the configuration constraints, row-major (constraint, coordinate): exact\nderivatives of [`residual_position`], for projecting a state back onto the constraints.",
            quote!(N_POSITION_CONSTRAINTS * NQ),
            Compute::Jacobian(eqs.residual_position.clone()),
        ),
    ])
}

/// `∂f/∂q` of the entries `f` of `graph` by its `nq` coordinates, row-major, on a copy of it.
fn jacobian(graph: &Graph, f: &[NodeId], nq: usize) -> (Graph, Vec<NodeId>) {
    let mut g = graph.clone();
    let coordinate = |i| Var { kind: VarKind::Coordinate, index: i };
    let d: Vec<Vec<NodeId>> = (0..nq).map(|i| g.derivatives(f, coordinate(i))).collect();
    let roots = (0..f.len()).flat_map(|r| d.iter().map(move |di| di[r])).collect();
    (g, roots)
}

/// One of the model's further outputs ([`Equations::outputs`]: mass matrix, bias, inverse
/// dynamics, ...) as a function of the state.
pub(super) fn further(o: &Output) -> Result<StateFn, EmitError> {
    if o.entries.len() != o.entry_names.len() {
        let (n, e, k) = (&o.name, o.entries.len(), o.entry_names.len());
        return Err(EmitError::Shape(format!("`{n}`: {e} entries, {k} names")));
    }
    let len: syn::Expr =
        syn::parse_str(&o.len).map_err(|e| EmitError::Shape(format!("`{}`: length `{}`: {e}", o.name, o.len)))?;
    let parts: usize = o.arrays.iter().map(|a| a.count).sum();
    if !o.arrays.is_empty() && parts != o.entries.len() {
        let (n, e) = (&o.name, o.entries.len());
        return Err(EmitError::Shape(format!("`{n}`: {e} entries for arrays of {parts}")));
    }
    Ok(StateFn {
        name: o.name.clone(),
        summary: o.doc.clone(),
        entry_names: Some(o.entry_names.clone()),
        errors: NON_FINITE,
        args: o.reads.into(),
        len: quote!(#len),
        compute: Compute::Roots(o.entries.clone()),
        backs: None,
        counts_label: o.name.clone(),
        arrays: o.arrays.clone(),
    })
}

/// `contact_forces` and, with point contacts, `friction_cone_ratios`: closed forms of the
/// state (`u'` substituted, so one evaluation shares the forward pass with it).
fn contact_fns(c: &crate::equations::ContactForces, graph: &Graph) -> Result<Vec<StateFn>, EmitError> {
    let n: usize = c.contacts.iter().map(|(_, k)| k).sum();
    check_len("contact force components", c.forces.len(), n, "the contacts' sizes")?;
    let axes = ["fx", "fy", "fz", "mx", "my", "mz"];
    let names = c.contacts.iter().flat_map(|(f, k)| axes[..*k].iter().map(move |a| format!("{a}_{f}"))).collect();
    if graph.vars_used(&c.forces).iter().any(|v| v.kind == VarKind::Acceleration) {
        return Err(EmitError::Shape("the contact forces must be in closed form (not in the accelerations)".into()));
    }
    let state_fn = |name: &str, summary: &str, len: TokenStream, roots: &[NodeId], names: Vec<String>| StateFn {
        name: name.into(),
        summary: summary.into(),
        entry_names: Some(names),
        errors: "\n# Errors\n[`EvalError::NonFinite`] when an output is NaN or infinite: at a toggle position of the\ncontact set's dependent speeds, where `u'` is singular too.\n",
        args: Args::STATE,
        len,
        compute: Compute::Roots(roots.to_vec()),
        backs: None,
        counts_label: name.into(),
        arrays: vec![],
    };
    let mut fns = vec![state_fn(
        "contact_forces",
        "The contact forces: what holds each contact frame, on the robot, in world axes, contact by\ncontact in the order of [`CONTACTS`]: a point contact's force (3 numbers), a revolute closure's\nforce and its moment about the first frame's x and y axes (5), a rigid contact's force and then\nits moment about the frame's origin (6); a loop closure's on its first frame (the second bears\nthe opposite). From the generalized constraint forces\n`F^c = -F + M u' + L` of Eq. 96 (`F^c = J^T f` for the contacts' Jacobian `J`), at the `u'` of\n[`u_dot`].",
        quote!(N_CONTACT_FORCES),
        &c.forces,
        names,
    )];
    if !c.friction_cone_ratios.is_empty() {
        let (names, roots): (Vec<String>, Vec<NodeId>) =
            c.friction_cone_ratios.iter().map(|(f, r)| (format!("mu_{f}"), *r)).unzip();
        fns.push(state_fn(
            "friction_cone_ratios",
            "Each point contact's friction-cone ratio `|f_t| / f_n` (the force's tangential magnitude over\nits normal component, the ground's normal being the world's `z`), in the order of the point\ncontacts with the ground in [`CONTACTS`]: the contact holds without slipping while it stays below the\nfriction coefficient and `f_n > 0`.",
            quote!(N_POINT_CONTACTS),
            &roots,
            names,
        ));
    }
    Ok(fns)
}
