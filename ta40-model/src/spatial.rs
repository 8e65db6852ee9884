//! The spatial helpers of the source's §2.2 on nalgebra types (Eq. 2.2.1–2.2.5).
//!
//! ```
//! use ta40_model::spatial::{rot, rot_z, trans};
//! use ta40_model::nalgebra::{Unit, Vector3};
//! // A rotation about z equals Rodrigues' Rot(k, φ) with k = z (Eq. 2.2.3).
//! let k = Unit::new_normalize(Vector3::z());
//! assert!((rot(&k, 0.3) - rot_z(0.3)).norm() < 1e-15);
//! // Trans(a, b, c) moves the origin.
//! assert_eq!(trans(1.0, 2.0, 3.0)[(1, 3)], 2.0);
//! ```

use nalgebra::{Matrix3, Matrix4, Unit, Vector3};

/// Rodrigues' formula: the point `r_p` after a screw motion of angle `phi` about the axis through
/// `r_s` with unit direction `k`, plus a slide `d` along `k` (Eq. 2.2.1).
pub fn rodrigues_point(
    r_p: &Vector3<f64>,
    r_s: &Vector3<f64>,
    k: &Unit<Vector3<f64>>,
    d: f64,
    phi: f64,
) -> Vector3<f64> {
    let k = k.as_ref();
    let v = r_p - r_s;
    let (s, c) = phi.sin_cos();
    v * c + k.cross(&v) * s + k * (v.dot(k) * (1.0 - c)) + r_s + k * d
}

/// The general rotation `Rot(k, φ)` about unit axis `k` (Eq. 2.2.3), as a 3×3 matrix.
///
/// The source prints the off-diagonal signs of Eq. 2.2.3 inconsistently; this is the matrix of
/// Eq. 2.2.1 (`R v = v cos φ + k × v sin φ + (v·k) k (1 − cos φ)`).
pub fn rot3(k: &Unit<Vector3<f64>>, phi: f64) -> Matrix3<f64> {
    let (kx, ky, kz) = (k.x, k.y, k.z);
    let (s, c) = phi.sin_cos();
    let v = 1.0 - c;
    Matrix3::new(
        kx * kx * v + c,
        kx * ky * v - kz * s,
        kx * kz * v + ky * s,
        kx * ky * v + kz * s,
        ky * ky * v + c,
        ky * kz * v - kx * s,
        kx * kz * v - ky * s,
        ky * kz * v + kx * s,
        kz * kz * v + c,
    )
}

/// `Rot(k, φ)` as a homogeneous transform.
pub fn rot(k: &Unit<Vector3<f64>>, phi: f64) -> Matrix4<f64> {
    homogeneous(&rot3(k, phi), &Vector3::zeros())
}

/// `T = [R p; 0 1]` (Eq. 2.2.5).
pub fn homogeneous(r: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    t.fixed_view_mut::<3, 1>(0, 3).copy_from(p);
    t
}

/// Applies `T` to a point (Eq. 2.2.4).
pub fn transform_point(t: &Matrix4<f64>, r: &Vector3<f64>) -> Vector3<f64> {
    (t * r.push(1.0)).xyz()
}

/// `Rot(x, θ)`.
pub fn rot_x(theta: f64) -> Matrix4<f64> {
    let (s, c) = theta.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

/// `Rot(y, Ψ)`.
pub fn rot_y(psi: f64) -> Matrix4<f64> {
    let (s, c) = psi.sin_cos();
    Matrix4::new(
        c, 0.0, s, 0.0, 0.0, 1.0, 0.0, 0.0, -s, 0.0, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

/// `Rot(z, φ)`.
pub fn rot_z(phi: f64) -> Matrix4<f64> {
    let (s, c) = phi.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

/// `Trans(a, b, c)`.
pub fn trans(a: f64, b: f64, c: f64) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    t[(0, 3)] = a;
    t[(1, 3)] = b;
    t[(2, 3)] = c;
    t
}

pub use ta40_core::dh_matrix;
