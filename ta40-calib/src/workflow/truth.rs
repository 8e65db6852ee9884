//! What a simulation knows in the identified parameters: the independent errors that
//! reproduce the simulated arm (a noiseless identification) and the ground-truth record.
//!
//! Kept apart from [`crate::workflow::simulate`] so that the simulation itself does not depend
//! on the solver.

use crate::io::data::{MeasurementSet, Sample};
use crate::io::named::named_values;
use crate::io::transform::RigidTransform;
use crate::model::sampling::{random_configuration, rng};
use crate::solve::identify::{identify, IdentifyOptions};
use crate::workflow::simulate::{GroundTruth, Simulation, Simulator};
use crate::Error;
use ta40_model::{ErrorModel, Measurement};

/// Configurations of the noiseless fit in [`Simulator::equivalent_reduced`].
pub const EQUIVALENCE_POSES: usize = 300;

impl<R: ErrorModel> Simulator<R> {
    /// The independent errors that reproduce the true arm: the noiseless least-squares fit of
    /// `fk_with_errors(q, expand(ε*))` to `fk_with_errors(q, ε_true)` over
    /// [`EQUIVALENCE_POSES`] configurations (a dedicated stream of the seed).
    ///
    /// `reduce(ε_true)` ([`Self::true_reduced`]) is the first-order equivalent: with exact error
    /// transforms it differs from this by O(ε²) — a few µm for 1 mm / 1 mrad errors on the
    /// TA-40, which is several σ of a good calibration. An unbiased identification converges to
    /// this vector; compare estimates with it. For full-pose data the fit is exact (the
    /// elimination is an exact reparametrisation); position-only it is a best fit.
    pub fn equivalent_reduced(&self, kind: Measurement) -> Result<Vec<f64>, Error> {
        let mut r = rng(self.config().seed, u64::MAX);
        let mut samples: Vec<Sample<R>> = Vec::with_capacity(EQUIVALENCE_POSES);
        for _ in 0..EQUIVALENCE_POSES {
            let q = random_configuration::<R>(&mut r);
            let t = self.true_pose(&q);
            samples.push(match kind {
                Measurement::Pose => Sample::pose(q, &t),
                Measurement::Position => Sample::position(q, t.translation.vector),
            });
        }
        let set = MeasurementSet::new(kind, samples)?;
        let options = IdentifyOptions {
            kind,
            initial: Some(self.true_reduced(kind)),
            step_tolerance: 1e-9,
            ..IdentifyOptions::pose()
        };
        Ok(identify(&set, &options)?.estimate)
    }

    /// The ground truth of the arm and of one simulated data set.
    pub fn ground_truth(&self, sim: &Simulation<R>) -> Result<GroundTruth, Error> {
        let eps = self.true_errors().as_ref();
        Ok(GroundTruth {
            robot: R::NAME.into(),
            base_errors: R::BASE_ERRORS,
            config: *self.config(),
            poses: sim.data.len(),
            stream: sim.stream,
            outliers: sim.outliers.clone(),
            true_errors: named_values(R::error_ids(), eps),
            true_reduced_pose: named_values(
                R::kept(Measurement::Pose),
                &self.true_reduced(Measurement::Pose),
            ),
            true_reduced_position: named_values(
                R::kept(Measurement::Position),
                &self.true_reduced(Measurement::Position),
            ),
            equivalent_reduced_pose: named_values(
                R::kept(Measurement::Pose),
                &self.equivalent_reduced(Measurement::Pose)?,
            ),
            equivalent_reduced_position: named_values(
                R::kept(Measurement::Position),
                &self.equivalent_reduced(Measurement::Position)?,
            ),
            tracker_from_world: self.tracker_from_world().as_ref().map(RigidTransform::from),
            tracker_origin: self.tracker_origin().into(),
            elastic: self.elastic().cloned(),
            setup: None,
        })
    }
}
