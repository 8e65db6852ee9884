//! Checking a plan by simulation: the calibrated model against the simulated truth, noise
//! free, over fresh configurations (the accuracy the prediction claims; held-out residuals
//! are dominated by the tracker's noise and say little about the model).

use crate::io::data::MeasurementSet;
use crate::model::sampling::{random_configuration, rng};
use crate::solve::identify::{identify, IdentifyOptions};
use crate::workflow::simulate::Simulator;
use crate::Error;
use ta40_model::{ErrorModel, Measurement};

/// Stream of the seed for the fresh evaluation configurations.
pub const EVALUATION_STREAM: u64 = 0x6576_616c; // "eval"

/// `n` fresh random configurations within the limits (stream [`EVALUATION_STREAM`] of `seed`).
pub fn fresh<R: ErrorModel>(n: usize, seed: u64) -> Vec<R::Joints> {
    let mut r = rng(seed, EVALUATION_STREAM);
    (0..n).map(|_| random_configuration::<R>(&mut r)).collect()
}

/// RMS tool-position distance (m) between the true arm and the model with errors `model` over
/// `qs`, both noise free.
pub fn model_error<R: ErrorModel>(sim: &Simulator<R>, model: &R::Errors, qs: &[R::Joints]) -> f64 {
    let ss: f64 = qs
        .iter()
        .map(|q| {
            (sim.true_pose(q).translation.vector - R::fk_with_errors(q, model).translation.vector)
                .norm_squared()
        })
        .sum();
    (ss / qs.len().max(1) as f64).sqrt()
}

/// Measures `qs` with the simulator (data set `stream`), identifies `kind`'s errors and
/// returns the calibrated full error vector.
///
/// `qs` must not come from [`Simulator::sample`] with the same `stream`: `measure` draws its
/// noise from the start of the stream, which is where `sample` drew those configurations, so
/// the noise would be a function of the configurations. Calibrate such a set with
/// [`calibrate_data`] on the sampled data instead.
pub fn calibrate_at<R: ErrorModel>(
    sim: &Simulator<R>,
    qs: &[R::Joints],
    stream: u64,
    kind: Measurement,
) -> Result<R::Errors, Error> {
    calibrate_data(&sim.measure(qs, stream)?.data, kind)
}

/// Identifies `kind`'s errors from measured data; the calibrated full error vector.
pub fn calibrate_data<R: ErrorModel>(
    data: &MeasurementSet<R>,
    kind: Measurement,
) -> Result<R::Errors, Error> {
    let options = match kind {
        Measurement::Pose => IdentifyOptions::pose(),
        Measurement::Position => IdentifyOptions::position(),
    };
    identify(data, &options)?.errors()
}
