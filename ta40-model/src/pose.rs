//! Conversions used by the generated code.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

/// An isometry from rotation columns x, y, z and origin p (all in the world frame).
///
/// Shepperd's method as nalgebra's `UnitQuaternion::from_rotation_matrix` writes it (same case
/// choice, same formulas), with one division instead of three: the conversion was about a sixth
/// of the generated FK's time. The factor `1/(2√t)` is taken as `√t · (0.5/t)`, so the square
/// root and the division run side by side instead of one after the other (the conversion ends
/// the FK's dependency chain); that is one rounding more (≤ 1e-15 from nalgebra's quaternion).
#[inline]
pub fn pose_from_columns(x: [f64; 3], y: [f64; 3], z: [f64; 3], p: [f64; 3]) -> Isometry3<f64> {
    // m(i, j) = row i of column j.
    let (m00, m11, m22) = (x[0], y[1], z[2]);
    let tr = m00 + m11 + m22;
    let (w, i, j, k) = if tr > 0.0 {
        let t = tr + 1.0;
        let (root, half_inv) = (t.sqrt(), 0.5 / t);
        let inv = root * half_inv;
        (
            0.5 * root,
            (y[2] - z[1]) * inv,
            (z[0] - x[2]) * inv,
            (x[1] - y[0]) * inv,
        )
    } else if m00 > m11 && m00 > m22 {
        let t = 1.0 + m00 - m11 - m22;
        let (root, half_inv) = (t.sqrt(), 0.5 / t);
        let inv = root * half_inv;
        (
            (y[2] - z[1]) * inv,
            0.5 * root,
            (y[0] + x[1]) * inv,
            (z[0] + x[2]) * inv,
        )
    } else if m11 > m22 {
        let t = 1.0 + m11 - m00 - m22;
        let (root, half_inv) = (t.sqrt(), 0.5 / t);
        let inv = root * half_inv;
        (
            (z[0] - x[2]) * inv,
            (y[0] + x[1]) * inv,
            0.5 * root,
            (z[1] + y[2]) * inv,
        )
    } else {
        let t = 1.0 + m22 - m00 - m11;
        let (root, half_inv) = (t.sqrt(), 0.5 / t);
        let inv = root * half_inv;
        (
            (x[1] - y[0]) * inv,
            (z[0] + x[2]) * inv,
            (z[1] + y[2]) * inv,
            0.5 * root,
        )
    };
    let r = UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k));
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
    use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

    #[test]
    fn pose_from_columns_agrees_with_nalgebra() {
        // Every Shepperd case: small and large angles about each axis and mixed axes.
        let axes = [
            Vector3::x(),
            Vector3::y(),
            Vector3::z(),
            Vector3::new(0.3, -0.5, 0.8),
            Vector3::new(-0.9, 0.1, 0.2),
        ];
        for a in axes {
            for angle in [0.0, 0.3, 1.5, 2.2, 3.0, 3.1, -2.7] {
                let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(a), angle);
                let m: Matrix3<f64> = *r.matrix();
                let col = |j: usize| [m[(0, j)], m[(1, j)], m[(2, j)]];
                let got = super::pose_from_columns(col(0), col(1), col(2), [1.0, 2.0, 3.0]);
                let want = UnitQuaternion::from_rotation_matrix(&r);
                let (g, w) = (got.rotation.quaternion(), want.quaternion());
                assert!((g.coords - w.coords).norm() < 1e-15, "{a:?} {angle}");
                assert_eq!(got.translation.vector, Vector3::new(1.0, 2.0, 3.0));
            }
        }
    }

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
