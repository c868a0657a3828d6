//! Building `syn` expressions and statements directly, for function bodies.
//!
//! A generated body has thousands of statements (`pendulum_cart_12`'s `linear_system`: 1 500).
//! Printing them as text and having `syn` lex and parse that text back for `prettyplease`
//! cost a fifth of deriving and emitting the model, so the printer builds the syntax tree
//! itself. The trees are the ones parsing the same text gives: operators associate to the
//! left ([`binary`] re-associates an unparenthesized right operand of the same precedence),
//! negative literals are negations of positive ones, and parentheses are [`paren`] nodes where
//! the text has them. `prettyplease` therefore prints exactly the text the printer would have.
//!
//! Bodies enter the rest of the module, which is still written with `quote!`, as
//! placeholders ([`Splices`]) that are replaced after the module's tokens are parsed.

use proc_macro2::{Span, TokenStream};
use quote::quote;
use std::cell::RefCell;
use syn::punctuated::Punctuated;
use syn::{BinOp, Expr, Stmt};

fn span() -> Span {
    Span::call_site()
}

/// The identifier `name` as an expression (`q1`, `k7`).
/// The identifier `name`, raw for `r#type`.
fn rust_ident(name: &str) -> syn::Ident {
    match name.strip_prefix("r#") {
        Some(raw) => syn::Ident::new_raw(raw, span()),
        None => syn::Ident::new(name, span()),
    }
}

pub(crate) fn ident(name: &str) -> Expr {
    path(false, &[name])
}

/// A path expression: `::libm::sin` (`leading`), `f64::sin`.
pub(crate) fn path(leading: bool, segments: &[&str]) -> Expr {
    let mut p = syn::Path { leading_colon: leading.then(Default::default), segments: Punctuated::new() };
    for s in segments {
        p.segments.push(syn::PathSegment::from(rust_ident(s)));
    }
    Expr::Path(syn::ExprPath { attrs: vec![], qself: None, path: p })
}

/// `base[i]`.
pub(crate) fn index(base: Expr, i: usize) -> Expr {
    let lit = syn::LitInt::new(&i.to_string(), span());
    Expr::Index(syn::ExprIndex {
        attrs: vec![],
        expr: Box::new(base),
        bracket_token: Default::default(),
        index: Box::new(Expr::Lit(syn::ExprLit { attrs: vec![], lit: syn::Lit::Int(lit) })),
    })
}

/// A float literal written as `repr` (`0.5`, `1e-5`); `repr` is a non-negative finite number
/// in Rust's float literal syntax.
pub(crate) fn float(repr: &str) -> Expr {
    Expr::Lit(syn::ExprLit { attrs: vec![], lit: syn::Lit::Float(syn::LitFloat::new(repr, span())) })
}

/// `(e)`.
pub(crate) fn paren(e: Expr) -> Expr {
    Expr::Paren(syn::ExprParen { attrs: vec![], paren_token: Default::default(), expr: Box::new(e) })
}

/// `-e`.
pub(crate) fn neg(e: Expr) -> Expr {
    Expr::Unary(syn::ExprUnary { attrs: vec![], op: syn::UnOp::Neg(Default::default()), expr: Box::new(e) })
}

/// `f(args...)`.
pub(crate) fn call(f: Expr, args: Vec<Expr>) -> Expr {
    Expr::Call(syn::ExprCall {
        attrs: vec![],
        func: Box::new(f),
        paren_token: Default::default(),
        args: args.into_iter().collect(),
    })
}

/// `(a, b)`.
pub(crate) fn tuple(elems: Vec<Expr>) -> Expr {
    Expr::Tuple(syn::ExprTuple { attrs: vec![], paren_token: Default::default(), elems: elems.into_iter().collect() })
}

/// The binary operators the printer writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Op {
    Add,
    Sub,
    Mul,
    Div,
}

impl Op {
    fn syn(self) -> BinOp {
        match self {
            Op::Add => BinOp::Add(Default::default()),
            Op::Sub => BinOp::Sub(Default::default()),
            Op::Mul => BinOp::Mul(Default::default()),
            Op::Div => BinOp::Div(Default::default()),
        }
    }

    fn additive(op: &BinOp) -> Option<bool> {
        match op {
            BinOp::Add(_) | BinOp::Sub(_) => Some(true),
            BinOp::Mul(_) | BinOp::Div(_) => Some(false),
            _ => None,
        }
    }
}

/// `left op right`, as parsing the text `left op right` builds it: when `right` is itself an
/// (unparenthesized) binary expression of the same precedence, the text reads
/// `left op r1 op' r2`, which parses as `(left op r1) op' r2`.
pub(crate) fn binary(left: Expr, op: Op, right: Expr) -> Expr {
    let additive = matches!(op, Op::Add | Op::Sub);
    match right {
        Expr::Binary(b) if Op::additive(&b.op) == Some(additive) => {
            let syn::ExprBinary { attrs, left: r1, op: op2, right: r2 } = b;
            Expr::Binary(syn::ExprBinary { attrs, left: Box::new(binary(left, op, *r1)), op: op2, right: r2 })
        }
        right => {
            Expr::Binary(syn::ExprBinary { attrs: vec![], left: Box::new(left), op: op.syn(), right: Box::new(right) })
        }
    }
}

/// `let name = value;`, or `let (a, b) = value;` for two names.
pub(crate) fn let_stmt(names: &[&str], value: Expr) -> Stmt {
    let pat_ident = |n: &str| {
        syn::Pat::Ident(syn::PatIdent {
            attrs: vec![],
            by_ref: None,
            mutability: None,
            ident: rust_ident(n),
            subpat: None,
        })
    };
    let pat = match names {
        [one] => pat_ident(one),
        many => syn::Pat::Tuple(syn::PatTuple {
            attrs: vec![],
            paren_token: Default::default(),
            elems: many.iter().map(|n| pat_ident(n)).collect(),
        }),
    };
    Stmt::Local(syn::Local {
        attrs: vec![],
        let_token: Default::default(),
        modifiers: Default::default(),
        pat,
        init: Some(syn::LocalInit { eq_token: Default::default(), expr: Box::new(value), diverge: None }),
        semi_token: Default::default(),
    })
}

/// `target = value;`.
pub(crate) fn assign_stmt(target: Expr, value: Expr) -> Stmt {
    Stmt::Expr(
        Expr::Assign(syn::ExprAssign {
            attrs: vec![],
            left: Box::new(target),
            eq_token: Default::default(),
            right: Box::new(value),
        }),
        Some(Default::default()),
    )
}

/// The name of the placeholder macro a body stands in for until it is spliced.
const PLACEHOLDER: &str = "__kane_splice";

/// Statement lists held back from the module's tokens: [`Splices::hold`] gives a placeholder
/// statement to write in their place, [`Splices::fill`] puts them into the parsed file.
#[derive(Default)]
pub(crate) struct Splices {
    held: RefCell<Vec<Option<Vec<Stmt>>>>,
}

impl Splices {
    /// A placeholder statement standing for `stmts`.
    pub(crate) fn hold(&self, stmts: Vec<Stmt>) -> TokenStream {
        let mut held = self.held.borrow_mut();
        held.push(Some(stmts));
        let n = proc_macro2::Literal::usize_unsuffixed(held.len() - 1);
        let name = syn::Ident::new(PLACEHOLDER, span());
        quote!(#name!(#n);)
    }

    /// Replace every placeholder among the top-level functions' statements (and those of the
    /// functions nested in them) by its statements. Fails if a placeholder is elsewhere (or is
    /// unknown), since the module would then lose a body.
    pub(crate) fn fill(&self, file: &mut syn::File) -> Result<(), String> {
        let mut held = self.held.borrow_mut();
        for item in &mut file.items {
            let syn::Item::Fn(f) = item else { continue };
            fill_block(&mut held, &mut f.block)?;
        }
        match held.iter().position(Option::is_some) {
            Some(k) => Err(format!("body placeholder {k} is not at the top level of a function")),
            None => Ok(()),
        }
    }
}

/// [`Splices::fill`] in one function's body, and in the functions nested in it (a large body's
/// parts).
fn fill_block(held: &mut [Option<Vec<Stmt>>], block: &mut syn::Block) -> Result<(), String> {
    let stmts = std::mem::take(&mut block.stmts);
    for mut stmt in stmts {
        if let Stmt::Item(syn::Item::Fn(f)) = &mut stmt {
            fill_block(held, &mut f.block)?;
        }
        match placeholder(&stmt) {
            Some(k) => {
                let body = held
                    .get_mut(k)
                    .and_then(Option::take)
                    .ok_or_else(|| format!("body placeholder {k} is unknown or used twice"))?;
                block.stmts.extend(body);
            }
            None => block.stmts.push(stmt),
        }
    }
    Ok(())
}

/// The index `k` of a placeholder statement `__kane_splice!(k);`.
fn placeholder(stmt: &Stmt) -> Option<usize> {
    let mac = match stmt {
        Stmt::Macro(m) => &m.mac,
        Stmt::Expr(Expr::Macro(m), _) => &m.mac,
        _ => return None,
    };
    if !mac.path.is_ident(PLACEHOLDER) {
        return None;
    }
    mac.tokens.to_string().parse().ok()
}

/// Print statements the way the emitted module prints them, as the body of `fn f()`.
#[cfg(test)]
pub(crate) fn print(stmts: Vec<Stmt>) -> String {
    let mut file: syn::File = syn::parse_quote!(
        fn f() {}
    );
    let syn::Item::Fn(f) = &mut file.items[0] else { unreachable!("parsed a function") };
    f.block.stmts = stmts;
    prettyplease::unparse(&file)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The built trees print as the text they stand for, and parse back to themselves (the
    /// check that associativity and negative literals are built as the parser builds them:
    /// a tree that differs would print with extra parentheses).
    #[test]
    fn trees_print_as_their_text() {
        let (a, b, c) = (ident("a"), ident("b"), ident("c"));
        let cases: Vec<(Expr, &str)> = vec![
            // a - (b * c) with the right operand of higher precedence: no re-association.
            (binary(a.clone(), Op::Sub, binary(b.clone(), Op::Mul, c.clone())), "a - b * c"),
            // 2.0 * (a * b) written without parentheses: the parser's ((2.0 * a) * b).
            (binary(float("2.0"), Op::Mul, binary(a.clone(), Op::Mul, b.clone())), "2.0 * a * b"),
            (binary(a.clone(), Op::Mul, binary(b.clone(), Op::Div, c.clone())), "a * b / c"),
            (binary(a.clone(), Op::Mul, paren(binary(b.clone(), Op::Div, c.clone()))), "a * (b / c)"),
            (binary(a.clone(), Op::Add, neg(float("0.5"))), "a + -0.5"),
            (neg(paren(binary(a.clone(), Op::Mul, b.clone()))), "-(a * b)"),
            (
                call(path(true, &["libm", "pow"]), vec![index(ident("kk"), 3), neg(float("1e-5"))]),
                "::libm::pow(kk[3], -1e-5)",
            ),
        ];
        for (tree, text) in cases {
            let printed = print(vec![assign_stmt(ident("x"), tree.clone())]);
            assert_eq!(printed, format!("fn f() {{\n    x = {text};\n}}\n"));
            let parsed: Expr = syn::parse_str(text).unwrap();
            assert_eq!(print(vec![assign_stmt(ident("x"), parsed)]), printed, "{text}");
        }
    }

    #[test]
    fn let_statements_and_assignments() {
        let stmts = vec![
            let_stmt(&["k0"], ident("q1")),
            let_stmt(&["k1", "k2"], call(path(true, &["libm", "sincos"]), vec![ident("q1")])),
            assign_stmt(index(ident("kk"), 0), call(path(false, &["f64", "sin"]), vec![ident("q2")])),
        ];
        assert_eq!(
            print(stmts),
            "fn f() {\n    let k0 = q1;\n    let (k1, k2) = ::libm::sincos(q1);\n    kk[0] = f64::sin(q2);\n}\n"
        );
    }

    /// Placeholders come back as their statements, in place; one left behind is an error, not
    /// a body silently lost.
    #[test]
    fn splices_fill_placeholders_in_place() {
        let s = Splices::default();
        let hold = s.hold(vec![let_stmt(&["k0"], ident("q1"))]);
        let mut file: syn::File = syn::parse2(quote!(fn f() { let a = 1.0; #hold g(k0); })).unwrap();
        s.fill(&mut file).unwrap();
        assert_eq!(prettyplease::unparse(&file), "fn f() {\n    let a = 1.0;\n    let k0 = q1;\n    g(k0);\n}\n");

        let s = Splices::default();
        let hold = s.hold(vec![]);
        let mut file: syn::File = syn::parse2(quote!(fn f() { if true { #hold } })).unwrap();
        assert!(s.fill(&mut file).unwrap_err().contains("not at the top level"));
    }
}
