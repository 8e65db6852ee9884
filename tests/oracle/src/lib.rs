//! Independent oracles for ta40's tests, shared by the model compiler's tests and the
//! cross-crate tests.
//!
//! - [`urdf::UrdfOracle`]: a URDF's own chain between any two links (up and down the tree),
//!   read with urdf-rs and multiplied out joint by joint; with a complete error
//!   parametrisation of that chain and its numerical rank.
//! - [`mat`]: the elementary homogeneous matrices, literal 4×4 entries.
//!
//! Nothing here uses ta40-codegen (no chain IR, no fixed-joint merging, no DH conversion).

pub mod mat;
pub mod rank;
pub mod urdf;

/// Joint kind as an oracle reads it from the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OracleKind {
    Revolute,
    Prismatic,
}

impl OracleKind {
    /// Whether the compiled model's kind is this one.
    pub fn matches(self, k: ta40_core::JointKind) -> bool {
        matches!(
            (self, k),
            (OracleKind::Revolute, ta40_core::JointKind::Revolute)
                | (OracleKind::Prismatic, ta40_core::JointKind::Prismatic)
        )
    }
}

/// A moving joint as the file describes it: name, kind, limits (rad or m; `None` = none given).
#[derive(Debug, Clone, PartialEq)]
pub struct OracleJoint {
    pub name: String,
    pub kind: OracleKind,
    pub limits: Option<(f64, f64)>,
}
