//! Planning a measurement campaign: which configurations to measure so that few poses
//! determine the parameters well — chosen from a candidate set before anything is measured,
//! with the accuracy they will give predicted.
//!
//! | step | file |
//! |---|---|
//! | candidates: random within limits, or a CSV of allowed configurations | `candidates.rs` |
//! | the cell's constraints (margins, box, tracker range and incidence, separation) | `constraints.rs` |
//! | every candidate's weighted rows, evaluated once into one buffer | `rows.rs` |
//! | the criteria (D, E, O4, test-pose) | `criteria.rs` |
//! | D-optimal exchange (Fedorov 1972, Mitchell 1974 DETMAX) with Woodbury updates | `detmax.rs` |
//! | exchanges for E, O4 and test-pose | `refine.rs` |
//! | the recompute-from-scratch reference of the exchange (tests, benchmark) | `naive.rs` |
//! | the predicted σ, model error and held-out RMS | `predict.rs` |
//! | the report page | `report.rs` |
//! | the best any design can do: the continuous optimum and its certified bound | `bound.rs` |
//! | checking a plan by simulation (calibrated model against the truth) | `check.rs` |
//!
//! ```
//! use ta40_calib::plan::{self, PlanOptions};
//! use ta40_model::{Measurement, Ta40};
//! let candidates = plan::candidates::random::<Ta40>(2000, 0.0, 1)?;
//! let options = PlanOptions { poses: 20, ..PlanOptions::default() };
//! let p = plan::plan::<Ta40>(candidates, &Measurement::Position, None, &options)?;
//! assert_eq!(p.configurations.len(), 20);
//! // The planned poses beat as many random ones.
//! assert!(p.prediction.random_rms < p.random_prediction.random_rms);
//! # Ok::<(), ta40_calib::Error>(())
//! ```

pub mod bound;
pub mod candidates;
pub mod check;
pub mod constraints;
pub mod criteria;
pub mod detmax;
pub mod naive;
pub mod predict;
pub mod refine;
pub mod report;
pub mod rows;

pub use constraints::{Constraints, Sight};
pub use criteria::{Criterion, TestWeights, Values};
pub use predict::Prediction;
pub use rows::{CandidateRows, NoiseSpec};

use crate::error::Setting;
use crate::model::measure::MeasurementKind;
use crate::model::sampling::{random_configuration, rng};
use crate::Error;
use detmax::ExchangeOptions;
use ta40_model::ErrorModel;

/// Random configurations the predicted model error is averaged over (and the random
/// comparison set is drawn from).
pub const PREDICTION_POSES: usize = 1000;

/// Stream of the seed for the prediction's random configurations.
pub const PREDICTION_STREAM: u64 = 0x7072_6564; // "pred"

/// Settings of [`plan`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanOptions {
    /// Poses to choose.
    pub poses: usize,
    /// The criterion.
    pub criterion: Criterion,
    /// Starts of the D-optimal exchange (the greedy one and random ones).
    pub starts: usize,
    /// Seed of the random starts and of the prediction's random poses.
    pub seed: u64,
    /// Most exchanges per start (and rounds of the other criteria's exchange).
    pub max_exchanges: usize,
    /// The tracker noise model the rows are weighted with.
    pub noise: NoiseSpec,
    /// The cell's constraints.
    pub constraints: Constraints,
}

impl Default for PlanOptions {
    /// 30 poses, D-optimal, 4 starts, seed 1, the simulator's default tracker, no constraints.
    fn default() -> Self {
        PlanOptions {
            poses: 30,
            criterion: Criterion::D,
            starts: 4,
            seed: 1,
            max_exchanges: 1000,
            noise: NoiseSpec::tracker_default(),
            constraints: Constraints::default(),
        }
    }
}

/// A planned campaign.
#[derive(Debug, Clone)]
pub struct Plan<R: ErrorModel> {
    /// The chosen configurations, in candidate order.
    pub configurations: Vec<R::Joints>,
    /// Their indices among the feasible candidates.
    pub indices: Vec<usize>,
    /// Candidates given, and feasible after the constraints.
    pub candidates: (usize, usize),
    /// The unknowns' names.
    pub names: Vec<String>,
    /// Whether each unknown is a rotation (rad) rather than a translation (m).
    pub rotational: Vec<bool>,
    /// Rows per pose.
    pub rows: usize,
    /// The criterion values of the plan.
    pub values: Values,
    /// The D-optimal search: greedy start, every start's result, the winner's exchanges.
    pub search: detmax::Design,
    /// Exchanges of the E / O4 / test-pose refinement (0 for D).
    pub refinements: usize,
    /// The predicted accuracy of the plan.
    pub prediction: Prediction,
    /// The same prediction for as many random configurations (within the limits).
    pub random_prediction: Prediction,
    /// The criterion values of those random configurations.
    pub random_values: Values,
}

/// Most candidates a plan takes: each holds its whitened rows and scores (≈ 1 KB for a 6-joint
/// arm), so memory stays under ≈ 100 MB; more are an error, not an allocation failure.
pub const MAX_CANDIDATES: usize = 100_000;

/// Most starts of the exchange (each a full DETMAX search; a few are enough, see `detmax`).
pub const MAX_STARTS: usize = 100;

/// Refuses a candidate count above [`MAX_CANDIDATES`] (before anything is allocated for them).
pub fn check_candidate_count(m: usize) -> Result<(), Error> {
    if m > MAX_CANDIDATES {
        return Err(Error::invalid(
            "candidates",
            format!(
                "{m} candidates: at most {MAX_CANDIDATES} (about 1 KB of memory each); a few \
                 thousand random ones are plenty for a design of tens of poses"
            ),
        ));
    }
    Ok(())
}

/// Plans `options.poses` configurations among `candidates` for measurement `kind`
/// (`working`: the configurations the arm will work at, for the test-pose criterion and the
/// predicted working error).
pub fn plan<R: ErrorModel>(
    candidates: Vec<R::Joints>,
    kind: &dyn MeasurementKind<R>,
    working: Option<&[R::Joints]>,
    options: &PlanOptions,
) -> Result<Plan<R>, Error> {
    if options.poses == 0 {
        return Err(Error::invalid("poses", "must be at least 1"));
    }
    if options.criterion == Criterion::TestPose && working.is_none_or(|w| w.is_empty()) {
        return Err(Error::setting(
            Setting::Working,
            "the test-pose criterion needs the working configurations",
        ));
    }
    if options.starts == 0 || options.starts > MAX_STARTS {
        return Err(Error::invalid(
            "starts",
            format!("{}: between 1 and {MAX_STARTS}", options.starts),
        ));
    }
    let given = candidates.len();
    check_candidate_count(given)?;
    let feasible = options.constraints.filter::<R>(candidates, options.poses)?;
    let rows = CandidateRows::build::<R>(&feasible, kind, &options.noise)?;
    let sep = constraints::Separation::new::<R>(&feasible, options.constraints.min_distance);
    let obs = kind.observation();
    let test = working.map(|w| TestWeights::build::<R>(w, obs, rows.scale()));
    let exchange = ExchangeOptions {
        poses: options.poses,
        starts: options.starts,
        seed: options.seed,
        max_exchanges: options.max_exchanges,
    };
    let search = detmax::d_optimal(&rows, &exchange, sep.as_ref())?;
    let (indices, refinements) = match options.criterion {
        Criterion::D => (search.indices.clone(), 0),
        c => refine::refine(
            &rows,
            &search.indices,
            c,
            test.as_ref(),
            sep.as_ref(),
            options.max_exchanges,
        )?,
    };
    let m = rows.information(&indices);
    let values = criteria::values(&m, test.as_ref());
    let mut r = rng(options.seed, PREDICTION_STREAM);
    let random: Vec<R::Joints> = (0..PREDICTION_POSES)
        .map(|_| random_configuration::<R>(&mut r))
        .collect();
    let cov = covariance(&rows, &m)?;
    let prediction = predict::predict::<R>(&cov, obs, &options.noise, working, &random);
    // The comparison: as many random configurations, with the same noise model.
    let random_set = &random[..options.poses.min(random.len())];
    let random_rows = CandidateRows::build::<R>(random_set, kind, &options.noise)?;
    let all: Vec<usize> = (0..random_set.len()).collect();
    let rm = random_rows.information(&all);
    let random_cov = covariance(&random_rows, &rm)?;
    let random_prediction =
        predict::predict::<R>(&random_cov, obs, &options.noise, working, &random);
    let random_test = working.map(|w| TestWeights::build::<R>(w, obs, random_rows.scale()));
    let random_values = criteria::values(&rm, random_test.as_ref());
    Ok(Plan {
        configurations: indices.iter().map(|&i| feasible[i]).collect(),
        indices,
        candidates: (given, feasible.len()),
        names: R::kept(obs)
            .iter()
            .map(|id| id.name().to_string())
            .collect(),
        rotational: R::kept(obs)
            .iter()
            .map(|id| id.component.is_rotation())
            .collect(),
        rows: rows.rows(),
        values,
        search,
        refinements,
        prediction,
        random_prediction,
        random_values,
    })
}

/// `Cov(ε*)` of a design's information matrix (an error when it is singular).
pub fn covariance(
    rows: &CandidateRows,
    m: &nalgebra::DMatrix<f64>,
) -> Result<nalgebra::DMatrix<f64>, Error> {
    let inv = m
        .clone()
        .cholesky()
        .ok_or_else(|| {
            Error::Numerical("the planned set does not determine every parameter".into())
        })?
        .inverse();
    Ok(rows.unscale(&inv))
}
