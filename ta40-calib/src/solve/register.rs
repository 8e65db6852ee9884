//! Best-fit rigid transform between two point sets (Kabsch/Horn, reflection-safe), and the
//! registration of measurements taken in a tracker's frame to the robot's world frame.
//!
//! A laser tracker measures in its own frame. Before the linearised identification, the
//! tracker→world transform is estimated from the measured positions and the nominal FK
//! positions; the base error `E_0` then absorbs what the nominal model leaves (the residual
//! registration error is a constant rigid transform, exactly what `E_0` describes).
//!
//! ```
//! use ta40_calib::register::fit_rigid;
//! use ta40_model::nalgebra::{Isometry3, Vector3};
//! let t = Isometry3::new(Vector3::new(1.0, -2.0, 0.5), Vector3::new(0.3, -0.2, 1.1));
//! let a = [Vector3::x(), Vector3::y(), Vector3::z(), Vector3::new(1.0, 1.0, 1.0)];
//! let b: Vec<_> = a.iter().map(|p| t.transform_point(&(*p).into()).coords).collect();
//! let fit = fit_rigid(&a, &b).unwrap();
//! assert!((fit.transform.to_homogeneous() - t.to_homogeneous()).norm() < 1e-12);
//! assert!(fit.rms < 1e-12);
//! ```

use crate::io::data::MeasurementSet;
/// The best-fit rigid transform (defined with the setups, which fit it too).
pub use crate::model::rigid::{fit_rigid, RigidFit};
use crate::Error;
use nalgebra::{Isometry3, Vector3};
use ta40_model::Robot;

/// The tracker pose found by [`register`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Registration {
    /// `p_tracker = tracker_from_world · p_world`.
    pub tracker_from_world: Isometry3<f64>,
    /// The fit of the nominal FK positions to the measurements (its RMS includes the arm's
    /// kinematic errors and the noise).
    pub fit: RigidFit,
}

impl Registration {
    /// `set` (measured in the tracker frame) expressed in the world frame.
    pub fn to_world<R: Robot>(&self, set: &MeasurementSet<R>) -> MeasurementSet<R> {
        set.transformed(&self.tracker_from_world.inverse())
    }
}

/// Estimates the tracker frame of `set` from its measured positions and the nominal FK.
pub fn register<R: Robot>(set: &MeasurementSet<R>) -> Result<Registration, Error> {
    let nominal: Vec<Vector3<f64>> = set.iter().map(|s| R::fk(&s.q).translation.vector).collect();
    let measured: Vec<Vector3<f64>> = set.iter().map(|s| s.position).collect();
    let fit = fit_rigid(&nominal, &measured)?;
    Ok(Registration {
        tracker_from_world: fit.transform,
        fit,
    })
}

/// [`register`] over any [`crate::io::data::Samples`] (the points are held: 48 bytes per pose).
pub fn register_source<R: Robot>(
    set: &dyn crate::io::data::Samples<R>,
) -> Result<Registration, Error> {
    let (mut nominal, mut measured) = (Vec::new(), Vec::new());
    set.for_each(&mut |_, _, s| {
        nominal.push(R::fk(&s.q).translation.vector);
        measured.push(s.position);
        Ok(())
    })?;
    let fit = fit_rigid(&nominal, &measured)?;
    Ok(Registration {
        tracker_from_world: fit.transform,
        fit,
    })
}

/// [`register_source`] for measured targets at run-time offsets ([`crate::model::setup::TargetSet`]):
/// the nominal points are `fk(q)·r_t` of each sample's target.
pub fn register_targets<R: Robot>(
    set: &dyn crate::io::data::Samples<R>,
    targets: &crate::model::setup::TargetSet,
) -> Result<Registration, Error> {
    let (mut nominal, mut measured) = (Vec::new(), Vec::new());
    set.for_each(&mut |i, _, s| {
        if usize::from(s.target) >= targets.len() {
            return Err(Error::invalid(
                "measurements",
                format!("sample {i}: target {} does not exist", s.target + 1),
            ));
        }
        nominal.push(targets.point(s, &R::fk(&s.q), &[]).position);
        measured.push(s.position);
        Ok(())
    })?;
    let fit = fit_rigid(&nominal, &measured)?;
    Ok(Registration {
        tracker_from_world: fit.transform,
        fit,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_is_never_returned() {
        // Coplanar points: the smallest singular value is 0, the sign must make a rotation.
        let t = Isometry3::new(Vector3::new(0.1, 0.2, 0.3), Vector3::new(2.0, 0.5, -1.0));
        let a = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(0.0, 2.0, 0.0),
            Vector3::new(1.0, 1.0, 0.0),
        ];
        let b: Vec<_> = a
            .iter()
            .map(|p| t.transform_point(&(*p).into()).coords)
            .collect();
        let fit = fit_rigid(&a, &b).unwrap();
        assert!(
            fit.transform
                .rotation
                .to_rotation_matrix()
                .matrix()
                .determinant()
                > 0.0
        );
        assert!((fit.transform.to_homogeneous() - t.to_homogeneous()).norm() < 1e-12);
    }

    #[test]
    fn degenerate_sets_are_errors() {
        let line: Vec<_> = (0..5).map(|i| Vector3::new(i as f64, 0.0, 0.0)).collect();
        assert!(matches!(
            fit_rigid(&line, &line),
            Err(Error::Registration(_))
        ));
        assert!(fit_rigid(&line[..2], &line[..2]).is_err());
        assert!(fit_rigid(&line, &line[..4]).is_err());
        let mut bad = line.clone();
        bad[0].x = f64::NAN;
        assert!(fit_rigid(&bad, &line).is_err());
    }
}
