//! What every generated function shares: its body's bindings and assignments, the context a
//! body is printed in, and the doc text built from closed forms.

use super::ast::{self, Splices};
use super::expr::{Body, body};
use super::parts::{Layout, PART, part_of};
use super::{Config, EmitError};
use crate::equations::Equations;
use crate::ir::{Graph, NodeId, Var, VarKind};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use std::fmt::Write as _;

/// The prefix of a body's temporaries (`_k0`, `_k1`, ...): a leading `_` no declared name has.
const TEMP_PREFIX: &str = "_k";

/// The array of a large body's variables, which its parts read ([`Function::parts`]).
const VARS_ARRAY: &str = "_kv";

/// An unsuffixed integer literal (`3`, not `3usize`).
pub(super) fn lit(n: usize) -> proc_macro2::Literal {
    proc_macro2::Literal::usize_unsuffixed(n)
}

/// `#[doc = ...]` attributes, one per line of `text`, each made safe for a comment
/// ([`crate::comment_text`]: a doc may name a user's frame or title).
pub(super) fn docs(text: &str) -> TokenStream {
    let mut ts = TokenStream::new();
    for line in text.lines() {
        let line = format!(" {}", crate::comment_text(line));
        let line = line.trim_end();
        ts.extend(quote!(#[doc = #line]));
    }
    ts
}

/// What every function body is printed with: the emitter's options, the variables'
/// identifiers, the splices that hold the bodies until the module is parsed, and the float
/// type.
pub(super) struct Context<'a> {
    pub(super) cfg: &'a Config,
    pub(super) idents: &'a HashMap<Var, String>,
    pub(super) splices: &'a Splices,
    pub(super) ty: Ident,
}

impl Context<'_> {
    /// The body computing `roots` of `graph`.
    pub(super) fn function(&self, graph: &Graph, roots: &[NodeId]) -> Result<Function, EmitError> {
        Ok(Function { body: body(graph, roots, self.cfg, self.idents, TEMP_PREFIX)? })
    }
}

/// One function body, as the template needs it.
pub(super) struct Function {
    pub(super) body: Body,
}

impl Function {
    /// The body's bindings: its variables read from the argument arrays, then its temporaries
    /// (held in the context's splices, see [`Splices`]).
    pub(super) fn lets(&mut self, ctx: &Context<'_>) -> TokenStream {
        let mut ts = TokenStream::new();
        for v in &self.body.vars {
            let name = format_ident!("{}", ctx.idents[v]);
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
            let n = lit(self.body.layout.as_ref().map_or(self.body.n_temps, |l| l.n_slots));
            ts.extend(quote!(let mut #arr = [0.0; #n];));
        }
        let lets = std::mem::take(&mut self.body.lets);
        match &self.body.layout {
            Some(layout) => ts.extend(self.parts(ctx, layout, lets)),
            None => ts.extend(ctx.splices.hold(lets)),
        }
        ts
    }

    /// A very large body's temporaries computed by parts (past [`super::expr::MAX_IN_ONE`]):
    /// each [`PART`] statements a function of its own (`_part0`, `_part1`, .. nested in the
    /// body, never inlined), its temporaries `let` bindings, reading the body's variables
    /// from one array (`_kv`) and the temporaries of earlier parts from the temporaries'
    /// array, and storing there, at the slots of `layout`, those a later part or a root
    /// reads. The compiler's optimizer takes time faster than linear in a function's length
    /// (the bicycle's 19 000-statement Jacobian in one function took minutes); parts of a
    /// bounded length take time linear in the body's.
    fn parts(&self, ctx: &Context<'_>, layout: &Layout, lets: Vec<syn::Stmt>) -> TokenStream {
        let ty = &ctx.ty;
        let (arr, kv) = (format_ident!("{}", super::expr::TEMP_ARRAY), format_ident!("{}", VARS_ARRAY));
        let (n, nv) = (lit(layout.n_slots), lit(self.body.vars.len()));
        let names: Vec<Ident> = self.body.vars.iter().map(|v| format_ident!("{}", ctx.idents[v])).collect();
        let mut ts = quote!(let #kv: [#ty; #nv] = [#(#names),*];);
        let variables: Vec<TokenStream> = names
            .iter()
            .enumerate()
            .map(|(i, name)| {
                let i = lit(i);
                quote!(let #name = #kv[#i];)
            })
            .collect();
        let (defines, reads) = (&self.body.defines, &self.body.reads);
        let mut defined_in = vec![0; self.body.n_temps];
        for (k, temps) in defines.iter().enumerate() {
            temps.iter().for_each(|&t| defined_in[t] = part_of(k));
        }
        let temp = |t: usize| format_ident!("{}{}", TEMP_PREFIX, t);
        let at = |t: usize| lit(layout.slot[t].expect("a temporary read by a later part has a slot"));
        let mut lets = lets.into_iter().enumerate().peekable();
        let mut k = 0usize;
        while lets.peek().is_some() {
            let statements: Vec<(usize, syn::Stmt)> = lets.by_ref().take(PART).collect();
            let range = statements[0].0..statements[statements.len() - 1].0 + 1;
            let mut earlier: Vec<usize> =
                reads[range.clone()].iter().flatten().copied().filter(|&t| defined_in[t] < k).collect();
            earlier.sort_unstable();
            earlier.dedup();
            let loads = earlier.iter().map(|&t| {
                let (name, i) = (temp(t), at(t));
                quote!(let #name = #arr[#i];)
            });
            let stores = defines[range].iter().flatten().filter(|&&t| layout.slot[t].is_some()).map(|&t| {
                let (name, i) = (temp(t), at(t));
                quote!(#arr[#i] = #name;)
            });
            let part = format_ident!("_part{}", k);
            let body = ctx.splices.hold(statements.into_iter().map(|(_, s)| s).collect());
            ts.extend(quote! {
                #[inline(never)]
                #[allow(unused_variables, non_snake_case, clippy::all)]
                fn #part(#kv: &[#ty; #nv], #arr: &mut [#ty; #n]) {
                    #(#variables)*
                    #(#loads)*
                    #body
                    #(#stores)*
                }
                #part(&#kv, &mut #arr);
            });
            k += 1;
        }
        ts
    }

    /// `target[i] = root_i;` for every root, in order (held in the context's splices).
    pub(super) fn assign(&mut self, target: &str, ctx: &Context<'_>) -> TokenStream {
        self.assign_each(ctx, |i| ast::index(ast::ident(target), i))
    }

    /// `target(i) = root_i;` for every root, in order (held in the context's splices).
    pub(super) fn assign_each(&mut self, ctx: &Context<'_>, target: impl Fn(usize) -> syn::Expr) -> TokenStream {
        let roots = std::mem::take(&mut self.body.roots);
        ctx.splices.hold(roots.into_iter().enumerate().map(|(i, e)| ast::assign_stmt(target(i), e)).collect())
    }

    /// The indices of the variables of `kind` the body reads.
    pub(super) fn uses(&self, kind: VarKind) -> Vec<usize> {
        self.body.vars.iter().filter(|v| v.kind == kind).map(|v| v.index).collect()
    }
}

/// A function with more outputs than this lists none of them in its docs when its program is
/// too long to list: a robot's derivatives (three matrices of `n²` entries), its frame
/// Jacobians, a large mass matrix, whose first levels took most of a module's bytes (3.3 of
/// the ragdoll's 5.1 MB) and most of its emission, and read as noise.
const FIRST_LEVELS_MAX: usize = 128;

/// The closed forms of one function's outputs for its docs: the named program
/// ([`crate::ClosedForms`]'s lines for these outputs), or, past [`crate::print::DOC_LINES`]
/// lines, each output by its first levels (up to [`FIRST_LEVELS_MAX`] outputs).
pub(super) fn doc_list(eqs: &Equations, roots: &[NodeId], names: &[String]) -> String {
    use crate::print::{DOC_LINES, Label, Program, Section, Style, first_levels};
    let mut s = String::new();
    if roots.is_empty() {
        s.push_str("(none)\n");
    }
    if roots.len() > FIRST_LEVELS_MAX {
        // Each output is a line of the program at least, so it would not fit either.
        let n = roots.len();
        writeln!(
            s,
            "{n} outputs, too many to list even by their first levels here (`ClosedForms`, `kane derive --markdown`, prints them all)."
        )
        .unwrap();
        return s;
    }
    let outputs: Vec<_> = names.iter().map(|n| Label::Name(n.clone())).zip(roots.iter().copied()).collect();
    let program = Program::new(&eqs.graph, &eqs.intermediates, vec![Section { title: String::new(), outputs }]);
    let lines = &program.sections[0].1;
    if lines.len() <= DOC_LINES {
        for line in lines {
            let (f, elided) = program.formula(line, Style::Plain);
            let note = if elided { format!(" ({} ops)", program.ops(line)) } else { String::new() };
            writeln!(s, "- `{} = {f}`{note}", Style::Plain.label(&line.label)).unwrap();
        }
    } else {
        let left_out = program.n_names();
        writeln!(s, "First levels ({left_out} named quantities left out; `ClosedForms` prints them all):\n").unwrap();
        crate::print::remembering_ops(|| {
            for (r, n) in roots.iter().zip(names) {
                writeln!(s, "- `{n} = {}`", first_levels(&eqs.graph, *r)).unwrap();
            }
        });
    }
    s
}
