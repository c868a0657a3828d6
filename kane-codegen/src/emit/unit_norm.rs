//! Unit-norm groups of coordinates (a free base's quaternion): their residuals, and the
//! normalization that removes an integrator's drift from them.

use super::function::lit;
use super::{Config, EmitError, MathBackend};
use crate::equations::Equations;
use crate::rational::Precision;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// `normalize_coordinates` and `unit_norm_residuals` for the unit-norm groups of coordinates.
pub(super) fn unit_norm_fns(eqs: &Equations, cfg: &Config) -> Result<TokenStream, EmitError> {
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
