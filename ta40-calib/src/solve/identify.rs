//! Identification of the independent errors `ε*` from a measurement set.
//!
//! * [`Method::Linear`]: the source's one-shot linear least squares (Eq. 2.4.6–2.4.7): stack
//!   `G_e(q)` and `ΔX = X_measured ⊖ X_nominal` over all poses and solve `G_t ε* = ΔX_t` once.
//! * [`Method::GaussNewton`] and [`Method::LevenbergMarquardt`] (the default): re-linearise on
//!   the current estimate with `independent_jacobian_*_at(q, expand(ε̂*))` and residuals from
//!   `fk_with_errors(q, expand(ε̂*))` until every component of the step is below
//!   [`IdentifyOptions::step_tolerance`] times its standard deviation.
//!
//! Rows are weighted by `1/σ` ([`Weights`], or the rows' own σ columns); with a
//! [`RobustLoss`] the converged least-squares estimate is refined by IRLS. Every linear solve goes
//! through the incremental QR of the stacked system and an SVD of its small triangular factor
//! (see [`crate::solve::system`]); the covariance `σ̂²(GᵀG)⁻¹` comes from the same factors.
//!
//! ```no_run
//! use ta40_calib::data::MeasurementSet;
//! use ta40_calib::identify::{identify, IdentifyOptions};
//! use ta40_model::Ta40;
//! let data = MeasurementSet::<Ta40>::read_csv("measurements.csv")?.set;
//! let id = identify(&data, &IdentifyOptions::pose())?;
//! for p in id.parameters() {
//!     println!("{} = {:+.6} ± {:.6}", p.id, p.value, p.sigma);
//! }
//! # Ok::<(), ta40_calib::Error>(())
//! ```

use crate::io::data::{MeasurementSet, Samples};
use crate::model::measure::{MeasurementKind, MAX_ROWS};
use crate::model::param::{Geometric, ModelErrors, Parametrisation};
use crate::solve::diagnostics::{Diagnostics, DEFAULT_RANK_TOLERANCE};
use crate::solve::robust::{robust_scale, RobustLoss};
use crate::solve::system::{assemble, Assembled, ColumnScaling, Factor, Weighting, Weights};
use crate::Error;
use std::fmt;
use std::marker::PhantomData;
use ta40_model::{ErrorId, ErrorModel, Measurement};

/// The solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Method {
    /// One linear step at the initial estimate (the source's method).
    Linear,
    /// Undamped Gauss–Newton iterations.
    GaussNewton,
    /// Gauss–Newton with Levenberg–Marquardt damping (in scaled coordinates): steps that do not
    /// lower the cost are rejected and the damping raised.
    #[default]
    #[cfg_attr(feature = "cli", value(name = "lm"))]
    LevenbergMarquardt,
}

/// Options of [`identify`]. Start from [`IdentifyOptions::pose`] or
/// [`IdentifyOptions::position`] and change fields.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// Which rows to use (a full-pose set can be identified position-only).
    pub kind: Measurement,
    /// The solver.
    pub method: Method,
    /// Declared σ of the measurements (row weights `1/σ`).
    pub weights: Weights,
    /// The loss on each pose's RMS standardised residual `u_i/ŝ` (ŝ: the robust σ); default
    /// [`crate::solve::robust::DEFAULT_LOSS`] (Huber, k = 3). [`RobustLoss::None`]: least squares.
    pub robust: RobustLoss,
    /// Poses whose RMS standardised residual `u_i/ŝ` exceeds this are listed in
    /// [`Identification::outliers`] (default [`crate::solve::robust::DEFAULT_THRESHOLD`] = 3).
    pub outlier_threshold: f64,
    /// Column scaling before the SVD.
    pub scaling: ColumnScaling,
    /// Maximum number of steps (per phase: least squares, then robust refinement).
    pub max_iterations: usize,
    /// Converged when every `|δε*_j| ≤ step_tolerance · σ_j` (σ_j the parameter's standard
    /// deviation from the declared weights).
    pub step_tolerance: f64,
    /// Relative singular-value threshold of the rank test.
    pub rank_tolerance: f64,
    /// Initial damping of Levenberg–Marquardt, relative to `σ_max²` of the scaled G.
    pub initial_damping: f64,
    /// Starting estimate `ε*` (default zero: the nominal model).
    pub initial: Option<Vec<f64>>,
}

impl IdentifyOptions {
    /// Full-pose identification with the defaults.
    pub fn pose() -> Self {
        IdentifyOptions {
            kind: Measurement::Pose,
            method: Method::default(),
            weights: Weights::default(),
            robust: crate::solve::robust::DEFAULT_LOSS,
            outlier_threshold: crate::solve::robust::DEFAULT_THRESHOLD,
            scaling: ColumnScaling::default(),
            max_iterations: 30,
            step_tolerance: 1e-4,
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            initial_damping: 1e-6,
            initial: None,
        }
    }

    /// Position-only identification with the defaults.
    pub fn position() -> Self {
        IdentifyOptions {
            kind: Measurement::Position,
            ..Self::pose()
        }
    }

    /// The same options with another method.
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    fn check(&self, p: usize) -> Result<(), Error> {
        self.weights.check()?;
        self.robust.check()?;
        if !(self.outlier_threshold.is_finite() && self.outlier_threshold > 0.0) {
            return Err(Error::invalid(
                "outlier threshold",
                format!("must be positive, not {}", self.outlier_threshold),
            ));
        }
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !positive(self.step_tolerance) {
            return Err(Error::invalid("step tolerance", "must be positive"));
        }
        if !(positive(self.rank_tolerance) && self.rank_tolerance < 1.0) {
            return Err(Error::invalid("rank tolerance", "must be in (0, 1)"));
        }
        if !(self.initial_damping.is_finite() && self.initial_damping >= 0.0) {
            return Err(Error::invalid("initial damping", "must be ≥ 0"));
        }
        if self.max_iterations == 0 {
            return Err(Error::invalid("max iterations", "must be at least 1"));
        }
        if let Some(init) = &self.initial {
            if init.len() != p {
                return Err(Error::invalid(
                    "initial estimate",
                    format!("{} values for {p} parameters", init.len()),
                ));
            }
            if !init.iter().all(|v| v.is_finite()) {
                return Err(Error::invalid("initial estimate", "not finite"));
            }
        }
        Ok(())
    }
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self::pose()
    }
}

/// One identified parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameter {
    /// Which error.
    pub id: ErrorId,
    /// Estimate (m or rad).
    pub value: f64,
    /// Standard deviation `σ̂·sqrt((GᵀG)⁻¹_jj)` (m or rad).
    pub sigma: f64,
}

/// One identified unknown of a parametrisation, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// The parametrisation's name of it (`εy3`, `δq2`, …).
    pub name: String,
    /// Estimate (m or rad).
    pub value: f64,
    /// Standard deviation.
    pub sigma: f64,
}

/// The state after one step (entry 0: the starting estimate).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct IterationRecord {
    /// Accepted steps so far.
    pub iteration: usize,
    /// `Σ 2·rows·ρ(u)`: the weighted sum of squares (without a robust loss).
    pub cost: f64,
    /// RMS of `‖Δp‖` over the poses (m).
    pub rms_position: f64,
    /// RMS of `‖δφ‖` (rad), full-pose identification only.
    pub rms_orientation: Option<f64>,
    /// Largest `|δε*_j|/σ_j` of the step that led here (0 for the start).
    pub step: f64,
    /// Levenberg–Marquardt damping used for that step (relative to `σ_max²`).
    pub damping: f64,
    /// Whether the robust loss was active.
    pub robust: bool,
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Termination {
    /// [`Method::Linear`]: one step by definition.
    SingleStep,
    /// The step fell below the tolerance.
    StepBelowTolerance,
    /// Levenberg–Marquardt found no step that lowers the cost (a minimum to machine precision).
    NoImprovement,
    /// The iteration limit was reached first.
    MaxIterations,
}

/// The result of [`identify`].
pub struct Identification<R: ErrorModel> {
    /// The observation whose independent errors [`Self::estimate`] holds.
    pub kind: Measurement,
    /// The solver used.
    pub method: Method,
    /// `ε̂*`, in the order of [`ErrorModel::kept`] for `kind`.
    pub estimate: Vec<f64>,
    /// Standard deviation of each estimate.
    pub sigma: Vec<f64>,
    /// The unknowns actually identified ([`crate::model::param`]): `ε*` itself for the geometric
    /// parametrisation, else e.g. joint offsets or the free subset.
    pub unknowns: Vec<Unknown>,
    /// The measurement kind's setup unknowns as identified (target offsets, a pivot, a plane:
    /// [`MeasurementKind::setup_names`]); empty for the built-in kinds.
    pub setup: Vec<Unknown>,
    /// Covariance of [`Self::setup`] (m², rad²), `None` without setup unknowns.
    pub setup_covariance: Option<nalgebra::DMatrix<f64>>,
    /// A-posteriori standard deviation of unit weight `σ̂ = sqrt(Σ‖W·ΔX_i‖²/(rows − parameters))`
    /// over the poses not flagged as outliers: ≈ 1 when the declared σ's are right.
    pub sigma0: f64,
    /// Steps taken (accepted).
    pub iterations: usize,
    /// Evaluations of the stacked system (steps tried, including rejected ones).
    pub evaluations: usize,
    /// Why the iteration stopped.
    pub termination: Termination,
    /// `true` unless the iteration limit was hit.
    pub converged: bool,
    /// Every accepted state, from the start.
    pub history: Vec<IterationRecord>,
    /// Conditioning at the last linearisation.
    pub diagnostics: Diagnostics,
    /// Final robust weight of each pose (all 1 without a robust loss).
    pub pose_weights: Vec<f64>,
    /// The loss used ([`IdentifyOptions::robust`]).
    pub loss: RobustLoss,
    /// The redescending stage that followed the loss's fit
    /// ([`crate::solve::robust::redescending_after`]), when a pose was beyond the loss's threshold.
    pub redescending: Option<RobustLoss>,
    /// The robust σ `ŝ` of the final fit in units of the declared σ
    /// ([`crate::solve::robust::robust_scale`]): ≈ 1 when the declared σ are right.
    pub robust_scale: f64,
    /// [`IdentifyOptions::outlier_threshold`].
    pub outlier_threshold: f64,
    /// Each pose's RMS standardised residual `u_i/ŝ` at the estimate.
    pub standardised: Vec<f64>,
    /// The poses (0-based rows of the set) whose standardised residual exceeds the threshold,
    /// ascending.
    pub outliers: Vec<usize>,
    _robot: PhantomData<fn() -> R>,
}

impl<R: ErrorModel> Clone for Identification<R> {
    fn clone(&self) -> Self {
        Identification {
            kind: self.kind,
            method: self.method,
            estimate: self.estimate.clone(),
            sigma: self.sigma.clone(),
            unknowns: self.unknowns.clone(),
            setup: self.setup.clone(),
            setup_covariance: self.setup_covariance.clone(),
            sigma0: self.sigma0,
            iterations: self.iterations,
            evaluations: self.evaluations,
            termination: self.termination,
            converged: self.converged,
            history: self.history.clone(),
            diagnostics: self.diagnostics.clone(),
            pose_weights: self.pose_weights.clone(),
            loss: self.loss,
            redescending: self.redescending,
            robust_scale: self.robust_scale,
            outlier_threshold: self.outlier_threshold,
            standardised: self.standardised.clone(),
            outliers: self.outliers.clone(),
            _robot: PhantomData,
        }
    }
}

impl<R: ErrorModel> fmt::Debug for Identification<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Identification")
            .field("robot", &R::NAME)
            .field("kind", &self.kind)
            .field("method", &self.method)
            .field("parameters", &self.parameters())
            .field("sigma0", &self.sigma0)
            .field("iterations", &self.iterations)
            .field("termination", &self.termination)
            .finish_non_exhaustive()
    }
}

impl<R: ErrorModel> Identification<R> {
    /// The identified error ids ([`ErrorModel::kept`]).
    pub fn ids(&self) -> &'static [ErrorId] {
        R::kept(self.kind)
    }

    /// Id, value and σ of every parameter.
    pub fn parameters(&self) -> Vec<Parameter> {
        self.ids()
            .iter()
            .zip(&self.estimate)
            .zip(&self.sigma)
            .map(|((&id, &value), &sigma)| Parameter { id, value, sigma })
            .collect()
    }

    /// The full error vector `expand(ε̂*)`, to evaluate the calibrated arm with
    /// `fk_with_errors`.
    ///
    /// Errors when [`Self::estimate`] no longer has the kind's length (the fields are public).
    pub fn errors(&self) -> Result<R::Errors, Error> {
        R::expand_dyn(self.kind, &self.estimate).ok_or_else(|| {
            Error::invalid(
                "identification",
                format!(
                    "{} estimates for the {} {} parameters",
                    self.estimate.len(),
                    R::independent_count(self.kind),
                    self.kind
                ),
            )
        })
    }

    /// The last history entry: the fit at the estimate.
    pub fn final_record(&self) -> &IterationRecord {
        self.history
            .last()
            .expect("history starts with the initial state")
    }
}

/// The kind of a set and the kind asked for must fit (full pose needs orientations).
pub(crate) fn check_kind<R: ErrorModel>(
    set: &MeasurementSet<R>,
    kind: Measurement,
) -> Result<(), Error> {
    MeasurementKind::<R>::accepts(&kind, set)
}

/// RMS of position and orientation errors of an assembled set.
fn rms(a: &Assembled) -> (f64, Option<f64>) {
    let n = a.poses.max(1) as f64;
    (
        (a.sum_position2 / n).sqrt(),
        a.sum_orientation2.map(|o| (o / n).sqrt()),
    )
}

/// Each pose's RMS standardised residual `u_i/scale` against the arm with errors `eps`
/// (`u_i = sqrt(‖W·ΔX_i‖²/rows)`, rows whitened by their own σ or `weights`): with the
/// [`Identification::robust_scale`] of a fit, the measure its outliers were flagged by.
pub fn standardised<R: ErrorModel>(
    set: &MeasurementSet<R>,
    kind: Measurement,
    eps: &R::Errors,
    weights: &Weights,
    scale: f64,
) -> Result<Vec<f64>, Error> {
    standardised_source(set, kind, eps, weights, scale)
}

/// [`standardised`] over any [`Samples`].
pub fn standardised_source<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: Measurement,
    eps: &R::Errors,
    weights: &Weights,
    scale: f64,
) -> Result<Vec<f64>, Error> {
    check_kind(&MeasurementSet::<R>::empty(set.kind()), kind)?;
    standardised_kind(
        set,
        &kind,
        (&ModelErrors::Constant(*eps), &[]),
        weights,
        scale,
    )
}

/// [`standardised_source`] for any [`MeasurementKind`] at a model's errors (one vector, or
/// per sample: [`ModelErrors`]) with the kind's setup unknowns.
pub fn standardised_kind<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    (eps, setup): (&ModelErrors<'_, R>, &[f64]),
    weights: &Weights,
    scale: f64,
) -> Result<Vec<f64>, Error> {
    weights.check()?;
    let mut out = Vec::with_capacity(set.len());
    set.for_each(&mut |_, _, s| {
        let model = R::fk_with_errors(&s.q, &eps.at(s)?);
        let sr = kind.sample_rows(s, &model, setup, weights);
        let n = sr.rows.clamp(1, MAX_ROWS);
        let ss: f64 = (0..n)
            .map(|r| (sr.residual[r] * sr.weight[r]).powi(2))
            .sum();
        out.push((ss / n as f64).sqrt() / scale);
        Ok(())
    })?;
    Ok(out)
}

/// Identifies `ε*` from `set` (see the module documentation).
///
/// Errors: a kind mismatch, invalid options, a rank-deficient data set ([`Error::RankDeficient`]
/// naming the parameters), or a numerical failure (a diverging iteration).
pub fn identify<R: ErrorModel>(
    set: &MeasurementSet<R>,
    options: &IdentifyOptions,
) -> Result<Identification<R>, Error> {
    identify_with_progress(set, options, &mut |_| {})
}

/// [`identify`], calling `progress` with every new history entry (the start, each accepted
/// step): for a progress bar or a log.
pub fn identify_with_progress<R: ErrorModel>(
    set: &MeasurementSet<R>,
    options: &IdentifyOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Identification<R>, Error> {
    identify_kind_with_progress(set, &options.kind, options, progress)
}

/// [`identify`] with the rows of any [`MeasurementKind`] (`options.kind` is not used): the
/// unknowns are the kept errors of the kind's observation.
pub fn identify_kind<R: ErrorModel>(
    set: &MeasurementSet<R>,
    measurement: &dyn MeasurementKind<R>,
    options: &IdentifyOptions,
) -> Result<Identification<R>, Error> {
    identify_kind_with_progress(set, measurement, options, &mut |_| {})
}

/// [`identify_kind`] with a progress hook (see [`identify_with_progress`]).
pub fn identify_kind_with_progress<R: ErrorModel>(
    set: &MeasurementSet<R>,
    measurement: &dyn MeasurementKind<R>,
    options: &IdentifyOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Identification<R>, Error> {
    let params = Geometric {
        observation: measurement.observation(),
    };
    identify_with(set, measurement, &params, options, progress)
}

/// The general identification: the rows of `measurement`, the unknowns of `params`
/// ([`crate::model::param`]); `options.kind` is not used, `options.initial` (if given) is the unknowns'
/// start. The result's [`Identification::estimate`] is the observation's `ε*` (with its
/// covariance propagated from the unknowns'), [`Identification::unknowns`] the unknowns.
pub fn identify_with<R: ErrorModel>(
    set: &MeasurementSet<R>,
    measurement: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    options: &IdentifyOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Identification<R>, Error> {
    measurement.accepts(set)?;
    identify_source(set, measurement, params, options, progress)
}

/// [`identify_with`] over any [`Samples`]: a set in memory or a CSV file read once per
/// linearisation ([`crate::io::data::CsvSource`]). Memory: the incremental QR's `p × p` factor
/// and 8 bytes per pose per linearisation (its whitened residual, for the robust scale and the
/// reweighting; two linearisations at a time), plus the result's 16 bytes per pose
/// (standardised residual, weight).
pub fn identify_source<R: ErrorModel>(
    set: &dyn Samples<R>,
    measurement: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    options: &IdentifyOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Identification<R>, Error> {
    let problem = Problem::new(set, measurement, params, options)?;
    let est = options.initial.clone().unwrap_or_else(|| {
        let mut x = params.initial();
        x.extend(measurement.setup_initial());
        x
    });
    let mut st = problem.start(est, progress)?;
    // Least squares first; then the robust loss on `u_i/ŝ`, then its redescending stage.
    problem.phase(&mut st, RobustLoss::None, 1.0, progress)?;
    let scale = problem.robust_rounds(&mut st, progress)?;
    let (scale, redescending) = problem.redescending_rounds(&mut st, scale, progress)?;
    problem.finish(st, (scale, redescending))
}

/// Levenberg–Marquardt: the damping after the first rejected undamped step (relative to
/// `σ_max²` of the scaled G).
const FIRST_DAMPING: f64 = 1e-6;
/// Levenberg–Marquardt: a rejected step multiplies the damping by this, an accepted one divides.
const DAMPING_FACTOR: f64 = 10.0;
/// Levenberg–Marquardt: damping beyond this finds no step that lowers the cost.
const MAX_DAMPING: f64 = 1e12;
/// The robust scale has settled when a round changes it by less than this fraction.
const SCALE_SETTLED: f64 = 0.01;

/// One identification's data, rows, unknowns and options (see [`identify_source`]).
struct Problem<'a, R: ErrorModel> {
    set: &'a dyn Samples<R>,
    measurement: &'a dyn MeasurementKind<R>,
    params: &'a dyn Parametrisation<R>,
    options: &'a IdentifyOptions,
    kind: Measurement,
    /// The unknowns' names: the parametrisation's `θ` (`m`), then the kind's setup unknowns.
    names: Vec<String>,
    m: usize,
    p: usize,
}

impl<'a, R: ErrorModel> Problem<'a, R> {
    /// Checks the parametrisation, the options and the kind against each other.
    fn new(
        set: &'a dyn Samples<R>,
        measurement: &'a dyn MeasurementKind<R>,
        params: &'a dyn Parametrisation<R>,
        options: &'a IdentifyOptions,
    ) -> Result<Self, Error> {
        let kind = measurement.observation();
        params.check(kind)?;
        let m = params.len();
        let setup_names = measurement.setup_names();
        let p = m + setup_names.len();
        let names: Vec<String> = (0..m)
            .map(|j| params.name(j))
            .chain(setup_names.iter().cloned())
            .collect();
        if p == 0 {
            return Err(Error::invalid(
                "parameters",
                "every unknown is fixed: there is nothing to identify (free at least one, or use \
                 `validate` to evaluate a fixed model)",
            ));
        }
        options.check(p)?;
        if measurement.rows() > MAX_ROWS {
            return Err(Error::invalid(
                "measurement kind",
                format!(
                    "`{}` gives {} rows per sample; at most {MAX_ROWS}",
                    measurement.name(),
                    measurement.rows()
                ),
            ));
        }
        measurement.accepts(set)?;
        Ok(Problem {
            set,
            measurement,
            params,
            options,
            kind,
            names,
            m,
            p,
        })
    }

    /// The system at `est` (with its factor when `jacobian`).
    fn eval(
        &self,
        est: &[f64],
        robust: RobustLoss,
        scale: f64,
        jacobian: bool,
    ) -> Result<Assembled, Error> {
        let weighting = Weighting {
            weights: &self.options.weights,
            robust,
            scale,
        };
        assemble(
            self.set,
            self.measurement,
            self.params,
            est,
            &weighting,
            jacobian,
        )
    }

    /// The factor of an assembled system and its diagnostics.
    fn factor(&self, a: &Assembled) -> Result<(Factor, Diagnostics), Error> {
        let tri = a.tri.as_ref().ok_or_else(|| {
            Error::Numerical("the system was assembled without its Jacobian".into())
        })?;
        let f = Factor::new(tri, self.options.scaling)?;
        let d = Diagnostics::from_factor(
            &f,
            self.kind,
            self.names.clone(),
            self.set.len(),
            a.rows,
            self.options.rank_tolerance,
        )?;
        Ok((f, d))
    }

    /// The start: the system at `est`, checked for redundancy.
    fn start(
        &self,
        est: Vec<f64>,
        progress: &mut dyn FnMut(&IterationRecord),
    ) -> Result<State, Error> {
        // `sys`: the latest linearisation (its factor `fac`); `at_est`: the fit at `est`.
        let sys = self.eval(&est, RobustLoss::None, 1.0, true)?;
        crate::solve::redundancy::check(self.kind, self.set.len(), sys.rows, self.p)?;
        let (fac, diag) = self.factor(&sys)?;
        let first = record(&sys, 0, 0.0, 0.0, false);
        progress(&first);
        Ok(State {
            est,
            sys,
            fac,
            diag,
            at_est: None,
            history: vec![first],
            iterations: 0,
            evaluations: 1,
            termination: Termination::MaxIterations,
        })
    }

    /// One phase: iterations with a fixed loss and scale from `st.est` (re-weighted there first
    /// unless it is the least-squares start).
    fn phase(
        &self,
        st: &mut State,
        loss: RobustLoss,
        scale: f64,
        progress: &mut dyn FnMut(&IterationRecord),
    ) -> Result<(), Error> {
        let options = self.options;
        let robust = loss != RobustLoss::None;
        if robust {
            st.sys = self.eval(&st.est, loss, scale, true)?;
            st.evaluations += 1;
            (st.fac, st.diag) = self.factor(&st.sys)?;
            st.at_est = None;
            st.accept_record(record(&st.sys, st.iterations, 0.0, 0.0, true), progress);
        }
        let mut damping = match options.method {
            Method::LevenbergMarquardt => options.initial_damping,
            _ => 0.0,
        };
        let mut steps = 0;
        st.termination = Termination::MaxIterations;
        while steps < options.max_iterations {
            let smax2 = st.fac.s[0] * st.fac.s[0];
            let (delta, _predicted) = st.fac.step(damping * smax2, self.p);
            let unit = st.fac.unit_sigma();
            let size = delta
                .iter()
                .zip(&unit)
                .map(|(d, s)| (d / s).abs())
                .fold(0.0, f64::max);
            if !size.is_finite() {
                return Err(Error::Numerical("the step is not finite".into()));
            }
            let trial: Vec<f64> = st.est.iter().zip(&delta).map(|(e, d)| e + d).collect();
            let small = size <= options.step_tolerance;
            if options.method == Method::Linear || small {
                self.last_step(st, trial, (loss, scale), (size, damping), progress)?;
                break;
            }
            let next = self.eval(&trial, loss, scale, true)?;
            st.evaluations += 1;
            if !next.cost.is_finite() {
                return Err(Error::Numerical(
                    "the iteration diverged (non-finite residuals)".into(),
                ));
            }
            if options.method == Method::LevenbergMarquardt && next.cost > st.sys.cost {
                // Rejected: raise the damping and retry from the same point.
                damping = if damping == 0.0 {
                    FIRST_DAMPING
                } else {
                    damping * DAMPING_FACTOR
                };
                if damping > MAX_DAMPING {
                    st.termination = Termination::NoImprovement;
                    break;
                }
                continue;
            }
            st.est = trial;
            steps += 1;
            st.iterations += 1;
            st.sys = next;
            (st.fac, st.diag) = self.factor(&st.sys)?;
            st.at_est = None;
            let r = record(&st.sys, st.iterations, size, damping, robust);
            st.accept_record(r, progress);
            damping /= DAMPING_FACTOR;
        }
        Ok(())
    }

    /// The last step of a phase: the fit at the new estimate needs no new linearisation.
    fn last_step(
        &self,
        st: &mut State,
        trial: Vec<f64>,
        (loss, scale): (RobustLoss, f64),
        (size, damping): (f64, f64),
        progress: &mut dyn FnMut(&IterationRecord),
    ) -> Result<(), Error> {
        let method = self.options.method;
        let a = self.eval(&trial, loss, scale, false)?;
        st.evaluations += 1;
        if method == Method::LevenbergMarquardt && a.cost > st.sys.cost {
            st.termination = Termination::NoImprovement;
            return Ok(());
        }
        st.est = trial;
        st.iterations += 1;
        let robust = loss != RobustLoss::None;
        st.accept_record(record(&a, st.iterations, size, damping, robust), progress);
        st.at_est = Some(a);
        st.termination = if method == Method::Linear {
            Termination::SingleStep
        } else {
            Termination::StepBelowTolerance
        };
        Ok(())
    }

    /// The robust phases: the scale ŝ re-estimated from the fit after each round until it
    /// settles (the method [`Method::Linear`] stays one step). Returns the final scale.
    fn robust_rounds(
        &self,
        st: &mut State,
        progress: &mut dyn FnMut(&IterationRecord),
    ) -> Result<f64, Error> {
        let rows_per_sample = st.current().rows_per_sample;
        let used = self.p as f64 / st.current().rows.max(1) as f64;
        let mut scale = robust_scale(&st.current().u, rows_per_sample, used);
        let loss = self.options.robust;
        if loss.is_none() || self.options.method == Method::Linear {
            return Ok(scale);
        }
        for round in 0..MAX_SCALE_ROUNDS {
            // Every weight 1 at the least-squares fit: the robust fit is that fit.
            if round == 0
                && st
                    .current()
                    .u
                    .iter()
                    .all(|&u| loss.weight(u / scale) == 1.0)
            {
                break;
            }
            self.phase(st, loss, scale, progress)?;
            let next = robust_scale(&st.current().u, rows_per_sample, used);
            let settled = (next / scale - 1.0).abs() < SCALE_SETTLED;
            scale = next;
            if settled {
                break;
            }
        }
        Ok(scale)
    }

    /// A redescending stage from the robust fit when a pose is beyond the loss's threshold
    /// (never on clean data: the fit stays the least-squares one), at the robust scale of that
    /// fit, re-estimated until it settles. Returns the final scale and the stage, if it ran.
    fn redescending_rounds(
        &self,
        st: &mut State,
        mut scale: f64,
        progress: &mut dyn FnMut(&IterationRecord),
    ) -> Result<(f64, Option<RobustLoss>), Error> {
        let loss = self.options.robust;
        let Some(stage) = crate::solve::robust::redescending_after(loss) else {
            return Ok((scale, None));
        };
        if self.options.method == Method::Linear
            || !st.current().u.iter().any(|&u| loss.weight(u / scale) < 1.0)
        {
            return Ok((scale, None));
        }
        let rows_per_sample = st.current().rows_per_sample;
        let used = self.p as f64 / st.current().rows.max(1) as f64;
        for _ in 0..MAX_SCALE_ROUNDS {
            self.phase(st, stage, scale, progress)?;
            let next = robust_scale(&st.current().u, rows_per_sample, used);
            let settled = (next / scale - 1.0).abs() < SCALE_SETTLED;
            scale = next;
            if settled {
                break;
            }
        }
        Ok((scale, Some(stage)))
    }

    /// The result at the final state: flags, σ̂, the unknowns with their σ, `ε*` with its
    /// covariance.
    fn finish(
        self,
        st: State,
        (scale, redescending): (f64, Option<RobustLoss>),
    ) -> Result<Identification<R>, Error> {
        let State {
            est,
            sys,
            fac,
            diag,
            at_est,
            history,
            iterations,
            evaluations,
            termination,
        } = st;
        let sys = at_est.unwrap_or(sys);
        let standardised: Vec<f64> = sys.u.iter().map(|u| u / scale).collect();
        let outliers: Vec<usize> = standardised
            .iter()
            .enumerate()
            .filter(|(_, z)| z.is_nan() || **z > self.options.outlier_threshold)
            .map(|(i, _)| i)
            .collect();
        let pose_weights: Vec<f64> = sys
            .u
            .iter()
            .map(|u| sys.loss.weight(u / sys.scale))
            .collect();
        let sigma0 = self.sigma0(&sys, &pose_weights, &outliers);
        let theta_sigma: Vec<f64> = fac.unit_sigma().iter().map(|s| s * sigma0).collect();
        let (m, p) = (self.m, self.p);
        let mut unknowns: Vec<Unknown> = self
            .names
            .into_iter()
            .zip(&est)
            .zip(&theta_sigma)
            .map(|((name, &value), &sigma)| Unknown { name, value, sigma })
            .collect();
        let setup = unknowns.split_off(m);
        let setup_covariance = (!setup.is_empty()).then(|| {
            fac.covariance()
                .view((m, m), (p - m, p - m))
                .map(|v| v * sigma0 * sigma0)
        });
        let (estimate, sigma) =
            reduced_estimate(self.params, self.kind, est, theta_sigma, &fac, m, sigma0);
        Ok(Identification {
            kind: self.kind,
            method: self.options.method,
            estimate,
            sigma,
            unknowns,
            setup,
            setup_covariance,
            sigma0,
            iterations,
            evaluations,
            converged: termination != Termination::MaxIterations,
            termination,
            history,
            diagnostics: diag,
            pose_weights,
            loss: self.options.robust,
            redescending,
            robust_scale: scale,
            outlier_threshold: self.options.outlier_threshold,
            standardised,
            outliers,
            _robot: PhantomData,
        })
    }

    /// σ̂ from the poses within the threshold, unweighted (the least-squares σ̂ when none is
    /// flagged): a flagged pose's bounded but non-zero weighted residual would inflate it.
    fn sigma0(&self, sys: &Assembled, pose_weights: &[f64], outliers: &[usize]) -> f64 {
        let n = sys.rows_per_sample as f64;
        let mut ss = sys.weighted_ss;
        let mut kept_rows = sys.rows;
        for (i, (&u, &w)) in sys.u.iter().zip(pose_weights).enumerate() {
            ss -= w * n * u * u;
            if outliers.binary_search(&i).is_err() {
                ss += n * u * u;
            } else {
                kept_rows = kept_rows.saturating_sub(sys.rows_per_sample);
            }
        }
        let dof = kept_rows.saturating_sub(self.p);
        if dof > 0 {
            (ss.max(0.0) / dof as f64).sqrt()
        } else {
            f64::NAN
        }
    }
}

/// The iteration record of an assembled system.
fn record(
    a: &Assembled,
    iteration: usize,
    step: f64,
    damping: f64,
    robust: bool,
) -> IterationRecord {
    let (rp, ro) = rms(a);
    IterationRecord {
        iteration,
        cost: a.cost,
        rms_position: rp,
        rms_orientation: ro,
        step,
        damping,
        robust,
    }
}

/// `ε* = T·θ + c` with `Cov(ε*) = T·Cov(θ)·Tᵀ` (the identity for the geometric unknowns): the
/// observation's `ε*` and σ from the unknowns `est` (setup unknowns after the first `m`).
fn reduced_estimate<R: ErrorModel>(
    params: &dyn Parametrisation<R>,
    kind: Measurement,
    mut est: Vec<f64>,
    mut theta_sigma: Vec<f64>,
    fac: &Factor,
    m: usize,
    sigma0: f64,
) -> (Vec<f64>, Vec<f64>) {
    est.truncate(m);
    theta_sigma.truncate(m);
    if params.is_identity() {
        return (est, theta_sigma);
    }
    let pk = R::independent_count(kind);
    let mut red = vec![0.0; pk];
    let mut t = vec![0.0; pk * m];
    params.reduced(&est, None, &mut red);
    params.derivative(&est, None, &mut t);
    let t = nalgebra::DMatrix::from_column_slice(pk, m, &t);
    let cov = &t * fac.covariance().view((0, 0), (m, m)) * t.transpose();
    let sigma = (0..pk)
        .map(|k| cov[(k, k)].max(0.0).sqrt() * sigma0)
        .collect();
    (red, sigma)
}

/// At most this many re-estimations of the robust scale (each a robust phase).
const MAX_SCALE_ROUNDS: usize = 6;

/// The state of an identification between phases.
struct State {
    est: Vec<f64>,
    sys: Assembled,
    fac: Factor,
    diag: Diagnostics,
    at_est: Option<Assembled>,
    history: Vec<IterationRecord>,
    iterations: usize,
    evaluations: usize,
    termination: Termination,
}

impl State {
    /// The fit at the estimate.
    fn current(&self) -> &Assembled {
        self.at_est.as_ref().unwrap_or(&self.sys)
    }

    /// Appends an accepted state to the history and reports it.
    fn accept_record(&mut self, r: IterationRecord, progress: &mut dyn FnMut(&IterationRecord)) {
        self.history.push(r);
        progress(&r);
    }
}
