//! URDF `<origin xyz rpy>` to and from isometries (`R = Rz(yaw)·Ry(pitch)·Rx(roll)`).

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion};

/// `xyz` and `rpy` of a URDF `<origin>` for `t` (`R = Rz(yaw)·Ry(pitch)·Rx(roll)`).
pub fn origin_xyz_rpy(t: &Isometry3<f64>) -> ([f64; 3], [f64; 3]) {
    let v = t.translation.vector;
    (
        [v.x, v.y, v.z],
        rpy(t.rotation.to_rotation_matrix().matrix()),
    )
}

/// The isometry of a URDF `<origin xyz rpy>`.
pub fn origin_isometry(xyz: [f64; 3], rpy: [f64; 3]) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    )
}

/// Roll, pitch, yaw of `R = Rz(y)·Ry(p)·Rx(r)`, accurate also near pitch = ±90°: yaw from the
/// first column, then roll and pitch from `Rz(y)ᵀ·R = Ry(p)·Rx(r)`, so that an error of yaw
/// (ill-determined at the singularity) is compensated by roll and the rotation is exact.
fn rpy(m: &Matrix3<f64>) -> [f64; 3] {
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    let (sy, cy) = yaw.sin_cos();
    let pitch = (-m[(2, 0)]).atan2(cy * m[(0, 0)] + sy * m[(1, 0)]);
    let roll = (sy * m[(0, 2)] - cy * m[(1, 2)]).atan2(cy * m[(1, 1)] - sy * m[(0, 1)]);
    [roll, pitch, yaw]
}

/// `<origin xyz="…" rpy="…"/>` with shortest round-trip values.
pub(super) fn origin_tag(t: &Isometry3<f64>) -> String {
    let (p, r) = origin_xyz_rpy(t);
    // `+ 0.0` turns −0 into 0.
    let (p, r) = (p.map(|v| v + 0.0), r.map(|v| v + 0.0));
    format!(
        "<origin xyz=\"{:?} {:?} {:?}\" rpy=\"{:?} {:?} {:?}\"/>",
        p[0], p[1], p[2], r[0], r[1], r[2]
    )
}
