//! The exact rigid error transform `E_i` used to evaluate the "real" arm (Eq. 2.4.3), and its
//! derivative — the one implementation the compile-time proof, the generated code and the runtime
//! share.
//!
//! `E(ε) = Trans(x, y, z) · Rot(exp([ω]×))` with `ω = (p, s, r)` (rotations about x, y, z):
//! translate, then rotate about the displaced origin. To first order this is Eq. 2.4.2,
//! `I + [ω]×` with translation `(x, y, z)`.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// `exp([ω]×)` (Rodrigues) and the left Jacobian `J_l(ω)` of SO(3), row-major, such that
/// `exp([ω + δ]×) ≈ exp([J_l(ω)·δ]×) · exp([ω]×)`.
///
/// The identification Jacobian on an errored chain needs `J_l` to be the exact derivative of
/// [`error_transform`] with respect to ω. Accurate to rounding for every ω: a series below
/// |ω| = 1e-4, and `1 − cos θ = sin²θ / (1 + cos θ)` (no cancellation) above.
///
/// ```
/// let (r, jl) = ta40_core::exp_and_left_jacobian([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
/// assert!((r[0][1] + 1.0).abs() < 1e-15 && (r[1][0] - 1.0).abs() < 1e-15);
/// assert!((jl[2][2] - 1.0).abs() < 1e-15);
/// ```
#[inline]
pub fn exp_and_left_jacobian(w: [f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    // a = sin θ/θ, b = (1 − cos θ)/θ², c = (θ − sin θ)/θ³.
    let (a, b, c) = if t2 < 1e-8 {
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = t2.sqrt();
        let (s, co) = t.sin_cos();
        let one_minus_cos = if co > 0.0 {
            s * s / (1.0 + co)
        } else {
            1.0 - co
        };
        (s / t, one_minus_cos / t2, (t - s) / (t2 * t))
    };
    let k = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let mut k2 = [[0.0; 3]; 3];
    for (i, row) in k2.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = k[i][0] * k[0][j] + k[i][1] * k[1][j] + k[i][2] * k[2][j];
        }
    }
    let mut r = [[0.0; 3]; 3];
    let mut jl = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let id = if i == j { 1.0 } else { 0.0 };
            r[i][j] = id + a * k[i][j] + b * k2[i][j];
            jl[i][j] = id + b * k[i][j] + c * k2[i][j];
        }
    }
    (r, jl)
}

/// `J_l(ω)` as a matrix (see [`exp_and_left_jacobian`]).
pub fn left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let (_, jl) = exp_and_left_jacobian([w.x, w.y, w.z]);
    Matrix3::from_fn(|i, j| jl[i][j])
}

/// `ω = (p, s, r)` of one frame's six errors `(x, y, z, s, r, p)`.
#[inline]
pub fn rotation_vector(e: &[f64; 6]) -> Vector3<f64> {
    Vector3::new(e[5], e[3], e[4])
}

/// `E(ε)` for one frame's six errors `(x, y, z, s, r, p)`, as an isometry.
///
/// ```
/// use ta40_core::error_transform;
/// let e = error_transform(&[0.001, 0.0, 0.0, 0.0, 0.0, 0.002]);
/// assert_eq!(e.translation.vector.x, 0.001);
/// assert!((e.rotation.angle() - 0.002).abs() < 1e-15); // p: about x
/// ```
pub fn error_transform(e: &[f64; 6]) -> Isometry3<f64> {
    let w = rotation_vector(e);
    let (r, _) = exp_and_left_jacobian([w.x, w.y, w.z]);
    let m = Matrix3::from_fn(|i, j| r[i][j]);
    Isometry3::from_parts(
        Translation3::new(e[0], e[1], e[2]),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rodrigues_reference(w: Vector3<f64>) -> Matrix3<f64> {
        *Rotation3::from_scaled_axis(w).matrix()
    }

    #[test]
    fn exp_matches_nalgebra_across_scales() {
        for &scale in &[0.0, 1e-9, 1e-5, 1e-4, 1.0001e-4, 1e-3, 0.1, 1.0, 3.0] {
            let w = Vector3::new(0.3, -0.5, 0.8).normalize() * scale;
            let (r, _) = exp_and_left_jacobian([w.x, w.y, w.z]);
            let m = Matrix3::from_fn(|i, j| r[i][j]);
            assert!(
                (m - rodrigues_reference(w)).abs().max() < 1e-15,
                "θ = {scale}"
            );
        }
    }

    #[test]
    fn left_jacobian_is_the_derivative_of_exp() {
        // exp(ω + hδ) exp(ω)ᵀ ≈ exp(h [J_l δ]×): compare by central differences.
        for &scale in &[1e-6, 1e-4, 2e-4, 1e-2, 1.0, 2.5] {
            let w = Vector3::new(0.2, 0.7, -0.4).normalize() * scale;
            let jl = left_jacobian(&w);
            for k in 0..3 {
                let h = 1e-6;
                let mut d = Vector3::zeros();
                d[k] = h;
                // Quaternions: their log keeps its digits at tiny angles (acos of a trace does not).
                let plus = UnitQuaternion::from_scaled_axis(w + d);
                let minus = UnitQuaternion::from_scaled_axis(w - d);
                let fd = (plus * minus.inverse()).scaled_axis() / (2.0 * h);
                assert!((fd - jl.column(k)).norm() < 1e-8, "θ = {scale}, k = {k}");
            }
        }
    }

    #[test]
    fn transform_translates_then_rotates() {
        let e = error_transform(&[1.0, 2.0, 3.0, 0.0, 0.1, 0.0]);
        let p = e * nalgebra::Point3::new(1.0, 0.0, 0.0);
        let expected = Vector3::new(1.0 + 0.1f64.cos(), 2.0 + 0.1f64.sin(), 3.0);
        assert!((p.coords - expected).norm() < 1e-15);
    }
}
