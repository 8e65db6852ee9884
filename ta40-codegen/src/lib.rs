//! The ta40 model compiler, as a library so that its stages can be tested and reused:
//! `attr` (the attribute) → `load` (parse a URDF or DH YAML into a [`chain::Chain`] and convert
//! it to a [`dh::DhModel`]) → `validate` (redundancy elimination and its numerical proof) →
//! `expand` (straight-line Rust tokens).
//!
//! `ta40-macros` is a thin proc-macro wrapper around [`derive_robot`].

pub mod analysis;
pub mod attr;
pub mod chain;
pub mod convert;
pub mod dh;
pub mod error;
pub mod expand;
pub mod ik;
pub mod load;
pub mod parse;
pub mod validate;

use proc_macro2::TokenStream;

/// `#[derive(Robot)]`: attribute → description → tokens; every failure is a `syn::Error`
/// at the attribute's span.
///
/// With `TA40_EXPANSION_TIMING` set in the environment, the expansion time is printed to stderr
/// (how the README's figure is measured inside a real build).
pub fn derive_robot(input: TokenStream) -> syn::Result<TokenStream> {
    let start = std::time::Instant::now();
    let out = derive_robot_inner(input);
    if std::env::var_os("TA40_EXPANSION_TIMING").is_some() {
        if let Ok(ts) = &out {
            eprintln!(
                "ta40: #[derive(Robot)] expanded in {:.1} ms ({} bytes of tokens)",
                start.elapsed().as_secs_f64() * 1e3,
                ts.to_string().len()
            );
        }
    }
    out
}

fn derive_robot_inner(input: TokenStream) -> syn::Result<TokenStream> {
    let input: syn::DeriveInput = syn::parse2(input)?;
    let attr = attr::parse_attr(&input)?;
    let describe = |e: error::DescError| syn::Error::new(attr.span, e.to_string());
    let dir = load::manifest_dir().map_err(describe)?;
    let loaded = load::load(&attr.source, &dir).map_err(describe)?;
    let proven = validate::validate(attr.source.path(), &loaded.model, attr.relative_to_base)
        .map_err(describe)?;
    Ok(expand::expand_robot(&input.ident, &attr, &loaded, &proven))
}
