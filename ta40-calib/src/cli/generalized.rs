//! The command-line options of the generalized (configuration- and load-dependent) errors:
//! `simulate --elastic --payload 0,50,100` and `calibrate --model generalized --basis …` (the
//! calibration itself is the common one, [`crate::workflow::calibrate`], with
//! [`crate::workflow::prepare::GeneralizedSpec`]).

use super::CliError;
use crate::model::param::LinearSpec;
use crate::workflow::generalized::{Family, SelectOptions};
use crate::workflow::prepare::{GeneralizedSpec, ParamSpec};
use crate::workflow::simulate::elastic::ElasticArm;
use crate::workflow::simulate::{Simulation, Simulator};
use clap::{Args, ValueEnum};
use ta40_model::ErrorModel;

/// `simulate`: an elastic arm and the payloads of the poses.
#[derive(Debug, Clone, Default, Args)]
pub struct ElasticArgs {
    /// Simulate an elastic arm: link masses, joint torsional stiffness and link bending under
    /// gravity and the payload (the TA-40 defaults: docs/generalized.md)
    #[arg(long)]
    pub elastic: bool,
    /// Payloads of the poses in percent of the rated load, taken in turn, e.g. 0,50,100 (writes
    /// the payload_kg column)
    #[arg(long, value_name = "PERCENTS", value_delimiter = ',')]
    pub payload: Vec<f64>,
}

/// `calibrate`: which model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum ModelKind {
    /// Constant geometric errors ε* (the source's method)
    #[default]
    Geometric,
    /// Geometric errors plus configuration- and load-dependent terms (selected from --basis)
    Generalized,
}

/// `calibrate`: the model and the generalized basis.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// The error model
    #[arg(long, value_enum, default_value_t = ModelKind::Geometric)]
    pub model: ModelKind,
    /// Basis families of the generalized terms (gravity, load, com, trig, poly)
    #[arg(long, default_value = "gravity,load", value_name = "LIST")]
    pub basis: String,
    /// Smallest partial t statistic of a selected generalized term
    #[arg(long, default_value_t = crate::workflow::generalized::select::DEFAULT_THRESHOLD, value_name = "T")]
    pub select_threshold: f64,
    /// Also cross-validate the selection with this many folds (0: no)
    #[arg(long, default_value_t = 0, value_name = "K")]
    pub folds: usize,
}

/// The simulator of `simulate`, elastic when asked, and its payloads in kg.
pub(super) fn simulator<R: ErrorModel>(
    sim: Simulator<R>,
    a: &ElasticArgs,
) -> Result<(Simulator<R>, Vec<f64>), CliError> {
    let arm = ElasticArm::default_for::<R>()?;
    if let Some(p) = a.payload.iter().find(|p| !(p.is_finite() && **p >= 0.0)) {
        return Err(CliError::Usage(format!(
            "--payload: {p} is not a percentage ≥ 0"
        )));
    }
    let kg = a
        .payload
        .iter()
        .map(|p| p / 100.0 * arm.rated_payload)
        .collect();
    let sim = if a.elastic {
        sim.with_elastic(arm)?
    } else {
        sim
    };
    Ok((sim, kg))
}

/// Simulates `poses` poses of data set `stream` under the payloads.
pub(super) fn sample<R: ErrorModel>(
    sim: &Simulator<R>,
    poses: usize,
    stream: u64,
    payloads: &[f64],
) -> Result<Simulation<R>, CliError> {
    Ok(sim.sample_loaded(poses, stream, payloads)?)
}

impl ModelArgs {
    /// The parametrisation: `linear` (`--params`, `--fix`, `--prior`) for the geometric model,
    /// the generalized spec of `--basis` and `--select-threshold` for the generalized one.
    pub fn spec(&self, linear: LinearSpec) -> Result<ParamSpec, CliError> {
        match self.model {
            ModelKind::Geometric => Ok(ParamSpec::Linear(linear)),
            ModelKind::Generalized => {
                if !linear.is_geometric() {
                    return Err(CliError::Usage(
                        "--model generalized identifies every geometric error with its terms: \
                         not with --params, --fix or --prior"
                            .into(),
                    ));
                }
                let t = self.select_threshold;
                if !(t.is_finite() && t > 0.0) {
                    return Err(CliError::Usage(format!(
                        "--select-threshold must be positive, not {t}"
                    )));
                }
                let families =
                    Family::parse_list(&self.basis).map_err(|e| CliError::Usage(e.to_string()))?;
                Ok(ParamSpec::Generalized(GeneralizedSpec {
                    families,
                    select: SelectOptions {
                        threshold: t,
                        ..SelectOptions::default()
                    },
                }))
            }
        }
    }
}
