//! Runtime vocabulary of ta40 and the generated TA-40 model.
//!
//! A robot description (URDF or DH table in YAML) becomes a typed model with
//! `#[derive(Robot)]`; the generated code names only `::ta40_model` items, so a user crate needs
//! this crate alone:
//!
//! ```
//! use ta40_model::{Robot, Ta40};
//! let q = [0.0; 6];
//! let pose = Ta40::fk(&q);
//! // At q = 0 the flange of the TA-40 (assumed geometry) is at (0.990, 0, 1.075) m.
//! assert!((pose.translation.vector - ta40_model::nalgebra::Vector3::new(0.99, 0.0, 1.075)).norm() < 1e-12);
//! assert_eq!(<Ta40 as Robot>::DOF, 6);
//! ```
#![warn(missing_docs)]
// Every unsafe operation in its own block, in the generated code (the derive on `Ta40`) too.
#![deny(unsafe_op_in_unsafe_fn)]
extern crate self as ta40_model;

pub use nalgebra;
pub use ta40_macros::Robot;

mod error_model;
mod fixed;
pub mod ik;
mod joint;
mod pose;
mod robot;
mod sincos;
pub mod spatial;

pub use error_model::ErrorModel;
pub use fixed::{FixedMatrix, FixedVector};
pub use joint::{row_values, DescriptionKind, DhRow, JointSpec, RowJoint, UrdfFrame};
pub use robot::Robot;
/// The vocabulary shared with the model compiler (defined once, in `ta40-core`).
pub use ta40_core::{
    error_transform, joint::CONTINUOUS_REVOLUTE_RANGE, joint::UNLIMITED_PRISMATIC_RANGE,
    left_jacobian, ErrorComponent, ErrorId, JointKind, Measurement, SplitMix64, TargetFamilies,
    TargetFamily,
};

/// What only the generated code uses: not part of the public API (no stability promise).
#[doc(hidden)]
pub mod __private {
    pub use crate::ik::pieper::solve as pieper_solve;
    pub use crate::ik::reversed::solve as reversed_pieper_solve;
    pub use crate::ik::reversed::solve_search1d as search1d_reversed_solve;
    pub use crate::ik::search1d::solve as search1d_solve;
    pub use crate::ik::three_parallel::solve as three_parallel_solve;
    pub use crate::ik::three_parallel::solve_relaxed as three_parallel_solve_relaxed;
    pub use crate::pose::{pose_from_columns, sin_cos};
    #[cfg(target_arch = "x86_64")]
    pub use crate::sincos::{has_avx2_fma, load_scalars, sin_cos_array_fma};
    pub use ta40_core::exp_and_left_jacobian;
    pub use ta40_core::ik_family::{Search1dParams, ThreeParallelParams};
    pub use ta40_core::pieper::{PieperCase, PieperParams, Rigid};
}

/// The TA-40 with the **assumed** nominal geometry of docs/design.md (the manufacturer's table is
/// not available), generated from `urdf/ta40.urdf`.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(urdf = "../urdf/ta40.urdf", base = "base_link", tip = "tool0")]
pub struct Ta40;
