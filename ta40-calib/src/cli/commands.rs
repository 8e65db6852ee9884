//! What the subcommands share: reading data and models, identification options, writing and
//! listing the outputs, tables.

use super::console::{self, say, tell};
use super::progress::{show_iteration, Progress};
use super::{CliError, SolverArgs, UnitArgs};
use crate::io::atomic::StagingDir;
use crate::io::data::{LimitWarning, MeasurementSet};
use crate::io::named::values_for;
use crate::io::output::Overwrite;
use crate::report::{write_html, ReportContext};
use crate::solve::identify::IdentifyOptions;
use crate::workflow::calibrate::{calibrate as run_calibration, Calibration, CalibrationOptions};
use crate::workflow::export_urdf::write_urdf;
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::simulate::{GroundTruth, Simulation, Simulator};
use crate::Error;
use std::path::{Path, PathBuf};
use ta40_model::{ErrorModel, Measurement};

/// Refuses an output folder that is a file or already has something in it (a missing folder is
/// fine: [`StagingDir`] makes it once everything is written).
pub(super) fn check_out_dir(dir: &Path) -> Result<(), CliError> {
    Ok(crate::io::atomic::check_out_dir(dir)?)
}

/// Prints the joint-limit warnings of a loaded file on stderr as one line (`total`: all of them,
/// of which `warnings` are the first), unless `--quiet`.
pub(super) fn warn_limits(path: &Path, warnings: &[LimitWarning], total: usize) {
    if console::quiet() {
        return;
    }
    if let Some(s) = crate::io::data::summarise_limits(warnings, total) {
        tell!("warning: {}: {s}", path.display());
    }
}

/// Reads a measurement CSV in the given units (see [`UnitArgs`]), converted to metres and
/// radians, with the line of each sample; a file without data rows is an error. Joint-limit
/// warnings (of the converted values) go to stderr unless the joints are implausible anyway.
pub(super) fn read_set_lines<R: ErrorModel>(
    path: &Path,
    units: &UnitArgs,
) -> Result<(MeasurementSet<R>, Vec<u64>), CliError> {
    let loaded = MeasurementSet::<R>::read_csv(path)?;
    if loaded.set.is_empty() {
        return Err(CliError::Input(format!(
            "{}: no measurements: the file has no data rows after its header",
            path.display()
        )));
    }
    let (m, r) = units.factors();
    let set = if (m, r) == (1.0, 1.0) {
        loaded.set
    } else {
        loaded.set.converted(m, r)
    };
    let mut warnings = set.limit_warnings();
    for w in &mut warnings {
        w.line = loaded.lines.get(w.sample).copied();
    }
    if crate::solve::plausibility::check_joints(&set, &loaded.lines).is_ok() {
        warn_limits(path, &warnings, warnings.len());
    }
    Ok((set, loaded.lines))
}

/// Opens a CSV for streaming (warnings on stderr); no data rows is an error.
pub(super) fn open_source<R: ErrorModel>(
    path: &Path,
    units: &UnitArgs,
) -> Result<crate::io::data::CsvSource<R>, CliError> {
    let (m, r) = units.factors();
    let src = crate::io::data::CsvSource::<R>::open(path, m, r)?;
    if crate::io::data::Samples::is_empty(&src) {
        return Err(CliError::Input(format!(
            "{}: no measurements: the file has no data rows after its header",
            path.display()
        )));
    }
    warn_limits(path, &src.warnings, src.warning_count);
    Ok(src)
}

/// A plausibility error names the file.
pub(super) fn in_file(path: &Path, e: Error) -> CliError {
    match e {
        Error::Implausible { .. } => CliError::Input(format!(
            "{}: {} (--no-plausibility identifies anyway)",
            path.display(),
            super::hint::error_message(&e)
        )),
        e => e.into(),
    }
}

/// Reads a calibrated model; `force` turns a description mismatch into a warning.
pub(super) fn read_model<R: ErrorModel>(
    path: &Path,
    force: bool,
) -> Result<CalibratedModel, CliError> {
    match CalibratedModel::read_yaml_with::<R>(path, force) {
        Ok((m, warning)) => {
            if let Some(w) = warning {
                tell!("warning: {w} (used anyway: --force)");
            }
            Ok(m)
        }
        Err(e)
            if matches!(
                e.root(),
                Error::ModelMismatch {
                    what: "description",
                    ..
                }
            ) =>
        {
            Err(CliError::Input(format!(
                "{e}; --force uses the model anyway"
            )))
        }
        Err(e) => Err(e.into()),
    }
}

/// A write error inside a staging folder, named by the final path.
pub(super) fn relabel(staging: &StagingDir, e: CliError) -> CliError {
    match e {
        CliError::Calib(e) => CliError::Calib(staging.relabel(e)),
        e => e,
    }
}

/// `before/after` as `12.3×`, also when `after` is zero.
pub(super) fn ratio(before: f64, after: f64) -> String {
    if after > 0.0 {
        format!("{:.1}×", before / after)
    } else if before > 0.0 {
        "∞×".into()
    } else {
        "1.0×".into()
    }
}

pub(super) use crate::workflow::calibrate::stats_table;

/// The identification options of the command line for a measurement kind.
pub(super) fn identify_options(
    kind: Measurement,
    solver: &SolverArgs,
) -> Result<IdentifyOptions, CliError> {
    let t = solver.outlier_threshold;
    if !(t.is_finite() && t > 0.0) {
        return Err(CliError::Usage(format!(
            "--outlier-threshold must be a positive number of robust σ, not {t}"
        )));
    }
    Ok(IdentifyOptions {
        kind,
        method: solver.method,
        max_iterations: solver.max_iterations,
        robust: solver.loss.into(),
        outlier_threshold: t,
        ..IdentifyOptions::pose()
    })
}

/// Registration (optional), identification with a progress bar, validation.
pub(super) fn calibrate_with_progress<R: ErrorModel>(
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
    options: &CalibrationOptions,
    progress: Progress,
) -> Result<Calibration<R>, CliError> {
    let pb = progress.iterations(options.identify.max_iterations);
    let c = run_calibration(data, holdout, options, &mut |r| show_iteration(&pb, r));
    pb.finish_and_clear();
    Ok(c?)
}

/// The true `ε*` of a ground-truth file for `kind` (the exactly equivalent / best-fitting one).
pub(super) fn truth_for<R: ErrorModel>(
    truth: &GroundTruth,
    kind: Measurement,
) -> Result<Vec<f64>, CliError> {
    // Checks the robot and the full error names as well.
    truth.errors::<R>()?;
    let named = match kind {
        Measurement::Pose => &truth.equivalent_reduced_pose,
        Measurement::Position => &truth.equivalent_reduced_position,
    };
    Ok(values_for::<R>("ground truth", R::kept(kind), named)?)
}

/// Writes the outputs of a calibration into `dir` (a staging folder) and returns the names
/// written, in order.
pub(super) fn write_outputs<R: ErrorModel>(
    dir: &Path,
    c: &Calibration<R>,
    ctx: &ReportContext,
    notes: &str,
) -> Result<Vec<PathBuf>, CliError> {
    let mut files = Vec::new();
    let never = Overwrite::Never;
    let model = c.model()?;
    let name = PathBuf::from;
    let p = name("calibrated.yaml");
    model.write_yaml(dir.join(&p), never)?;
    files.push(p);
    let p = name("calibrated.urdf");
    write_urdf::<R>(&model, dir.join(&p), never)?;
    files.push(p);
    // Streamed data keeps no per-pose tables: no residual CSVs.
    if !c.training.after.residuals.is_empty() {
        let p = name("residuals_identification.csv");
        c.training.write_csv(dir.join(&p), never)?;
        files.push(p);
    }
    if let Some(h) = c.holdout.as_ref().filter(|h| !h.after.residuals.is_empty()) {
        let p = name("residuals_holdout.csv");
        h.write_csv(dir.join(&p), never)?;
        files.push(p);
    }
    let p = name("outliers.csv");
    crate::io::output::write_with(&dir.join(&p), never, |w| c.outliers.write_to(w))?;
    files.push(p);
    let p = name("summary.txt");
    crate::io::output::write_with(&dir.join(&p), never, |w| {
        std::io::Write::write_all(w, c.summary_table().as_bytes())?;
        std::io::Write::write_all(w, notes.as_bytes())
    })?;
    files.push(p);
    let p = name("report.html");
    write_html(dir.join(&p), c, ctx, never)?;
    files.push(p);
    Ok(files)
}

/// What a written file is, for the listing printed after a command.
fn describe(path: &Path) -> &'static str {
    match path.file_name().and_then(|n| n.to_str()).unwrap_or("") {
        "report.html" => "HTML report (charts, diagnostics, parameters)",
        "calibrated.yaml" => "calibrated model: ε* with σ, full ε",
        "calibrated.urdf" => "calibrated URDF (reproduces the calibrated FK)",
        "summary.txt" => "the before/after table",
        "outliers.csv" => "flagged poses: line, standardised residual, weight",
        "residuals_identification.csv" => "per-pose residuals, identification set",
        "residuals_holdout.csv" => "per-pose residuals, held-out set",
        "identification.csv" => "simulated measurements, identification set",
        "holdout.csv" => "simulated measurements, held-out set",
        "ground_truth.yaml" => "the simulated arm's true errors",
        _ => "",
    }
}

/// Prints the list of written files.
pub(super) fn print_files(dir: &Path, files: &[PathBuf]) {
    say!("wrote {}/", dir.display());
    for f in files {
        let name = f
            .file_name()
            .map(|n| n.to_string_lossy())
            .unwrap_or_default();
        say!("  {name:<30} {}", describe(f));
    }
}

/// Simulates data set `stream` with a spinner and writes nothing.
pub(super) fn simulate_set<R: ErrorModel>(
    sim: &Simulator<R>,
    poses: usize,
    stream: u64,
    what: &str,
    progress: Progress,
) -> Result<Simulation<R>, CliError> {
    let pb = progress.spinner(format!("simulating {poses} {what} poses"));
    let s = sim.sample(poses, stream);
    pb.finish_and_clear();
    Ok(s?)
}

/// The ground truth (includes two noiseless fits of the equivalent ε*) with a spinner.
pub(super) fn ground_truth<R: ErrorModel>(
    sim: &Simulator<R>,
    s: &Simulation<R>,
    progress: Progress,
) -> Result<GroundTruth, CliError> {
    let pb = progress.spinner("computing the ground truth (equivalent independent errors)");
    let t = sim.ground_truth(s);
    pb.finish_and_clear();
    Ok(t?)
}
