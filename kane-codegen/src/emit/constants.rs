//! The module's constants: names and sizes, and which parameters and inputs each function
//! reads.

use super::function::lit;
use super::table::EmittedFn;
use crate::equations::Equations;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The module's names and sizes: `NAME`, `NQ`, `NU`, ..., `COORDINATES`, ..., `FRAMES`.
pub(super) fn constants(eqs: &Equations) -> TokenStream {
    let mut items = TokenStream::new();
    let (nq, nu, np, nw) = (eqs.coordinates.len(), eqs.speeds.len(), eqs.parameters.len(), eqs.inputs.len());
    let strs = |v: &[String]| {
        let v = v.iter().map(|s| s.as_str());
        quote!([#(#v),*])
    };
    let (qn, un, pn, wn) = (strs(&eqs.coordinates), strs(&eqs.speeds), strs(&eqs.parameters), strs(&eqs.inputs));
    let (n_ind, npos, nvel) =
        (lit(eqs.n_independent), lit(eqs.residual_position.len()), lit(eqs.residual_velocity.len()));
    let (nq_l, nu_l, np_l, nw_l) = (lit(nq), lit(nu), lit(np), lit(nw));
    let name = &eqs.name;
    items.extend(quote! {
        /// Model name.
        pub const NAME: &str = #name;
        /// Number of generalized coordinates.
        pub const NQ: usize = #nq_l;
        /// Number of generalized speeds (independent first).
        pub const NU: usize = #nu_l;
        /// Number of independent speeds (degrees of freedom).
        pub const N_INDEPENDENT: usize = #n_ind;
        /// Number of constant parameters.
        pub const NP: usize = #np_l;
        /// Number of specified inputs.
        pub const NW: usize = #nw_l;
        /// Number of configuration-constraint residuals.
        pub const N_POSITION_CONSTRAINTS: usize = #npos;
        /// Number of velocity-constraint residuals (dependent speeds).
        pub const N_VELOCITY_CONSTRAINTS: usize = #nvel;
        /// Coordinate names, in `q` order.
        pub const COORDINATES: [&str; NQ] = #qn;
        /// Speed names, in `u` order.
        pub const SPEEDS: [&str; NU] = #un;
        /// Parameter names, in `p` order.
        pub const PARAMETERS: [&str; NP] = #pn;
        /// Input names, in `w` order.
        pub const INPUTS: [&str; NW] = #wn;
    });
    if !eqs.frames.is_empty() {
        let (nf, names) = (lit(eqs.frames.len()), strs(&eqs.frames));
        items.extend(quote! {
            /// Number of frames the kinematic functions report.
            pub const NF: usize = #nf;
            /// Frame names, in the order of the kinematic functions' blocks.
            pub const FRAMES: [&str; NF] = #names;
        });
    }
    if let Some(c) = &eqs.contacts {
        let names: Vec<String> = c.contacts.iter().map(|(n, _)| n.clone()).collect();
        let sizes = c.contacts.iter().map(|(_, k)| lit(*k));
        let (nc, nf, np) = (lit(names.len()), lit(c.forces.len()), lit(c.friction_cone_ratios.len()));
        let names = strs(&names);
        items.extend(quote! {
            /// Number of contacts.
            pub const NC: usize = #nc;
            /// The contacts' frames, in the order of [`contact_forces`]' blocks.
            pub const CONTACTS: [&str; NC] = #names;
            /// Each contact's number of force components: 3 (a point contact's force), 5 (a
            /// revolute closure's force and moment about two axes) or 6 (a rigid contact's
            /// force, then its moment about the frame's origin).
            pub const CONTACT_SIZES: [usize; NC] = [#(#sizes),*];
            /// Number of contact force components, all contacts together.
            pub const N_CONTACT_FORCES: usize = #nf;
            /// Number of point contacts with the ground (the entries of [`friction_cone_ratios`]).
            pub const N_POINT_CONTACTS: usize = #np;
        });
        if !c.actuated.is_empty() {
            let (na, names) = (lit(c.actuated.len()), strs(&c.actuated));
            items.extend(quote! {
                /// Number of actuated speeds (the efforts `actuator_efforts` returns).
                pub const N_ACTUATED: usize = #na;
                /// The actuated speeds' efforts, in the order of `actuator_efforts`' `efforts`.
                pub const ACTUATED: [&str; N_ACTUATED] = #names;
            });
        }
    }
    items
}

/// `<FUNCTION>_PARAMETERS` and `<FUNCTION>_INPUTS` for every function in `fns` that reports
/// what it reads (every one but `u_dot_corrected`, which reads what `u_dot` reads).
pub(super) fn reads(fns: &[EmittedFn]) -> TokenStream {
    let mut items = TokenStream::new();
    for f in fns.iter().filter(|f| f.backs.is_none_or(|m| m.variant().is_some())) {
        let pc = format_ident!("{}_PARAMETERS", f.name.to_uppercase());
        let wc = format_ident!("{}_INPUTS", f.name.to_uppercase());
        let (pl, wl) = (lit(f.parameters.len()), lit(f.inputs.len()));
        let ps = f.parameters.iter().map(|i| lit(*i));
        let ws = f.inputs.iter().map(|i| lit(*i));
        let dp = format!(" Indices of the parameters [`{}`] reads.", f.name);
        let dw = format!(" Indices of the inputs [`{}`] reads.", f.name);
        items.extend(quote! {
            #[doc = #dp]
            pub const #pc: [usize; #pl] = [#(#ps),*];
            #[doc = #dw]
            pub const #wc: [usize; #wl] = [#(#ws),*];
        });
    }
    items
}
