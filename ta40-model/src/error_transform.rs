//! The exact rigid error transform `E_i` used to evaluate the "real" arm (Eq. 2.4.3).
//!
//! `E(ε) = Trans(x, y, z) · Rot(exp([ω]×))` with `ω = (p, s, r)` (rotations about x, y, z):
//! translate, then rotate about the displaced origin. To first order this is Eq. 2.4.2,
//! `I + [ω]×` with translation `(x, y, z)`.

/// `exp([ω]×)` (Rodrigues) and the left Jacobian `J_l(ω)` of SO(3), row-major, such that
/// `exp([ω + δ]×) ≈ exp([J_l(ω)·δ]×) · exp([ω]×)`.
///
/// The identification Jacobian on an errored chain needs `J_l` to be the exact derivative of
/// [`E`](self) with respect to ω.
pub fn exp_and_left_jacobian(w: [f64; 3]) -> ([[f64; 3]; 3], [[f64; 3]; 3]) {
    let t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    // Series below 1e-8 rad²: the closed forms lose digits there.
    let (a, b, c) = if t2 < 1e-8 {
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t = t2.sqrt();
        let (s, co) = t.sin_cos();
        (s / t, (1.0 - co) / t2, (t - s) / (t2 * t))
    };
    let k = [[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]];
    let mut k2 = [[0.0; 3]; 3];
    for (i, row) in k2.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..3).map(|m| k[i][m] * k[m][j]).sum();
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

/// `E(ε)` for one frame's six errors `(x, y, z, s, r, p)`, as an isometry.
pub fn error_transform(e: &[f64; 6]) -> nalgebra::Isometry3<f64> {
    let (r, _) = exp_and_left_jacobian([e[5], e[3], e[4]]);
    let m = nalgebra::Matrix3::from_fn(|i, j| r[i][j]);
    nalgebra::Isometry3::from_parts(
        nalgebra::Translation3::new(e[0], e[1], e[2]),
        nalgebra::UnitQuaternion::from_rotation_matrix(
            &nalgebra::Rotation3::from_matrix_unchecked(m),
        ),
    )
}
