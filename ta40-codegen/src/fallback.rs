//! What a failed derive emits besides its error: the items of a placeholder model, so that the
//! user's code that names the struct (`Arm::fk`, `cli::run::<Arm>()`, `R: ErrorModel` bounds)
//! still type-checks and the build reports the description's error once, not followed by a
//! cascade of "no function `fk`" and "trait `Robot` is not implemented" errors (the approach of
//! `thiserror`'s fallback impls). The placeholder is never run: the build fails.

use crate::analysis::{eliminate, Measurement};
use crate::attr::{RobotAttr, Source};
use crate::dh::{DhJoint, DhModel, JointKind};
use crate::load::Loaded;
use crate::prove::Proven;
use nalgebra::Isometry3;
use proc_macro2::{Span, TokenStream};
use std::path::PathBuf;

/// Joints of the placeholder when the description could not be read far enough to count them.
pub const UNKNOWN_DOF: usize = 6;

/// The error as `compile_error!` plus the placeholder's items for `ident`.
///
/// `dof`: the description's joint count when it was parsed (a failed proof), `None` otherwise;
/// `attr`: the attribute when it parsed; `file`: the description file when it exists, so that
/// the placeholder still `include_str!`s it and cargo rebuilds when the user fixes it.
pub fn with_fallback(
    ident: &syn::Ident,
    error: syn::Error,
    attr: Option<&RobotAttr>,
    dof: Option<usize>,
    file: Option<PathBuf>,
) -> TokenStream {
    let mut out = error.into_compile_error();
    let n = dof.unwrap_or(UNKNOWN_DOF).max(1);
    let model = placeholder(n);
    let relative_to_base = attr.is_some_and(|a| a.relative_to_base);
    let attr = attr.cloned().unwrap_or_else(|| RobotAttr {
        source: Source::Dh {
            path: String::new(),
        },
        relative_to_base,
        span: Span::call_site(),
    });
    let proven = Proven {
        pose: eliminate(&model, Measurement::Pose, relative_to_base),
        position: eliminate(&model, Measurement::Position, relative_to_base),
        // Never used: the build already failed with `error`.
        targets: ta40_core::TargetFamilies {
            on_last_axis: 0,
            off_axis: 0,
            three: 0,
        },
    };
    let loaded = Loaded {
        model,
        chain: None,
        abs_path: file.unwrap_or_default(),
        snapped: Vec::new(),
    };
    out.extend(crate::expand::expand_robot(ident, &attr, &loaded, &proven));
    out
}

/// An n-joint revolute chain with alternating twists (no special geometry).
fn placeholder(n: usize) -> DhModel {
    let joints = (0..n)
        .map(|i| DhJoint {
            name: format!("placeholder_{}", i + 1),
            kind: JointKind::Revolute,
            theta: 0.0,
            d: 0.1,
            a: 0.1,
            alpha: if i % 2 == 0 { 1.0 } else { -1.0 },
            limits: None,
            post: None,
            mimic: None,
        })
        .collect();
    DhModel {
        name: "placeholder".into(),
        joints,
        base: Isometry3::identity(),
        tool: Isometry3::identity(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fallback_carries_the_error_and_the_items() {
        let ident = syn::Ident::new("Arm", Span::call_site());
        let err = syn::Error::new(Span::call_site(), "the description is broken");
        let ts = with_fallback(&ident, err, None, Some(7), None).to_string();
        assert!(ts.contains("compile_error"), "{ts}");
        assert!(ts.contains("the description is broken"));
        assert!(ts.contains("impl :: ta40_model :: Robot for Arm"), "{ts}");
        assert!(ts.contains("impl :: ta40_model :: ErrorModel for Arm"));
        // Seven joints: `[f64; 7usize]` joint arrays.
        assert!(ts.contains("[f64 ; 7usize]"), "{ts}");
        // No file: nothing is included.
        assert!(!ts.contains("include_str"));
    }
}
