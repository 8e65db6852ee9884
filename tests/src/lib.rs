//! Cross-crate tests of ta40: derived models for every description in `urdf/`, independent
//! oracles, and helpers shared by the integration tests (`tests/`), the compile-fail suite
//! (`compile_fail/ui/`, run by the `ta40-compile-fail` crate) and the benchmarks (`benches/`).
//!
//! The models need `ta40-model` alone (`#[derive(ta40_model::Robot)]`), as a user crate that
//! swaps the description would write them; see [`models`].

pub mod compare;
pub mod models;
pub mod oracle;
pub mod sample;

pub use models::{
    Description, FixedContinuous, GripperTree, MimicGripper, Model, Puma560, Puma560OffsetTool,
    Puma560Tool, Scara, SkewTilted, Stanford, Ta40Dh, Ta40Urdf, Ur5, NAMES,
};

/// Tolerance of the FK identities: metres.
pub const TOL_M: f64 = 1e-12;
/// Tolerance of the FK identities: radians.
pub const TOL_RAD: f64 = 1e-12;
