//! `#[derive(Robot)]` — compiles a robot description into straight-line kinematics.
//!
//! ```ignore
//! #[derive(ta40_model::Robot)]
//! #[robot(urdf = "urdf/ta40.urdf", base = "base_link", tip = "tool0")]
//! pub struct Ta40;
//! ```
//! Paths are relative to the invoking crate's `Cargo.toml`. See `ta40-codegen` for the stages.
//!
//! # What the derive adds
//!
//! Trait impls: `ta40_model::Robot`, `ta40_model::ErrorModel` and `ta40_model::AnalyticIk` for
//! the struct. Inherent items on the struct (so that they are `const` and callable without the
//! traits in scope); a user's `impl` of the same struct must not define these names:
//!
//! - description: `NAME`, `DOF`, `DH_ROWS`, `DESCRIPTION_FILE`, `DESCRIPTION` (the file's text),
//!   `URDF_FRAMES`, `JOINTS`, `ROW_JOINTS`, `DH`, `BASE`, `TOOL`;
//! - kinematics: `fk`, `fk_matrix`, `frames`;
//! - error model: `BASE_ERRORS`, `N_ERRORS`, `ERROR_IDS`, `POSE_KEPT`, `POSE_KEPT_INDICES`,
//!   `POSITION_KEPT`, `POSITION_KEPT_INDICES`, `fk_with_errors`, `error_jacobian`,
//!   `error_jacobian_at`, `independent_jacobian_pose`, `independent_jacobian_pose_at`,
//!   `independent_jacobian_position`, `independent_jacobian_position_at`, `reduce_pose`,
//!   `reduce_position`, `expand_pose`, `expand_position`;
//! - inverse kinematics: `IK_FAMILY`, `IK_FAMILY_REASON`, `HAS_ANALYTIC_IK`, and for an arm with
//!   a closed-form family `IK_PARAMS` and `ik_all`.
//!
//! Nothing else is named in the user's module: the emitted functions' parameters and locals are
//! all `__`-prefixed, so a user's lowercase constants in scope (`const c1`, `static out`) cannot
//! turn them into patterns or values of their own (a compile-and-run case proves it for every
//! emitter), and the description is embedded with `::core::include_str!`.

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
