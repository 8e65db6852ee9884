//! Elementary homogeneous matrices, written out entry by entry for the oracles.
//!
//! Deliberately independent of `ta40_model::spatial` (which the spatial tests check against
//! nalgebra) and of ta40-codegen: every function here is a literal 4×4 matrix.

use nalgebra::{Matrix3, Matrix4, Vector3};

/// `Trans(x, y, z)`.
pub fn translation(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    #[rustfmt::skip]
    let m = Matrix4::new(
        1.0, 0.0, 0.0, x,
        0.0, 1.0, 0.0, y,
        0.0, 0.0, 1.0, z,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// Rotation about x by `a`.
pub fn rx(a: f64) -> Matrix4<f64> {
    let (s, c) = (a.sin(), a.cos());
    #[rustfmt::skip]
    let m = Matrix4::new(
        1.0, 0.0, 0.0, 0.0,
        0.0, c,   -s,  0.0,
        0.0, s,   c,   0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// Rotation about y by `a`.
pub fn ry(a: f64) -> Matrix4<f64> {
    let (s, c) = (a.sin(), a.cos());
    #[rustfmt::skip]
    let m = Matrix4::new(
        c,   0.0, s,   0.0,
        0.0, 1.0, 0.0, 0.0,
        -s,  0.0, c,   0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// Rotation about z by `a`.
pub fn rz(a: f64) -> Matrix4<f64> {
    let (s, c) = (a.sin(), a.cos());
    #[rustfmt::skip]
    let m = Matrix4::new(
        c,   -s,  0.0, 0.0,
        s,   c,   0.0, 0.0,
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

/// URDF `<origin xyz rpy>`: `Trans(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll)`.
pub fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> Matrix4<f64> {
    translation(xyz[0], xyz[1], xyz[2]) * rz(rpy[2]) * ry(rpy[1]) * rx(rpy[0])
}

/// Rotation by `phi` about the unit axis `k` (Rodrigues: `I + sin φ K + (1 − cos φ) K²`,
/// `K` the cross-product matrix of `k`).
pub fn rodrigues(k: &Vector3<f64>, phi: f64) -> Matrix4<f64> {
    #[rustfmt::skip]
    let kx = Matrix3::new(
        0.0,  -k.z, k.y,
        k.z,  0.0,  -k.x,
        -k.y, k.x,  0.0,
    );
    let r = Matrix3::identity() + kx * phi.sin() + kx * kx * (1.0 - phi.cos());
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    m
}

/// Standard DH link transform `Rz(θ) · Tz(d) · Tx(a) · Rx(α)`, as a product of the four factors.
pub fn dh_link(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    rz(theta) * translation(0.0, 0.0, d) * translation(a, 0.0, 0.0) * rx(alpha)
}

/// The inverse of a rigid transform `[R p; 0 1]`: `[Rᵀ −Rᵀp; 0 1]`.
pub fn rigid_inverse(m: &Matrix4<f64>) -> Matrix4<f64> {
    let r = m.fixed_view::<3, 3>(0, 0).transpose();
    let p = -(r * m.fixed_view::<3, 1>(0, 3));
    let mut out = Matrix4::identity();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    out.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    out
}
