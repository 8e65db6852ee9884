//! Plain runtime products over a DH table (`&[DhRow]` + base + tool).

use super::mat;
use nalgebra::{Isometry3, Matrix4, Translation3, UnitQuaternion, Vector3};
use ta40_model::{DhRow, JointKind};

/// `B · A_1(q_1) ⋯ A_n(q_n) · T_tool` with each `A_i` the product of its four elementary factors
/// (the oracle: no closed-form link matrix, no nalgebra rotations), times the row's constant
/// `K_i` when it has one.
pub fn dh_product(
    rows: &[DhRow],
    base: &Matrix4<f64>,
    tool: &Matrix4<f64>,
    q: &[f64],
) -> Matrix4<f64> {
    dh_frames(rows, base, q).last().copied().unwrap_or(*base) * tool
}

/// World poses of DH frames 0…n: `B`, `B·A_1`, …, `B·A_1⋯A_n`.
pub fn dh_frames(rows: &[DhRow], base: &Matrix4<f64>, q: &[f64]) -> Vec<Matrix4<f64>> {
    assert_eq!(rows.len(), q.len(), "one joint value per DH row");
    let mut t = *base;
    let mut out = vec![t];
    for (r, &qi) in rows.iter().zip(q) {
        let (theta, d) = theta_d(r, qi);
        t *= mat::dh_link(theta, d, r.a, r.alpha);
        if let Some(k) = &r.post {
            t *= k.to_homogeneous();
        }
        out.push(t);
    }
    out
}

/// `(θ_i, d_i)` of a row at joint value `q` (revolute: θ varies; prismatic: d varies).
fn theta_d(r: &DhRow, q: f64) -> (f64, f64) {
    match r.kind {
        JointKind::Revolute => (r.theta + q, r.d),
        JointKind::Prismatic => (r.theta, r.d + q),
    }
}

/// The TA-40 FK as a straightforward runtime implementation writes it (the benchmark's
/// baseline): loop over the rows, build each `A_i` as an nalgebra isometry, multiply.
#[inline]
pub fn dh_loop_isometry(
    rows: &[DhRow],
    base: &Isometry3<f64>,
    tool: &Isometry3<f64>,
    q: &[f64],
) -> Isometry3<f64> {
    let mut t = *base;
    for (r, &qi) in rows.iter().zip(q) {
        let (theta, d) = theta_d(r, qi);
        let rz = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta);
        let rx = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), r.alpha);
        let p = rz * Vector3::new(r.a, 0.0, d);
        t *= Isometry3::from_parts(Translation3::from(p), rz * rx);
        if let Some(k) = &r.post {
            t *= k;
        }
    }
    t * tool
}
