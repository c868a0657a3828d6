//! The optional `kane_runtime::Model` impl: each trait method forwards its slices to the
//! module function that backs it ([`Method`]), or says what the model lacks.

use super::table::{Absent, Args, EmittedFn, Method};
use crate::equations::Equations;
use proc_macro2::TokenStream;
use quote::{format_ident, quote};

/// The method's slices as parameters (`q: &[f64], u: &[f64], ...,`) and as the arrays the
/// function takes (`fixed(q, "q")?, ...,`).
fn slices(args: Args) -> (TokenStream, TokenStream) {
    let (mut params, mut forward) = (TokenStream::new(), TokenStream::new());
    for name in args.names().skip(1) {
        let ident = format_ident!("{name}");
        params.extend(quote!(#ident: &[f64],));
        forward.extend(quote!(fixed(#ident, #name)?,));
    }
    (params, forward)
}

/// The trait method `method`, forwarding to its function when `backed`.
fn method_item(method: Method, backed: bool) -> TokenStream {
    let ident = format_ident!("{}", method.name());
    let (params, forward) = slices(method.args());
    let sig = quote!(fn #ident(&self, t: f64, #params out: &mut [f64]) -> Result<(), EvalError>);
    if backed {
        return quote!(#sig { #ident(t, #forward fixed_mut(out, "out")?) });
    }
    let name = method.name();
    match method.absent() {
        Absent::Empty => quote!(#[allow(unused_variables)] #sig { fixed_mut::<0>(out, "out").map(|_| ()) }),
        Absent::NotGenerated => {
            quote!(#[allow(unused_variables)] #sig { Err(EvalError::NotGenerated { output: #name }) })
        }
        Absent::TraitDefault => quote!(),
    }
}

/// `Model::uses`: each `Output` the runtime names, answered from the backing function's
/// `*_PARAMETERS` and `*_INPUTS`, or empty.
fn uses_item(rt: &TokenStream, backed: &[Method]) -> TokenStream {
    let arms = Method::ALL.into_iter().filter_map(|m| {
        let variant = format_ident!("{}", m.variant()?);
        Some(if backed.contains(&m) {
            let pc = format_ident!("{}_PARAMETERS", m.name().to_uppercase());
            let wc = format_ident!("{}_INPUTS", m.name().to_uppercase());
            quote!(#rt::Output::#variant => #rt::Uses { parameters: &#pc, inputs: &#wc },)
        } else {
            quote!(#rt::Output::#variant => #rt::Uses { parameters: &[], inputs: &[] },)
        })
    });
    quote! {
        fn uses(&self, output: #rt::Output) -> #rt::Uses {
            match output {
                #(#arms)*
            }
        }
    }
}

/// `linearize` and `states`, copying the module's arrays into the trait's slices.
fn linearize_items() -> TokenStream {
    quote! {
        fn states(&self) -> &'static [&'static str] { &STATES }
        fn linearize(&self, t: f64, q: &[f64], u: &[f64], p: &[f64], w: &[f64], a: &mut [f64], b: &mut [f64]) -> Result<(), EvalError> {
            let (mut am, mut bm) = ([[0.0; N_STATES]; N_STATES], [[0.0; NW]; N_STATES]);
            if a.len() != N_STATES * N_STATES {
                return Err(EvalError::Dimension { argument: "a", expected: N_STATES * N_STATES, found: a.len() });
            }
            if b.len() != N_STATES * NW {
                return Err(EvalError::Dimension { argument: "b", expected: N_STATES * NW, found: b.len() });
            }
            linearize(t, fixed(q, "q")?, fixed(u, "u")?, fixed(p, "p")?, fixed(w, "w")?, &mut am, &mut bm)?;
            for i in 0..N_STATES {
                a[i * N_STATES..(i + 1) * N_STATES].copy_from_slice(&am[i]);
                b[i * NW..(i + 1) * NW].copy_from_slice(&bm[i]);
            }
            Ok(())
        }
    }
}

/// `struct Model`, the type the runtime's traits are implemented for: the model as a value.
pub(super) fn model_struct() -> TokenStream {
    quote! {
        /// This model as a value: a `kane_runtime::Model` (in `f64`) and the typed traits of
        /// `kane_runtime::typed` for the functions it has.
        #[derive(Clone, Copy, Debug, Default)]
        pub struct Model;
    }
}

/// The `kane_runtime::Model` impl of `struct Model` (the runtime at `rt`) over the emitted
/// functions `fns`.
pub(super) fn model_impl(eqs: &Equations, rt: &TokenStream, fns: &[EmittedFn]) -> TokenStream {
    let backed: Vec<Method> = fns.iter().filter_map(|f| f.backs).collect();
    let has_fc = backed.contains(&Method::ConstraintForces);
    let uses = uses_item(rt, &backed);
    let methods = Method::ALL.into_iter().map(|m| method_item(m, backed.contains(&m)));
    let has_energy = backed.contains(&Method::Energy).then(|| {
        quote!(
            fn has_energy(&self) -> bool {
                true
            }
        )
    });
    let linearize = eqs.linearization.is_some().then(linearize_items);
    let normalize = (!eqs.unit_norm.is_empty()).then(|| {
        quote! {
            fn normalize(&self, q: &mut [f64]) -> bool {
                fixed_mut(q, "q").is_ok_and(normalize_coordinates)
            }
        }
    });
    quote! {
        impl #rt::Model for Model {
            fn name(&self) -> &'static str { NAME }
            fn coordinates(&self) -> &'static [&'static str] { &COORDINATES }
            fn speeds(&self) -> &'static [&'static str] { &SPEEDS }
            fn n_independent(&self) -> usize { N_INDEPENDENT }
            fn u_dot_ops(&self) -> Option<usize> { Some(U_DOT_OPS) }
            fn parameters(&self) -> &'static [&'static str] { &PARAMETERS }
            fn inputs(&self) -> &'static [&'static str] { &INPUTS }
            fn n_position_constraints(&self) -> usize { N_POSITION_CONSTRAINTS }
            fn has_constraint_forces(&self) -> bool { #has_fc }
            #has_energy
            #uses
            #(#methods)*
            #linearize
            #normalize
        }
    }
}
