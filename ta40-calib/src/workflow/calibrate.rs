//! One calibration end to end: optional registration of tracker-frame data, identification,
//! before/after statistics on the identification set and on a held-out set, the model record
//! and a summary table — what the `calibrate` and `demo` commands run.
//!
//! ```
//! use ta40_calib::calibrate::{calibrate, CalibrationOptions};
//! use ta40_calib::simulate::{SimConfig, Simulator, TrackerPlacement};
//! use ta40_model::Ta40;
//! let sim = Simulator::<Ta40>::new(SimConfig {
//!     tracker: TrackerPlacement::Random,
//!     ..SimConfig::default()
//! })?;
//! let (train, test) = (sim.sample(80, 0)?.data, sim.sample(40, 1)?.data);
//! let options = CalibrationOptions { register: true, ..CalibrationOptions::default() };
//! let c = calibrate(&train, Some(&test), &options, &mut |_| {})?;
//! assert!(c.holdout.as_ref().unwrap().improvement() > 50.0);
//! println!("{}", c.summary_table());
//! let model = c.model()?; // write with model.write_yaml(path, Overwrite::Never)
//! assert!(model.registration.is_some());
//! # Ok::<(), ta40_calib::Error>(())
//! ```

use crate::error::Setting;
use crate::io::data::{MeasurementSet, Samples, Transformed};
use crate::model::measure::MeasurementKind;
use crate::model::param::ParamSpec;
use crate::solve::eliminate::{identify_eliminating, Elimination};
use crate::solve::identify::{Identification, IdentifyOptions, IterationRecord};
use crate::solve::register::{register_source, register_targets, Registration};
use crate::solve::robust::RobustLoss;
use crate::workflow::campaign::{Campaign, CampaignKind};
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::validate::{compare_kind, compare_source, Comparison, ErrorStats};
use crate::Error;
use std::fmt::Write;
use ta40_model::{ErrorModel, FixedVector};

/// Options of [`calibrate`].
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationOptions {
    /// How to identify (kind, method, weights, robust loss, …).
    pub identify: IdentifyOptions,
    /// The data is in an unknown tracker frame: register it to the nominal model first (the
    /// held-out set is assumed to be in the same tracker frame).
    pub register: bool,
    /// Identify again without the flagged poses (the result is that second fit; the flags are
    /// the first fit's).
    pub exclude_outliers: bool,
    /// Check the data against the nominal model before identifying ([`crate::solve::plausibility`]):
    /// units, degrees, a misfit no small geometric error explains. Default on.
    pub plausibility: bool,
    /// The CSV line of each identification sample ([`crate::io::data::Loaded::lines`]), for the
    /// outlier list; empty: samples are named by their 0-based index.
    pub lines: Vec<u64>,
    /// The same for the held-out set.
    pub holdout_lines: Vec<u64>,
    /// The measurement setup known at run time (targets, pivots, planes); empty: the compiled
    /// model's own observation ([`CalibrationOptions::identify`]'s kind).
    pub campaign: Campaign,
    /// The unknowns: all of `ε*` (default), joint offsets, fixed values, priors.
    pub params: ParamSpec,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        CalibrationOptions {
            identify: IdentifyOptions::default(),
            register: false,
            exclude_outliers: false,
            plausibility: true,
            lines: Vec::new(),
            holdout_lines: Vec::new(),
            campaign: Campaign::default(),
            params: ParamSpec::default(),
        }
    }
}

/// A pose whose RMS standardised residual exceeds the outlier threshold.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Flagged {
    /// 0-based row of its set.
    pub index: usize,
    /// Its CSV line, when known.
    pub line: Option<u64>,
    /// RMS standardised residual `u/ŝ` (in robust σ).
    pub standardised: f64,
    /// Its robust weight in the fit (1 for held-out poses, which are not fitted).
    pub weight: f64,
    /// `‖Δp‖` at the calibrated model (m).
    pub position: f64,
    /// `‖δφ‖` at the calibrated model (rad), full-pose data.
    pub orientation: Option<f64>,
}

impl Flagged {
    /// `line 12` or `pose 10`.
    pub fn place(&self) -> String {
        match self.line {
            Some(l) => format!("line {l}"),
            None => format!("pose {}", self.index),
        }
    }
}

impl OutlierReport {
    /// The loss, and the redescending stage after it when one ran.
    pub fn loss_text(&self) -> String {
        match self.redescending {
            Some(r) => format!("{}, then {}", loss_name(self.loss), loss_name(r)),
            None => loss_name(self.loss),
        }
    }
}

/// The outlier screening of a calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct OutlierReport {
    /// The loss used.
    pub loss: RobustLoss,
    /// The redescending stage that followed it, when one ran.
    pub redescending: Option<RobustLoss>,
    /// Poses beyond this many robust σ are flagged.
    pub threshold: f64,
    /// The robust σ `ŝ` in units of the declared σ.
    pub scale: f64,
    /// Flagged identification poses (of the first fit when they were excluded).
    pub identification: Vec<Flagged>,
    /// Poses of the identification set.
    pub identification_poses: usize,
    /// Flagged held-out poses (the calibrated model's residual against the same `ŝ`).
    pub holdout: Vec<Flagged>,
    /// Whether the flagged identification poses were left out of the final fit.
    pub excluded: bool,
}

/// The result of [`calibrate`]. The comparisons are in the world frame (after registration).
pub struct Calibration<R: ErrorModel> {
    /// The tracker → world registration, when the data was registered (with the frame fitted
    /// inside the identification folded in, when it was).
    pub registration: Option<Registration>,
    /// The measurement frame fitted with the parameters ([`crate::frame`]), when `--register`
    /// met a parametrisation without the base frame's errors.
    pub frame: Option<crate::frame::FrameEstimate>,
    /// The identification.
    pub identification: Identification<R>,
    /// The identification set before and after.
    pub training: Comparison,
    /// The held-out set before and after.
    pub holdout: Option<Comparison>,
    /// Flagged poses, the robust σ and the threshold.
    pub outliers: OutlierReport,
    /// The run-time setup and what was identified of it, for a campaign.
    pub setup: Option<SetupEstimate>,
}

impl SetupEstimate {
    /// The record for the model file.
    pub fn record<R: ErrorModel>(
        &self,
        id: &Identification<R>,
    ) -> crate::workflow::campaign::SetupRecord {
        let start = self.kind.as_kind::<R>().setup_initial();
        crate::workflow::campaign::SetupRecord {
            kind: self.kind.name().into(),
            nominal: self.kind.campaign(&start),
            calibrated: self.kind.campaign(&self.values),
            bar_offset: match &self.kind {
                CampaignKind::Ballbar(b)
                    if b.length == crate::model::setup::BarLength::Identified =>
                {
                    Some(b.offset_at(&self.values))
                }
                _ => None,
            },
            unknowns: id
                .setup
                .iter()
                .map(|u| crate::workflow::model_io::ParameterRecord {
                    name: u.name.clone(),
                    value: u.value,
                    sigma: u.sigma,
                })
                .collect(),
            not_identified: self
                .elimination
                .dropped
                .iter()
                .map(|d| d.to_string())
                .collect(),
        }
    }

    /// Summary lines: the kind, the count and what the data did not determine.
    pub fn summary(&self) -> String {
        let e = &self.elimination;
        let mut t = format!(
            "{}: {} target{}; {} unknowns identified ({} of the arm, {} of the setup)",
            self.kind.name(),
            self.kind.targets().len(),
            if self.kind.targets().len() == 1 {
                ""
            } else {
                "s"
            },
            e.count(),
            e.free_params.len(),
            e.free_setup.len()
        );
        if let Some(f) = &self.family {
            t.push('\n');
            t.push_str(&f.describe(e.count()));
        }
        if !e.dropped.is_empty() {
            t.push_str("\nnot identifiable from this data (held at their start):");
            for d in &e.dropped {
                t.push_str(&format!("\n  {d}"));
            }
        }
        t
    }
}

/// A campaign's setup as identified ([`crate::model::setup`], [`crate::solve::eliminate`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SetupEstimate {
    /// The kind, with its first guesses.
    pub kind: CampaignKind,
    /// All of the kind's setup unknowns at the estimate (dropped ones at their start).
    pub values: Vec<f64>,
    /// Which unknowns the data determined, and what the others are combinations of.
    pub elimination: Elimination,
    /// For target positions: the compile-time family the targets belong to.
    pub family: Option<crate::model::setup::family::FamilyCheck>,
}

/// Registers (optionally), identifies and validates.
pub fn calibrate<R: ErrorModel>(
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
    options: &CalibrationOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Calibration<R>, Error> {
    calibrate_source(
        data,
        holdout.map(|h| h as &dyn Samples<R>),
        options,
        true,
        progress,
    )
}

/// The samples of a source without some of them (sorted indices), renumbered.
struct Without<'a, R: ErrorModel> {
    inner: &'a dyn Samples<R>,
    skip: &'a [usize],
}

impl<R: ErrorModel> Samples<R> for Without<'_, R> {
    fn kind(&self) -> ta40_model::Measurement {
        self.inner.kind()
    }
    fn reading(&self) -> crate::io::data::Reading {
        self.inner.reading()
    }
    fn len(&self) -> usize {
        self.inner.len() - self.skip.len()
    }
    fn for_each(&self, f: &mut crate::io::data::Visitor<'_, R>) -> Result<(), Error> {
        let mut k = 0;
        self.inner.for_each(&mut |i, line, s| {
            if self.skip.binary_search(&i).is_ok() {
                return Ok(());
            }
            k += 1;
            f(k - 1, line, s)
        })
    }
}

/// [`calibrate`] over any [`Samples`] (e.g. a [`crate::io::data::CsvSource`], read once per pass):
/// with `per_pose` false the comparisons keep only their statistics (no per-pose residual
/// tables), so memory does not grow with the data beyond the identification's ≈ 24 bytes per
/// pose (and 48 more while registering).
pub fn calibrate_source<R: ErrorModel>(
    data: &dyn Samples<R>,
    holdout: Option<&dyn Samples<R>>,
    options: &CalibrationOptions,
    per_pose: bool,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Calibration<R>, Error> {
    check_target_indices(data, options.campaign.targets.len(), &options.lines)?;
    // Unknown target offsets get their first guess from the positions (setup::guess).
    let campaign = options
        .campaign
        .with_guessed_targets::<R>(data, options.register)?
        .kind::<R>(data)?;
    if campaign.is_some() && options.register && !data.reading().has_position() {
        return Err(Error::setting(
            Setting::Register,
            format!(
                "{} data has no tracker frame to register",
                data.reading().name()
            ),
        ));
    }
    // The plausibility checks compare the data with the compiled tool point: not for targets
    // elsewhere on the tool, distances or contacts.
    let plausibility = options.plausibility && campaign.is_none();
    if plausibility {
        crate::solve::plausibility::check_before_registration(data, &options.lines)?;
    } else if options.plausibility {
        crate::solve::plausibility::check_campaign_units(
            data,
            &options.lines,
            data.reading().has_position(),
        )?;
    }
    let registration = match (&campaign, options.register) {
        (_, false) => None,
        (Some(c), true) => Some(register_targets(data, c.targets())?),
        (None, true) => Some(register_source(data)?),
    };
    let train = world(data, registration.as_ref());
    let train = train.as_ref();
    let kind = options.identify.kind;
    if plausibility {
        crate::solve::plausibility::check_misfit(train, kind, options.register)?;
    }
    let measurement: &dyn MeasurementKind<R> = match &campaign {
        Some(c) => c.as_kind::<R>(),
        None => &options.identify.kind,
    };
    let params = options.params.build::<R>(measurement.observation())?;
    // A parametrisation without the base frame's errors cannot absorb what the nominal
    // registration leaves: the frame's six unknowns then enter the fit ([`crate::frame`]).
    let framed = (options.register && !options.params.is_geometric())
        .then(|| crate::frame::FrameKind::new(measurement))
        .transpose()?;
    let run = |set: &dyn Samples<R>,
               progress: &mut dyn FnMut(&IterationRecord)|
     -> Result<Fit<R>, Error> {
        if let Some(f) = &framed {
            let out = identify_eliminating(set, f, params.as_ref(), &options.identify, progress)?;
            return Ok((out.identification, Some((out.elimination, out.setup))));
        }
        match &campaign {
            Some(_) => {
                let out = identify_eliminating(
                    set,
                    measurement,
                    params.as_ref(),
                    &options.identify,
                    progress,
                )?;
                Ok((out.identification, Some((out.elimination, out.setup))))
            }
            None if options.params.is_geometric() => Ok((
                identify_source_with_progress(set, &options.identify, progress)?,
                None,
            )),
            None => Ok((
                crate::solve::identify::identify_source(
                    set,
                    measurement,
                    params.as_ref(),
                    &options.identify,
                    progress,
                )?,
                None,
            )),
        }
    };
    let (first, first_setup) = run(train, progress)?;
    // `first` stays the screening fit (its flags, standardised residuals and weights).
    let (identification, setup_fit, screened) =
        if options.exclude_outliers && !first.outliers.is_empty() {
            let rest = Without {
                inner: train,
                skip: &first.outliers,
            };
            let (refit, refit_setup) = run(&rest, progress)?;
            (refit, refit_setup, Some(first))
        } else {
            (first, first_setup, None)
        };
    let excluded = screened.is_some();
    let first = screened.as_ref().unwrap_or(&identification);
    let eps = identification.errors()?;
    let setup0 = measurement.setup_initial();
    // The fitted frame folds into the registration; the campaign keeps its own unknowns.
    let (setup_fit, frame) = match (&framed, setup_fit) {
        (Some(f), Some((elimination, values))) => {
            let own = setup0.len();
            let estimate = crate::frame::FrameEstimate::new(
                f.frame_of(&values),
                &identification,
                &elimination,
                campaign.is_none(),
            );
            let campaign_fit = campaign
                .is_some()
                .then(|| (elimination, values[..own].to_vec()));
            (campaign_fit, Some(estimate))
        }
        (_, fit) => (fit, None),
    };
    let registration = match (registration, &frame) {
        (Some(r), Some(f)) => Some(f.registration(&r)),
        (r, _) => r,
    };
    let train_world = world(data, registration.as_ref());
    let train = train_world.as_ref();
    let setup = setup_fit
        .as_ref()
        .map_or(setup0.clone(), |(_, v)| v.clone());
    let zero = R::Errors::zeros();
    let compare = |set: &dyn Samples<R>| match &campaign {
        None => compare_source(set, kind, &eps, per_pose),
        Some(_) => compare_kind(set, measurement, (&zero, &setup0), (&eps, &setup), per_pose),
    };
    let training = compare(train)?;
    let holdout_world = holdout.map(|h| world(h, registration.as_ref()));
    let holdout = holdout_world.as_deref().map(compare).transpose()?;
    let scale = first.robust_scale;
    let threshold = options.identify.outlier_threshold;
    // The flagged poses' residuals at the calibrated model (one more pass).
    let flags = |set: &dyn Samples<R>,
                 lines: &[u64],
                 z: &dyn Fn(usize) -> Option<(f64, f64)>|
     -> Result<Vec<Flagged>, Error> {
        let mut out = Vec::new();
        set.for_each(&mut |i, line, s| {
            if let Some((standardised, weight)) = z(i) {
                let r = measurement.residual(s, &R::fk_with_errors(&s.q, &eps), &setup);
                out.push(Flagged {
                    index: i,
                    line: line.or_else(|| lines.get(i).copied()),
                    standardised,
                    weight,
                    position: r.position_error(),
                    orientation: r.orientation_error(),
                });
            }
            Ok(())
        })?;
        Ok(out)
    };
    let identification_flags = flags(train, &options.lines, &|i| {
        first
            .outliers
            .binary_search(&i)
            .is_ok()
            .then(|| (first.standardised[i], first.pose_weights[i]))
    })?;
    let holdout_flags = match &holdout_world {
        Some(h) => {
            let z = crate::solve::identify::standardised_kind(
                h.as_ref(),
                measurement,
                (&eps, &setup),
                &options.identify.weights,
                scale,
            )?;
            flags(h.as_ref(), &options.holdout_lines, &|i| {
                z.get(i)
                    .filter(|z| z.is_nan() || **z > threshold)
                    .map(|&z| (z, 1.0))
            })?
        }
        None => Vec::new(),
    };
    let redescending = identification.redescending;
    Ok(Calibration {
        registration,
        frame,
        identification,
        training,
        holdout,
        outliers: OutlierReport {
            loss: options.identify.robust,
            redescending,
            threshold,
            scale,
            identification: identification_flags,
            identification_poses: train.len(),
            holdout: holdout_flags,
            excluded,
        },
        setup: match (campaign, setup_fit) {
            (Some(kind), Some((elimination, values))) => Some(SetupEstimate {
                family: match &kind {
                    CampaignKind::Targets(t) => {
                        crate::model::setup::family::FamilyCheck::of::<R>(&t.targets)
                    }
                    _ => None,
                },
                kind,
                values,
                elimination,
            }),
            _ => None,
        },
    })
}

/// An identification with, for a campaign, its elimination and full setup vector.
type Fit<R> = (Identification<R>, Option<(Elimination, Vec<f64>)>);

/// `set` in the world frame (with the registration's inverse, if any).
fn world<'a, R: ErrorModel>(
    set: &'a dyn Samples<R>,
    registration: Option<&Registration>,
) -> Box<dyn Samples<R> + 'a> {
    match registration {
        Some(r) => Box::new(Transformed {
            inner: set,
            transform: r.tracker_from_world.inverse(),
        }),
        None => Box::new(Borrowed(set)),
    }
}

/// A borrowed source as a boxed one.
struct Borrowed<'a, R: ErrorModel>(&'a dyn Samples<R>);

impl<R: ErrorModel> Samples<R> for Borrowed<'_, R> {
    fn kind(&self) -> ta40_model::Measurement {
        self.0.kind()
    }
    fn reading(&self) -> crate::io::data::Reading {
        self.0.reading()
    }
    fn len(&self) -> usize {
        self.0.len()
    }
    fn for_each(&self, f: &mut crate::io::data::Visitor<'_, R>) -> Result<(), Error> {
        self.0.for_each(f)
    }
}

/// [`crate::solve::identify::identify_with_progress`] over a source.
fn identify_source_with_progress<R: ErrorModel>(
    set: &dyn Samples<R>,
    options: &IdentifyOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Identification<R>, Error> {
    let params = crate::model::param::Geometric {
        observation: options.kind,
    };
    crate::solve::identify::identify_source(set, &options.kind, &params, options, progress)
}

/// `huber (k = 3)`, `cauchy (c = 2.385)`, `l2`.
pub fn loss_name(loss: RobustLoss) -> String {
    match loss {
        RobustLoss::None => "l2 (least squares)".into(),
        RobustLoss::Huber { k } => format!("huber (k = {k} robust σ)"),
        RobustLoss::Cauchy { c } => format!("cauchy (c = {c} robust σ)"),
        RobustLoss::Hampel { a, b, c } => format!("hampel (a, b, c = {a}, {b}, {c} robust σ)"),
    }
}

/// Every row's `target` names one of the campaign's `count` targets (none given: only target
/// 1, the tool point). The error names the CSV line (`lines`: each sample's, when the set does
/// not carry it) or the 1-based data row.
fn check_target_indices<R: ErrorModel>(
    data: &dyn Samples<R>,
    count: usize,
    lines: &[u64],
) -> Result<(), Error> {
    let count = count.max(1);
    data.for_each(&mut |i, line, s| {
        let k = usize::from(s.target) + 1;
        if k <= count {
            return Ok(());
        }
        let place = match line.or_else(|| lines.get(i).copied()) {
            Some(l) => format!("line {l}"),
            None => format!("data row {}", i + 1),
        };
        Err(Error::invalid(
            "measurements",
            format!(
                "{place}: target {k} does not exist: the campaign has {count} target{} \
                 (--target once per target, in the order of the `target` column)",
                if count == 1 { "" } else { "s" }
            ),
        ))
    })
}

/// σ̂ above this is a warning ([`Calibration::warnings`]): for Gaussian noise of the declared σ
/// it is 1, and above 3 even a few hundred rows of heavy-tailed noise are unlikely.
pub const SUSPECT_SIGMA0: f64 = 3.0;

/// At most this many flagged poses are listed in the summary (all are in `outliers.csv`).
const LISTED: usize = 10;

impl OutlierReport {
    /// The summary lines: how many poses were flagged, which (the first `LISTED`) and how far.
    pub fn summary(&self) -> String {
        let mut t = String::new();
        let list = |flags: &[Flagged]| {
            let mut s: Vec<String> = flags
                .iter()
                .take(LISTED)
                .map(|f| format!("{} ({:.1} σ)", f.place(), f.standardised))
                .collect();
            if flags.len() > LISTED {
                s.push(format!("… {} more", flags.len() - LISTED));
            }
            s.join(", ")
        };
        let _ = write!(
            t,
            "outliers: {} of {} identification poses flagged (RMS standardised residual > {} robust σ; \
             robust σ = {:.3} × the declared σ; loss {})",
            self.identification.len(),
            self.identification_poses,
            self.threshold,
            self.scale,
            self.loss_text()
        );
        if !self.identification.is_empty() {
            let _ = write!(t, ": {}", list(&self.identification));
            if self.excluded {
                t.push_str("; excluded from the fit");
            }
        }
        t.push('\n');
        if !self.holdout.is_empty() {
            let _ = writeln!(
                t,
                "held-out poses beyond {} robust σ: {}: {}",
                self.threshold,
                self.holdout.len(),
                list(&self.holdout)
            );
        }
        t
    }

    /// All flagged poses as CSV: `set,line,pose,standardised,weight,position_m,orientation_rad`
    /// (a header only when none was flagged).
    pub fn write_to(&self, mut w: impl std::io::Write) -> std::io::Result<()> {
        writeln!(
            w,
            "set,line,pose,standardised,weight,position_m,orientation_rad,excluded"
        )?;
        for (set, flags, excluded) in [
            ("identification", &self.identification, self.excluded),
            ("holdout", &self.holdout, false),
        ] {
            for f in flags.iter() {
                writeln!(
                    w,
                    "{set},{},{},{:?},{:?},{:?},{},{}",
                    f.line.map(|l| l.to_string()).unwrap_or_default(),
                    f.index,
                    f.standardised,
                    f.weight,
                    f.position,
                    f.orientation.map(|o| format!("{o:?}")).unwrap_or_default(),
                    excluded
                )?;
            }
        }
        Ok(())
    }
}

impl<R: ErrorModel> Calibration<R> {
    /// The model record (with the registration, if any) for [`CalibratedModel::write_yaml`].
    pub fn model(&self) -> Result<CalibratedModel, crate::Error> {
        let mut m = CalibratedModel::from_identification(&self.identification)?;
        m.setup = self.setup.as_ref().map(|s| s.record(&self.identification));
        Ok(match &self.registration {
            Some(r) => m.with_registration(&r.tracker_from_world),
            None => m,
        })
    }

    /// What makes this calibration doubtful, one sentence each naming the likely causes (empty
    /// for a sound fit): no convergence, a fit worse than the nominal model on the
    /// identification or held-out set, σ̂ above [`SUSPECT_SIGMA0`], fewer poses than
    /// [`crate::redundancy::recommended_poses`].
    pub fn warnings(&self) -> Vec<String> {
        let id = &self.identification;
        let mut w = Vec::new();
        if !id.converged {
            w.push(format!(
                "the identification did NOT converge in {} iterations: the parameters are not a \
                 least-squares minimum; raise --max-iterations, or look for fixed values or \
                 priors the data contradicts, data in the wrong units or frame, or a model that \
                 does not describe the arm",
                id.iterations
            ));
        }
        let worse = |name: &str, c: &Comparison| {
            let (b, a) = (c.before.stats.position.rms, c.after.stats.position.rms);
            (a > b).then(|| {
                format!(
                    "the calibrated model fits the {name} data worse than the nominal model \
                     ({:.1} µm vs {:.1} µm RMS): fixed values or priors the data contradicts \
                     (--fix, --prior), a fit that did not converge, or a held-out set of another \
                     arm or frame",
                    a * 1e6,
                    b * 1e6
                )
            })
        };
        w.extend(worse("identification", &self.training));
        if let Some(h) = &self.holdout {
            w.extend(worse("held-out", h));
        }
        if id.sigma0 > SUSPECT_SIGMA0 {
            w.push(format!(
                "σ̂ = {:.2}: the residuals are {:.1}× the declared measurement σ; the declared σ \
                 are too small, or the data has errors the model does not: a measured point other \
                 than the compiled tool point (a target), deflection under load (--model \
                 generalized), fixed values or priors the data contradicts",
                id.sigma0, id.sigma0
            ));
        }
        let p = id.unknowns.len() + id.setup.len();
        let recommended = crate::redundancy::recommended_poses(id.kind, p);
        if id.diagnostics.poses < recommended {
            w.push(format!(
                "{} poses for {p} parameters: fewer than the {recommended} recommended ({}× the \
                 parameters in rows); the σ are optimistic and outliers cannot be told from \
                 errors, measure more poses",
                id.diagnostics.poses,
                crate::redundancy::RECOMMENDED_RATIO
            ));
        }
        w
    }

    /// A plain-text table: RMS / mean / max of the position (µm) and orientation (µrad) errors
    /// before and after, per set, and the identification's figures.
    pub fn summary_table(&self) -> String {
        let mut t = String::new();
        let id = &self.identification;
        let _ = writeln!(
            t,
            "{}: {} parameters from {} poses ({:?}), {} iterations, {}; σ̂ = {:.3}, condition number {:.1}",
            R::NAME,
            id.unknowns.len() + id.setup.len(),
            id.diagnostics.poses,
            id.method,
            id.iterations,
            if id.converged { "converged" } else { "NOT converged" },
            id.sigma0,
            id.diagnostics.condition_number,
        );
        let kept = R::kept(id.kind);
        if id.unknowns.len() != kept.len()
            || id
                .unknowns
                .iter()
                .zip(kept)
                .any(|(u, k)| u.name != k.name())
        {
            let list: Vec<String> = id
                .unknowns
                .iter()
                .map(|u| format!("{} = {:.6e} ± {:.1e}", u.name, u.value, u.sigma))
                .collect();
            let _ = writeln!(t, "unknowns: {}", list.join(", "));
        }
        if let Some(setup) = &self.setup {
            let _ = writeln!(t, "{}", setup.summary());
        }
        if let Some(frame) = &self.frame {
            let _ = writeln!(t, "{}", frame.summary());
        }
        let _ = writeln!(
            t,
            "{:<14} {:>6}  {:>27}  {:>27}",
            "set", "poses", "position µm rms/mean/max", "orientation µrad rms/mean/max"
        );
        let mut row = |name: &str, s: &ErrorStats| {
            let p = s.position;
            let o = s
                .orientation
                .map(|o| {
                    format!(
                        "{:>8.1} {:>8.1} {:>9.1}",
                        o.rms * 1e6,
                        o.mean * 1e6,
                        o.max * 1e6
                    )
                })
                .unwrap_or_else(|| format!("{:>27}", "–"));
            let _ = writeln!(
                t,
                "{name:<14} {:>6}  {:>8.1} {:>8.1} {:>9.1}  {o}",
                s.poses,
                p.rms * 1e6,
                p.mean * 1e6,
                p.max * 1e6
            );
        };
        row("train before", &self.training.before.stats);
        row("train after", &self.training.after.stats);
        if let Some(h) = &self.holdout {
            row("held-out bef.", &h.before.stats);
            row("held-out after", &h.after.stats);
        }
        t.push_str(&self.outliers.summary());
        t
    }
}
