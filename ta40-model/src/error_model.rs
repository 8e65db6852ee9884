//! The `ErrorModel` trait: the generated error model, identification Jacobian and redundancy
//! elimination of a [`Robot`] (source §2.4–2.7, as docs/design.md states them).

use crate::{ErrorId, FixedMatrix, FixedVector, Measurement, Robot};
use nalgebra::{DMatrix, Isometry3};

/// Generated for every `#[derive(Robot)]`.
///
/// Errors: `T(q, ε) = B · E_0 · A_1 · E_1 ⋯ A_n · E_n · T_tool` (Eq. 2.4.3, re-indexed), six
/// errors per frame in the order (x, y, z, s, r, p), frame-major. With the attribute option
/// `relative_to_base` there is no `E_0` and the vector has 6n entries.
pub trait ErrorModel: Robot {
    /// Whether `E_0` (the base's location error) is part of the model.
    const BASE_ERRORS: bool;
    /// Length of the full error vector: 6(n+1), or 6n without `E_0`.
    const N_ERRORS: usize;
    /// The run-time target families' counts, proven at compile time (generated; `None` for a
    /// hand-written model).
    const TARGET_FAMILIES: Option<crate::TargetFamilies> = None;
    /// Full error vector `ε`.
    type Errors: FixedVector;
    /// `J_e`: 6 × [`Self::N_ERRORS`].
    type ErrorJacobian: FixedMatrix;
    /// Independent errors `ε*` for full-pose measurements.
    type PoseErrors: FixedVector;
    /// `G_e` for full-pose measurements: 6 × (number of kept errors).
    type PoseJacobian: FixedMatrix;
    /// Independent errors `ε*` for position-only measurements.
    type PositionErrors: FixedVector;
    /// `G_e` for position-only measurements: 3 × (number of kept errors).
    type PositionJacobian: FixedMatrix;

    /// The id of every entry of the full vector, in order.
    fn error_ids() -> &'static [ErrorId];
    /// The kept (independent) error ids for a measurement kind, in vector order.
    fn kept(kind: Measurement) -> &'static [ErrorId];
    /// Positions of [`Self::kept`] in the full vector.
    fn kept_indices(kind: Measurement) -> &'static [usize];

    /// Tool pose of the arm with errors `ε` (Eq. 2.4.3), exact rigid `E_i` (see
    /// [`crate::error_transform()`]).
    fn fk_with_errors(q: &Self::Joints, eps: &Self::Errors) -> Isometry3<f64>;
    /// `J_e(q)` at the nominal chain (Eq. 2.4.5): `ΔX ≈ J_e ε`, `ΔX = [Δp; δφ]` in the world frame.
    fn error_jacobian(q: &Self::Joints) -> Self::ErrorJacobian;
    /// `∂X/∂ε` on the chain that already includes `eps` (for iterative identification).
    fn error_jacobian_at(q: &Self::Joints, eps: &Self::Errors) -> Self::ErrorJacobian;

    /// `ε* = M ε` for full-pose measurements (Eq. 2.5.7–2.5.8, generalised).
    fn reduce_pose(eps: &Self::Errors) -> Self::PoseErrors;
    /// `ε* = M ε` for position-only measurements (adds §2.7's eliminations).
    fn reduce_position(eps: &Self::Errors) -> Self::PositionErrors;
    /// The full vector with `ε*` in the kept places and zeros elsewhere: the same end-effector
    /// error to first order (Eq. 2.5.6).
    fn expand_pose(eps: &Self::PoseErrors) -> Self::Errors;
    /// As [`Self::expand_pose`] for position-only `ε*`.
    fn expand_position(eps: &Self::PositionErrors) -> Self::Errors;

    /// `G_e(q)`: only the kept columns of `J_e`, computed directly (Eq. 2.5.6).
    fn independent_jacobian_pose(q: &Self::Joints) -> Self::PoseJacobian;
    /// `G_e(q)` for position-only measurements (top three rows).
    fn independent_jacobian_position(q: &Self::Joints) -> Self::PositionJacobian;
    /// `G_e` on the chain that includes `eps`.
    fn independent_jacobian_pose_at(q: &Self::Joints, eps: &Self::Errors) -> Self::PoseJacobian;
    /// `G_e` (position rows) on the chain that includes `eps`.
    fn independent_jacobian_position_at(
        q: &Self::Joints,
        eps: &Self::Errors,
    ) -> Self::PositionJacobian;

    /// Number of independent errors for a measurement kind.
    fn independent_count(kind: Measurement) -> usize {
        Self::kept(kind).len()
    }

    /// `G_e` for either kind as a dynamic matrix, on the chain that includes `eps`.
    fn independent_jacobian_dyn(
        kind: Measurement,
        q: &Self::Joints,
        eps: &Self::Errors,
    ) -> DMatrix<f64> {
        match kind {
            Measurement::Pose => Self::independent_jacobian_pose_at(q, eps).to_dmatrix(),
            Measurement::Position => Self::independent_jacobian_position_at(q, eps).to_dmatrix(),
        }
    }

    /// Full `ε` from independent errors given as a slice (length must be the kind's count).
    fn expand_dyn(kind: Measurement, eps_star: &[f64]) -> Option<Self::Errors> {
        match kind {
            Measurement::Pose => {
                Self::PoseErrors::from_slice(eps_star).map(|e| Self::expand_pose(&e))
            }
            Measurement::Position => {
                Self::PositionErrors::from_slice(eps_star).map(|e| Self::expand_position(&e))
            }
        }
    }

    /// `ε*` of either kind as a vector.
    fn reduce_dyn(kind: Measurement, eps: &Self::Errors) -> Vec<f64> {
        match kind {
            Measurement::Pose => Self::reduce_pose(eps).as_ref().to_vec(),
            Measurement::Position => Self::reduce_position(eps).as_ref().to_vec(),
        }
    }
}
