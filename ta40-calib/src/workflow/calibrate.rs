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
use crate::io::data::Sample;
use crate::io::data::{MeasurementSet, Samples, Transformed};
use crate::model::measure::MeasurementKind;
use crate::model::param::{ModelErrors, Parametrisation};
use crate::model::residual::Residual;
use crate::solve::eliminate::{identify_eliminating, Elimination};
use crate::solve::frame::{FrameEstimate, FrameKind};
use crate::solve::identify::{identify_source, Identification, IdentifyOptions, IterationRecord};
use crate::solve::register::{register_source, register_targets, Registration};
use crate::solve::robust::RobustLoss;
use crate::workflow::campaign::{Campaign, CampaignKind};
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::prepare::{ParamSpec, ParametrisationSpec, Prepared};
use crate::workflow::validate::{compare_at, Comparison, ErrorStats, GroupedStats, PoseHook};
use crate::workflow::warning::Warning;
use crate::Error;
use std::fmt::Write;
use ta40_model::{ErrorModel, Measurement};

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
    /// The measurement frame fitted with the parameters ([`crate::solve::frame`]), when `--register`
    /// met a parametrisation without the base frame's errors.
    pub frame: Option<crate::solve::frame::FrameEstimate>,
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
    /// The parametrisation as prepared from the data ([`crate::workflow::prepare`]).
    pub parametrisation: Box<dyn Prepared<R>>,
    /// Measured configurations of the identification set: consecutive rows at the same joint
    /// values (several targets read at one pose) count once.
    pub configurations: usize,
    /// All of its unknowns at the estimate (the identified ones of [`Identification::unknowns`]).
    pub theta: Vec<f64>,
    /// The parametrisation's reference models on both sets (the geometric part of a
    /// generalized model).
    pub references: Vec<Reference>,
    /// Held-out statistics of the calibrated model per group of the parametrisation (e.g. per
    /// payload), groups ascending.
    pub holdout_groups: Vec<(String, ErrorStats)>,
    /// The values the report plots the held-out residuals against, per pose
    /// ([`Prepared::covariates`]; empty for streamed data).
    pub holdout_covariates: Vec<Vec<f64>>,
}

/// A reference model of the parametrisation on both sets ([`Prepared::references`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Its name (`geometric`).
    pub name: String,
    /// Its statistics on the identification set.
    pub training: ErrorStats,
    /// The held-out set before (nominal) and at the reference model.
    pub holdout: Option<Comparison>,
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

/// Where the rows come from: the compiled model's own observation, or a measurement setup
/// known at run time (whose unknowns the data must be tested for: [`crate::solve::eliminate`]).
enum Observation {
    /// The tool pose or the tool point, with the compiled kept errors.
    Compiled(Measurement),
    /// Targets, a ballbar or planes of a campaign.
    RunTime(CampaignKind),
}

/// An identification with, for a run-time setup, its elimination and full setup vector.
struct Fit<R: ErrorModel> {
    identification: Identification<R>,
    setup: Option<(Elimination, Vec<f64>)>,
}

impl Observation {
    /// The campaign of the options (unknown target offsets guessed from the positions,
    /// [`crate::model::setup::guess`]), or the compiled observation without one.
    fn resolve<R: ErrorModel>(
        data: &dyn Samples<R>,
        options: &CalibrationOptions,
    ) -> Result<Self, Error> {
        let campaign = options
            .campaign
            .with_guessed_targets::<R>(data, options.register)?
            .kind::<R>(data)?;
        match campaign {
            None => Ok(Observation::Compiled(options.identify.kind)),
            Some(_) if options.register && !data.reading().has_position() => Err(Error::setting(
                Setting::Register,
                format!(
                    "{} data has no tracker frame to register",
                    data.reading().name()
                ),
            )),
            Some(c) => Ok(Observation::RunTime(c)),
        }
    }

    /// The kind whose rows are identified.
    fn kind<R: ErrorModel>(&self) -> &dyn MeasurementKind<R> {
        match self {
            Observation::Compiled(m) => m,
            Observation::RunTime(c) => c.as_kind::<R>(),
        }
    }

    /// The plausibility checks compare the data with the compiled tool point: not for targets
    /// elsewhere on the tool, distances or contacts.
    fn checks_plausibility(&self, options: &CalibrationOptions) -> bool {
        options.plausibility && matches!(self, Observation::Compiled(_))
    }

    /// The tracker → world registration, when asked for.
    fn register<R: ErrorModel>(
        &self,
        data: &dyn Samples<R>,
        register: bool,
    ) -> Result<Option<Registration>, Error> {
        if !register {
            return Ok(None);
        }
        match self {
            Observation::Compiled(_) => register_source(data).map(Some),
            Observation::RunTime(c) => register_targets(data, c.targets()).map(Some),
        }
    }

    /// Identifies the unknowns of `params` (and the setup's) from `set`; with `framed`, the
    /// measurement frame's six unknowns too (after the setup's own, [`crate::solve::frame`]).
    fn identify<R: ErrorModel>(
        &self,
        set: &dyn Samples<R>,
        (params, framed): (&dyn Parametrisation<R>, Option<&FrameKind<'_, R>>),
        options: &IdentifyOptions,
        progress: &mut dyn FnMut(&IterationRecord),
    ) -> Result<Fit<R>, Error> {
        if let Some(f) = framed {
            let out = identify_eliminating(set, f, params, options, progress)?;
            return Ok(Fit {
                identification: out.identification,
                setup: Some((out.elimination, out.setup)),
            });
        }
        match self {
            Observation::Compiled(m) => Ok(Fit {
                identification: identify_source(set, m, params, options, progress)?,
                setup: None,
            }),
            Observation::RunTime(c) => {
                let out = identify_eliminating(set, c.as_kind::<R>(), params, options, progress)?;
                Ok(Fit {
                    identification: out.identification,
                    setup: Some((out.elimination, out.setup)),
                })
            }
        }
    }

    /// What was identified of a run-time setup.
    fn setup_estimate<R: ErrorModel>(
        self,
        fit: Option<(Elimination, Vec<f64>)>,
    ) -> Option<SetupEstimate> {
        match (self, fit) {
            (Observation::RunTime(kind), Some((elimination, values))) => Some(SetupEstimate {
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
        }
    }
}

/// The identification of the final model and the screening fit whose flags are reported.
struct Screened<R: ErrorModel> {
    /// The result (the refit without the flagged poses when they were excluded).
    fit: Fit<R>,
    /// The first fit, when the result is a refit.
    first: Option<Identification<R>>,
}

impl<R: ErrorModel> Screened<R> {
    /// The fit whose flags, standardised residuals and weights are reported.
    fn screening(&self) -> &Identification<R> {
        self.first.as_ref().unwrap_or(&self.fit.identification)
    }
}

/// Identifies, and with [`CalibrationOptions::exclude_outliers`] identifies again without the
/// flagged poses (`framed`: with the measurement frame's unknowns).
fn identify_screened<R: ErrorModel>(
    train: &dyn Samples<R>,
    observation: &Observation,
    (prepared, framed): (&dyn Prepared<R>, Option<&FrameKind<'_, R>>),
    options: &CalibrationOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Screened<R>, Error> {
    let identify = IdentifyOptions {
        initial: prepared
            .initial()
            .or_else(|| options.identify.initial.clone()),
        ..options.identify.clone()
    };
    let params = (prepared.parametrisation(), framed);
    let first = observation.identify(train, params, &identify, progress)?;
    if !options.exclude_outliers || first.identification.outliers.is_empty() {
        return Ok(Screened {
            fit: first,
            first: None,
        });
    }
    let rest = Without {
        inner: train,
        skip: &first.identification.outliers,
    };
    let refit = observation.identify(&rest, params, &identify, progress)?;
    Ok(Screened {
        fit: refit,
        first: Some(first.identification),
    })
}

/// The errors of the identified model: one vector, or per sample for a parametrisation that
/// depends on it (`theta`: all of its unknowns).
fn model_errors<'a, R: ErrorModel>(
    prepared: &'a dyn Prepared<R>,
    theta: &'a [f64],
    id: &Identification<R>,
) -> Result<ModelErrors<'a, R>, Error> {
    let params = prepared.parametrisation();
    Ok(if params.depends_on_sample() {
        ModelErrors::PerSample {
            params,
            theta,
            observation: id.kind,
        }
    } else {
        ModelErrors::Constant(id.errors()?)
    })
}

/// The models a set is evaluated against: the nominal one with the setup as given, the
/// calibrated one with the identified setup.
struct Models<'a, R: ErrorModel> {
    kind: &'a dyn MeasurementKind<R>,
    /// The compiled observation, when the rows are its own (the comparison is labelled so).
    compiled: Option<Measurement>,
    calibrated: ModelErrors<'a, R>,
    setup0: Vec<f64>,
    setup: Vec<f64>,
}

/// What a pass over a set collects besides its comparison.
struct Extras<R: ErrorModel> {
    /// The held-out set's: statistics by group and covariates of the parametrisation.
    holdout: bool,
    groups: GroupedStats,
    covariates: Vec<Vec<f64>>,
    /// Configurations (consecutive rows at the same joints count once) and the last one.
    configurations: usize,
    last: Option<R::Joints>,
}

impl<R: ErrorModel> Extras<R> {
    fn new(holdout: bool) -> Self {
        Extras {
            holdout,
            groups: GroupedStats::default(),
            covariates: Vec::new(),
            configurations: 0,
            last: None,
        }
    }
}

impl<R: ErrorModel> Models<'_, R> {
    /// Before (nominal) and after (calibrated) on `set`; `extras`: also the held-out groups
    /// and covariates of `prepared`.
    fn compare(
        &self,
        set: &dyn Samples<R>,
        per_pose: bool,
        prepared: &dyn Prepared<R>,
        extras: &mut Extras<R>,
    ) -> Result<Comparison, Error> {
        let nominal = ModelErrors::<R>::nominal();
        let x = extras;
        let mut hook = |s: &Sample<R>, r: &Residual| {
            if x.last.as_ref() != Some(&s.q) {
                x.configurations += 1;
                x.last = Some(s.q);
            }
            if x.holdout {
                if let Some(key) = prepared.group(s) {
                    x.groups.add(key, r);
                }
                if per_pose && !prepared.covariate_names().is_empty() {
                    let mut v = Vec::new();
                    prepared.covariates(s, &mut v);
                    x.covariates.push(v);
                }
            }
        };
        let mut c = compare_at(
            set,
            self.kind,
            (&nominal, &self.setup0),
            (&self.calibrated, &self.setup),
            per_pose,
            Some(&mut hook as &mut PoseHook<'_, R>),
        )?;
        if let Some(k) = self.compiled {
            c.kind = k;
        }
        Ok(c)
    }

    /// `set` against each of `prepared`'s reference models.
    fn references(
        &self,
        set: &dyn Samples<R>,
        per_pose: bool,
        prepared: &dyn Prepared<R>,
    ) -> Result<Vec<(String, Comparison)>, Error> {
        let nominal = ModelErrors::<R>::nominal();
        prepared
            .references()
            .into_iter()
            .map(|(name, eps)| {
                let c = compare_at(
                    set,
                    self.kind,
                    (&nominal, &self.setup0),
                    (&ModelErrors::Constant(eps), &self.setup0),
                    per_pose,
                    None,
                )?;
                Ok((name, c))
            })
            .collect()
    }

    /// The flagged poses' residuals at the calibrated model (one more pass): `z(i)` gives the
    /// standardised residual and weight of a flagged pose.
    fn flags(
        &self,
        set: &dyn Samples<R>,
        lines: &[u64],
        z: &dyn Fn(usize) -> Option<(f64, f64)>,
    ) -> Result<Vec<Flagged>, Error> {
        let mut out = Vec::new();
        set.for_each(&mut |i, line, s| {
            if let Some((standardised, weight)) = z(i) {
                let model = R::fk_with_errors(&s.q, &self.calibrated.at(s)?);
                let r = self.kind.residual(s, &model, &self.setup);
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
    }

    /// The held-out poses beyond the threshold of the screening fit's robust σ.
    fn holdout_flags(
        &self,
        set: &dyn Samples<R>,
        lines: &[u64],
        options: &IdentifyOptions,
        scale: f64,
    ) -> Result<Vec<Flagged>, Error> {
        let z = crate::solve::identify::standardised_kind(
            set,
            self.kind,
            (&self.calibrated, &self.setup),
            &options.weights,
            scale,
        )?;
        let threshold = options.outlier_threshold;
        self.flags(set, lines, &|i| {
            z.get(i)
                .filter(|z| z.is_nan() || **z > threshold)
                .map(|&z| (z, 1.0))
        })
    }
}

/// The figures of a calibration beyond its identification: comparisons, references, flags.
struct Validated {
    configurations: usize,
    training: Comparison,
    holdout: Option<Comparison>,
    references: Vec<Reference>,
    holdout_groups: Vec<(String, ErrorStats)>,
    holdout_covariates: Vec<Vec<f64>>,
    identification_flags: Vec<Flagged>,
    holdout_flags: Vec<Flagged>,
}

/// Compares the calibrated model with the nominal one (and the references) on both sets, and
/// lists the flagged poses.
fn validate_sets<R: ErrorModel>(
    models: &Models<'_, R>,
    prepared: &dyn Prepared<R>,
    screening: &Identification<R>,
    (train, holdout): (&dyn Samples<R>, Option<&dyn Samples<R>>),
    options: &CalibrationOptions,
    per_pose: bool,
) -> Result<Validated, Error> {
    let mut train_extras = Extras::new(false);
    let training = models.compare(train, per_pose, prepared, &mut train_extras)?;
    let mut extras = Extras::new(true);
    let holdout_cmp = holdout
        .map(|h| models.compare(h, per_pose, prepared, &mut extras))
        .transpose()?;
    let mut references: Vec<Reference> = models
        .references(train, false, prepared)?
        .into_iter()
        .map(|(name, c)| Reference {
            name,
            training: c.after.stats,
            holdout: None,
        })
        .collect();
    if let Some(h) = holdout {
        for (r, (_, c)) in references
            .iter_mut()
            .zip(models.references(h, per_pose, prepared)?)
        {
            r.holdout = Some(c);
        }
    }
    let identification_flags = models.flags(train, &options.lines, &|i| {
        screening
            .outliers
            .binary_search(&i)
            .is_ok()
            .then(|| (screening.standardised[i], screening.pose_weights[i]))
    })?;
    let holdout_flags = match holdout {
        Some(h) => models.holdout_flags(
            h,
            &options.holdout_lines,
            &options.identify,
            screening.robust_scale,
        )?,
        None => Vec::new(),
    };
    Ok(Validated {
        configurations: train_extras.configurations,
        training,
        holdout: holdout_cmp,
        references,
        holdout_groups: extras.groups.stats(),
        holdout_covariates: extras.covariates,
        identification_flags,
        holdout_flags,
    })
}

/// [`calibrate`] over any [`Samples`] (e.g. a [`crate::io::data::CsvSource`], read once per pass):
/// with `per_pose` false the comparisons keep only their statistics (no per-pose residual
/// tables), so memory does not grow with the data beyond the identification's ≈ 24 bytes per
/// pose (and 48 more while registering). The steps: the observation (compiled or a run-time
/// setup), plausibility, registration, the parametrisation prepared from the data,
/// identification with outlier screening, validation.
pub fn calibrate_source<R: ErrorModel>(
    data: &dyn Samples<R>,
    holdout: Option<&dyn Samples<R>>,
    options: &CalibrationOptions,
    per_pose: bool,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Calibration<R>, Error> {
    check_target_indices(data, options.campaign.targets.len(), &options.lines)?;
    let observation = Observation::resolve(data, options)?;
    let plausibility = observation.checks_plausibility(options);
    if plausibility {
        crate::solve::plausibility::check_before_registration(data, &options.lines)?;
    } else if options.plausibility {
        crate::solve::plausibility::check_campaign_units(
            data,
            &options.lines,
            data.reading().has_position(),
        )?;
    }
    let registration = observation.register(data, options.register)?;
    let train = world(data, registration.as_ref());
    let train = train.as_ref();
    if plausibility {
        crate::solve::plausibility::check_misfit(train, options.identify.kind, options.register)?;
    }
    let kind = observation.kind::<R>();
    let prepared = options.params.prepare::<R>(
        train,
        kind,
        matches!(observation, Observation::RunTime(_)),
        &options.identify,
    )?;
    // A parametrisation without the base frame's errors cannot absorb what the nominal
    // registration leaves: the frame's six unknowns then enter the fit ([`crate::solve::frame`]).
    let framed = (options.register && !options.params.is_geometric())
        .then(|| FrameKind::new(kind))
        .transpose()?;
    let mut screened = identify_screened(
        train,
        &observation,
        (prepared.as_ref(), framed.as_ref()),
        options,
        progress,
    )?;
    let setup0 = kind.setup_initial();
    let frame = framed
        .as_ref()
        .and_then(|f| fold_frame(f, &observation, &mut screened.fit, setup0.len()));
    let registration = match (registration, &frame) {
        (Some(r), Some(f)) => Some(f.registration(&r)),
        (r, _) => r,
    };
    let train_world = world(data, registration.as_ref());
    let train = train_world.as_ref();
    let id = &screened.fit.identification;
    let theta: Vec<f64> = id.unknowns.iter().map(|u| u.value).collect();
    let models = Models {
        kind,
        compiled: match observation {
            Observation::Compiled(m) => Some(m),
            Observation::RunTime(_) => None,
        },
        calibrated: model_errors(prepared.as_ref(), &theta, id)?,
        setup: screened
            .fit
            .setup
            .as_ref()
            .map_or(setup0.clone(), |(_, v)| v.clone()),
        setup0,
    };
    let holdout_world = holdout.map(|h| world(h, registration.as_ref()));
    let v = validate_sets(
        &models,
        prepared.as_ref(),
        screened.screening(),
        (train, holdout_world.as_deref()),
        options,
        per_pose,
    )?;
    drop(models);
    let identification_poses = train.len();
    let scale = screened.screening().robust_scale;
    let Screened { fit, first } = screened;
    Ok(Calibration {
        registration,
        frame,
        outliers: OutlierReport {
            loss: options.identify.robust,
            redescending: fit.identification.redescending,
            threshold: options.identify.outlier_threshold,
            scale,
            identification: v.identification_flags,
            identification_poses,
            holdout: v.holdout_flags,
            excluded: first.is_some(),
        },
        identification: fit.identification,
        training: v.training,
        holdout: v.holdout,
        setup: observation.setup_estimate::<R>(fit.setup),
        theta,
        references: v.references,
        holdout_groups: v.holdout_groups,
        holdout_covariates: v.holdout_covariates,
        parametrisation: prepared,
        configurations: v.configurations,
    })
}

/// The measurement frame fitted with `framed` ([`crate::solve::frame`]): its estimate (folded
/// into the registration by the caller), and `fit`'s setup reduced to the campaign's own
/// `own` values (none for the compiled observation). `None` when the fit has no setup.
fn fold_frame<R: ErrorModel>(
    framed: &FrameKind<'_, R>,
    observation: &Observation,
    fit: &mut Fit<R>,
    own: usize,
) -> Option<FrameEstimate> {
    let (elimination, values) = fit.setup.take()?;
    let compiled = matches!(observation, Observation::Compiled(_));
    let estimate = FrameEstimate::new(
        framed.frame_of(&values),
        &fit.identification,
        &elimination,
        compiled,
    );
    fit.setup = (!compiled).then(|| (elimination, values[..own].to_vec()));
    Some(estimate)
}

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

/// `huber (k = 3)`, `cauchy (c = 2.385)`, `l2`.
pub fn loss_name(loss: RobustLoss) -> String {
    match loss {
        RobustLoss::None => "l2 (least squares)".into(),
        RobustLoss::Huber { k } => format!("huber (k = {k} robust σ)"),
        RobustLoss::Cauchy { c } => format!("cauchy (c = {c} robust σ)"),
        RobustLoss::Hampel { a, b, c } => format!("hampel (a, b, c = {a}, {b}, {c} robust σ)"),
    }
}

/// A before/after table in the layout of [`Calibration::summary_table`]: RMS / mean / max of
/// the position (µm) and orientation (µrad) errors per row.
pub fn stats_table(rows: &[(&str, &ErrorStats)]) -> String {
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
                 (one target offset per target, in the order of the `target` column)",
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
        self.parametrisation.store(&self.identification, &mut m)?;
        Ok(match &self.registration {
            Some(r) => m.with_registration(&r.tracker_from_world),
            None => m,
        })
    }

    /// The errors of the calibrated model (per sample for a parametrisation that depends on
    /// it, such as the generalized model).
    pub fn errors(&self) -> Result<ModelErrors<'_, R>, Error> {
        model_errors(
            self.parametrisation.as_ref(),
            &self.theta,
            &self.identification,
        )
    }

    /// What makes this calibration doubtful, one sentence each naming the likely causes (empty
    /// for a sound fit): no convergence, a fit worse than the nominal model on the
    /// identification or held-out set, σ̂ above [`SUSPECT_SIGMA0`], fewer poses than
    /// [`crate::solve::redundancy::recommended_poses`].
    pub fn warnings(&self) -> Vec<Warning> {
        let id = &self.identification;
        let mut w = Vec::new();
        if !id.converged {
            w.push(Warning::naming(
                format!(
                    "the identification did NOT converge in {} iterations: the parameters are \
                     not a least-squares minimum; raise the iteration limit, or look for a fixed \
                     parameter or a prior the data contradicts, data in the wrong units or frame, \
                     or a model that does not describe the arm",
                    id.iterations
                ),
                &[
                    Setting::IterationLimit,
                    Setting::FixedParameter,
                    Setting::Prior,
                ],
            ));
        }
        let worse = |name: &str, c: &Comparison| {
            let (b, a) = (c.before.stats.position.rms, c.after.stats.position.rms);
            (a > b).then(|| {
                Warning::naming(
                    format!(
                        "the calibrated model fits the {name} data worse than the nominal model \
                         ({:.1} µm vs {:.1} µm RMS): a fixed parameter or a prior the data \
                         contradicts, a fit that did not converge, or a held-out set of another \
                         arm or frame",
                        a * 1e6,
                        b * 1e6
                    ),
                    &[Setting::FixedParameter, Setting::Prior],
                )
            })
        };
        w.extend(worse("identification", &self.training));
        if let Some(h) = &self.holdout {
            w.extend(worse("held-out", h));
        }
        if id.sigma0 > SUSPECT_SIGMA0 {
            w.push(Warning::naming(
                format!(
                    "σ̂ = {:.2}: the residuals are {:.1}× the declared measurement σ; the declared \
                     σ are too small, or the data has errors the model does not: a measured point \
                     other than the compiled tool point (a target), deflection under load (the \
                     generalized model), a parametrisation that cannot describe the arm's errors \
                     (the joint offsets or the angular errors only: use all of them), a fixed \
                     parameter or a prior the data contradicts",
                    id.sigma0, id.sigma0
                ),
                &[
                    Setting::Target,
                    Setting::Parametrisation,
                    Setting::FixedParameter,
                    Setting::Prior,
                ],
            ));
        }
        let p = id.unknowns.len() + id.setup.len();
        let recommended = crate::solve::redundancy::recommended_poses(id.kind, p);
        if id.diagnostics.poses < recommended {
            w.push(Warning::naming(
                format!(
                    "{} poses for {p} parameters: fewer than the {recommended} recommended ({}× \
                     the parameters in rows); the σ are optimistic and outliers cannot be told \
                     from errors, measure more poses",
                    id.diagnostics.poses,
                    crate::solve::redundancy::RECOMMENDED_RATIO
                ),
                &[],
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
            "{}: {} parameters from {} ({:?}), {} iterations, {}; σ̂ = {:.3}, condition number {:.1}",
            R::NAME,
            id.unknowns.len() + id.setup.len(),
            self.rows_and_poses(),
            id.method,
            id.iterations,
            if id.converged { "converged" } else { "NOT converged" },
            id.sigma0,
            id.diagnostics.condition_number,
        );
        if let Some(line) = self.parametrisation.headline(id) {
            let _ = writeln!(t, "{line}");
        }
        let kept = R::kept(id.kind);
        if self.parametrisation.lists_unknowns() && id.unknowns.len() != kept.len()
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
            if list.is_empty() {
                let _ = writeln!(t, "unknowns: none (every one held at its given value)");
            } else {
                let _ = writeln!(t, "unknowns: {}", list.join(", "));
            }
        }
        if let Some(setup) = &self.setup {
            let _ = writeln!(t, "{}", setup.summary());
        }
        if let Some(frame) = &self.frame {
            let _ = writeln!(t, "{}", frame.summary());
        }
        let mut rows = vec![
            ("train before", &self.training.before.stats),
            ("train after", &self.training.after.stats),
        ];
        if let Some(h) = &self.holdout {
            rows.push(("held-out bef.", &h.before.stats));
            rows.push(("held-out after", &h.after.stats));
        }
        t.push_str(&stats_table(&rows));
        t.push_str(&self.outliers.summary());
        t.push_str(&self.parametrisation_summary());
        t
    }

    /// `200 poses`, or `600 rows (200 poses)` when several rows (targets) share a
    /// configuration.
    fn rows_and_poses(&self) -> String {
        let rows = self.identification.diagnostics.poses;
        // Fewer configurations than rows: targets share them (not the poses an outlier
        // exclusion left out of the identification rows).
        if self.configurations > 0 && self.configurations < rows {
            format!("{rows} rows ({} poses)", self.configurations)
        } else {
            format!("{rows} poses")
        }
    }

    /// The rows of the parametrisation's references beside the calibrated model, then each
    /// held-out group, then its sections (see [`Prepared`]).
    fn parametrisation_summary(&self) -> String {
        let mut t = String::new();
        let name = self.parametrisation.name();
        if !self.references.is_empty() {
            let mut rows: Vec<(String, ErrorStats)> = Vec::new();
            for r in &self.references {
                rows.push((format!("train {}", r.name), r.training));
            }
            rows.push((format!("train {name}"), self.training.after.stats));
            if let Some(h) = &self.holdout {
                rows.push(("held-out nominal".into(), h.before.stats));
                for r in &self.references {
                    if let Some(c) = &r.holdout {
                        rows.push((format!("held-out {}", r.name), c.after.stats));
                    }
                }
                rows.push((format!("held-out {name}"), h.after.stats));
            }
            let rows: Vec<(&str, &ErrorStats)> =
                rows.iter().map(|(n, s)| (n.as_str(), s)).collect();
            t.push_str(&stats_table(&rows));
        }
        if !self.holdout_groups.is_empty() {
            let _ = writeln!(t, "held-out, {name} model, by group:");
            let rows: Vec<(&str, &ErrorStats)> = self
                .holdout_groups
                .iter()
                .map(|(n, s)| (n.as_str(), s))
                .collect();
            t.push_str(&stats_table(&rows));
        }
        for s in self.parametrisation.sections(&self.identification) {
            if !s.title.is_empty() {
                let _ = writeln!(t, "{}:", s.title);
            }
            for l in &s.lines {
                let _ = writeln!(t, "{l}");
            }
        }
        t
    }
}
