//! A rigid transform as it is written in YAML files: translation (m) and unit quaternion.

use crate::io::named::finite_array;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};

/// Largest accepted deviation of a quaternion's norm from 1, stored (YAML) or measured (CSV).
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// Deserializes a finite unit quaternion `[w, x, y, z]` (norm 1 within
/// [`QUATERNION_NORM_TOLERANCE`]).
fn unit_quaternion<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[f64; 4], D::Error> {
    let q = finite_array::<D, 4>(d)?;
    check_unit(&q).map_err(serde::de::Error::custom)?;
    Ok(q)
}

fn check_unit(q: &[f64; 4]) -> Result<(), String> {
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    if q.iter().all(|v| v.is_finite()) && (norm - 1.0).abs() <= QUATERNION_NORM_TOLERANCE {
        Ok(())
    } else {
        Err(format!(
            "the rotation quaternion {q:?} has norm {norm}, expected 1 (tolerance 1e-6)"
        ))
    }
}

/// `p' = R·p + t` with `rotation = [w, x, y, z]` (normalised when converted).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidTransform {
    /// Translation t in metres.
    #[serde(deserialize_with = "finite_array")]
    pub translation: [f64; 3],
    /// Rotation as a unit quaternion `[w, x, y, z]`.
    #[serde(deserialize_with = "unit_quaternion")]
    pub rotation: [f64; 4],
}

impl From<&Isometry3<f64>> for RigidTransform {
    fn from(iso: &Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let q = iso.rotation.quaternion();
        RigidTransform {
            translation: [t.x, t.y, t.z],
            rotation: [q.w, q.i, q.j, q.k],
        }
    }
}

impl RigidTransform {
    /// Finite translation, finite unit quaternion (what reading a file checks).
    pub fn check(&self) -> Result<(), String> {
        if let Some(t) = self.translation.iter().find(|v| !v.is_finite()) {
            return Err(format!("the translation component {t} is not finite"));
        }
        check_unit(&self.rotation)
    }

    /// The isometry (the quaternion is normalised).
    pub fn to_isometry(&self) -> Isometry3<f64> {
        let [w, x, y, z] = self.rotation;
        let [tx, ty, tz] = self.translation;
        Isometry3::from_parts(
            Translation3::new(tx, ty, tz),
            UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)),
        )
    }
}
