//! Replacing symbols by expressions.

use std::collections::HashMap;
use symbolica::atom::{Atom, AtomCore, AtomView, Symbol};

/// `expr` with every symbol in `map` replaced by its value (functions' arguments included).
pub fn substitute(expr: &Atom, map: &HashMap<Symbol, Atom>) -> Atom {
    if map.is_empty() || !map.keys().any(|s| expr.contains_symbol(*s)) {
        return expr.clone();
    }
    walk(expr.as_view(), map)
}

fn walk(v: AtomView<'_>, map: &HashMap<Symbol, Atom>) -> Atom {
    match v {
        AtomView::Num(_) => v.to_owned(),
        AtomView::Var(x) => map.get(&x.get_symbol()).cloned().unwrap_or_else(|| v.to_owned()),
        AtomView::Fun(f) => {
            let args: Vec<Atom> = f.iter().map(|a| walk(a, map)).collect();
            f.get_symbol().call_args(args.iter())
        }
        AtomView::Pow(p) => {
            let (b, e) = p.get_base_exp();
            walk(b, map).pow(walk(e, map))
        }
        AtomView::Mul(m) => m.iter().fold(Atom::num(1), |acc, f| acc * walk(f, map)),
        AtomView::Add(a) => a.iter().fold(Atom::num(0), |acc, t| acc + walk(t, map)),
    }
}
