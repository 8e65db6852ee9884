//! The `Robot` trait: what `#[derive(Robot)]` generates, and what calibration and IK are
//! generic over.

use crate::{DescriptionKind, DhRow, FixedVector, JointSpec, RowJoint, UrdfFrame};
use nalgebra::Isometry3;

/// A serial arm compiled from a description: `T(q) = B · A_1(q_1) ⋯ A_n(q_n) · T_tool`.
///
/// Implemented by `#[derive(Robot)]`; every method is straight-line generated code.
///
/// `q` holds the `DOF` independent joints. A URDF with coupled (`<mimic>`) joints on the chain
/// has more DH rows than that (`DH_ROWS`): each row's value is `RowJoint::value(q)`
/// ([`Robot::row_joints`]), and the frames, the DH table and the errors are per row. Code that
/// walks the table indexes it by row, q by [`RowJoint::joint`].
pub trait Robot: 'static {
    /// The robot's name from its description.
    const NAME: &'static str;
    /// Number of independent joints: the length of q.
    const DOF: usize;
    /// Number of DH rows n (the chain's moving joints, coupled ones included); `DOF` without
    /// `<mimic>` joints on the chain.
    const DH_ROWS: usize;
    /// Whether the description is a URDF or a DH table.
    const DESCRIPTION_KIND: DescriptionKind;
    /// The description file as the attribute names it.
    const DESCRIPTION_FILE: &'static str;
    /// The description's text, embedded at compile time.
    const DESCRIPTION: &'static str;
    /// Joint values `[f64; DOF]` (rad for revolute, m for prismatic), in chain order.
    type Joints: FixedVector;
    /// World poses of DH frames 0…n, `[Isometry3<f64>; DH_ROWS + 1]`.
    type Frames: AsRef<[Isometry3<f64>]> + Copy + core::fmt::Debug;

    /// Names, kinds and limits of the independent joints, base to tip (q order, `DOF` entries).
    fn joints() -> &'static [JointSpec];
    /// The standard DH table, one row per moving joint of the chain (`DH_ROWS` rows).
    fn dh() -> &'static [DhRow];
    /// For each DH row, the joint value it takes (`DH_ROWS` entries).
    fn row_joints() -> &'static [RowJoint];
    /// Base transform `B`: world → DH frame 0.
    fn base() -> Isometry3<f64>;
    /// Tool transform `T_tool`: DH frame n → tool.
    fn tool() -> Isometry3<f64>;
    /// DH frames in the source URDF, k = 0…n (empty for a DH table).
    fn urdf_frames() -> &'static [UrdfFrame];
    /// Tool pose in the world (Eq. 2.3.1 with B and T_tool).
    fn fk(q: &Self::Joints) -> Isometry3<f64>;
    /// The same tool pose as the homogeneous matrix `[R p; 0 1]` (no quaternion conversion).
    fn fk_matrix(q: &Self::Joints) -> nalgebra::Matrix4<f64>;
    /// World poses of all DH frames 0…n (frame 0 = B).
    fn frames(q: &Self::Joints) -> Self::Frames;
}
