//! The `#[robot(...)]` attribute: which description to compile, and options.

use syn::{spanned::Spanned, DeriveInput, LitStr};

/// What the attribute asks for.
#[derive(Debug, Clone)]
pub struct RobotAttr {
    /// The description to compile.
    pub source: Source,
    /// `relative_to_base`: calibrate relative to the arm's own base (drop E_0; 6n errors).
    pub relative_to_base: bool,
    /// The description path's span, where errors about the description are reported.
    pub span: proc_macro2::Span,
}

/// Where the description is.
#[derive(Debug, Clone)]
pub enum Source {
    /// A URDF and the chain selected in it.
    Urdf {
        /// Path relative to the crate's `Cargo.toml`.
        path: String,
        /// The base link (default: the root).
        base: Option<String>,
        /// The tip link (default: the unique leaf).
        tip: Option<String>,
    },
    /// A DH table in YAML.
    Dh {
        /// Path relative to the crate's `Cargo.toml`.
        path: String,
    },
}

impl Source {
    /// The path as the attribute writes it.
    pub fn path(&self) -> &str {
        match self {
            Source::Urdf { path, .. } | Source::Dh { path } => path,
        }
    }
}

const USAGE: &str = "expected #[robot(urdf = \"path.urdf\", base = \"link\", tip = \"link\")] or #[robot(dh = \"path.dh.yaml\")], optionally with `relative_to_base`";

/// Reads `#[robot(...)]` from the derive input, rejecting anything but a unit struct.
pub fn parse_attr(input: &DeriveInput) -> syn::Result<RobotAttr> {
    match &input.data {
        syn::Data::Struct(s) if matches!(s.fields, syn::Fields::Unit) => {}
        _ => {
            return Err(syn::Error::new(
                input.ident.span(),
                "#[derive(Robot)] goes on a unit struct, e.g. `pub struct Ta40;`",
            ))
        }
    }
    if !input.generics.params.is_empty() {
        return Err(syn::Error::new(
            input.generics.span(),
            "#[derive(Robot)] does not take generic parameters",
        ));
    }
    let mut attrs = input.attrs.iter().filter(|a| a.path().is_ident("robot"));
    let attr = attrs.next().ok_or_else(|| {
        syn::Error::new(
            input.ident.span(),
            format!("missing #[robot(...)]: {USAGE}"),
        )
    })?;
    if let Some(extra) = attrs.next() {
        return Err(syn::Error::new(
            extra.span(),
            "only one #[robot(...)] attribute is allowed",
        ));
    }

    let (mut urdf, mut dh, mut base, mut tip) = (None, None, None, None);
    let mut relative_to_base = false;
    attr.parse_nested_meta(|meta| {
        let slot = if meta.path.is_ident("urdf") {
            &mut urdf
        } else if meta.path.is_ident("dh") {
            &mut dh
        } else if meta.path.is_ident("base") {
            &mut base
        } else if meta.path.is_ident("tip") {
            &mut tip
        } else if meta.path.is_ident("relative_to_base") {
            relative_to_base = true;
            return Ok(());
        } else {
            return Err(meta.error(format!("unknown option: {USAGE}")));
        };
        if slot.is_some() {
            return Err(meta.error("this option is given twice"));
        }
        let s: LitStr = meta.value()?.parse()?;
        *slot = Some(s);
        Ok(())
    })?;

    // Description errors point at the path literal (on stable, a whole attribute's span is only
    // its `#`).
    let span = urdf
        .as_ref()
        .or(dh.as_ref())
        .map_or_else(|| attr.span(), LitStr::span);
    let source = match (urdf, dh) {
        (Some(u), None) => Source::Urdf {
            path: u.value(),
            base: base.map(|b| b.value()),
            tip: tip.map(|t| t.value()),
        },
        (None, Some(d)) => {
            if let Some(b) = base.or(tip) {
                return Err(syn::Error::new(
                    b.span(),
                    "`base` and `tip` select a chain in a URDF; a DH table is already a chain",
                ));
            }
            Source::Dh { path: d.value() }
        }
        (Some(_), Some(d)) => {
            return Err(syn::Error::new(
                d.span(),
                "give either `urdf` or `dh`, not both",
            ))
        }
        (None, None) => return Err(syn::Error::new(span, USAGE)),
    };
    Ok(RobotAttr {
        source,
        relative_to_base,
        span,
    })
}
