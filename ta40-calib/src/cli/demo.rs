//! `demo`: simulate → calibrate → validate → write everything, in a new folder.

use super::commands::{
    calibrate_with_progress, check_out_dir, ground_truth, identify_options, print_files,
    simulate_set, truth_for, write_outputs,
};
use super::{CliError, Progress, SimArgs, SolverArgs};
use crate::io::atomic::StagingDir;
use crate::io::output::Overwrite;
use crate::report::ReportContext;
use crate::workflow::calibrate::CalibrationOptions;
use crate::workflow::simulate::{NoiseModel, Simulator, TrackerPlacement};
use clap::Args;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};
use ta40_model::ErrorModel;

/// `demo`.
#[derive(Debug, Clone, Args)]
pub struct DemoArgs {
    /// Output folder: must not exist or be empty (default: a new `ta40-demo-<UTC time>` folder)
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Poses of the identification set
    #[arg(long, default_value_t = 200, value_name = "N")]
    pub poses: usize,
    /// Poses of the held-out validation set
    #[arg(long, default_value_t = 100, value_name = "N")]
    pub holdout: usize,
    /// Calibrate from N planned (D-optimal) poses instead of --poses random ones, and print
    /// them side by side with N random poses
    #[arg(long, value_name = "N")]
    pub planned: Option<usize>,
    /// Simulation options.
    #[command(flatten)]
    pub sim: SimArgs,
    /// Identification options.
    #[command(flatten)]
    pub solver: SolverArgs,
}

/// What a demo run produced.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOutcome {
    /// The output folder.
    pub dir: PathBuf,
    /// Every file written, in order.
    pub files: Vec<PathBuf>,
    /// Held-out RMS position error before and after calibration (m).
    pub holdout_rms: (f64, f64),
    /// Largest `|ε̂* − ε*_true| / σ` over the parameters (world-frame data only).
    pub max_normalised_deviation: Option<f64>,
}

/// `YYYYMMDD-HHMMSS` (UTC) of a Unix time.
fn utc_stamp(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// `ta40-demo-<UTC time>`: the default folder (made unique with `-2`, `-3`, … when it is
/// committed, see [`StagingDir::new_unique`]).
fn demo_dir_name() -> PathBuf {
    let secs = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    PathBuf::from(format!("ta40-demo-{}", utc_stamp(secs)))
}

fn noise_text(n: &NoiseModel, kind: ta40_model::Measurement) -> String {
    let pose = kind == ta40_model::Measurement::Pose;
    let o = |v: &f64| {
        if pose {
            format!(", orientation σ {:.1} µrad", v * 1e6)
        } else {
            String::new()
        }
    };
    match n {
        NoiseModel::None => "noiseless measurements".into(),
        NoiseModel::Gaussian {
            position,
            orientation,
        } => format!(
            "Gaussian noise σ {:.1} µm{}",
            position * 1e6,
            o(orientation)
        ),
        NoiseModel::LaserTracker { orientation } => format!(
            "laser-tracker noise (σ = MPE/2, MPE = 15 µm + 6 µm/m){}",
            o(orientation)
        ),
    }
}

/// Runs the demo for robot `R` and prints its table and file list.
pub fn demo<R: ErrorModel>(a: &DemoArgs, progress: Progress) -> Result<DemoOutcome, CliError> {
    let config = a.sim.config();
    // Check everything that can fail on the arguments before any work.
    let sim = Simulator::<R>::new(config)?;
    let kind = config.kind;
    let (poses, identify) = checked_counts::<R>(a, kind)?;
    let registered = config.tracker == TrackerPlacement::Random;
    // Printed once the files are written.
    let mut text = header::<R>(a, poses, registered);
    let planned = a
        .planned
        .map(|n| super::demo_planned::plan_for::<R>(&sim, n))
        .transpose()?;
    let train = match &planned {
        Some(pl) => sim.measure(&pl.configurations, 0)?,
        None => simulate_set(&sim, a.poses, 0, "identification", progress)?,
    };
    let holdout = (a.holdout > 0)
        .then(|| simulate_set(&sim, a.holdout, 1, "held-out", progress))
        .transpose()?;
    let truth = ground_truth(&sim, &train, progress)?;

    let options = CalibrationOptions {
        identify,
        register: registered,
        exclude_outliers: a.solver.exclude_outliers,
        // identification.csv: a header, then one line per pose.
        lines: (2..).take(poses).collect(),
        holdout_lines: (2..).take(a.holdout).collect(),
        ..CalibrationOptions::default()
    };
    let c = calibrate_with_progress(
        &train.data,
        holdout.as_ref().map(|h| &h.data),
        &options,
        progress,
    )?;
    text.push_str(&c.summary_table());

    // After a registration the frame-0 errors absorb its residual: no comparison with the truth.
    let true_star = (!registered)
        .then(|| truth_for::<R>(&truth, kind))
        .transpose()?;
    let max_dev = true_star
        .as_ref()
        .map(|t| largest_deviation(&c.identification, t));
    if let Some(d) = max_dev {
        let _ = writeln!(
            text,
            "{} parameters identified; largest |estimate − truth| = {d:.2} σ",
            c.identification.estimate.len()
        );
    }
    let holdout_rms = holdout_lines(&c, &mut text);
    let ctx = context::<R>(a, poses, true_star);
    let staging = match &a.out {
        Some(d) => StagingDir::new(d)?,
        None => StagingDir::new_unique(&demo_dir_name())?,
    };
    let write_all = || -> Result<Vec<PathBuf>, CliError> {
        let mut names = Vec::new();
        let n = PathBuf::from("identification.csv");
        train
            .data
            .write_csv(staging.path().join(&n), Overwrite::Never)?;
        names.push(n);
        if let Some(h) = &holdout {
            let n = PathBuf::from("holdout.csv");
            h.data
                .write_csv(staging.path().join(&n), Overwrite::Never)?;
            names.push(n);
        }
        let n = PathBuf::from("ground_truth.yaml");
        truth.write_yaml(staging.path().join(&n), Overwrite::Never)?;
        names.push(n);
        names.extend(write_outputs(staging.path(), &c, &ctx, "")?);
        Ok(names)
    };
    // Everything into a staging folder, renamed into place when complete.
    let names = write_all().map_err(|e| super::commands::relabel(&staging, e))?;
    let dir = staging.commit()?;
    let files: Vec<PathBuf> = names.iter().map(|n| dir.join(n)).collect();

    if let Some(pl) = &planned {
        text.push_str(&super::demo_planned::comparison(
            &sim,
            pl,
            holdout.as_ref().map(|h| &h.data),
        )?);
    }
    super::console::out(format_args!("{text}"));
    print_files(&dir, &files);
    Ok(DemoOutcome {
        dir,
        files,
        holdout_rms,
        max_normalised_deviation: max_dev,
    })
}

/// The pose count and identification options, checked before any work.
fn checked_counts<R: ErrorModel>(
    a: &DemoArgs,
    kind: ta40_model::Measurement,
) -> Result<(usize, crate::solve::identify::IdentifyOptions), CliError> {
    let poses = a.planned.unwrap_or(a.poses);
    if poses == 0 {
        return Err(CliError::Usage("--poses must be at least 1".into()));
    }
    let p = R::kept(kind).len();
    if let Err(e) = crate::solve::redundancy::check(kind, poses, poses * kind.rows(), p) {
        let option = if a.planned.is_some() {
            "--planned"
        } else {
            "--poses"
        };
        return Err(CliError::Usage(format!("{option} {poses}: {e}")));
    }
    let identify = identify_options(kind, &a.solver)?;
    if a.solver.max_iterations == 0 {
        return Err(CliError::Usage(
            "--max-iterations must be at least 1".into(),
        ));
    }
    if let Some(d) = &a.out {
        check_out_dir(d)?;
    }
    Ok((poses, identify))
}

/// The first two lines: the simulation and what was measured.
fn header<R: ErrorModel>(a: &DemoArgs, poses: usize, registered: bool) -> String {
    let config = a.sim.config();
    let kind = config.kind;
    let mut text = String::new();
    let _ = writeln!(
        text,
        "{} calibration demo (simulated arm, seed {}): {} identification + {} held-out poses, {}",
        R::NAME,
        config.seed,
        poses,
        a.holdout,
        match kind {
            ta40_model::Measurement::Pose => "full pose measured",
            ta40_model::Measurement::Position => "position only measured",
        }
    );
    let _ = writeln!(
        text,
        "true errors σ {:.3} mm / {:.3} mrad, {}{}",
        config.true_errors.sigma_translation * 1e3,
        config.true_errors.sigma_rotation * 1e3,
        noise_text(&config.noise, kind),
        if registered {
            ", unknown tracker frame (registered)"
        } else {
            ""
        }
    );
    text
}

/// The largest `|estimate − truth|/σ` over the parameters.
fn largest_deviation<R: ErrorModel>(
    id: &crate::solve::identify::Identification<R>,
    truth: &[f64],
) -> f64 {
    id.estimate
        .iter()
        .zip(&id.sigma)
        .zip(truth)
        .map(|((e, s), t)| ((e - t) / s).abs())
        .fold(0.0, f64::max)
}

/// The held-out line (if any) into `text`; the RMS position error before and after (of the
/// identification set without a held-out set).
fn holdout_lines<R: ErrorModel>(
    c: &crate::workflow::calibrate::Calibration<R>,
    text: &mut String,
) -> (f64, f64) {
    match &c.holdout {
        Some(h) => {
            let _ = writeln!(
                text,
                "held-out RMS position error {:.1} µm → {:.2} µm ({} smaller)",
                h.before.stats.position.rms * 1e6,
                h.after.stats.position.rms * 1e6,
                super::commands::ratio(h.before.stats.position.rms, h.after.stats.position.rms)
            );
            (h.before.stats.position.rms, h.after.stats.position.rms)
        }
        None => (
            c.training.before.stats.position.rms,
            c.training.after.stats.position.rms,
        ),
    }
}

/// The report's title and provenance.
fn context<R: ErrorModel>(a: &DemoArgs, poses: usize, truth: Option<Vec<f64>>) -> ReportContext {
    let config = a.sim.config();
    let kind = config.kind;
    ReportContext {
        title: Some(format!("{} calibration demo (simulated)", R::NAME)),
        facts: vec![
            (
                "simulation".into(),
                format!(
                    "seed {}, true errors σ {} m / {} rad, {}",
                    config.seed,
                    config.true_errors.sigma_translation,
                    config.true_errors.sigma_rotation,
                    noise_text(&config.noise, kind)
                ),
            ),
            (
                "data".into(),
                format!(
                    "{} identification poses, {} held-out poses (other stream of the same arm)",
                    poses, a.holdout
                ),
            ),
        ],
        truth,
    }
}

/// The folder name is a valid UTC time stamp.
#[cfg(test)]
mod tests {
    use super::utc_stamp;

    #[test]
    fn stamps() {
        assert_eq!(utc_stamp(0), "19700101-000000");
        assert_eq!(utc_stamp(951_782_400), "20000229-000000");
        assert_eq!(utc_stamp(1_700_000_000), "20231114-221320");
        assert_eq!(utc_stamp(4_102_444_799), "20991231-235959");
    }
}
