//! The standard Denavit–Hartenberg row and its transform (source §2.3), defined once for the
//! model compiler (which builds rows from a description) and the runtime (which reads the rows
//! the compiler emitted).

use crate::JointKind;
use nalgebra::{Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3};

/// One row of the standard DH table, `A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)·K_i` (Eq. 2.3.2).
/// `theta` and `d` are the constant parts θ⁰ and d⁰; `K_i` ([`DhRow::post`]) is the identity
/// except after the first joint of a nearly parallel pair of URDF axes, which the compiler takes
/// as exactly parallel and keeps exact with the constant residual `K_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DhRow {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// θ⁰ (rad): θ = q + θ⁰ for a revolute joint, the constant θ for a prismatic one.
    pub theta: f64,
    /// d⁰ (m): d = q + d⁰ for a prismatic joint, the constant d for a revolute one.
    pub d: f64,
    /// a (m), along x_i.
    pub a: f64,
    /// α (rad), about x_i.
    pub alpha: f64,
    /// `K_i`: the constant rigid transform after `Rx(α_i)`; `None` = identity (every row of a
    /// DH table, and of a URDF without nearly parallel axes).
    pub post: Option<Isometry3<f64>>,
}

impl DhRow {
    /// `(θ_i, d_i)` at joint value `q` (Eq. 2.3.2 and 2.3.4).
    pub fn theta_d(&self, q: f64) -> (f64, f64) {
        self.kind.split(self.theta, self.d, q)
    }

    /// `A_i(q)` as an isometry, times `K_i` when the row has one.
    pub fn transform(&self, q: f64) -> Isometry3<f64> {
        let (theta, d) = self.theta_d(q);
        let a = dh_transform(theta, d, self.a, self.alpha);
        match &self.post {
            Some(k) => a * k,
            None => a,
        }
    }

    /// `A_i(q)` as a homogeneous matrix (Eq. 2.3.3 with its rows corrected), times `K_i` when
    /// the row has one.
    pub fn matrix(&self, q: f64) -> Matrix4<f64> {
        let (theta, d) = self.theta_d(q);
        let a = dh_matrix(theta, d, self.a, self.alpha);
        match &self.post {
            Some(k) => a * k.to_homogeneous(),
            None => a,
        }
    }
}

/// `Rz(θ)·Tz(d)·Tx(a)·Rx(α)` as an isometry.
pub fn dh_transform(theta: f64, d: f64, a: f64, alpha: f64) -> Isometry3<f64> {
    let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
    let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), alpha);
    let p = rz * Vector3::new(a, 0.0, d);
    Isometry3::from_parts(Translation3::from(p), rz * rx)
}

/// `A_i = Rot(z, θ)·Trans(0, 0, d)·Trans(a, 0, 0)·Rot(x, α)` (Eq. 2.3.2), written out as the
/// corrected Eq. 2.3.3.
pub fn dh_matrix(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    #[rustfmt::skip]
    let m = Matrix4::new(
        ct, -st * ca, st * sa, a * ct,
        st, ct * ca, -ct * sa, a * st,
        0.0, sa, ca, d,
        0.0, 0.0, 0.0, 1.0,
    );
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The matrix and the isometry are the same transform, and both equal the product of the
    /// four elementary motions built independently.
    #[test]
    fn matrix_and_isometry_are_the_elementary_product() {
        let row = DhRow {
            kind: JointKind::Revolute,
            theta: 0.3,
            d: 0.12,
            a: -0.4,
            alpha: 1.1,
            post: None,
        };
        let q = -0.7;
        let product = Isometry3::rotation(Vector3::z() * (q + 0.3))
            * Isometry3::translation(0.0, 0.0, 0.12)
            * Isometry3::translation(-0.4, 0.0, 0.0)
            * Isometry3::rotation(Vector3::x() * 1.1);
        assert!((row.transform(q).to_homogeneous() - product.to_homogeneous()).norm() < 1e-15);
        assert!((row.matrix(q) - product.to_homogeneous()).norm() < 1e-15);
    }
}
