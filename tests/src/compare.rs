//! Pose comparison in metres and radians.

use nalgebra::{Isometry3, Matrix3, Matrix4};

/// A pose as a homogeneous matrix.
pub fn matrix(t: &Isometry3<f64>) -> Matrix4<f64> {
    t.to_homogeneous()
}

/// `(|p_a − p_b|, angle of R_aᵀ R_b)`. The angle is taken with `atan2(|vee(R − Rᵀ)|/2, (tr R − 1)/2)`,
/// accurate near zero (unlike `acos` of the trace).
pub fn pose_error(a: &Matrix4<f64>, b: &Matrix4<f64>) -> (f64, f64) {
    let dp = (a.fixed_view::<3, 1>(0, 3) - b.fixed_view::<3, 1>(0, 3)).norm();
    let ra: Matrix3<f64> = a.fixed_view::<3, 3>(0, 0).into();
    let rb: Matrix3<f64> = b.fixed_view::<3, 3>(0, 0).into();
    (dp, rotation_angle(&(ra.transpose() * rb)))
}

/// Rotation angle of a rotation matrix, accurate for small angles.
pub fn rotation_angle(r: &Matrix3<f64>) -> f64 {
    let v = nalgebra::Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    (0.5 * v.norm()).atan2(0.5 * (r.trace() - 1.0))
}

/// Panics with `what` unless the poses agree to `tol_m` and `tol_rad`.
#[track_caller]
pub fn assert_pose_eq(a: &Matrix4<f64>, b: &Matrix4<f64>, tol_m: f64, tol_rad: f64, what: &str) {
    let (dp, dr) = pose_error(a, b);
    assert!(
        dp <= tol_m && dr <= tol_rad,
        "{what}: poses differ by {dp:.3e} m / {dr:.3e} rad (tolerance {tol_m:e} m / {tol_rad:e} rad)\n{a}{b}"
    );
}
