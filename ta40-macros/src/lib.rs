//! `#[derive(Robot)]` — compiles a robot description into straight-line kinematics.
//!
//! ```ignore
//! #[derive(ta40_model::Robot)]
//! #[robot(urdf = "urdf/ta40.urdf", base = "base_link", tip = "tool0")]
//! pub struct Ta40;
//! ```
//! Paths are relative to the invoking crate's `Cargo.toml`. See `ta40-codegen` for the stages.

#![warn(missing_docs)]

use proc_macro::TokenStream;

/// Compiles the description named by `#[robot(...)]` into the `Robot`, `ErrorModel` and
/// `AnalyticIk` impls of the struct (see `ta40-codegen`).
#[proc_macro_derive(Robot, attributes(robot))]
pub fn derive_robot(input: TokenStream) -> TokenStream {
    ta40_codegen::derive_robot(input.into())
        .unwrap_or_else(syn::Error::into_compile_error)
        .into()
}
