//! The run-time target families, proven like the compiled kinds: the numerical rank
//! of the stacked position rows of targets at given offsets on the tool, with their offsets as
//! unknowns, over the proof's configurations of the nominal chain.
//!
//! A target at offset `r` (tool frame) is at `x = p + R·r`; its rows are `L·J_e` with
//! `L = [I | −[R·r]×]` (the error Jacobian's rows are the tool's `Δp, δφ`, world frame) and its
//! offset's columns are `R`. Offsets of the families, with `ℓ` the characteristic length: on
//! the last joint's axis `ℓ/10` from the point of the axis nearest the tool point; off the axis
//! that point moved `ℓ/10` along a fixed generic direction; three targets at three generic
//! offsets of size `ℓ/10`. Columns are scaled like the proof's (rotations in units of ℓ, unit
//! norm) and the rank uses the proof's relative tolerance.

use super::rank::{normalise_columns, rank_of};
use super::{characteristic_length, error_jacobian, proof_configs, ErrorSpace};
use crate::dh::DhModel;
use nalgebra::{DMatrix, Matrix3, Vector3};
use ta40_core::{ErrorComponent, TargetFamilies};

/// The three families' counts for `model`.
pub fn target_families(model: &DhModel, relative_to_base: bool) -> TargetFamilies {
    let len = characteristic_length(model);
    let (point, axis) = last_axis(model);
    let generic = [
        Vector3::new(0.62, -0.37, 0.69),
        Vector3::new(-0.41, 0.83, 0.38),
        Vector3::new(0.29, 0.45, -0.84),
    ]
    .map(|d| d.normalize() * len / 10.0);
    let on = point + axis * len / 10.0;
    let off = point + generic[0];
    let three = [point + generic[0], point + generic[1], point + generic[2]];
    TargetFamilies {
        on_last_axis: rank(model, relative_to_base, &[on], len),
        off_axis: rank(model, relative_to_base, &[off], len),
        three: rank(model, relative_to_base, &three, len),
    }
}

/// The last joint's axis in the tool frame (it is fixed there: the joint turns the tool about
/// it): the axis point nearest the tool point, and its unit direction.
fn last_axis(model: &DhModel) -> (Vector3<f64>, Vector3<f64>) {
    let q = model.sample_q(0);
    let frames = model.frames(&q);
    let tool = model.fk(&q);
    let inv = tool.inverse();
    // Frame n−1: the last row's axis is its z.
    let before = frames[frames.len().saturating_sub(2)];
    let origin = inv
        .transform_point(&before.translation.vector.into())
        .coords;
    let dir = inv.rotation * (before.rotation * Vector3::z());
    // The point of the line nearest the tool frame's origin.
    (origin - dir * origin.dot(&dir), dir)
}

/// Rank of the stacked rows of targets at `offsets` with their offsets' columns.
fn rank(model: &DhModel, relative_to_base: bool, offsets: &[Vector3<f64>], len: f64) -> usize {
    let space = ErrorSpace::of(model, relative_to_base);
    let existing = space.existing();
    let cols = existing.len() + 3 * offsets.len();
    let rows_per = 3 * offsets.len();
    let configs = proof_configs(cols, rows_per);
    let mut a = DMatrix::zeros(rows_per * configs, cols);
    for k in 0..configs {
        let q = model.sample_q(k as u64);
        let j = error_jacobian(model, &q, None);
        let rot = model.fk(&q).rotation.to_rotation_matrix().into_inner();
        for (t, r) in offsets.iter().enumerate() {
            let w = rot * r;
            let skew = Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0);
            // L·J_e = J_p − [R·r]×·J_φ.
            let rows = j.rows(0, 3) - skew * j.rows(3, 3);
            let at = rows_per * k + 3 * t;
            for (c, &i) in existing.iter().enumerate() {
                let scale = if ErrorComponent::of(i).is_rotation() {
                    1.0 / len
                } else {
                    1.0
                };
                for d in 0..3 {
                    a[(at + d, c)] = rows[(d, i)] * scale;
                }
            }
            let off = existing.len() + 3 * t;
            a.view_mut((at, off), (3, 3)).copy_from(&rot);
        }
    }
    normalise_columns(&mut a);
    let r = if a.nrows() > a.ncols() { a.qr().r() } else { a };
    rank_of(&r.singular_values()).0
}
