//! Joint and DH-row types of the generated code (the joint kind itself is `ta40_core`'s).

use crate::JointKind;

/// A joint as the description names it, with its limits (rad or m; `None` = continuous).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSpec {
    /// The joint name in the description.
    pub name: &'static str,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Limits `(lower, upper)` in rad or m; `None` for a continuous joint.
    pub limits: Option<(f64, f64)>,
}

impl JointSpec {
    /// True when `q` is inside the limits (always for a continuous joint).
    pub fn within_limits(&self, q: f64) -> bool {
        self.limits.is_none_or(|(lo, hi)| q >= lo && q <= hi)
    }

    /// The range configurations are drawn from: the limits, or the kind's default
    /// ([`crate::CONTINUOUS_REVOLUTE_RANGE`]) for a joint without them.
    pub fn sample_range(&self) -> (f64, f64) {
        self.kind.sample_range(self.limits)
    }
}

/// Where a DH row's joint value comes from: `q_row = multiplier·q[joint] + offset`. An
/// independent row has multiplier 1, offset 0 and `coupled == false`; a coupled row is a URDF
/// `<mimic>` joint (a parallel gripper's second finger, a coupled wrist), which moves with its
/// leader and is not one of the arm's `DOF` joint values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RowJoint {
    /// The row's joint name in the description.
    pub name: &'static str,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Index into q of the independent joint (the row's own, or its leader's).
    pub joint: usize,
    /// m (1 for an independent row).
    pub multiplier: f64,
    /// o (0 for an independent row; rad or m, the row's unit).
    pub offset: f64,
    /// Whether the row follows another joint (`<mimic>`).
    pub coupled: bool,
}

impl RowJoint {
    /// The row's value at the independent joint values `q`.
    #[inline]
    pub fn value(&self, q: &[f64]) -> f64 {
        self.multiplier * q[self.joint] + self.offset
    }
}

/// One value per DH row from the independent joint values `q` (`rows` = `R::row_joints()`).
pub fn row_values(rows: &[RowJoint], q: &[f64]) -> Vec<f64> {
    rows.iter().map(|r| r.value(q)).collect()
}

pub use ta40_core::DhRow;

/// Where DH frame k sits in the URDF the model was compiled from (empty for DH tables):
/// what an exporter needs to write a calibrated URDF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrdfFrame {
    /// The link that carries DH frame k: the base link for k = 0, else the link moving joint k
    /// moves (its URDF child, or its URDF parent where the chain runs up the tree).
    pub link: &'static str,
    /// The chain joint (moving or fixed) that leaves this link towards the tip; `None` at the tip.
    pub outgoing_joint: Option<&'static str>,
    /// Whether [`UrdfFrame::outgoing_joint`] is traversed up the URDF tree (from its child link
    /// to its parent link: the chain runs from a base below it, e.g. a humanoid's sole).
    pub outgoing_up: bool,
    /// The link's frame expressed in DH frame k (`G_k`, constant).
    pub link_in_dh: nalgebra::Isometry3<f64>,
}

/// The kind of description a model was compiled from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DescriptionKind {
    /// A URDF.
    Urdf,
    /// A DH table in YAML.
    DhYaml,
}
