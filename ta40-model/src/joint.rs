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

/// One row of the standard DH table, `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)·K_i` (Eq. 2.3.2).
/// `theta` and `d` are the constant parts θ⁰ and d⁰; `K_i` ([`DhRow::post`]) is the identity
/// except after the first joint of a nearly parallel pair of URDF axes, which the compiler takes
/// as exactly parallel and keeps exact with the constant residual `K_i` (docs/descriptions.md, "Nearly
/// parallel axes").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// θ⁰ (rad): θ = q + θ⁰ for a revolute joint, the constant θ for a prismatic one.
    pub theta: f64,
    /// d⁰ (m): d = q + d⁰ for a prismatic joint, the constant d for a revolute one.
    pub d: f64,
    /// a (m), along x_i.
    pub a: f64,
    /// α (rad), about x_i.
    pub alpha: f64,
    /// `K_i`: the constant rigid transform after `Rx(α_i)`; `None` = identity (every row of a
    /// DH table, and of a URDF without nearly parallel axes).
    pub post: Option<nalgebra::Isometry3<f64>>,
}

impl DhRow {
    /// `(θ_i, d_i)` at joint value `q`.
    pub fn theta_d(&self, q: f64) -> (f64, f64) {
        self.kind.split(self.theta, self.d, q)
    }

    /// `A_i(q)` as a homogeneous matrix (Eq. 2.3.3 with its rows corrected: see the errata in docs/design.md), times
    /// `K_i` when the row has one.
    pub fn matrix(&self, q: f64) -> nalgebra::Matrix4<f64> {
        let (theta, d) = self.theta_d(q);
        let a = crate::spatial::dh_matrix(theta, d, self.a, self.alpha);
        match &self.post {
            Some(k) => a * k.to_homogeneous(),
            None => a,
        }
    }
}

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
