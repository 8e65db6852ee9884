//! The load a sample was measured under: a payload mass at the tool and/or a measured wrench
//! at the tool, for configuration- and load-dependent (generalized) errors
//! ([`crate::workflow::generalized`]).
//!
//! CSV columns (all optional, see [`crate::io::data`]): `payload_kg` (kg, ≥ 0: a mass whose centre
//! of mass is the tool point, pulled by gravity along the world −z axis) and `fx, fy, fz, tx,
//! ty, tz` (all six or none: an external force in N and moment in N·m applied to the arm at the
//! tool point, in the world frame). Both may be given; they add up.

use nalgebra::Vector3;

/// Standard gravity (m/s²), pointing along the world −z axis.
pub const GRAVITY: f64 = 9.80665;

/// Largest accepted payload (kg) or wrench component (N, N·m): far beyond any arm, so that
/// squares stay finite.
pub const MAX_LOAD: f64 = 1e7;

/// A sample's load (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    /// Payload mass at the tool point (kg).
    pub payload_kg: Option<f64>,
    /// External wrench at the tool point, world frame: `[fx, fy, fz, tx, ty, tz]` (N, N·m).
    pub wrench: Option<[f64; 6]>,
}

impl Load {
    /// A payload of `kg` at the tool point.
    pub fn payload(kg: f64) -> Self {
        Load {
            payload_kg: Some(kg),
            wrench: None,
        }
    }

    /// The total force (N) and moment about the tool point (N·m) the load applies to the arm at
    /// the tool, world frame: the payload's weight plus the wrench.
    pub fn force_moment(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut f = Vector3::zeros();
        let mut t = Vector3::zeros();
        if let Some(m) = self.payload_kg {
            f.z -= m * GRAVITY;
        }
        if let Some(w) = self.wrench {
            f += Vector3::new(w[0], w[1], w[2]);
            t += Vector3::new(w[3], w[4], w[5]);
        }
        (f, t)
    }

    /// Checks the values: finite, payload ≥ 0, magnitudes ≤ [`MAX_LOAD`]. The error names the
    /// column.
    pub fn check(&self) -> Result<(), (&'static str, f64)> {
        if let Some(m) = self.payload_kg {
            if !(m.is_finite() && (0.0..=MAX_LOAD).contains(&m)) {
                return Err(("payload_kg", m));
            }
        }
        if let Some(w) = self.wrench {
            for (name, v) in WRENCH_COLUMNS.iter().zip(w) {
                if !(v.is_finite() && v.abs() <= MAX_LOAD) {
                    return Err((name, v));
                }
            }
        }
        Ok(())
    }
}

/// The wrench columns, in order.
pub const WRENCH_COLUMNS: [&str; 6] = ["fx", "fy", "fz", "tx", "ty", "tz"];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn payload_and_wrench_add_up() {
        let l = Load {
            payload_kg: Some(2.0),
            wrench: Some([1.0, 0.0, 3.0, 0.0, 0.5, 0.0]),
        };
        let (f, t) = l.force_moment();
        assert_eq!(f, Vector3::new(1.0, 0.0, 3.0 - 2.0 * GRAVITY));
        assert_eq!(t, Vector3::new(0.0, 0.5, 0.0));
        assert!(l.check().is_ok());
        assert_eq!(Load::payload(-1.0).check(), Err(("payload_kg", -1.0)));
    }
}
