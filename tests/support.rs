//! Helpers shared by kane's end-to-end tests.

use kane_sym::{Atom, KaneEquations};

/// Parse `src` as an expression in the model's symbols: `{name}` is replaced by the model's
/// namespaced symbol for `name`, so the paper's formulas can be typed as written.
pub fn paper_expr(eqs: &KaneEquations, src: &str) -> Atom {
    let mut out = String::new();
    let mut rest = src;
    while let Some(i) = rest.find('{') {
        out.push_str(&rest[..i]);
        let j = rest[i..].find('}').expect("closing brace") + i;
        let name = &rest[i + 1..j];
        let sym = eqs.symbol(name).unwrap_or_else(|| panic!("no symbol `{name}`"));
        out.push_str(&format!("({})", sym_name(&sym)));
        rest = &rest[j + 1..];
    }
    out.push_str(rest);
    symbolica::parse!(out)
}

fn sym_name(a: &Atom) -> String {
    use symbolica::atom::AtomCore;
    a.get_symbol().expect("a symbol").get_name().to_string()
}
