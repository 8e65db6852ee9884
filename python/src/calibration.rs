//! `calibrate(...)` for Python: the request (the CLI's options under Python names), the run
//! through the library's one `calibrate`, and the result kept whole so that its files are the
//! CLI's files.

use crate::ops::OpResult;
use std::path::{Path, PathBuf};
use ta40_calib::atomic::StagingDir;
use ta40_calib::calibrate::{calibrate, Calibration, CalibrationOptions};
use ta40_calib::campaign::Campaign;
use ta40_calib::export_urdf::export_urdf;
use ta40_calib::param::{LinearSpec, ParamSet};
use ta40_calib::prepare::ParamSpec;
use ta40_calib::report::{write_html, ReportContext};
use ta40_calib::robust::RobustLoss;
use ta40_calib::validate::{Comparison, ErrorStats};
use ta40_calib::{IdentifyOptions, MeasurementSet, Overwrite};
use ta40_model::{ErrorModel, Measurement};

/// Where measurements come from.
#[derive(Debug, Clone)]
pub enum Source {
    /// A measurement CSV file (errors name it and the line).
    File(PathBuf),
    /// Columns already turned into the CSV's text (errors name `label` and the line).
    Text {
        /// `data` or `holdout`.
        label: &'static str,
        /// The CSV text.
        text: String,
    },
}

/// The options of a calibration, as the CLI's `calibrate` takes them.
#[derive(Debug, Clone)]
pub struct CalibrateRequest {
    /// Identification data.
    pub data: Source,
    /// Held-out data, same frame.
    pub holdout: Option<Source>,
    /// Identify from the positions only.
    pub position_only: bool,
    /// Register tracker-frame data to the nominal model first.
    pub register: bool,
    /// `huber`, `cauchy` or `l2`.
    pub loss: String,
    /// Outlier threshold in robust σ (`None`: the library's default).
    pub threshold: Option<f64>,
    /// Identify again without the flagged poses.
    pub exclude_outliers: bool,
    /// Check units, degrees and misfit first.
    pub plausibility: bool,
    /// `all`, `joint-offsets` or `angular`.
    pub params: String,
    /// `NAME=VALUE` entries.
    pub fixed: Vec<String>,
    /// `NAME=VALUE±SIGMA` entries.
    pub priors: Vec<String>,
    /// Target offsets `X,Y,Z` (m) on the tool.
    pub targets: Vec<String>,
}

/// The loss by its CLI name.
fn loss(name: &str) -> OpResult<RobustLoss> {
    let d = IdentifyOptions::default().robust;
    match name {
        "huber" => Ok(match d {
            RobustLoss::Huber { .. } => d,
            _ => RobustLoss::Huber {
                k: ta40_calib::robust::DEFAULT_THRESHOLD,
            },
        }),
        "cauchy" => Ok(RobustLoss::Cauchy { c: 2.385 }),
        "l2" | "none" => Ok(RobustLoss::None),
        other => Err(format!(
            "loss: unknown loss {other:?} (expected \"huber\", \"cauchy\" or \"l2\")"
        )),
    }
}

/// The library's options for `r`.
fn options(r: &CalibrateRequest, kind: Measurement) -> OpResult<CalibrationOptions> {
    let err = |e: ta40_calib::Error| e.to_string();
    let mut identify = match kind {
        Measurement::Pose => IdentifyOptions::pose(),
        Measurement::Position => IdentifyOptions::position(),
    };
    identify.robust = loss(&r.loss)?;
    if let Some(t) = r.threshold {
        if !(t.is_finite() && t > 0.0) {
            return Err(format!("threshold: must be a positive number, got {t}"));
        }
        identify.outlier_threshold = t;
    }
    let params = ParamSpec::Linear(LinearSpec {
        set: ParamSet::parse(&r.params).map_err(err)?,
        fixed: r
            .fixed
            .iter()
            .map(|f| LinearSpec::parse_fixed(f))
            .collect::<Result<_, _>>()
            .map_err(err)?,
        priors: r
            .priors
            .iter()
            .map(|f| LinearSpec::parse_prior(f))
            .collect::<Result<_, _>>()
            .map_err(err)?,
    });
    Ok(CalibrationOptions {
        identify,
        register: r.register,
        exclude_outliers: r.exclude_outliers,
        plausibility: r.plausibility,
        campaign: Campaign::from_options(None, &r.targets).map_err(err)?,
        params,
        ..CalibrationOptions::default()
    })
}

/// The set of a source with the line of each sample; errors name the file or column set and
/// the line.
fn read<R: ErrorModel>(source: &Source) -> OpResult<(MeasurementSet<R>, Vec<u64>)> {
    let (loaded, what) = match source {
        Source::File(path) => (
            MeasurementSet::<R>::read_csv(path).map_err(|e| e.to_string())?,
            path.display().to_string(),
        ),
        Source::Text { label, text } => (
            MeasurementSet::<R>::from_reader(text.as_bytes())
                .map_err(|e| format!("{label}: {e}"))?,
            label.to_string(),
        ),
    };
    if loaded.set.is_empty() {
        return Err(format!(
            "{what}: no measurements: the data has no rows after its header"
        ));
    }
    Ok((loaded.set, loaded.lines))
}

/// Runs the calibration of `r` on the arm `R`.
pub fn run<R: ErrorModel>(r: &CalibrateRequest) -> OpResult<CalibrationOutput> {
    // The options first, as the CLI checks its arguments before it reads a file.
    loss(&r.loss)?;
    let (set, lines) = read::<R>(&r.data)?;
    let holdout = r.holdout.as_ref().map(read::<R>).transpose()?;
    let kind = if r.position_only {
        Measurement::Position
    } else {
        set.kind()
    };
    let mut opts = options(r, kind)?;
    opts.lines = lines;
    if let Some((_, l)) = &holdout {
        opts.holdout_lines = l.clone();
    }
    let c = calibrate(&set, holdout.as_ref().map(|(s, _)| s), &opts, &mut |_| {})
        .map_err(|e| e.to_string())?;
    CalibrationOutput::new(c)
}

/// Before/after statistics of one set (m, rad).
#[derive(Debug, Clone, Copy)]
pub struct Stats {
    /// Number of poses.
    pub poses: usize,
    /// Position error RMS, mean, max before calibration.
    pub position_before: [f64; 3],
    /// The same after.
    pub position_after: [f64; 3],
    /// Orientation error RMS, mean, max before (full-pose data).
    pub orientation_before: Option<[f64; 3]>,
    /// The same after.
    pub orientation_after: Option<[f64; 3]>,
}

impl Stats {
    fn of(c: &Comparison) -> Stats {
        let s = |e: &ErrorStats| [e.position.rms, e.position.mean, e.position.max];
        let o = |e: &ErrorStats| e.orientation.map(|o| [o.rms, o.mean, o.max]);
        Stats {
            poses: c.after.stats.poses,
            position_before: s(&c.before.stats),
            position_after: s(&c.after.stats),
            orientation_before: o(&c.before.stats),
            orientation_after: o(&c.after.stats),
        }
    }
}

/// What every calibration result offers, whatever the arm.
pub trait CalibrationFiles: Send + Sync {
    /// The calibrated model YAML (`calibrated.yaml`).
    fn model_yaml(&self) -> OpResult<String>;
    /// The calibrated URDF text (`calibrated.urdf`).
    fn urdf(&self) -> OpResult<String>;
    /// Writes the CLI's outputs into `dir` (new or empty), all or nothing; returns the names.
    fn write(&self, dir: &Path) -> OpResult<Vec<String>>;
}

struct Kept<R: ErrorModel>(Calibration<R>);

impl<R: ErrorModel> CalibrationFiles for Kept<R>
where
    Calibration<R>: Send + Sync,
{
    fn model_yaml(&self) -> OpResult<String> {
        Ok(self.0.model().map_err(|e| e.to_string())?.to_yaml())
    }

    fn urdf(&self) -> OpResult<String> {
        let model = self.0.model().map_err(|e| e.to_string())?;
        Ok(export_urdf::<R>(&model).map_err(|e| e.to_string())?.text)
    }

    fn write(&self, dir: &Path) -> OpResult<Vec<String>> {
        write_outputs(&self.0, dir).map_err(|e| e.to_string())
    }
}

/// The files of the CLI's `calibrate`, staged and published in one step.
fn write_outputs<R: ErrorModel>(
    c: &Calibration<R>,
    dir: &Path,
) -> Result<Vec<String>, ta40_calib::Error> {
    ta40_calib::atomic::check_out_dir(dir)?;
    let staging = StagingDir::new(dir)?;
    let at = |name: &str| staging.path().join(name);
    let never = Overwrite::Never;
    let mut names = vec!["calibrated.yaml", "calibrated.urdf"];
    let model = c.model()?;
    model.write_yaml(at("calibrated.yaml"), never)?;
    ta40_calib::export_urdf::write_urdf::<R>(&model, at("calibrated.urdf"), never)?;
    if !c.training.after.residuals.is_empty() {
        c.training
            .write_csv(at("residuals_identification.csv"), never)?;
        names.push("residuals_identification.csv");
    }
    if let Some(h) = c.holdout.as_ref().filter(|h| !h.after.residuals.is_empty()) {
        h.write_csv(at("residuals_holdout.csv"), never)?;
        names.push("residuals_holdout.csv");
    }
    ta40_calib::output::write_with(&at("outliers.csv"), never, |w| c.outliers.write_to(w))?;
    ta40_calib::output::write_with(&at("summary.txt"), never, |w| {
        std::io::Write::write_all(w, c.summary_table().as_bytes())
    })?;
    write_html(at("report.html"), c, &ReportContext::default(), never)?;
    names.extend(["outliers.csv", "summary.txt", "report.html"]);
    staging.commit()?;
    Ok(names.into_iter().map(String::from).collect())
}

/// A finished calibration: its figures as plain values, and the whole result for its files.
pub struct CalibrationOutput {
    /// Names of the identified unknowns (`εy3`, `δq2`, …; setup unknowns after the arm's).
    pub names: Vec<String>,
    /// Their estimates (m, rad).
    pub estimates: Vec<f64>,
    /// Their standard deviations.
    pub sigma: Vec<f64>,
    /// The full error vector ε of the calibrated arm (what `fk_with_errors` takes).
    pub errors: Vec<f64>,
    /// A-posteriori σ̂ (1 when the declared noise is right).
    pub sigma0: f64,
    /// Whether the iteration converged.
    pub converged: bool,
    /// Accepted steps.
    pub iterations: usize,
    /// Condition number of the scaled identification Jacobian.
    pub condition_number: f64,
    /// Poses used.
    pub poses: usize,
    /// 0-based indices of the flagged identification poses.
    pub outliers: Vec<usize>,
    /// Identification set before/after.
    pub training: Stats,
    /// Held-out set before/after.
    pub holdout: Option<Stats>,
    /// The CLI's summary table.
    pub summary: String,
    /// The result, for the model, the URDF and the files.
    pub files: Box<dyn CalibrationFiles>,
}

impl CalibrationOutput {
    fn new<R: ErrorModel>(c: Calibration<R>) -> OpResult<Self> {
        let id = &c.identification;
        let mut names: Vec<String> = id.unknowns.iter().map(|u| u.name.clone()).collect();
        let mut estimates: Vec<f64> = id.unknowns.iter().map(|u| u.value).collect();
        let mut sigma: Vec<f64> = id.unknowns.iter().map(|u| u.sigma).collect();
        for u in &id.setup {
            names.push(u.name.clone());
            estimates.push(u.value);
            sigma.push(u.sigma);
        }
        let errors = id.errors().map_err(|e| e.to_string())?.as_ref().to_vec();
        Ok(CalibrationOutput {
            names,
            estimates,
            sigma,
            errors,
            sigma0: id.sigma0,
            converged: id.converged,
            iterations: id.iterations,
            condition_number: id.diagnostics.condition_number,
            poses: id.diagnostics.poses,
            outliers: c.outliers.identification.iter().map(|f| f.index).collect(),
            training: Stats::of(&c.training),
            holdout: c.holdout.as_ref().map(Stats::of),
            summary: c.summary_table(),
            files: Box::new(Kept(c)),
        })
    }
}
