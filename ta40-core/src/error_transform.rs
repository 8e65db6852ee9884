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
/// [`error_transform`] with respect to ω. Accurate to rounding for every ω: below |ω| = 0.1 rad
/// (every calibration estimate) the three coefficients are their Taylor series to θ⁸ (truncation
/// < 0.03 ulp; no sqrt, sine or division, so the generated Jacobian at an estimate stays cheap, and
/// no cancellation in `(θ − sin θ)/θ³`), above it the closed forms with
/// `1 − cos θ = sin²θ / (1 + cos θ)`.
///
/// ```
/// let (r, jl) = ta40_core::exp_and_left_jacobian([0.0, 0.0, std::f64::consts::FRAC_PI_2]);
/// assert!((r[0][1] + 1.0).abs() < 1e-15 && (r[1][0] - 1.0).abs() < 1e-15);
/// assert!((jl[2][2] - 1.0).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn exp_and_left_jacobian(w: [f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    let (a, b, c) = coefficients(t2);
    // I + u·[ω]× + v·[ω]×², with [ω]×² = ωωᵀ − θ² I, written out: the zeros of [ω]× cost nothing
    // (a product with 0.0 is not folded away in IEEE arithmetic); inlined at every generated use.
    let (xy, xz, yz) = (w[0] * w[1], w[0] * w[2], w[1] * w[2]);
    let (xx, yy, zz) = (w[0] * w[0] - t2, w[1] * w[1] - t2, w[2] * w[2] - t2);
    let m = |u: f64, v: f64| {
        [
            [1.0 + v * xx, -(u * w[2]) + v * xy, u * w[1] + v * xz],
            [u * w[2] + v * xy, 1.0 + v * yy, -(u * w[0]) + v * yz],
            [-(u * w[1]) + v * xz, u * w[0] + v * yz, 1.0 + v * zz],
        ]
    };
    (m(a, b), m(b, c))
}

/// `a = sin θ/θ`, `b = (1 − cos θ)/θ²`, `c = (θ − sin θ)/θ³` at `t2 = θ²`.
#[inline]
fn coefficients(t2: f64) -> (f64, f64, f64) {
    if t2 < SERIES_T2 {
        // Horner in θ²; the coefficients are ±1/k! (constant-folded, no division at run time).
        let u = t2;
        let f = |k: [f64; 5]| k[0] + u * (k[1] + u * (k[2] + u * (k[3] + u * k[4])));
        (
            f([1.0, -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0]),
            f([
                0.5,
                -1.0 / 24.0,
                1.0 / 720.0,
                -1.0 / 40320.0,
                1.0 / 3628800.0,
            ]),
            f([
                1.0 / 6.0,
                -1.0 / 120.0,
                1.0 / 5040.0,
                -1.0 / 362880.0,
                1.0 / 39916800.0,
            ]),
        )
    } else {
        let t = t2.sqrt();
        let (s, co) = t.sin_cos();
        let one_minus_cos = if co > 0.0 {
            s * s / (1.0 + co)
        } else {
            1.0 - co
        };
        (s / t, one_minus_cos / t2, (t - s) / (t2 * t))
    }
}

/// θ² below which [`exp_and_left_jacobian`] uses the series: θ < 0.1 rad, where the first
/// omitted term (θ¹⁰/11! in sin θ/θ) is below 3e-18.
const SERIES_T2: f64 = 1e-2;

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
    fn series_and_closed_form_agree_at_the_switch() {
        // Both sides of θ = 0.1 against a 20-term series summed in f64 (an independent oracle).
        let oracle = |t2: f64, first: usize| {
            let (mut term, mut sum) = (1.0, 0.0);
            let mut fact = 1.0;
            for k in 1..=first {
                fact *= k as f64;
            }
            term /= fact;
            for k in 0..20 {
                sum += term;
                let m = (first + 2 * k) as f64;
                term *= -t2 / ((m + 1.0) * (m + 2.0));
            }
            sum
        };
        for &t in &[1e-4, 1e-3, 0.05, 0.0999999, 0.1000001, 0.2, 1.0] {
            let t2: f64 = t * t;
            let (a, b, c) = coefficients(t2);
            // The series keeps 1 ulp; the closed forms a few, and c loses digits to cancellation
            // just above the switch.
            let (tol, tol_c) = if t < 0.1 {
                (2e-16, 2e-16)
            } else {
                (6e-16, 1e-12)
            };
            assert!((a - oracle(t2, 1)).abs() <= tol, "a at θ = {t}");
            assert!((b - oracle(t2, 2)).abs() <= tol, "b at θ = {t}");
            assert!((c - oracle(t2, 3)).abs() <= tol_c, "c at θ = {t}");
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
