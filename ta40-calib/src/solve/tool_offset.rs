//! Whether an unknown tool offset explains a misfit of the nominal model: the measured point
//! may be a marker or reflector elsewhere on the tool than the compiled tool point.
//!
//! The check refits the nominal model with the point free: `p_i ≈ G·T(q_i)·r`, the offset `r`
//! in the tool frame and, for registered data, a rigid `G` (the registration made with the
//! wrong point is off too). Without `G`, `r` is the mean of `R_iᵀ(p_i − t_i)` (the normal
//! matrix `Σ R_iᵀR_i` is `n·I`); with it, that `r` and the Kabsch fit of the points `T(q_i)·r`
//! ([`crate::register::fit_rigid`]) start a Gauss–Newton refit of both.

use crate::register::fit_rigid;
use nalgebra::{Isometry3, Point3, Vector3};

/// Most Gauss–Newton steps of the registered refit (it converges in a few from the start).
const ROUNDS: usize = 30;

/// `T_i·r` for every pose.
fn points_at(poses: &[Isometry3<f64>], r: &Vector3<f64>) -> Vec<Vector3<f64>> {
    poses
        .iter()
        .map(|t| (t * Point3::from(*r)).coords)
        .collect()
}

/// One Gauss–Newton step of `p_i ≈ G·T_i·r` in `(δr, δt, δφ)`, `G` perturbed on the left
/// (`x ↦ x + δt + δφ × x`); solved by SVD of the 9 × 9 normal equations.
fn gauss_newton_step(
    poses: &[Isometry3<f64>],
    measured: &[Vector3<f64>],
    g: &Isometry3<f64>,
    r: &Vector3<f64>,
) -> Option<nalgebra::SVector<f64, 9>> {
    let mut n = nalgebra::SMatrix::<f64, 9, 9>::zeros();
    let mut b = nalgebra::SVector::<f64, 9>::zeros();
    for (t, p) in poses.iter().zip(measured) {
        let x = (g * t * Point3::from(*r)).coords;
        let mut j = nalgebra::SMatrix::<f64, 3, 9>::zeros();
        j.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(g.rotation * t.rotation).to_rotation_matrix().into_inner());
        j.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&nalgebra::Matrix3::identity());
        j.fixed_view_mut::<3, 3>(0, 6)
            .copy_from(&(-x.cross_matrix()));
        n += j.transpose() * j;
        b += j.transpose() * (p - x);
    }
    n.svd(true, true).solve(&b, 1e-12).ok()
}

/// The refit of the tool point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolOffsetFit {
    /// The offset of the measured point in the tool frame (m).
    pub offset: Vector3<f64>,
    /// Median distance of the measurements from the refitted model (m).
    pub median: f64,
}

/// Refits `measured[i] ≈ G·poses[i]·r` (`G` the identity unless `registered`); `None` when the
/// points do not allow it (fewer than three, collinear).
pub fn fit_tool_offset(
    poses: &[Isometry3<f64>],
    measured: &[Vector3<f64>],
    registered: bool,
) -> Option<ToolOffsetFit> {
    if poses.len() != measured.len() || poses.len() < 3 {
        return None;
    }
    let n = poses.len() as f64;
    // The offset for the identity frame (the answer for data in the world frame).
    let mut r = poses
        .iter()
        .zip(measured)
        .map(|(t, p)| {
            t.rotation
                .inverse_transform_vector(&(p - t.translation.vector))
        })
        .sum::<Vector3<f64>>()
        / n;
    let mut g = Isometry3::identity();
    if registered {
        g = fit_rigid(&points_at(poses, &r), measured).ok()?.transform;
        for _ in 0..ROUNDS {
            let step = gauss_newton_step(poses, measured, &g, &r)?;
            r += Vector3::new(step[0], step[1], step[2]);
            let twist = Isometry3::new(
                Vector3::new(step[3], step[4], step[5]),
                Vector3::new(step[6], step[7], step[8]),
            );
            g = twist * g;
            if step.norm() < 1e-13 {
                break;
            }
        }
    }
    let mut d: Vec<f64> = poses
        .iter()
        .zip(measured)
        .map(|(t, p)| ((g * t * Point3::from(r)).coords - p).norm())
        .collect();
    d.sort_by(f64::total_cmp);
    let median = d[d.len() / 2];
    (median.is_finite() && r.iter().all(|v| v.is_finite()))
        .then_some(ToolOffsetFit { offset: r, median })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn poses() -> Vec<Isometry3<f64>> {
        (0..40)
            .map(|i| {
                let a = i as f64 * 0.37;
                Isometry3::from_parts(
                    Vector3::new(a.cos(), a.sin(), 0.1 * a).into(),
                    UnitQuaternion::from_scaled_axis(Vector3::new(a.sin(), 0.5 * a.cos(), a)),
                )
            })
            .collect()
    }

    #[test]
    fn recovers_the_offset_with_and_without_a_frame() {
        let r = Vector3::new(0.03, -0.02, 0.06);
        let g = Isometry3::new(
            Vector3::new(0.01, 0.02, -0.01),
            Vector3::new(0.01, -0.02, 0.015),
        );
        let poses = poses();
        let plain: Vec<_> = poses.iter().map(|t| (t * Point3::from(r)).coords).collect();
        let fit = fit_tool_offset(&poses, &plain, false).unwrap();
        assert!(
            (fit.offset - r).norm() < 1e-12 && fit.median < 1e-12,
            "{fit:?}"
        );
        let moved: Vec<_> = poses
            .iter()
            .map(|t| (g * t * Point3::from(r)).coords)
            .collect();
        let fit = fit_tool_offset(&poses, &moved, true).unwrap();
        assert!(
            (fit.offset - r).norm() < 1e-6 && fit.median < 1e-6,
            "{fit:?}"
        );
        assert!(fit_tool_offset(&poses[..2], &moved[..2], true).is_none());
    }
}
