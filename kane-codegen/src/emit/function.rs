//! What every generated function shares: its body's bindings and assignments, the context a
//! body is printed in, and the doc text built from closed forms.

use super::ast::{self, Splices};
use super::expr::{Body, body};
use super::{Config, EmitError};
use crate::equations::Equations;
use crate::ir::{Graph, NodeId, Var, VarKind};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use std::collections::HashMap;
use std::fmt::Write as _;

/// The prefix of a body's temporaries (`_k0`, `_k1`, ...): a leading `_` no declared name has.
const TEMP_PREFIX: &str = "_k";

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
            let n = lit(self.body.n_temps);
            ts.extend(quote!(let mut #arr = [0.0; #n];));
        }
        ts.extend(ctx.splices.hold(std::mem::take(&mut self.body.lets)));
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

/// The closed forms of one function's outputs for its docs: the named program
/// ([`crate::ClosedForms`]'s lines for these outputs), or, past [`crate::print::DOC_LINES`]
/// lines, each output by its first levels.
pub(super) fn doc_list(eqs: &Equations, roots: &[NodeId], names: &[String]) -> String {
    use crate::print::{DOC_LINES, Label, Program, Section, Style, first_levels};
    let mut s = String::new();
    if roots.is_empty() {
        s.push_str("(none)\n");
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
        for (r, n) in roots.iter().zip(names) {
            writeln!(s, "- `{n} = {}`", first_levels(&eqs.graph, *r)).unwrap();
        }
    }
    s
}
