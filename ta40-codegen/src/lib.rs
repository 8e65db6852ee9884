//! The ta40 model compiler, as a library so that its stages can be tested and reused:
//! `attr` (the attribute) → `load` (parse a URDF or DH YAML into a [`chain::Chain`] and convert
//! it to a [`dh::DhModel`]) → `expand` (straight-line Rust tokens).
//!
//! `ta40-macros` is a thin proc-macro wrapper around [`derive_robot`].

pub mod analysis;
pub mod attr;
pub mod chain;
pub mod convert;
pub mod dh;
pub mod error;
pub mod expand;
pub mod load;
pub mod parse;

use proc_macro2::TokenStream;

/// `#[derive(Robot)]`: attribute → description → tokens; every failure is a `syn::Error`
/// at the attribute's span.
pub fn derive_robot(input: TokenStream) -> syn::Result<TokenStream> {
    let input: syn::DeriveInput = syn::parse2(input)?;
    let attr = attr::parse_attr(&input)?;
    let describe = |e: error::DescError| syn::Error::new(attr.span, e.to_string());
    let dir = load::manifest_dir().map_err(describe)?;
    let loaded = load::load(&attr.source, &dir).map_err(describe)?;
    Ok(expand::expand_robot(&input.ident, &attr, &loaded))
}
