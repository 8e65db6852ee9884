//! The `ta40-calib` command line, generic over the robot: the binary runs it for the TA-40, and
//! any generated arm gets the same commands in a few lines:
//!
//! ```no_run
//! #[derive(ta40_model::Robot)]
//! #[robot(dh = "../urdf/puma560_tool.dh.yaml")]
//! struct Puma560;
//!
//! fn main() -> std::process::ExitCode {
//!     ta40_calib::cli::run::<Puma560>()
//! }
//! ```
//!
//! Commands (each has `--help`):
//!
//! | command | what it does |
//! |---|---|
//! | `demo` | simulate the arm (1 mm / 1 mrad errors, laser-tracker noise), calibrate, validate on held-out poses, print the table, write report, data, ground truth, calibrated YAML and URDF into a new folder |
//! | `simulate` | write a simulated measurement CSV and its ground truth (YAML) |
//! | `calibrate` | identify from a CSV, diagnose, validate, write the report and the calibrated YAML and URDF |
//! | `validate` | before/after statistics of a calibrated model on a CSV |
//! | `export` | a calibrated model as URDF |
//! | `compensate` | joint commands with which the calibrated arm reaches target poses or positions |
//! | `plan` | choose the configurations to measure and predict the accuracy they will give |
//! | `new` | a ready calibration crate for another arm's URDF or DH table ([`new`]) |
//!
//! Files are only ever created new: an existing output file is an error, and an output folder
//! must be new or empty. Outputs are all or nothing: files are written under temporary names
//! beside their targets and renamed into place when complete ([`crate::io::atomic`]); a failure
//! removes everything the command wrote. Results are printed only after the files are safe.
//! Errors print `error: …` (one line, echoed input capped) on standard error and exit with
//! status 1; command-line usage errors: status 2; a closed standard output (`| head -1`) is
//! not an error (status 0, files complete); another failure to write standard output after a
//! successful command: status 3. Progress bars go to standard error and are hidden with
//! `--quiet` or when it is not a terminal.

mod calibrate;
mod commands;
pub mod compensate;
pub(crate) mod console;
mod demo;
mod demo_planned;
mod export;
mod generalized;
pub mod hint;
#[cfg(feature = "scaffold")]
pub mod new;
#[cfg(feature = "scaffold")]
mod new_python;
pub mod plan;
mod progress;
mod reach;
pub mod sim_setup;
mod simulate;
mod validate;

pub use calibrate::{CalibrateArgs, SetupArgs};
pub use demo::DemoArgs;
pub use export::ExportArgs;
pub use generalized::{ElasticArgs, ModelArgs, ModelKind};
pub use progress::Progress;
pub use simulate::SimulateArgs;
pub use validate::ValidateArgs;

use crate::solve::identify::Method;
use crate::workflow::simulate::{NoiseModel, Outliers, SimConfig, TrackerPlacement, TrueErrors};
use clap::{Args, CommandFactory, FromArgMatches, Parser, Subcommand, ValueEnum};
use std::ffi::OsString;
use std::process::ExitCode;
use ta40_model::ik::AnalyticIk;
use ta40_model::{ErrorModel, Measurement};

/// The command line.
#[derive(Debug, Clone, Parser)]
#[command(
    name = "ta40-calib",
    version,
    about = "Kinematic calibration of a serial arm from measured tool poses",
    propagate_version = true
)]
pub struct Cli {
    /// No progress bars and no joint-limit warnings (results, other warnings and errors are
    /// still printed).
    #[arg(long, short, global = true)]
    pub quiet: bool,
    /// The command to run.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Clone, Subcommand)]
pub enum Command {
    /// Simulate the arm, calibrate it, validate on held-out poses, write everything into a new folder
    ///
    /// The arm gets random geometric errors (σ 1 mm / 1 mrad by default) and is "measured" by a
    /// simulated laser tracker (σ = MPE/2, MPE = 15 µm + 6 µm/m). Prints the before/after table and
    /// writes report.html, the data CSVs, the ground truth, calibrated.yaml and calibrated.urdf.
    Demo(DemoArgs),
    /// Write a simulated measurement set (CSV) and its ground truth (YAML)
    ///
    /// Another data set of the same simulated arm (for validation) is another `--stream` with the
    /// same `--seed`.
    Simulate(SimulateArgs),
    /// Identify the geometric errors from a measurement CSV; write report, calibrated YAML and URDF
    Calibrate(CalibrateArgs),
    /// Before/after error statistics of a calibrated model on a measurement CSV
    Validate(ValidateArgs),
    /// Write a calibrated model (YAML) as a URDF that reproduces the calibrated kinematics
    Export(ExportArgs),
    /// Joint commands with which the calibrated arm reaches target poses (nominal analytic IK,
    /// then Newton steps on the calibrated model)
    Compensate(compensate::CompensateArgs),
    /// Choose the configurations to measure (D/E/O4/test-pose optimal among candidates, with
    /// the cell's constraints) and predict the accuracy they give
    Plan(plan::PlanArgs),
    /// Create a calibration crate for your own arm from its URDF or DH table
    ///
    /// Checks the description with the model compiler first (prints the chain, DH table and
    /// identifiable counts, or the error the build would give), then writes DIR: Cargo.toml
    /// (path dependencies on this ta40 checkout), src/main.rs (the derive and this command
    /// line), the description and a README. Then: cd DIR && cargo run --release -- demo.
    /// With --python: a Python package instead (pyproject.toml for maturin, src/lib.rs with
    /// the derive and the extension module); then: pip install DIR
    #[cfg(feature = "scaffold")]
    New(new::NewArgs),
}

/// How the simulated arm and its measurements are made.
#[derive(Debug, Clone, Args)]
pub struct SimArgs {
    /// Seed of the simulation (true errors, configurations, noise)
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// σ of the true translation errors (m)
    #[arg(long, default_value_t = 1e-3, value_name = "M")]
    pub sigma_translation: f64,
    /// σ of the true rotation errors (rad)
    #[arg(long, default_value_t = 1e-3, value_name = "RAD")]
    pub sigma_rotation: f64,
    /// Measurement noise model
    #[arg(long, value_enum, default_value_t = NoiseKind::Tracker)]
    pub noise: NoiseKind,
    /// σ of each position coordinate for `--noise gaussian` (m)
    #[arg(long, default_value_t = 1e-5, value_name = "M")]
    pub noise_position: f64,
    /// σ of each orientation component (rad), for `tracker` and `gaussian` noise
    #[arg(long, default_value_t = 1e-5, value_name = "RAD")]
    pub noise_orientation: f64,
    /// Measure positions only (no orientation columns)
    #[arg(long)]
    pub position_only: bool,
    /// Express the measurements in an unknown (random) tracker frame; calibration then registers them
    #[arg(long)]
    pub tracker_frame: bool,
    /// Fraction of the poses that get a gross error (0…1)
    #[arg(long, default_value_t = 0.0, value_name = "FRACTION")]
    pub outliers: f64,
    /// Size of a gross error: position offset (m) and orientation offset (rad)
    #[arg(long, default_value_t = 1e-3, value_name = "SIZE")]
    pub outlier_size: f64,
}

/// The noise models of [`SimArgs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum NoiseKind {
    /// Laser tracker: σ = MPE/2, MPE = 15 µm + 6 µm/m of distance to the tracker
    Tracker,
    /// Isotropic Gaussian (`--noise-position`, `--noise-orientation`)
    Gaussian,
    /// Noiseless
    None,
}

impl SimArgs {
    /// The simulation settings.
    pub fn config(&self) -> SimConfig {
        let noise = match self.noise {
            NoiseKind::Tracker => NoiseModel::LaserTracker {
                orientation: self.noise_orientation,
            },
            NoiseKind::Gaussian => NoiseModel::Gaussian {
                position: self.noise_position,
                orientation: self.noise_orientation,
            },
            NoiseKind::None => NoiseModel::None,
        };
        let d = SimConfig::default();
        SimConfig {
            seed: self.seed,
            kind: if self.position_only {
                Measurement::Position
            } else {
                Measurement::Pose
            },
            true_errors: TrueErrors {
                sigma_translation: self.sigma_translation,
                sigma_rotation: self.sigma_rotation,
            },
            noise,
            outliers: (self.outliers > 0.0).then_some(Outliers {
                fraction: self.outliers,
                position: self.outlier_size,
                orientation: self.outlier_size,
            }),
            tracker: if self.tracker_frame {
                TrackerPlacement::Random
            } else {
                d.tracker
            },
            ..d
        }
    }
}

/// Options of the identification.
#[derive(Debug, Clone, Args)]
pub struct SolverArgs {
    /// Solver: Levenberg–Marquardt, Gauss–Newton, or the source's single linear step
    #[arg(long, value_enum, default_value_t = Method::LevenbergMarquardt)]
    pub method: Method,
    /// Maximum number of iterations
    #[arg(long, default_value_t = 30, value_name = "N")]
    pub max_iterations: usize,
    /// Loss on each pose's standardised residual (in robust σ): huber (k = 3) bounds a gross
    /// error's influence and equals least squares on clean data; cauchy (c = 2.385) discounts
    /// gross errors more strongly; l2 is plain least squares
    #[arg(long, value_enum, default_value_t = LossArg::Huber)]
    pub loss: LossArg,
    /// Poses whose RMS standardised residual exceeds this many robust σ are flagged as outliers
    /// (listed in the summary, the report and outliers.csv)
    #[arg(long, default_value_t = crate::solve::robust::DEFAULT_THRESHOLD, value_name = "SIGMAS")]
    pub outlier_threshold: f64,
    /// Identify again without the flagged poses (the result is that second fit)
    #[arg(long)]
    pub exclude_outliers: bool,
}

/// The loss of [`SolverArgs`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LossArg {
    /// Least squares
    L2,
    /// Huber, k = 3 robust σ (the default)
    Huber,
    /// Cauchy, c = 2.385 robust σ
    Cauchy,
}

/// Cauchy's c for 95 % efficiency on Gaussian data.
pub const CAUCHY_C: f64 = 2.385;

impl From<LossArg> for crate::solve::robust::RobustLoss {
    fn from(l: LossArg) -> Self {
        match l {
            LossArg::L2 => crate::solve::robust::RobustLoss::None,
            LossArg::Huber => crate::solve::robust::DEFAULT_LOSS,
            LossArg::Cauchy => crate::solve::robust::RobustLoss::Cauchy { c: CAUCHY_C },
        }
    }
}

/// Units of a measurement CSV, converted to metres and radians on load.
#[derive(Debug, Clone, Args)]
pub struct UnitArgs {
    /// Unit of x, y, z, sigma_p and prismatic joint values in the CSV files
    #[arg(long, value_enum, default_value_t = LengthUnit::M)]
    pub length_unit: LengthUnit,
    /// Unit of revolute joint values and sigma_r in the CSV files
    #[arg(long, value_enum, default_value_t = AngleUnit::Rad)]
    pub angle_unit: AngleUnit,
}

/// `--length-unit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LengthUnit {
    /// Metres
    M,
    /// Millimetres
    Mm,
    /// Centimetres
    Cm,
    /// Inches
    In,
}

/// `--angle-unit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AngleUnit {
    /// Radians
    Rad,
    /// Degrees
    Deg,
}

impl UnitArgs {
    /// Metres and radians per unit of the data.
    pub fn factors(&self) -> (f64, f64) {
        let m = match self.length_unit {
            LengthUnit::M => 1.0,
            LengthUnit::Mm => 1e-3,
            LengthUnit::Cm => 1e-2,
            LengthUnit::In => 0.0254,
        };
        let r = match self.angle_unit {
            AngleUnit::Rad => 1.0,
            AngleUnit::Deg => std::f64::consts::PI / 180.0,
        };
        (m, r)
    }
}

/// Why a command failed.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A failure of the calibration library (data, files, identification), shown with the
    /// flags of the settings it names ([`hint::error_message`]).
    #[error("{}", hint::error_message(.0))]
    Calib(#[from] crate::Error),
    /// Options that do not make sense (or not together), e.g. `--poses 0`.
    #[error("{0}")]
    Usage(String),
    /// A file given on the command line that cannot be used as it is: empty, implausible,
    /// malformed targets, a model of another description.
    #[error("{0}")]
    Input(String),
    /// Valid input the command could not complete on, e.g. a target pose the IK cannot reach.
    #[error("{0}")]
    Failed(String),
}

/// The clap command with the robot's name in its description.
pub fn command<R: ErrorModel>() -> clap::Command {
    Cli::command().about(format!(
        "Kinematic calibration of the arm `{}` ({} joints, model compiled from {}) from measured tool poses",
        R::NAME,
        R::DOF,
        R::DESCRIPTION_FILE
    ))
}

/// Exit status of a command that succeeded (files written) whose standard output could not be
/// written for a reason other than a closed pipe.
pub const EXIT_STDOUT_FAILED: u8 = 3;

/// Parses the process's arguments and runs the command for robot `R`.
pub fn run<R: ErrorModel + AnalyticIk>() -> ExitCode {
    run_from::<R, _, _>(std::env::args_os())
}

/// [`run`] with given arguments (the first is the program name).
pub fn run_from<R, I, T>(args: I) -> ExitCode
where
    R: ErrorModel + AnalyticIk,
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match command::<R>()
        .try_get_matches_from(args)
        .and_then(|m| Cli::from_arg_matches(&m))
    {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout with status 0, usage errors to stderr with 2.
            let _ = e.print();
            return ExitCode::from(e.exit_code().clamp(0, 255) as u8);
        }
    };
    match execute::<R>(&cli) {
        Ok(()) => match console::stdout_failure() {
            None => ExitCode::SUCCESS,
            Some(what) => {
                console::tell!(
                    "error: {what}: the printed results are incomplete (the command succeeded \
                     and its files are written)"
                );
                ExitCode::from(EXIT_STDOUT_FAILED)
            }
        },
        Err(e) => {
            console::tell!("error: {}", crate::io::message::one_line(&e.to_string()));
            ExitCode::FAILURE
        }
    }
}

/// Runs a parsed command line for robot `R` (output on stdout, progress and warnings on stderr).
pub fn execute<R: ErrorModel + AnalyticIk>(cli: &Cli) -> Result<(), CliError> {
    let progress = Progress::new(cli.quiet);
    console::set_quiet(cli.quiet);
    match &cli.command {
        Command::Demo(a) => demo::demo::<R>(a, progress).map(|_| ()),
        Command::Simulate(a) => simulate::simulate::<R>(a, progress),
        Command::Calibrate(a) => calibrate::calibrate::<R>(a, progress),
        Command::Validate(a) => validate::validate::<R>(a),
        Command::Export(a) => export::export::<R>(a),
        Command::Compensate(a) => compensate::compensate::<R>(a),
        Command::Plan(a) => plan::plan::<R>(a),
        #[cfg(feature = "scaffold")]
        Command::New(a) => new::new_crate(a),
    }
}

pub use demo::{demo, DemoOutcome};
