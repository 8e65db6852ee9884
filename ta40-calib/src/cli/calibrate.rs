//! `calibrate`: identify from a measurement CSV (loaded or streamed), diagnose, validate, write
//! the report and the calibrated YAML and URDF.

use super::commands::{
    calibrate_with_progress, check_out_dir, identify_options, in_file, open_source, print_files,
    read_set_lines, relabel, truth_for, write_outputs,
};
use super::console::{say, tell};
use super::progress::{show_iteration, Progress};
use super::{CliError, ModelArgs, SolverArgs, UnitArgs};
use crate::io::atomic::StagingDir;
use crate::io::data::MeasurementSet;
use crate::model::param::LinearSpec;
use crate::report::ReportContext;
use crate::solve::identify::IdentifyOptions;
use crate::workflow::calibrate::{Calibration, CalibrationOptions};
use crate::workflow::model_selection::{Selection, SelectionOptions};
use crate::workflow::simulate::GroundTruth;
use clap::Args;
use std::path::PathBuf;
use ta40_model::{DescriptionKind, ErrorModel, Measurement};

/// A nominal-model RMS position error above this (m) suggests tracker-frame data.
const SUSPECT_FRAME_RMS: f64 = 0.05;

/// `calibrate`.
#[derive(Debug, Clone, Args)]
pub struct CalibrateArgs {
    /// Measurement CSV (header `q1..qn` or the joint names of the description in any order,
    /// then `x,y,z[,qw,qx,qy,qz][,sigma_p][,sigma_r]`)
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// Held-out measurement CSV for validation (same frame as --data)
    #[arg(long, value_name = "FILE")]
    pub holdout: Option<PathBuf>,
    /// Identify from the positions only (also for full-pose data)
    #[arg(long)]
    pub position_only: bool,
    /// The data is in a tracker's frame: register it to the nominal model first
    #[arg(long)]
    pub register: bool,
    /// Ground truth YAML of simulated data (`simulate` writes it): shown in the report
    #[arg(long, value_name = "FILE")]
    pub truth: Option<PathBuf>,
    /// Output folder (created; must be new or empty)
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Identification options.
    #[command(flatten)]
    pub solver: SolverArgs,
    /// Units of the data.
    #[command(flatten)]
    pub units: UnitArgs,
    /// Identify even when the data fails the plausibility checks (units, degrees, a misfit no
    /// small geometric error explains)
    #[arg(long)]
    pub no_plausibility: bool,
    /// Stream the CSV files (read again for every pass) instead of loading them: memory
    /// independent of the number of poses; no per-pose residual CSVs or charts. Automatic for a
    /// data file larger than --stream-above
    #[arg(long)]
    pub stream: bool,
    /// Data files larger than this (MiB) are streamed
    #[arg(long, default_value_t = 64, value_name = "MIB")]
    pub stream_above: u64,
    /// The run-time setup and the unknowns.
    #[command(flatten)]
    pub setup: SetupArgs,
    /// The error model and the generalized basis.
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The measurement setup known at run time and the unknowns (`calibrate`).
#[derive(Debug, Clone, Default, Args)]
pub struct SetupArgs {
    /// A target on the tool at this offset from the tool frame, x,y,z in m (repeatable: target
    /// 1, 2, …; the CSV's `target` column says which one a row measured). Its offset error is
    /// identified with the arm
    #[arg(long = "target", value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub targets: Vec<String>,
    /// Campaign YAML: targets, ballbar pivots and bar, contact planes (format: docs/formats.md)
    #[arg(long, value_name = "FILE", conflicts_with = "targets")]
    pub campaign: Option<PathBuf>,
    /// The unknowns: all independent errors, the joints' zero offsets only, the angular errors
    /// only, or `auto`: the candidate (joint offsets ⊂ DH lengths and angles ⊂ all [⊂ all with
    /// the --tolerance prior]) with the best cross-validated error over postures
    #[arg(
        long,
        default_value = "all",
        value_name = "all|joint-offsets|angular|auto"
    )]
    pub params: String,
    /// With --params auto: manufacturing tolerance LENGTH,ANGLE (m, rad), the σ of a prior on
    /// every geometric error, offered as one more candidate
    #[arg(long, value_name = "LENGTH,ANGLE")]
    pub tolerance: Option<String>,
    /// Hold an unknown at a known value, NAME=VALUE in m or rad (repeatable; e.g. ey3=0.0002)
    #[arg(long = "fix", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub fixed: Vec<String>,
    /// A Gaussian prior on an unknown, NAME=VALUE±SIGMA or NAME=VALUE+-SIGMA (repeatable):
    /// a maximum a-posteriori fit whose reported σ reflects prior and data
    #[arg(
        long = "prior",
        value_name = "NAME=VALUE±SIGMA",
        allow_hyphen_values = true
    )]
    pub priors: Vec<String>,
}

impl SetupArgs {
    /// The campaign and the parametrisation asked for.
    pub fn build(&self) -> Result<(crate::workflow::campaign::Campaign, LinearSpec), crate::Error> {
        use crate::model::param::ParamSet;
        use crate::workflow::campaign::Campaign;
        let campaign = Campaign::from_options(self.campaign.as_deref(), &self.targets)?;
        let set = match self.params.trim() {
            // The selection replaces it ([`SetupArgs::selection`]).
            "auto" => ParamSet::All,
            other => ParamSet::parse(other)?,
        };
        let spec = LinearSpec {
            set,
            fixed: self
                .fixed
                .iter()
                .map(|f| LinearSpec::parse_fixed(f))
                .collect::<Result<_, _>>()?,
            priors: self
                .priors
                .iter()
                .map(|f| LinearSpec::parse_prior(f))
                .collect::<Result<_, _>>()?,
        };
        Ok((campaign, spec))
    }

    /// `--params auto` (with `--tolerance`): the selection's options; `None` otherwise.
    pub fn selection(&self) -> Result<Option<SelectionOptions>, crate::Error> {
        let tolerance = self
            .tolerance
            .as_deref()
            .map(crate::workflow::model_selection::parse_tolerance)
            .transpose()?;
        match (self.params.trim() == "auto", tolerance) {
            (true, tolerance) => Ok(Some(SelectionOptions { tolerance })),
            (false, Some(_)) => Err(crate::Error::invalid(
                "--tolerance",
                "is a candidate of --params auto; with a fixed parametrisation give --prior",
            )),
            (false, None) => Ok(None),
        }
    }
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

/// Whether `calibrate` streams its data (see [`CalibrateArgs::stream`]).
fn streams(a: &CalibrateArgs) -> bool {
    a.stream
        || std::fs::metadata(&a.data)
            .map(|m| m.len() > a.stream_above.saturating_mul(1 << 20))
            .unwrap_or(false)
}

/// The calibration options of `calibrate` for data of kind `data_kind`, and the true `ε*` of
/// `--truth`.
fn calibration_options<R: ErrorModel>(
    a: &CalibrateArgs,
    data_kind: Measurement,
) -> Result<(CalibrationOptions, Option<Vec<f64>>), CliError> {
    let (kind, truth) = kind_and_truth::<R>(a, data_kind)?;
    let (campaign, linear) = a.setup.build()?;
    if a.setup.params.trim() == "auto" && a.model.model == super::ModelKind::Generalized {
        return Err(CliError::Usage(
            "--params auto chooses among geometric parametrisations: not with --model \
             generalized"
                .into(),
        ));
    }
    let options = CalibrationOptions {
        identify: IdentifyOptions {
            kind,
            ..identify_options(Measurement::Pose, &a.solver)?
        },
        register: a.register,
        exclude_outliers: a.solver.exclude_outliers,
        plausibility: !a.no_plausibility,
        params: a.model.spec(linear)?,
        campaign,
        ..CalibrationOptions::default()
    };
    Ok((options, truth))
}

/// The report's provenance lines.
fn report_context(a: &CalibrateArgs, data: String, truth: Option<Vec<f64>>) -> ReportContext {
    let mut facts = vec![("data".to_string(), data)];
    if let Some(h) = &a.holdout {
        facts.push(("held-out data".into(), h.display().to_string()));
    }
    ReportContext {
        title: None,
        facts,
        truth,
    }
}

/// Writes the outputs into a staging folder renamed to `--out` when complete, then prints the
/// summary (the files are safe) and `notes`.
fn publish<R: ErrorModel>(
    a: &CalibrateArgs,
    c: &Calibration<R>,
    ctx: &ReportContext,
    notes: &str,
) -> Result<(PathBuf, Vec<PathBuf>), CliError> {
    let staging = StagingDir::new(&a.out)?;
    let files = write_outputs(staging.path(), c, ctx, notes).map_err(|e| relabel(&staging, e))?;
    let dir = staging.commit()?;
    super::console::out(format_args!("{}{notes}", c.summary_table()));
    Ok((dir, files))
}

/// `calibrate` on streamed files.
fn calibrate_streamed<R: ErrorModel>(
    a: &CalibrateArgs,
    progress: Progress,
) -> Result<(), CliError> {
    use crate::io::data::Samples;
    if a.model.folds > 0 {
        return Err(CliError::Usage(
            "--folds cross-validates on data in memory; not with --stream".into(),
        ));
    }
    let data = open_source::<R>(&a.data, &a.units)?;
    let holdout = a
        .holdout
        .as_deref()
        .map(|h| open_source::<R>(h, &a.units))
        .transpose()?;
    if !a.no_plausibility && a.setup.targets.is_empty() && a.setup.campaign.is_none() {
        if let (Some(h), Some(p)) = (&holdout, &a.holdout) {
            crate::solve::plausibility::check_before_registration(h, &[])
                .map_err(|e| in_file(p, e))?;
        }
    }
    if a.setup.selection()?.is_some() {
        return Err(CliError::Usage(
            "--params auto cross-validates in memory: not with streamed data (--stream or a \
             file above --stream-above); choose --params all|joint-offsets|angular"
                .into(),
        ));
    }
    let (options, truth) = calibration_options::<R>(a, data.kind())?;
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
    let data_fact = format!("{} (streamed, {} poses)", a.data.display(), data.len());
    let ctx = report_context(a, data_fact, truth);
    let (dir, files) = publish(a, &c, &ctx, "")?;
    for w in c.warnings() {
        tell!("warning: {}", super::hint::warning_message(&w));
    }
    say!(
        "(streamed from {}: {} passes over the file; no per-pose residual CSVs)",
        a.data.display(),
        data.passes()
    );
    print_files(&dir, &files);
    Ok(())
}

/// `--folds K` of a generalized calibration: the selection cross-validated on the
/// (registered) identification set.
fn cross_validation<R: ErrorModel>(
    a: &CalibrateArgs,
    c: &Calibration<R>,
    data: &MeasurementSet<R>,
    options: &CalibrationOptions,
    progress: Progress,
) -> Result<String, CliError> {
    let crate::workflow::prepare::ParamSpec::Generalized(spec) = &options.params else {
        return Ok(String::new());
    };
    if a.model.folds == 0 {
        return Ok(String::new());
    }
    let world = match &c.registration {
        Some(r) => r.to_world(data),
        None => data.clone(),
    };
    let fit = crate::workflow::generalized::FitOptions {
        identify: options.identify.clone(),
        families: spec.families.clone(),
        select: spec.select,
    };
    let pb = progress.spinner(format!(
        "{}-fold cross-validation of the selection",
        a.model.folds
    ));
    let cv = crate::workflow::generalized::cross_validate(&world, &fit, a.model.folds, 1);
    pb.finish_and_clear();
    let cv = cv?;
    Ok(format!(
        "{}-fold cross-validation (selection repeated per fold; terms {:?}): RMS position geometric {:.1} µm, generalized {:.1} µm\n",
        a.model.folds,
        cv.terms,
        cv.geometric.position.rms * 1e6,
        cv.generalized.position.rms * 1e6
    ))
}

pub(super) fn calibrate<R: ErrorModel>(
    a: &CalibrateArgs,
    progress: Progress,
) -> Result<(), CliError> {
    check_out_dir(&a.out)?;
    if streams(a) {
        return calibrate_streamed::<R>(a, progress);
    }
    let (data, lines) = read_set_lines::<R>(&a.data, &a.units)?;
    let (holdout, holdout_lines) = match a.holdout.as_deref() {
        Some(h) => {
            let (s, l) = read_set_lines::<R>(h, &a.units)?;
            (Some(s), l)
        }
        None => (None, Vec::new()),
    };
    let (options, truth) = calibration_options::<R>(a, data.kind())?;
    let options = CalibrationOptions {
        lines,
        holdout_lines,
        ..options
    };
    check_out_dir(&a.out)?;
    if !a.no_plausibility && options.campaign.is_empty() {
        // The held-out set is checked here (the calibration checks the identification set).
        if let (Some(h), Some(p)) = (&holdout, &a.holdout) {
            crate::solve::plausibility::check_before_registration(h, &options.holdout_lines)
                .map_err(|e| in_file(p, e))?;
        }
    }
    let (c, selection) = match a.setup.selection()? {
        Some(sel) => crate::workflow::model_selection::calibrate_selected(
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
    let notes = cross_validation(a, &c, &data, &options, progress)?;
    let ctx = report_context(a, a.data.display().to_string(), truth);
    let (dir, files) = publish(a, &c, &ctx, &notes)?;
    extrapolation_and_selection(&c, &data, holdout.as_ref(), selection.as_ref(), &options);
    for w in c.warnings() {
        tell!("warning: {}", super::hint::warning_message(&w));
    }
    hints(a, &c, &data, &options);
    print_files(&dir, &files);
    Ok(())
}

/// After the summary: the held-out strata by the identification range
/// ([`crate::workflow::extrapolation`]) and, with `--params auto`, the selection's table, its
/// predicted held-out error and the variance components.
fn extrapolation_and_selection<R: ErrorModel>(
    c: &Calibration<R>,
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
    selection: Option<&Selection>,
    options: &CalibrationOptions,
) {
    if let (Some(h), Some(cmp)) = (holdout, &c.holdout) {
        say!(
            "{}",
            crate::workflow::extrapolation::strata(data, h, &cmp.after.residuals)
        );
    }
    if let Some(s) = selection {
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
}

/// What the data suggests after a calibration: a load-dependent model, a tracker frame.
fn hints<R: ErrorModel>(
    a: &CalibrateArgs,
    c: &Calibration<R>,
    data: &MeasurementSet<R>,
    options: &CalibrationOptions,
) {
    let s0 = c.identification.sigma0;
    let geometric = matches!(
        options.params,
        crate::workflow::prepare::ParamSpec::Linear(_)
    );
    if geometric && s0 > 3.0 && data.iter().any(|s| s.load.is_some()) {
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
}
