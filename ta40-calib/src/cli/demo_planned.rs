//! `demo --planned N`: the demo calibrates from N planned poses (D-optimal among 10,000 random
//! candidates, [`crate::workflow::plan`]) and prints them side by side with N random poses of the same
//! simulated arm: the accuracy of each calibrated model against the simulated truth over 1,000
//! fresh noise-free poses, and the held-out RMS, each with its prediction.

use super::CliError;
use crate::io::data::MeasurementSet;
use crate::workflow::plan::{self, check, CandidateRows, Plan, PlanOptions};
use crate::workflow::simulate::{Simulator, TrackerPlacement};
use std::fmt::Write as _;
use ta40_model::{ErrorModel, Measurement};

/// Random candidates the demo plans from.
pub const DEMO_CANDIDATES: usize = 10_000;

/// The demo's plan: `n` D-optimal poses for the simulator's kind and tracker.
pub(super) fn plan_for<R: ErrorModel>(sim: &Simulator<R>, n: usize) -> Result<Plan<R>, CliError> {
    let config = sim.config();
    let TrackerPlacement::World { position } = config.tracker else {
        return Err(CliError::Usage(
            "--planned needs the tracker in the world frame (not --tracker-frame)".into(),
        ));
    };
    let kind = config.kind;
    let options = PlanOptions {
        poses: n,
        seed: config.seed,
        noise: plan::NoiseSpec {
            noise: config.noise,
            tracker: position.into(),
        },
        ..PlanOptions::default()
    };
    let candidates = plan::candidates::random::<R>(DEMO_CANDIDATES, 0.0, config.seed)?;
    Ok(plan::plan::<R>(candidates, &kind, None, &options)?)
}

/// The side-by-side table: `n` random poses (data set 0 of the seed) against the planned ones.
pub(super) fn comparison<R: ErrorModel>(
    sim: &Simulator<R>,
    planned: &Plan<R>,
    holdout: Option<&MeasurementSet<R>>,
) -> Result<String, CliError> {
    let config = sim.config();
    let kind = config.kind;
    let n = planned.configurations.len();
    let fresh = check::fresh::<R>(1000, config.seed);
    let random_data = sim.sample(n, 0)?.data;
    let random: Vec<R::Joints> = random_data.samples().iter().map(|s| s.q).collect();
    let noise = plan::NoiseSpec {
        noise: config.noise,
        tracker: sim.tracker_origin(),
    };
    let rows = CandidateRows::build::<R>(&random, &kind, &noise)?;
    let all: Vec<usize> = (0..n).collect();
    let cov = plan::covariance(&rows, &rows.information(&all))?;
    let random_prediction = plan::predict::predict::<R>(&cov, kind, &noise, None, &fresh);
    let mut text = String::new();
    let _ = writeln!(
        text,
        "planned vs random, {n} poses each (same arm; model error = calibrated model vs the simulated truth over 1000 fresh noise-free poses):"
    );
    let _ = writeln!(
        text,
        "{:<16} {:>5}  {:>16} {:>11}  {:>14} {:>11}",
        "set", "poses", "model error µm", "predicted", "held-out µm", "predicted"
    );
    for (name, qs, pred) in [
        ("random", &random, &random_prediction),
        (
            "planned (D-opt)",
            &planned.configurations,
            &planned.prediction,
        ),
    ] {
        // The random set as sampled (its noise follows its configurations in the stream).
        let eps = if name == "random" {
            check::calibrate_data(&random_data, kind)?
        } else {
            check::calibrate_at(sim, qs, 0, kind)?
        };
        let acc = check::model_error(sim, &eps, &fresh);
        let ho = match holdout {
            Some(h) => format!(
                "{:.2}",
                crate::workflow::validate::evaluate(h, Measurement::Position, &eps)?
                    .stats
                    .position
                    .rms
                    * 1e6
            ),
            None => "–".into(),
        };
        let _ = writeln!(
            text,
            "{name:<16} {n:>5}  {:>16.2} {:>11.2}  {ho:>14} {:>11.2}",
            acc * 1e6,
            pred.random_rms * 1e6,
            pred.holdout_position * 1e6
        );
    }
    Ok(text)
}
