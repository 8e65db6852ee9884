//! Conversions used by the generated code.

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// An isometry from rotation columns x, y, z and origin p (all in the world frame).
#[inline]
pub fn pose_from_columns(x: [f64; 3], y: [f64; 3], z: [f64; 3], p: [f64; 3]) -> Isometry3<f64> {
    let m = Matrix3::from_columns(&[Vector3::from(x), Vector3::from(y), Vector3::from(z)]);
    let r = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m));
    Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), r)
}

/// `(sin x, cos x)` with one shared argument reduction (musl's `sincos` via `libm`): the
/// generated FK calls it once per revolute joint. `f64::sin_cos` makes two separate libm calls;
/// this is about 1.7× faster and equally accurate (< 1 ulp).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn sin_cos_agrees_with_std() {
        for x in [0.0, 0.5, -2.0, 3.0, 1e-9, 100.0] {
            let (s, c) = super::sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 2e-16 && (c - x.cos()).abs() <= 2e-16,
                "{x}"
            );
        }
    }
}
