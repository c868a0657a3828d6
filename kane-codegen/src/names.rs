//! Names: which names a model may declare, and the Rust identifier each one becomes.
//!
//! One rule for every name a user declares (coordinates, speeds, parameters, inputs, model
//! names): ASCII letters, digits and `_`, starting with a letter ([`check_name`]). Nothing
//! else is refused, so `k1`, `w`, `out`, `type` or `K1` next to `k1` are all fine names.
//!
//! The generated code never makes a user give a name up. Its own temporaries start with `_`
//! (`_k0`, `_kk`, `_shift_0`), a form no valid name has. Where a user's name is also a Rust
//! keyword, an argument of the generated functions (`q`, `out`, ...), or an item of the
//! generated module (`NQ`, `u_dot`, `Model`, ...), the local variable that holds it gets
//! another identifier, in the manner of prost-build: a keyword that may be raw becomes
//! `r#type`; anything else gains a trailing `_` (`q_`, `self_`), as many as it takes to be
//! unique. The names in docs, formulas and the `PARAMETERS` arrays stay the user's.

use std::collections::HashSet;

/// The rule [`check_name`] enforces, for error messages.
pub const NAME_RULE: &str = "ASCII letters, digits and `_`, starting with a letter";

/// Whether `name` may be declared: ASCII letters, digits and `_`, starting with a letter.
///
/// ```
/// use kane_codegen::is_valid_name;
/// assert!(is_valid_name("k1") && is_valid_name("type") && is_valid_name("K1"));
/// assert!(!is_valid_name("_k0") && !is_valid_name("2x") && !is_valid_name("x y") && !is_valid_name(""));
/// ```
pub fn is_valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic()) && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Rust's strict and reserved keywords (edition 2024).
const KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for", "if", "impl", "in",
    "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct", "super",
    "trait", "true", "type", "unsafe", "use", "where", "while", "async", "await", "dyn", "abstract", "become", "box",
    "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// Keywords that cannot be raw identifiers.
const NOT_RAW: &[&str] = &["crate", "self", "Self", "super"];

/// Whether `name` is a Rust keyword (a model name may not be one: it becomes a module name).
pub fn is_keyword(name: &str) -> bool {
    KEYWORDS.contains(&name)
}

/// Identifiers a local variable of a generated function must not take: the functions'
/// arguments, the module's items (a local `NQ` would be a pattern against the constant, a
/// local `u_dot` would hide the function), and the prelude's constructors.
const RESERVED: &[&str] = &[
    // arguments
    "t",
    "q",
    "u",
    "p",
    "w",
    "shift",
    "out",
    "u_dot",
    "t_matrix",
    "rhs",
    "a_matrix",
    "b_matrix",
    "jac",
    "acc",
    // functions and helpers
    "q_dot",
    "u_dot_corrected",
    "linear_system",
    "constraint_forces",
    "constraint_matrix",
    "residual_position",
    "residual_velocity",
    "position_jacobian",
    "energy",
    "linearize",
    "linearize_jacobians",
    "check_finite",
    "commit",
    "fixed",
    "fixed_mut",
    "solve",
    "solve_spd",
    "solve_reduced",
    // constants and types
    "NAME",
    "NQ",
    "NU",
    "N_INDEPENDENT",
    "NP",
    "NW",
    "N_POSITION_CONSTRAINTS",
    "N_VELOCITY_CONSTRAINTS",
    "COORDINATES",
    "SPEEDS",
    "PARAMETERS",
    "INPUTS",
    "U_DOT_OPS",
    "N_STATES",
    "STATES",
    "DEPENDENT_COORDINATES",
    "INDEPENDENT_COORDINATES",
    "N_JACOBIAN",
    "NX",
    "NIQ",
    "O_U",
    "O_G",
    "O_R",
    "O_T",
    "EvalError",
    "Model",
    // the prelude's constructors (a `let` of these is a pattern)
    "Ok",
    "Err",
    "Some",
    "None",
];

/// Whether a local variable may not be called `ident` in generated code.
pub(crate) fn is_reserved(ident: &str) -> bool {
    RESERVED.contains(&ident) || ident.ends_with("_PARAMETERS") || ident.ends_with("_INPUTS") || ident.starts_with('_')
}

/// The identifier of the local variable holding `name`, unique within `taken` (which it joins).
pub(crate) fn local_ident(name: &str, taken: &mut HashSet<String>) -> String {
    let mut ident = if is_keyword(name) && !NOT_RAW.contains(&name) { format!("r#{name}") } else { name.to_string() };
    while is_reserved(&ident) || (is_keyword(&ident) && !ident.starts_with("r#")) || taken.contains(&ident) {
        ident = format!("{}_", ident.trim_start_matches("r#"));
    }
    taken.insert(ident.clone());
    ident
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clashing_names_get_distinct_identifiers() {
        let mut taken = HashSet::new();
        let got: Vec<String> = ["k1", "K1", "w", "type", "self", "out", "NQ", "u_dot", "out_", "Ok"]
            .iter()
            .map(|n| local_ident(n, &mut taken))
            .collect();
        assert_eq!(got, ["k1", "K1", "w_", "r#type", "self_", "out_", "NQ_", "u_dot_", "out__", "Ok_"]);
    }
}
