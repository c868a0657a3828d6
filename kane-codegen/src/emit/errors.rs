//! The module's error type (the runtime's, or a copy of its own) and the finiteness check
//! every function hands its values out through.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// `EvalError` (the runtime's, or a module-local copy), `commit` and `check_finite`.
pub(super) fn error_items(ty: &Ident, rt: Option<&TokenStream>) -> TokenStream {
    let mut items = TokenStream::new();
    match rt {
        Some(rt) => items.extend(quote! {
            /// Errors a generated function reports.
            pub use #rt::EvalError;
        }),
        None => items.extend(quote! {
            /// Errors a generated function reports.
            #[derive(Clone, Copy, Debug, PartialEq, Eq)]
            pub enum EvalError {
                /// An output came out NaN or infinite (a singular configuration, or bad inputs).
                NonFinite { output: &'static str, index: usize },
                /// The numeric solve of `T u' = rhs` met a (numerically) zero pivot.
                Singular { pivot: usize },
                /// A slice argument has the wrong length.
                Dimension { argument: &'static str, expected: usize, found: usize },
                /// The model was generated without this output.
                NotGenerated { output: &'static str },
            }

            impl core::fmt::Display for EvalError {
                fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                    match self {
                        EvalError::NonFinite { output, index } => write!(f, "{output}[{index}] is not finite (singular configuration or non-finite input)"),
                        EvalError::Singular { pivot } => write!(f, "T is singular at this state (zero pivot at step {pivot}): a toggle position?"),
                        EvalError::Dimension { argument, expected, found } => write!(f, "`{argument}` has length {found}, the model needs {expected}"),
                        EvalError::NotGenerated { output } => write!(f, "the model was generated without `{output}`"),
                    }
                }
            }

            impl core::error::Error for EvalError {}
        }),
    }
    items.extend(quote! {
        /// Hand the computed `values` out if every one is finite; on `Err`, `out` keeps what it held.
        #[inline]
        fn commit<const N: usize>(values: [#ty; N], out: &mut [#ty; N], output: &'static str) -> Result<(), EvalError> {
            check_finite(&values, output)?;
            *out = values;
            Ok(())
        }
    });
    // The runtime's helpers are `f64`'s (its `Model` is); an `f32` module keeps its own check.
    if let Some(rt) = rt.filter(|_| ty == "f64") {
        items.extend(quote! {
            use #rt::support::{check_finite, fixed, fixed_mut};
        });
    } else {
        items.extend(quote! {
        #[inline]
        fn check_finite(values: &[#ty], output: &'static str) -> Result<(), EvalError> {
            let mut index = 0;
            while index < values.len() {
                if !values[index].is_finite() {
                    return Err(EvalError::NonFinite { output, index });
                }
                index += 1;
            }
            Ok(())
        }
        });
    }

    items
}
