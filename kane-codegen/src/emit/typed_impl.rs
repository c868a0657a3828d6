//! The module's impls of kane-runtime's typed traits (`kane_runtime::typed`): `Precision`,
//! then one trait per function the module has, each method forwarding its arrays to the
//! function (a matrix's rows viewed as the flat array the function writes, no copy).

use super::table::EmittedFn;
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// The trait a function backs, with its method: the signature after `&self, t: R,` and the
/// call forwarding it.
struct Backing {
    function: &'static str,
    method: TokenStream,
}

/// The methods of the functions `kane_runtime::typed` knows, by the function's name.
fn backings(ty: &Ident, flat: &TokenStream, flat3: &TokenStream) -> Vec<Backing> {
    let square = quote!(&mut [[#ty; NU]; NU]);
    let one = |function: &'static str, method: TokenStream| Backing { function, method };
    vec![
        one(
            "q_dot",
            quote! {
                fn q_dot_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; NQ]) -> Result<(), EvalError> { q_dot(t, q, u, p, w, out) }
            },
        ),
        one(
            "u_dot",
            quote! {
                fn u_dot_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; NU]) -> Result<(), EvalError> { u_dot(t, q, u, p, w, out) }
            },
        ),
        one(
            "mass_matrix",
            quote! {
                fn mass_matrix_into(&self, t: #ty, q: &[#ty; NQ], p: &[#ty; NP], out: #square) -> Result<(), EvalError> { mass_matrix(t, q, p, #flat(out, "out")?) }
            },
        ),
        one(
            "mass_matrix_inverse",
            quote! {
                fn mass_matrix_inverse_into(&self, t: #ty, q: &[#ty; NQ], p: &[#ty; NP], out: #square) -> Result<(), EvalError> { mass_matrix_inverse(t, q, p, #flat(out, "out")?) }
            },
        ),
        one(
            "bias",
            quote! {
                fn bias_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], out: &mut [#ty; NU]) -> Result<(), EvalError> { bias(t, q, u, p, out) }
            },
        ),
        one(
            "gravity",
            quote! {
                fn gravity_into(&self, t: #ty, q: &[#ty; NQ], p: &[#ty; NP], out: &mut [#ty; NU]) -> Result<(), EvalError> { gravity(t, q, p, out) }
            },
        ),
        one(
            "inverse_dynamics",
            quote! {
                fn inverse_dynamics_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], u_dot: &[#ty; NU], p: &[#ty; NP], out: &mut [#ty; NW]) -> Result<(), EvalError> { inverse_dynamics(t, q, u, u_dot, p, out) }
            },
        ),
        one(
            "inverse_dynamics_derivatives",
            quote! {
                fn inverse_dynamics_derivatives_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], u_dot: &[#ty; NU], p: &[#ty; NP], dtau_dq: #square, dtau_du: #square, dtau_da: #square) -> Result<(), EvalError> {
                    inverse_dynamics_derivatives(t, q, u, u_dot, p, #flat(dtau_dq, "dtau_dq")?, #flat(dtau_du, "dtau_du")?, #flat(dtau_da, "dtau_da")?)
                }
            },
        ),
        one(
            "u_dot_derivatives",
            quote! {
                fn u_dot_derivatives_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], du_dq: #square, du_du: #square, du_dw: &mut [[#ty; NW]; NU]) -> Result<(), EvalError> {
                    u_dot_derivatives(t, q, u, p, w, #flat(du_dq, "du_dq")?, #flat(du_du, "du_du")?, #flat(du_dw, "du_dw")?)
                }
            },
        ),
        one(
            "linearize",
            quote! {
                fn linearize_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], a_matrix: &mut [[#ty; N_STATES]; N_STATES], b_matrix: &mut [[#ty; NW]; N_STATES]) -> Result<(), EvalError> { linearize(t, q, u, p, w, a_matrix, b_matrix) }
            },
        ),
        one(
            "forward_kinematics",
            quote! {
                fn forward_kinematics_into(&self, t: #ty, q: &[#ty; NQ], p: &[#ty; NP], out: &mut [[#ty; 12]; NF]) -> Result<(), EvalError> { forward_kinematics(t, q, p, #flat(out, "out")?) }
            },
        ),
        one(
            "frame_jacobian",
            quote! {
                fn frame_jacobian_into(&self, t: #ty, q: &[#ty; NQ], p: &[#ty; NP], out: &mut [[[#ty; NU]; 6]; NF]) -> Result<(), EvalError> { frame_jacobian(t, q, p, #flat3(out, "out")?) }
            },
        ),
        one(
            "frame_acceleration_bias",
            quote! {
                fn frame_acceleration_bias_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], out: &mut [[#ty; 6]; NF]) -> Result<(), EvalError> { frame_acceleration_bias(t, q, u, p, #flat(out, "out")?) }
            },
        ),
        one(
            "constraint_forces",
            quote! {
                fn constraint_forces_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], u_dot: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; NU]) -> Result<(), EvalError> { constraint_forces(t, q, u, u_dot, p, w, out) }
            },
        ),
        one(
            "contact_forces",
            quote! {
                fn contact_forces_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; N_CONTACT_FORCES]) -> Result<(), EvalError> { contact_forces(t, q, u, p, w, out) }
            },
        ),
        one(
            "friction_cone_ratios",
            quote! {
                fn friction_cone_ratios_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], out: &mut [#ty; N_POINT_CONTACTS]) -> Result<(), EvalError> { friction_cone_ratios(t, q, u, p, w, out) }
            },
        ),
        one(
            "impact",
            quote! {
                fn impact_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], out: &mut [#ty; NU]) -> Result<(), EvalError> { impact(t, q, u, p, out) }
            },
        ),
        one(
            "manifold_derivatives",
            quote! {
                fn manifold_derivatives_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], w: &[#ty; NW], du_dq: &mut [[#ty; N_INDEPENDENT]; NU], du_du: &mut [[#ty; N_INDEPENDENT]; NU], du_dw: &mut [[#ty; NW]; NU], dforce_dq: &mut [[#ty; N_INDEPENDENT]; N_CONTACT_FORCES], dforce_du: &mut [[#ty; N_INDEPENDENT]; N_CONTACT_FORCES], dforce_dw: &mut [[#ty; NW]; N_CONTACT_FORCES]) -> Result<(), EvalError> {
                    manifold_derivatives(t, q, u, p, w, #flat(du_dq, "du_dq")?, #flat(du_du, "du_du")?, #flat(du_dw, "du_dw")?, #flat(dforce_dq, "dforce_dq")?, #flat(dforce_du, "dforce_du")?, #flat(dforce_dw, "dforce_dw")?)
                }
            },
        ),
        one(
            "contact_impulses",
            quote! {
                fn contact_impulses_into(&self, t: #ty, q: &[#ty; NQ], u: &[#ty; NU], p: &[#ty; NP], out: &mut [#ty; N_CONTACT_FORCES]) -> Result<(), EvalError> { contact_impulses(t, q, u, p, out) }
            },
        ),
    ]
}

/// Each trait, with the functions it needs (all of them, or it is not implemented) and the
/// module constants its sizes beyond `NQ, NU, NP, NW` are.
const TRAITS: [(&str, &[&str], &[&str]); 16] = [
    ("Dynamics", &["q_dot", "u_dot"], &[]),
    ("MassMatrix", &["mass_matrix"], &[]),
    ("MassMatrixInverse", &["mass_matrix_inverse"], &[]),
    ("Bias", &["bias"], &[]),
    ("Gravity", &["gravity"], &[]),
    ("InverseDynamics", &["inverse_dynamics"], &[]),
    ("InverseDynamicsDerivatives", &["inverse_dynamics_derivatives"], &[]),
    ("UDotDerivatives", &["u_dot_derivatives"], &[]),
    ("Linearization", &["linearize"], &["N_STATES"]),
    ("ForwardKinematics", &["forward_kinematics"], &["NF"]),
    ("FrameJacobian", &["frame_jacobian", "frame_acceleration_bias"], &["NF"]),
    ("ConstraintForces", &["constraint_forces"], &[]),
    ("ContactForces", &["contact_forces"], &["N_CONTACT_FORCES"]),
    ("FrictionConeRatios", &["friction_cone_ratios"], &["N_POINT_CONTACTS"]),
    ("Impact", &["impact", "contact_impulses"], &["N_CONTACT_FORCES"]),
    ("ManifoldDerivatives", &["manifold_derivatives"], &["N_INDEPENDENT", "N_CONTACT_FORCES"]),
];

/// `impl Precision` and the impl of every trait whose functions are all among `fns` (and
/// `linearize` when the module is `linearized`), for the struct `Model`, in `ty` (`f64`,
/// `f32`), the runtime at `rt`.
pub(super) fn typed_impls(rt: &TokenStream, ty: &Ident, fns: &[EmittedFn], linearized: bool) -> TokenStream {
    let (flat, flat3) = (quote!(#rt::support::flat_mut), quote!(#rt::support::flat3_mut));
    let backings = backings(ty, &flat, &flat3);
    let has = |name: &str| fns.iter().any(|f| f.name == name) || (linearized && name == "linearize");
    let mut items = quote! {
        impl #rt::typed::Precision for Model { type Real = #ty; }
    };
    for (name, functions, beyond) in TRAITS {
        if !functions.iter().all(|f| has(f)) {
            continue;
        }
        let methods = functions.iter().map(|f| &backings.iter().find(|b| b.function == *f).expect("a backing").method);
        let trait_ = quote::format_ident!("{name}");
        let extra = beyond.iter().map(|c| quote::format_ident!("{c}"));
        let sizes = quote!(NQ, NU, NP, NW #(, #extra)*);
        items.extend(quote! {
            impl #rt::typed::#trait_<#sizes> for Model { #(#methods)* }
        });
    }
    items
}
