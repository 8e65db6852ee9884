//! Best-fit rigid transform between two point sets (Kabsch/Horn, reflection-safe): the
//! registration of the tracker frame and the setups' closed-form first guesses both use it.

use crate::Error;
use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The rigid transform `T` minimising `Σ ‖T·a_i − b_i‖²`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidFit {
    /// The fitted `T`.
    pub transform: Isometry3<f64>,
    /// RMS of `‖T·a_i − b_i‖` (m).
    pub rms: f64,
    /// Largest `‖T·a_i − b_i‖` (m).
    pub max: f64,
    /// Number of point pairs.
    pub points: usize,
}

/// Kabsch/Horn: SVD of the cross-covariance of the centred point sets, with the sign of the
/// smallest singular direction chosen so that the result is a rotation (never a reflection).
///
/// Errors when the sets differ in length, have fewer than three points, are not finite, or the
/// points are (nearly) collinear, which leaves a rotation about their line undetermined.
pub fn fit_rigid(a: &[Vector3<f64>], b: &[Vector3<f64>]) -> Result<RigidFit, Error> {
    if a.len() != b.len() {
        return Err(Error::Registration(format!(
            "{} points against {} points",
            a.len(),
            b.len()
        )));
    }
    if a.len() < 3 {
        return Err(Error::Registration(format!(
            "{} points; at least 3 non-collinear points are needed",
            a.len()
        )));
    }
    if !a.iter().chain(b).all(|p| p.iter().all(|v| v.is_finite())) {
        return Err(Error::Registration("the points are not finite".into()));
    }
    let n = a.len() as f64;
    let ca = a.iter().sum::<Vector3<f64>>() / n;
    let cb = b.iter().sum::<Vector3<f64>>() / n;
    let mut h = Matrix3::zeros();
    for (p, q) in a.iter().zip(b) {
        h += (p - ca) * (q - cb).transpose();
    }
    let svd = h.svd(true, true);
    let (u, vt) = match (svd.u, svd.v_t) {
        (Some(u), Some(vt)) => (u, vt),
        _ => return Err(Error::Registration("the SVD failed".into())),
    };
    let mut s = svd.singular_values;
    // Sort descending (the 3×3 SVD is not guaranteed to be ordered).
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| s[j].total_cmp(&s[i]));
    let (u, vt) = (
        Matrix3::from_columns(&[u.column(idx[0]), u.column(idx[1]), u.column(idx[2])]),
        Matrix3::from_rows(&[vt.row(idx[0]), vt.row(idx[1]), vt.row(idx[2])]),
    );
    s = Vector3::new(s[idx[0]], s[idx[1]], s[idx[2]]);
    let spread = a.iter().map(|p| (p - ca).norm_squared()).sum::<f64>();
    if s[1].is_nan() || s[1] <= 1e-12 * spread.max(f64::MIN_POSITIVE) {
        return Err(Error::Registration(
            "the points are collinear (or coincide): the rotation is undetermined".into(),
        ));
    }
    let v = vt.transpose();
    let d = (v * u.transpose()).determinant().signum();
    let r = v * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, d)) * u.transpose();
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
    let t = cb - rot * ca;
    let transform = Isometry3::from_parts(Translation3::from(t), rot);
    let errs: Vec<f64> = a
        .iter()
        .zip(b)
        .map(|(p, q)| (transform.transform_point(&(*p).into()).coords - q).norm())
        .collect();
    Ok(RigidFit {
        transform,
        rms: (errs.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
        max: errs.iter().copied().fold(0.0, f64::max),
        points: a.len(),
    })
}
