//! The ta40 model compiler, as a library so that its stages can be tested and reused:
//! `attr` (the attribute) → `load` (parse a URDF or DH YAML into a [`chain::Chain`] and convert
//! it to a [`dh::DhModel`]) → `prove` (redundancy elimination and its numerical proof) →
//! `expand` (straight-line Rust tokens); [`check`] runs the first stages alone (what
//! `ta40-calib new` prints).
//!
//! `ta40-macros` is a thin proc-macro wrapper around [`derive_robot`].

#![warn(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod analysis;
pub mod attr;
pub mod chain;
pub mod check;
pub mod convert;
pub mod dh;
pub mod error;
pub mod expand;
pub mod fallback;
pub mod ik;
pub mod literal;
pub mod load;
pub mod parse;
pub mod prove;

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
    let ident = &input.ident;
    // From here on a failure is reported once, with placeholder items (see `fallback`).
    let attr = match attr::parse_attr(&input) {
        Ok(a) => a,
        // Items for a generic struct would add their own errors: the message alone then.
        Err(e) if !input.generics.params.is_empty() => return Err(e),
        Err(e) => return Ok(fallback::with_fallback(ident, e, None, None, None)),
    };
    let describe = |e: error::DescError| syn::Error::new(attr.span, e.to_string());
    let fail = |e: error::DescError, dof: Option<usize>, file: Option<std::path::PathBuf>| {
        fallback::with_fallback(ident, describe(e), Some(&attr), dof, file)
    };
    let dir = match load::manifest_dir() {
        Ok(d) => d,
        Err(e) => return Ok(fail(e, None, None)),
    };
    let file = Some(dir.join(attr.source.path())).filter(|p| p.is_file());
    let loaded = match load::load(&attr.source, &dir) {
        Ok(l) => l,
        Err(e) => return Ok(fail(e, None, file)),
    };
    match prove::prove(attr.source.path(), &loaded.model, attr.relative_to_base) {
        Ok(proven) => Ok(expand::expand_robot(ident, &attr, &loaded, &proven)),
        Err(e) => Ok(fail(e, Some(loaded.model.dof()), file)),
    }
}
