//! `simulate`, `calibrate`, `validate`, `export`, and the output helpers `demo` shares.

use super::console::{self, say, tell};
use super::progress::{show_iteration, Progress};
use super::{
    CalibrateArgs, CliError, ExportArgs, SimulateArgs, SolverArgs, UnitArgs, ValidateArgs,
};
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
use crate::workflow::validate::{compare, ErrorStats};
use crate::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use ta40_model::{DescriptionKind, ErrorModel, Measurement};

/// A nominal-model RMS position error above this (m) suggests tracker-frame data.
const SUSPECT_FRAME_RMS: f64 = 0.05;

/// Refuses an output folder that is a file or already has something in it (a missing folder is
/// fine: [`StagingDir`] makes it once everything is written).
pub(super) fn check_out_dir(dir: &Path) -> Result<(), CliError> {
    Ok(crate::io::atomic::check_out_dir(dir)?)
}

/// Prints the joint-limit warnings of a loaded file on stderr as one line (`total`: all of them,
/// of which `warnings` are the first), unless `--quiet`.
fn warn_limits(path: &Path, warnings: &[LimitWarning], total: usize) {
    if console::quiet() {
        return;
    }
    if let Some(s) = crate::data::summarise_limits(warnings, total) {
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

/// A plausibility error names the file.
fn in_file(path: &Path, e: Error) -> CliError {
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

/// A before/after table in the layout of [`Calibration::summary_table`].
pub(super) fn stats_table(rows: &[(&str, &ErrorStats)]) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "{:<14} {:>6}  {:>27}  {:>27}",
        "set", "poses", "position µm rms/mean/max", "orientation µrad rms/mean/max"
    );
    let cells = |s: &crate::workflow::validate::Stat| {
        format!(
            "{:>8.1} {:>8.1} {:>9.1}",
            s.rms * 1e6,
            s.mean * 1e6,
            s.max * 1e6
        )
    };
    for (name, s) in rows {
        let o = s
            .orientation
            .as_ref()
            .map(cells)
            .unwrap_or_else(|| format!("{:>27}", "–"));
        let _ = writeln!(t, "{name:<14} {:>6}  {}  {o}", s.poses, cells(&s.position));
    }
    t
}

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

/// The kind `calibrate` identifies (`--position-only` or the data's) and the true `ε*` of
/// `--truth` for it, when given.
fn kind_and_truth<R: ErrorModel>(
    a: &CalibrateArgs,
    data_kind: Measurement,
) -> Result<(Measurement, Option<Vec<f64>>), CliError> {
    let kind = if a.position_only {
        Measurement::Position
    } else {
        data_kind
    };
    let truth = a
        .truth
        .as_deref()
        .map(|p| GroundTruth::read_yaml(p).map_err(CliError::from))
        .transpose()?
        .map(|t| truth_for::<R>(&t, kind))
        .transpose()?;
    Ok((kind, truth))
}

/// Writes the outputs of a calibration into `dir` (a staging folder) and returns the names
/// written, in order.
pub(super) fn write_outputs<R: ErrorModel>(
    dir: &Path,
    c: &Calibration<R>,
    ctx: &ReportContext,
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
        std::io::Write::write_all(w, c.summary_table().as_bytes())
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

pub(super) fn simulate<R: ErrorModel>(
    a: &SimulateArgs,
    progress: Progress,
) -> Result<(), CliError> {
    if a.poses == 0 {
        return Err(CliError::Usage("--poses must be at least 1".into()));
    }
    let truth_path = a.truth.clone().unwrap_or_else(|| {
        let stem = a
            .out
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "measurements".into());
        a.out.with_file_name(format!("{stem}.truth.yaml"))
    });
    if truth_path == a.out {
        return Err(CliError::Usage(
            "--truth must differ from --out".to_string(),
        ));
    }
    // Refuse before any work.
    for p in [&a.out, &truth_path] {
        if p.exists() {
            return Err(Error::OutputExists(p.clone()).into());
        }
    }
    let setup = a.setup.true_setup(a.sim.seed)?;
    if setup.is_some() && !a.elastic.payload.is_empty() {
        return Err(CliError::Usage(
            "--payload is simulated for poses and positions of the tool point, not with a campaign"
                .into(),
        ));
    }
    let (sim, payloads) =
        super::generalized::simulator(Simulator::<R>::new(a.sim.config())?, &a.elastic)?;
    let s = if let Some(setup) = &setup {
        let pb = progress.spinner(format!("simulating {} poses of the campaign", a.poses));
        let s = sim.sample_setup(setup, a.poses, a.stream);
        pb.finish_and_clear();
        s?
    } else if a.elastic.elastic || !payloads.is_empty() {
        super::generalized::sample(&sim, a.poses, a.stream, &payloads)?
    } else {
        simulate_set(&sim, a.poses, a.stream, "", progress)?
    };
    let mut truth = ground_truth(&sim, &s, progress)?;
    truth.setup = setup;
    // Each file is written atomically and refuses an existing one; the ground truth first, so
    // that the CSV never appears without it (a kill in between leaves only the truth file) and a
    // concurrent run into the same names fails at the truth before it writes anything.
    truth.write_yaml(&truth_path, Overwrite::Never)?;
    crate::atomic::test_delay();
    if let Err(e) = s.data.write_csv(&a.out, Overwrite::Never) {
        let _ = std::fs::remove_file(&truth_path);
        return Err(e.into());
    }
    say!(
        "wrote {} ({} rows of {}, {} data, seed {}, stream {}) and {} (ground truth)",
        a.out.display(),
        s.data.len(),
        R::NAME,
        s.data.reading().name(),
        a.sim.seed,
        a.stream,
        truth_path.display()
    );
    Ok(())
}

/// Whether `calibrate` streams its data (see [`CalibrateArgs::stream`]).
fn streams(a: &CalibrateArgs) -> bool {
    a.stream
        || std::fs::metadata(&a.data)
            .map(|m| m.len() > a.stream_above.saturating_mul(1 << 20))
            .unwrap_or(false)
}

/// Opens a CSV for streaming (warnings on stderr); no data rows is an error.
fn open_source<R: ErrorModel>(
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

/// `calibrate` on streamed files.
fn calibrate_streamed<R: ErrorModel>(
    a: &CalibrateArgs,
    identify: IdentifyOptions,
    progress: Progress,
) -> Result<(), CliError> {
    use crate::io::data::Samples;
    let data = open_source::<R>(&a.data, &a.units)?;
    let holdout = a
        .holdout
        .as_deref()
        .map(|h| open_source::<R>(h, &a.units))
        .transpose()?;
    let (kind, truth) = kind_and_truth::<R>(a, data.kind())?;
    if !a.no_plausibility && a.setup.targets.is_empty() && a.setup.campaign.is_none() {
        if let (Some(h), Some(p)) = (&holdout, &a.holdout) {
            crate::solve::plausibility::check_before_registration(h, &[])
                .map_err(|e| in_file(p, e))?;
        }
    }
    let (campaign, params) = a.setup.build()?;
    if a.setup.selection()?.is_some() {
        return Err(CliError::Usage(
            "--params auto cross-validates in memory: not with streamed data (--stream or a \
             file above --stream-above); choose --params all|joint-offsets|angular"
                .into(),
        ));
    }
    let options = CalibrationOptions {
        identify: IdentifyOptions { kind, ..identify },
        register: a.register,
        exclude_outliers: a.solver.exclude_outliers,
        plausibility: !a.no_plausibility,
        campaign,
        params,
        ..CalibrationOptions::default()
    };
    let pb = progress.iterations(options.identify.max_iterations);
    let c = crate::workflow::calibrate::calibrate_source(
        &data,
        holdout.as_ref().map(|h| h as &dyn Samples<R>),
        &options,
        false,
        &mut |r| show_iteration(&pb, r),
    );
    pb.finish_and_clear();
    let c = c.map_err(|e| in_file(&a.data, e))?;
    let mut facts = vec![(
        "data".to_string(),
        format!("{} (streamed, {} poses)", a.data.display(), data.len()),
    )];
    if let Some(h) = &a.holdout {
        facts.push(("held-out data".into(), h.display().to_string()));
    }
    let ctx = ReportContext {
        title: None,
        facts,
        truth,
    };
    let staging = StagingDir::new(&a.out)?;
    let files = write_outputs(staging.path(), &c, &ctx).map_err(|e| relabel(&staging, e))?;
    let dir = staging.commit()?;
    super::console::out(format_args!("{}", c.summary_table()));
    for w in c.warnings() {
        tell!("warning: {w}");
    }
    say!(
        "(streamed from {}: {} passes over the file; no per-pose residual CSVs)",
        a.data.display(),
        data.passes()
    );
    print_files(&dir, &files);
    Ok(())
}

pub(super) fn calibrate<R: ErrorModel>(
    a: &CalibrateArgs,
    progress: Progress,
) -> Result<(), CliError> {
    check_out_dir(&a.out)?;
    if a.model.model == super::ModelKind::Generalized {
        return super::generalized::calibrate::<R>(a, progress);
    }
    if streams(a) {
        let identify = identify_options(Measurement::Pose, &a.solver)?;
        return calibrate_streamed::<R>(a, identify, progress);
    }
    let identify = identify_options(Measurement::Pose, &a.solver)?;
    let (data, lines) = read_set_lines::<R>(&a.data, &a.units)?;
    let (holdout, holdout_lines) = match a.holdout.as_deref() {
        Some(h) => {
            let (s, l) = read_set_lines::<R>(h, &a.units)?;
            (Some(s), l)
        }
        None => (None, Vec::new()),
    };
    let (kind, truth) = kind_and_truth::<R>(a, data.kind())?;
    let (campaign, params) = a.setup.build()?;
    check_out_dir(&a.out)?;
    if !a.no_plausibility && campaign.is_empty() {
        // The held-out set is checked here (the calibration checks the identification set).
        if let (Some(h), Some(p)) = (&holdout, &a.holdout) {
            crate::solve::plausibility::check_before_registration(h, &holdout_lines)
                .map_err(|e| in_file(p, e))?;
        }
    }
    let options = CalibrationOptions {
        identify: IdentifyOptions { kind, ..identify },
        register: a.register,
        exclude_outliers: a.solver.exclude_outliers,
        plausibility: !a.no_plausibility,
        lines,
        holdout_lines,
        campaign,
        params,
    };
    let (c, selection) = match a.setup.selection()? {
        Some(sel) => crate::model_selection::calibrate_selected(
            &data,
            holdout.as_ref(),
            &options,
            &sel,
            &mut |_| {},
        )
        .map_err(|e| in_file(&a.data, e))?,
        None => (
            calibrate_with_progress(&data, holdout.as_ref(), &options, progress).map_err(|e| {
                match e {
                    CliError::Calib(e) => in_file(&a.data, e),
                    e => e,
                }
            })?,
            None,
        ),
    };
    let mut facts = vec![("data".to_string(), a.data.display().to_string())];
    if let Some(h) = &a.holdout {
        facts.push(("held-out data".into(), h.display().to_string()));
    }
    let ctx = ReportContext {
        title: None,
        facts,
        truth,
    };
    // Everything into a staging folder beside --out, renamed to --out when complete.
    let staging = StagingDir::new(&a.out)?;
    let files = write_outputs(staging.path(), &c, &ctx).map_err(|e| relabel(&staging, e))?;
    let dir = staging.commit()?;

    // The files are safe: now the summary.
    super::console::out(format_args!("{}", c.summary_table()));
    if let (Some(h), Some(cmp)) = (&holdout, &c.holdout) {
        say!(
            "{}",
            crate::extrapolation::strata(&data, h, &cmp.after.residuals)
        );
    }
    if let Some(s) = &selection {
        super::console::out(format_args!("{}", s.table()));
        let measured = c.holdout.as_ref().map(|h| h.after.stats.position.rms);
        say!("{}", s.prediction_line(measured));
        let sigma = options.identify.weights.position;
        say!(
            "variance components per position coordinate: instrument σ {:.1} µm (declared), \
             unmodelled floor {:.1} µm",
            sigma * 1e6,
            s.floor(sigma) * 1e6
        );
    }
    for w in c.warnings() {
        tell!("warning: {w}");
    }
    let s0 = c.identification.sigma0;
    if s0 > 3.0 && data.iter().any(|s| s.load.is_some()) {
        tell!(
            "hint: σ̂ = {s0:.1} on data with a load column: configuration- or load-dependent \
             errors (deflection)? try --model generalized"
        );
    }
    let before = c.training.before.stats.position.rms;
    if a.no_plausibility && !a.register && before > SUSPECT_FRAME_RMS {
        tell!(
            "warning: the nominal model misses the data by {before:.3} m RMS: if it is in a \
             tracker's frame, calibrate with --register (without it the base error E_0 holds \
             the tracker transform, and the calibrated model is in the tracker's frame)"
        );
    }
    if R::DESCRIPTION_KIND == DescriptionKind::DhYaml {
        say!("(the description is a DH table: calibrated.urdf is a URDF of the DH chain)");
    }
    print_files(&dir, &files);
    Ok(())
}

/// `validate` of a geometric model without per-pose output: the file is streamed (one pass,
/// memory independent of its length), the output is the in-memory path's.
fn validate_streamed<R: ErrorModel>(
    a: &ValidateArgs,
    model: &crate::CalibratedModel,
) -> Result<(), CliError> {
    use crate::data::{Samples, Transformed};
    let src = open_source::<R>(&a.data, &a.units)?;
    let moved;
    let set: &dyn Samples<R> = match (&model.registration, a.world_frame) {
        (Some(reg), false) => {
            moved = Transformed {
                inner: &src,
                transform: reg.to_isometry().inverse(),
            };
            &moved
        }
        _ => &src,
    };
    let kind = match (model.kind, set.kind()) {
        (Measurement::Pose, Measurement::Pose) => Measurement::Pose,
        _ => Measurement::Position,
    };
    let eps = model.full_errors::<R>()?;
    let c = crate::validate::compare_source(set, kind, &eps, false)?;
    say!(
        "{}: {} model ({} parameters) on {} ({} poses, {})",
        R::NAME,
        crate::kind::kind_name(model.kind),
        model.parameters.len(),
        a.data.display(),
        set.len(),
        crate::kind::kind_name(kind)
    );
    super::console::out(format_args!(
        "{}",
        stats_table(&[("before", &c.before.stats), ("after", &c.after.stats)])
    ));
    say!(
        "RMS position error {} smaller",
        ratio(c.before.stats.position.rms, c.after.stats.position.rms)
    );
    Ok(())
}

/// A model with a run-time setup used on data its campaign gives no kind for.
fn no_setup(setup: &crate::workflow::campaign::SetupRecord) -> CliError {
    CliError::Input(format!(
        "the model was calibrated with {} but the data holds no readings of that kind",
        setup.kind
    ))
}

pub(super) fn validate<R: ErrorModel>(a: &ValidateArgs) -> Result<(), CliError> {
    let model = read_model::<R>(&a.model, a.force)?;
    if model.generalized.is_none() && model.setup.is_none() && a.residuals.is_none() {
        return validate_streamed::<R>(a, &model);
    }
    let mut set = read_set_lines::<R>(&a.data, &a.units)?.0;
    if let (Some(reg), false) = (&model.registration, a.world_frame) {
        // The model was identified from tracker data registered with this transform.
        set = set.transformed(&reg.to_isometry().inverse());
    }
    let kind = match (model.kind, set.kind(), &model.setup) {
        (Measurement::Pose, Measurement::Pose, None) => Measurement::Pose,
        _ => Measurement::Position,
    };
    if model.generalized.is_some() {
        let table = super::generalized::validate::<R>(&model, &set)?;
        say!(
            "{}: {} model with {} generalized terms on {} ({} poses)",
            R::NAME,
            crate::io::kind::kind_name(model.kind),
            model.generalized.as_ref().map_or(0, |g| g.terms.len()),
            a.data.display(),
            set.len()
        );
        super::console::out(format_args!("{table}"));
        return Ok(());
    }
    let eps = model.full_errors::<R>()?;
    let c = match &model.setup {
        None => compare(&set, kind, &eps)?,
        Some(setup) => {
            // Before: the nominal arm with the campaign as given; after: both calibrated.
            let kinds = [&setup.nominal, &setup.calibrated]
                .map(|c| c.kind::<R>(&set).map(|k| k.ok_or_else(|| no_setup(setup))));
            let [before, after] = kinds;
            let (before, after) = (before??, after??);
            let zero = <R::Errors as ta40_model::FixedVector>::zeros();
            let b = crate::workflow::validate::compare_kind(
                &set,
                before.as_kind::<R>(),
                (&zero, &[]),
                (&zero, &[]),
                true,
            )?;
            let mut c = crate::workflow::validate::compare_kind(
                &set,
                after.as_kind::<R>(),
                (&eps, &[]),
                (&eps, &[]),
                true,
            )?;
            c.before = b.before;
            c
        }
    };
    if let Some(p) = &a.residuals {
        c.write_csv(p, Overwrite::Never)?;
    }
    say!(
        "{}: {} model ({} parameters) on {} ({} poses, {})",
        R::NAME,
        crate::io::kind::kind_name(model.kind),
        model.parameters.len(),
        a.data.display(),
        set.len(),
        crate::io::kind::kind_name(kind)
    );
    super::console::out(format_args!(
        "{}",
        stats_table(&[("before", &c.before.stats), ("after", &c.after.stats)])
    ));
    say!(
        "RMS position error {} smaller",
        ratio(c.before.stats.position.rms, c.after.stats.position.rms)
    );
    if let Some(p) = &a.residuals {
        say!("wrote {} (per-pose residuals)", p.display());
    }
    Ok(())
}

pub(super) fn export<R: ErrorModel>(a: &ExportArgs) -> Result<(), CliError> {
    let model = read_model::<R>(&a.model, a.force)?;
    let u = write_urdf::<R>(&model, &a.urdf_out, Overwrite::Never)?;
    say!(
        "wrote {} (corrected: {})",
        a.urdf_out.display(),
        if u.changed.is_empty() {
            "nothing".to_string()
        } else {
            u.changed.join(", ")
        }
    );
    if let Some(t) = &u.added_tip {
        say!("the calibrated tool frame is the added link {t}");
    }
    if let Some(g) = &model.generalized {
        say!(
            "the model's {} configuration- and load-dependent terms are not in the URDF (it holds \
             the geometric part only); evaluate them from the YAML",
            g.terms.len()
        );
    }
    Ok(())
}
