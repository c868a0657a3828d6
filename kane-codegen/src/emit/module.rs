//! The generated module's layout: constants, functions, the optional `Model` impl.

use super::ast::Splices;
use super::constants::constants;
use super::counts::OpCounts;
use super::errors::error_items;
use super::function::{Context, lit};
use super::model_impl::{model_impl, model_struct};
use super::solve::Numeric;
use super::table;
use super::typed_impl::typed_impls;
use super::unit_norm::unit_norm_fns;
use super::{Config, EmitError};
use crate::equations::{Accelerations, Equations};
use crate::ir::{Var, VarKind};
use crate::rational::Precision;
use proc_macro2::TokenStream;
use quote::{ToTokens, format_ident, quote};
use std::collections::HashMap;
use std::fmt::Write as _;

fn check_model_name(name: &str) -> Result<(), EmitError> {
    if !crate::names::is_valid_name(name) || crate::names::is_keyword(name) {
        return Err(EmitError::BadName(format!(
            "model name `{name}`: use {} (not a Rust keyword)",
            crate::names::NAME_RULE
        )));
    }
    Ok(())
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
///     linearization: None, energy: None, unit_norm: vec![], frames: vec![], outputs: vec![], contacts: None,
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
    emit_reporting(eqs, cfg, &mut |_, _| {})
}

/// [`emit_with_counts`], calling `report(done, total)` as each of its `total` steps begins:
/// one per function, then printing the module (the longest single step of a large one), so
/// a caller can show how far a long emission is.
///
/// ```
/// # use kane_codegen::{Accelerations, Config, Equations, Graph, Var, VarKind};
/// # let mut g = Graph::new();
/// # let v = Var { kind: VarKind::Speed, index: 0 };
/// # g.name_var(v, "v");
/// # let vn = g.var(v);
/// # let zero = g.int(0);
/// # let eqs = Equations {
/// #     name: "drift".into(), title: "x' = v, v' = 0".into(),
/// #     coordinates: vec!["x".into()], speeds: vec!["v".into()], n_independent: 1,
/// #     parameters: vec![], inputs: vec![], graph: g,
/// #     q_dot: vec![vn], u_dot: Accelerations::Explicit(vec![zero]), u_dot_corrected: None,
/// #     constraint_forces: None, constraint_matrix: vec![], constraint_offset: vec![], intermediates: vec![], patterns: vec![],
/// #     residual_position: vec![], residual_velocity: vec![],
/// #     linearization: None, energy: None, unit_norm: vec![], frames: vec![], outputs: vec![], contacts: None,
/// # };
/// let mut steps = vec![];
/// kane_codegen::emit_reporting(&eqs, &Config::new(), &mut |done, total| steps.push((done, total))).unwrap();
/// // `q_dot`, `u_dot`, then printing.
/// assert_eq!(steps, [(0, 3), (1, 3), (2, 3)]);
/// ```
pub fn emit_reporting(
    eqs: &Equations,
    cfg: &Config,
    report: &mut dyn FnMut(usize, usize),
) -> Result<Emitted, EmitError> {
    check_shapes(eqs)?;
    let idents = identifiers(eqs)?;
    let rt = runtime_path(cfg)?;
    // Function bodies, built as syntax trees and put in place after the rest is parsed.
    let splices = Splices::default();
    let ctx = Context { cfg, idents: &idents, splices: &splices, ty: format_ident!("{}", cfg.precision.type_name()) };
    let mut items = constants(eqs);
    items.extend(error_items(&ctx.ty, rt.as_ref()));

    let numeric = match &eqs.u_dot {
        Accelerations::Explicit(_) => None,
        Accelerations::Linear { t, rhs } => Some(Numeric::new(eqs, &ctx, t, rhs)?),
    };
    let mut fns = Vec::new();
    let builtin = table::builtin(eqs, numeric.as_ref())?;
    let (n_builtin, linearization) = (builtin.len(), usize::from(eqs.linearization.is_some()));
    let steps = n_builtin + eqs.outputs.len() + linearization + 1;
    for f in builtin {
        report(fns.len(), steps);
        fns.push(f.emit(eqs, &ctx)?);
    }
    for o in &eqs.outputs {
        report(fns.len(), steps);
        fns.push(table::further(o)?.emit(eqs, &ctx)?);
    }
    for f in &fns[..n_builtin] {
        items.extend(f.item.clone());
        // The numeric solve right after the `u_dot` it backs.
        if let (Some(n), "u_dot") = (&numeric, f.name.as_str()) {
            items.extend(n.items());
        }
    }
    if !eqs.unit_norm.is_empty() {
        items.extend(unit_norm_fns(eqs, cfg)?);
    }
    items.extend(fns[n_builtin..].iter().map(|f| f.item.clone()));
    let mut counts: Vec<(String, OpCounts)> = fns.iter().map(|f| (f.counts_label.clone(), f.counts.clone())).collect();
    if let Some(dep_q) = &eqs.linearization {
        report(fns.len(), steps);
        items.extend(super::solve::lu_solve_fn(&ctx.ty));
        let (f, c) = super::linearize::linearization(eqs, dep_q, &ctx)?;
        items.extend(f);
        counts.push(("linearize (Jacobians, before the elimination)".into(), c));
    }
    items.extend(super::constants::reads(&fns));
    let u_dot = fns.iter().find(|f| f.name == "u_dot").expect("every module has u_dot");
    let total = lit(u_dot.counts.total());
    items.extend(quote! {
        /// Floating-point operations of one [`u_dot`] call (adds, muls, divisions and elementary
        /// function calls, the numeric solve included): the work a benchmark's floor is set by.
        pub const U_DOT_OPS: usize = #total;
    });
    if let Some(rt) = &rt {
        items.extend(model_struct());
        if cfg.precision == Precision::F64 {
            items.extend(model_impl(eqs, rt, &fns[..n_builtin]));
        }
        items.extend(typed_impls(rt, &ctx.ty, &fns, eqs.linearization.is_some()));
    }
    report(steps - 1, steps);
    let source = module_source(items, &splices, eqs, cfg, &counts)?;
    Ok(Emitted { source, counts })
}

/// Fails unless the model's name and sizes make a module.
fn check_shapes(eqs: &Equations) -> Result<(), EmitError> {
    check_model_name(&eqs.name)?;
    let (nq, nu) = (eqs.coordinates.len(), eqs.speeds.len());
    if eqs.q_dot.len() != nq {
        return Err(EmitError::Shape(format!("{} kinematic equations for {nq} coordinates", eqs.q_dot.len())));
    }
    if eqs.n_independent > nu {
        return Err(EmitError::Shape(format!("{} independent speeds out of {nu}", eqs.n_independent)));
    }
    Ok(())
}

/// The runtime crate's path for the `Model` impl, if one is wanted.
fn runtime_path(cfg: &Config) -> Result<Option<TokenStream>, EmitError> {
    let Some(path) = cfg.runtime_path.as_deref() else { return Ok(None) };
    let p: syn::Path = syn::parse_str(path)
        .map_err(|e| EmitError::BadName(format!("runtime path `{path}` is not a Rust path: {e}")))?;
    Ok(Some(quote!(#p)))
}

/// The file: the banner with the operation counts, then the items, parsed, with the bodies
/// spliced in, quieted and printed.
fn module_source(
    items: TokenStream,
    splices: &Splices,
    eqs: &Equations,
    cfg: &Config,
    counts: &[(String, OpCounts)],
) -> Result<String, EmitError> {
    let mut file: syn::File =
        syn::parse2(items).map_err(|e| EmitError::Unsupported(format!("emitted tokens do not parse: {e}")))?;
    splices.fill(&mut file).map_err(EmitError::Unsupported)?;
    quiet(&mut file);
    let mut out = String::new();
    let version = env!("CARGO_PKG_VERSION");
    let (command, title) = (crate::comment_text(&cfg.command), crate::comment_text(&eqs.title));
    writeln!(out, "// @generated by `{command}` (kane-codegen {version}). Do not edit by hand.").unwrap();
    writeln!(out, "// Model `{}`: {title}", eqs.name).unwrap();
    writeln!(out, "// Operation counts per call:").unwrap();
    for (n, c) in counts {
        writeln!(out, "//   {n}: {c}").unwrap();
    }
    writeln!(out).unwrap();
    out.push_str(&space_items(&prettyplease::unparse(&file)));
    // The invariant of `comment.rs`, checked on the whole file: text from a model's inputs
    // never leaves the comment or literal it was written into.
    if let Some((line, c)) = crate::comment::first_unsafe(&out) {
        return Err(EmitError::Unsupported(format!("line {line} holds the character U+{:04X} (kane's bug)", c as u32)));
    }
    Ok(out)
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
            contacts: None,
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

    /// With a runtime, the module implements the typed traits of the functions it has, in
    /// `f64` and `f32`; the dynamic `Model` only in `f64`, as it takes `f64` slices.
    #[test]
    fn the_typed_traits_follow_the_functions_and_the_precision() {
        let eqs = oscillator();
        let src = emit(&eqs, Config::new().model_impl("::kane_runtime")).unwrap();
        assert!(src.contains("impl ::kane_runtime::typed::Precision for Model {\n    type Real = f64;"), "{src}");
        assert!(src.contains("impl ::kane_runtime::typed::Dynamics<NQ, NU, NP, NW> for Model"), "{src}");
        assert!(!src.contains("typed::MassMatrix"), "no mass_matrix function, no MassMatrix impl:\n{src}");
        let src = emit(&eqs, Config::new().model_impl("::kane_runtime").precision(Precision::F32)).unwrap();
        assert!(src.contains("type Real = f32;") && src.contains("typed::Dynamics<NQ, NU, NP, NW> for Model"), "{src}");
        assert!(
            !src.contains("impl ::kane_runtime::Model for"),
            "an f32 module has no slice-and-f64 Model impl:\n{src}"
        );
        assert!(!src.contains("support::{check_finite"), "the runtime's checks are f64's:\n{src}");
    }
}
