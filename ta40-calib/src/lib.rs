//! Calibration runtime of ta40, generic over the generated error model
//! ([`ta40_model::ErrorModel`]): any `#[derive(Robot)]` arm works.
//!
//! The pipeline, one module per step:
//!
//! | step | module | main items |
//! |---|---|---|
//! | measurements (CSV) | [`data`] | [`MeasurementSet`], [`data::Sample`], [`data::Loaded`], [`data::CsvSource`] (streamed) |
//! | simulated campaigns | [`simulate`] | [`Simulator`], [`SimConfig`], [`simulate::GroundTruth`] |
//! | tracker → world | [`register`] | [`register::register`], [`register::fit_rigid`] |
//! | measurement kinds (the seam) | [`measure`] | [`measure::MeasurementKind`], [`measure::SampleRows`] |
//! | unknowns and how they enter ε* (the seam) | [`param`] | [`param::Parametrisation`], [`param::Geometric`], [`param::Linear`] |
//! | units, frame and joint values against the nominal model | [`plausibility`] | [`plausibility::check_joints`], [`plausibility::check_scale`], [`plausibility::check_misfit`] |
//! | configuration- and load-dependent generalized errors (basis, rank test, selection, fit, compensation) | [`generalized`] | [`generalized::Generalized`], [`generalized::fit()`], [`generalized::Evaluator`] |
//! | identification (robust by default, outlier flags) | [`identify`] | [`identify::identify`], [`IdentifyOptions`], [`Identification`] |
//! | identifiability | [`diagnostics`] | [`Diagnostics`], [`diagnostics::RankDeficiency`] |
//! | validation | [`validate`] | [`validate::compare`], [`validate::k_fold`], [`validate::ErrorStats`] |
//! | calibrated model (YAML) | [`model_io`] | [`CalibratedModel`] |
//! | calibrated model (URDF) | [`export_urdf`] | [`export_urdf::export_urdf`], [`export_urdf::calibrated_urdf`] |
//! | HTML report (SVG charts) | [`report`] | [`report::render`], [`report::write_html`], [`report::ReportContext`] |
//! | all of the above for one data set | [`calibrate`] | [`calibrate::calibrate`], [`calibrate::Calibration`] |
//! | the `ta40-calib` command line, for any robot | [`cli`] | [`cli::run`] |
//!
//! Conventions (DESIGN.md §3): metres and radians; the end-effector error is
//! `ΔX = [Δp; δφ]`, `Δp = p_measured − p_model` in the world frame and
//! `R_measured = exp([δφ]×)·R_model`; the identified vector is the reduced `ε*` of the
//! measurement kind, `ε = expand(ε*)` is what `fk_with_errors` takes. Files are written to new
//! paths only ([`Overwrite`]); user data never causes a panic, errors are [`Error`].
//!
//! ```
//! use ta40_calib::{identify, validate, IdentifyOptions, SimConfig, Simulator};
//! use ta40_calib::simulate::NoiseModel;
//! use ta40_model::{Measurement, Ta40};
//!
//! // A simulated TA-40 with 1 mm / 1 mrad errors, measured with 10 µm noise.
//! let config = SimConfig {
//!     seed: 3,
//!     noise: NoiseModel::Gaussian { position: 1e-5, orientation: 1e-5 },
//!     ..SimConfig::default()
//! };
//! let sim = Simulator::<Ta40>::new(config)?;
//! let train = sim.sample(60, 0)?.data;
//! let test = sim.sample(30, 1)?.data;
//!
//! let id = identify::identify(&train, &IdentifyOptions::pose())?;
//! assert!(id.converged);
//! let c = validate::compare(&test, Measurement::Pose, &id.errors()?)?;
//! assert!(c.after.stats.position.rms < 3e-5);
//! assert!(c.before.stats.position.rms > 50.0 * c.after.stats.position.rms);
//! # Ok::<(), ta40_calib::Error>(())
//! ```

#![warn(missing_docs)]

pub mod atomic;
pub mod calibrate;
pub mod campaign;
pub mod cli;
pub mod data;
pub mod diagnostics;
#[cfg(doctest)]
mod doc_examples;
pub mod eliminate;
mod error;
pub mod export_urdf;
pub mod generalized;
pub mod identify;
pub mod kind;
pub mod measure;
pub mod message;
pub mod model_io;
pub mod named;
pub mod output;
pub mod param;
pub mod plan;
pub mod plausibility;
mod qr;
pub mod redundancy;
pub mod register;
pub mod report;
pub mod residual;
pub mod robust;
pub mod setup;
pub mod simulate;
pub mod system;
pub mod transform;
pub mod validate;

pub use data::MeasurementSet;
pub use diagnostics::Diagnostics;
pub use error::Error;
pub use identify::{Identification, IdentifyOptions, Method};
pub use measure::MeasurementKind;
pub use model_io::CalibratedModel;
pub use output::Overwrite;
pub use simulate::{SimConfig, Simulator};
