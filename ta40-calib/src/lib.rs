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
//! ## Layout
//!
//! The modules are grouped by phase; a group uses only the groups above it in this list, and no
//! modules form a cycle (a unit test scans the source for `crate::` paths to keep it so):
//!
//! | group | owns |
//! |---|---|
//! | [`io`] | measurement data (CSV), all-or-nothing outputs, named values, transforms, messages |
//! | [`model`] | measurement kinds (the solver's seam), parametrisations, residuals, run-time setups |
//! | [`solve`] | the stacked system, QR, robust losses, identification, diagnostics, registration, plausibility, elimination |
//! | [`workflow`] | campaigns, simulation, planning, the generalized model, validation, model files, calibration |
//! | [`report`] | the HTML report |
//! | [`cli`] | the `ta40-calib` command line |
//!
//! The crate's [`Error`] and the error types it wraps (`error/`) are below them all. The
//! sampling of configurations (`model::sampling`) is shared by the simulation and the planning. Every module is also reachable at the crate
//! root under its old path (`ta40_calib::identify`, `ta40_calib::data`, …).
//!
//! Conventions (docs/design.md in the repository): metres and radians; the end-effector error is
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
#![deny(unsafe_op_in_unsafe_fn)]

#[cfg(test)]
mod architecture;
#[cfg(feature = "cli")]
pub mod cli;
#[cfg(doctest)]
mod doc_examples;
mod error;
pub mod io;
pub mod model;
#[cfg(feature = "report")]
pub mod report;
pub mod solve;
pub mod workflow;

// The modules at their paths before the grouping (kept for users and other branches).
pub use io::{atomic, data, kind, message, named, output, transform};
pub use model::{measure, param, residual, setup};
pub use solve::{
    diagnostics, eliminate, frame, identify, plausibility, redundancy, register, robust, system,
    tool_offset,
};
pub use workflow::{
    calibrate, campaign, export_urdf, extrapolation, generalized, model_io, model_selection, plan,
    prepare, simulate, validate, warning,
};

pub use data::MeasurementSet;
pub use diagnostics::Diagnostics;
pub use error::{Error, Fix, Setting};
pub use identify::{Identification, IdentifyOptions, Method};
pub use measure::MeasurementKind;
pub use model_io::CalibratedModel;
pub use output::Overwrite;
pub use simulate::{SimConfig, Simulator};
pub use warning::Warning;
