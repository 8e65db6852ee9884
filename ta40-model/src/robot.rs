//! The `Robot` trait: what `#[derive(Robot)]` generates, and what calibration and IK are
//! generic over.

use crate::{DescriptionKind, DhRow, FixedVector, JointSpec, UrdfFrame};
use nalgebra::Isometry3;

/// A serial arm compiled from a description: `T(q) = B · A_1(q_1) ⋯ A_n(q_n) · T_tool`.
///
/// Implemented by `#[derive(Robot)]`; every method is straight-line generated code.
pub trait Robot: 'static {
    /// The robot's name from its description.
    const NAME: &'static str;
    /// Number of moving joints n.
    const DOF: usize;
    /// Whether the description is a URDF or a DH table.
    const DESCRIPTION_KIND: DescriptionKind;
    /// The description file as the attribute names it.
    const DESCRIPTION_FILE: &'static str;
    /// The description's text, embedded at compile time.
    const DESCRIPTION: &'static str;
    /// Joint values `[f64; n]` (rad for revolute, m for prismatic), in chain order.
    type Joints: FixedVector;
    /// World poses of DH frames 0…n, `[Isometry3<f64>; n + 1]`.
    type Frames: AsRef<[Isometry3<f64>]> + Copy + core::fmt::Debug;

    /// Names, kinds and limits of the joints, base to tip.
    fn joints() -> &'static [JointSpec];
    /// The standard DH table, one row per joint.
    fn dh() -> &'static [DhRow];
    /// Base transform `B`: world → DH frame 0.
    fn base() -> Isometry3<f64>;
    /// Tool transform `T_tool`: DH frame n → tool.
    fn tool() -> Isometry3<f64>;
    /// DH frames in the source URDF, k = 0…n (empty for a DH table).
    fn urdf_frames() -> &'static [UrdfFrame];
    /// Tool pose in the world (Eq. 2.3.1 with B and T_tool).
    fn fk(q: &Self::Joints) -> Isometry3<f64>;
    /// World poses of all DH frames 0…n (frame 0 = B).
    fn frames(q: &Self::Joints) -> Self::Frames;
}
