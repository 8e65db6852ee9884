//! The run-time elimination: which unknowns a data set determines, for measurement setups
//! known only at run time (targets at any offset, several targets, a ballbar, planes).
//!
//! The compiled model proves its kept sets for the observations it was compiled for (the
//! tool pose; the tool point on its frame). A run-time setup adds unknowns (the targets'
//! offsets, pivots, planes) and may hide others (a target on the last joint's axis does not
//! see that joint's offset; a ballbar does not see the base frame). So the unknowns — the
//! parametrisation's, then the setup's — are tested on the data's own stacked, whitened
//! Jacobian at the starting estimate, in a stated order of preference: **setup unknowns
//! first**, then the parametrisation's in their order (for the geometric `ε*`, the compiled
//! kept order, base to tool). An unknown is kept when its unit-scaled column is farther than
//! [`DEPENDENCE_TOLERANCE`] from the span of the columns kept before it, else it is dropped,
//! held at its starting value and reported with the kept unknowns it is a combination of.
//! This is the same linear algebra as the diagnostics' rank (the factor `R` of the stacked
//! system, SVD least squares), applied column by column so that every dropped unknown has a
//! name and a reason. For one target the tool frame's six errors are the target's three
//! offsets plus three rotations that move the point like an offset change: 30 − 6 + 3 = 27 on
//! the TA-40; on the last axis the last joint's offset goes too.
//!
//! Readings that carry no length (plane contacts) leave one more direction undetermined, the
//! cell's uniform scale, which the column test at a misfitting start cannot see (the scale moves
//! the rows by the residual itself; [`crate::solve::scale`]). When the parametrisation can scale
//! the arm, the arm's unknown that carries most of the scale is dropped first and named
//! ([`Reason::UniformScale`]); holding it sets the calibrated arm's scale.

use crate::io::data::Samples;
use crate::model::measure::MeasurementKind;
use crate::model::param::{Parametrisation, Subset};
use crate::model::setup::FixedSetup;
use crate::solve::identify::{identify_source, Identification, IdentifyOptions, IterationRecord};
use crate::solve::robust::RobustLoss;
use crate::solve::scale::uniform_scale;
use crate::solve::system::{assemble, Weighting};
use crate::Error;
use nalgebra::{DMatrix, DVector};
use std::fmt;
use ta40_model::ErrorModel;

/// A unit-scaled column within this distance of the span of the kept columns is a combination
/// of them.
pub const DEPENDENCE_TOLERANCE: f64 = 1e-6;

/// A column shorter than this fraction of the longest one has no effect on the measurements
/// (rounding leaves ~1e-17 of an exactly zero column).
pub const NO_EFFECT_TOLERANCE: f64 = 1e-10;

/// Why an unknown is not determined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reason {
    /// Its column is a combination of the kept ones (none: it has no effect).
    Combination,
    /// It carries the cell's uniform scale, which readings without a length do not see
    /// ([`crate::solve::scale`]): held at its start, it sets the calibrated arm's scale. Its
    /// `like` is the scale's combination, exact at a perfect fit.
    UniformScale,
}

/// An unknown the data does not determine.
#[derive(Debug, Clone, PartialEq)]
pub struct Dropped {
    /// Its name.
    pub name: String,
    /// Distance of its unit-scaled column from the kept span at the start (0: an exact
    /// combination).
    pub distance: f64,
    /// The kept unknowns it moves the measurements like, with the coefficients of the
    /// combination (largest first, at most four), in the unknowns' own units per unit; for
    /// [`Reason::UniformScale`], the scale's direction over all the unknowns, kept or not.
    pub like: Vec<(String, f64)>,
    /// Why.
    pub reason: Reason,
}

impl fmt::Display for Dropped {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.like.is_empty() {
            return write!(f, "{}: no effect on the measurements", self.name);
        }
        let like: Vec<String> = self
            .like
            .iter()
            .map(|(n, c)| format!("{c:+.3}·{n}"))
            .collect();
        write!(f, "{} ≈ {}", self.name, like.join(" "))?;
        if self.reason == Reason::UniformScale {
            write!(
                f,
                " (the arm's uniform scale, which the readings do not see: held, it sets the \
                 calibrated arm's scale)"
            )?;
        }
        Ok(())
    }
}

/// The result of [`eliminate`].
#[derive(Debug, Clone, PartialEq)]
pub struct Elimination {
    /// Names of the kept unknowns, parametrisation first, then setup.
    pub kept: Vec<String>,
    /// The dropped unknowns, in the order they were tested.
    pub dropped: Vec<Dropped>,
    /// Indices of the kept unknowns of the parametrisation.
    pub free_params: Vec<usize>,
    /// Indices of the kept setup unknowns.
    pub free_setup: Vec<usize>,
    /// Number of the parametrisation's unknowns before the elimination.
    pub params: usize,
    /// Number of setup unknowns before the elimination.
    pub setup: usize,
}

impl Elimination {
    /// Number of unknowns identified.
    pub fn count(&self) -> usize {
        self.kept.len()
    }

    /// The dropped unknowns' names.
    pub fn dropped_names(&self) -> Vec<&str> {
        self.dropped.iter().map(|d| d.name.as_str()).collect()
    }
}

/// Tests the unknowns of `params` and `kind` on `set` at their start (see the module
/// documentation).
pub fn eliminate<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    options: &IdentifyOptions,
) -> Result<Elimination, Error> {
    let mut x0 = params.initial();
    x0.extend(kind.setup_initial());
    eliminate_at(set, kind, params, options, &x0)
}

/// [`eliminate`] at the unknowns `x0` (`[θ; setup]`, full vectors).
pub fn eliminate_at<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    options: &IdentifyOptions,
    x0: &[f64],
) -> Result<Elimination, Error> {
    kind.accepts(set)?;
    params.check(kind.observation())?;
    let m = params.len();
    let setup_names = kind.setup_names();
    let e = setup_names.len();
    let names: Vec<String> = (0..m)
        .map(|j| params.name(j))
        .chain(setup_names.iter().cloned())
        .collect();
    let weighting = Weighting {
        weights: &options.weights,
        robust: RobustLoss::None,
        scale: 1.0,
    };
    let a = assemble(set, kind, params, x0, &weighting, true)?;
    let tri = a
        .tri
        .ok_or_else(|| Error::Numerical("the system was assembled without its Jacobian".into()))?;
    let r = tri.r;
    if !r.iter().all(|v| v.is_finite()) {
        return Err(Error::Numerical(
            "the stacked Jacobian is not finite".into(),
        ));
    }
    let norms: Vec<f64> = (0..m + e).map(|j| r.column(j).norm()).collect();
    let longest = norms.iter().copied().fold(0.0, f64::max);
    let mut dropped = Vec::new();
    // The scale first: the start's misfit hides it from the column test.
    let scale =
        uniform_scale(set, kind, params, x0)?.and_then(|v| scale_unknown(&v, &norms, m, &names));
    let order: Vec<usize> = (m..m + e)
        .chain(0..m)
        .filter(|&j| scale.as_ref().is_none_or(|(s, _)| *s != j))
        .collect();
    let mut kept: Vec<usize> = Vec::new();
    for &j in &order {
        if norms[j] <= NO_EFFECT_TOLERANCE * longest {
            dropped.push(Dropped {
                name: names[j].clone(),
                distance: 0.0,
                like: Vec::new(),
                reason: Reason::Combination,
            });
            continue;
        }
        if kept.is_empty() {
            kept.push(j);
            continue;
        }
        let (distance, coef) = from_span(&r, &norms, &kept, j)?;
        if distance > DEPENDENCE_TOLERANCE {
            kept.push(j);
            continue;
        }
        // Coefficients in the unknowns' own units: col_j/‖j‖ = Σ c·col_k/‖k‖.
        let like = largest(
            kept.iter()
                .zip(coef.iter())
                .map(|(&k, &c)| (names[k].clone(), c * norms[j] / norms[k])),
        );
        dropped.push(Dropped {
            name: names[j].clone(),
            distance,
            like,
            reason: Reason::Combination,
        });
    }
    if let Some((j, like)) = scale {
        let (distance, _) = from_span(&r, &norms, &kept, j)?;
        dropped.insert(
            0,
            Dropped {
                name: names[j].clone(),
                distance,
                like,
                reason: Reason::UniformScale,
            },
        );
    }
    let mut free_params: Vec<usize> = kept.iter().copied().filter(|&j| j < m).collect();
    let mut free_setup: Vec<usize> = kept.iter().filter(|&&j| j >= m).map(|j| j - m).collect();
    free_params.sort_unstable();
    free_setup.sort_unstable();
    let kept_names = free_params
        .iter()
        .map(|&j| names[j].clone())
        .chain(free_setup.iter().map(|&j| names[m + j].clone()))
        .collect();
    Ok(Elimination {
        kept: kept_names,
        dropped,
        free_params,
        free_setup,
        params: m,
        setup: e,
    })
}

/// Distance of unknown `j`'s unit-scaled column of `r` from the span of the `kept` ones, and
/// the combination's coefficients (of the unit-scaled columns; SVD least squares).
fn from_span(
    r: &DMatrix<f64>,
    norms: &[f64],
    kept: &[usize],
    j: usize,
) -> Result<(f64, DVector<f64>), Error> {
    let col = r.column(j) / norms[j];
    let k = DMatrix::from_fn(r.nrows(), kept.len(), |i, c| {
        r[(i, kept[c])] / norms[kept[c]]
    });
    let coef: DVector<f64> = k
        .clone()
        .svd(true, true)
        .solve(&col, 1e-12)
        .map_err(|e| Error::Numerical(format!("elimination: {e}")))?;
    Ok(((&col - &k * &coef).norm(), coef))
}

/// The four largest coefficients (by magnitude), negligible ones left out.
fn largest(terms: impl Iterator<Item = (String, f64)>) -> Vec<(String, f64)> {
    let mut like: Vec<(String, f64)> = terms.filter(|(_, c)| c.abs() > 1e-9).collect();
    like.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    like.truncate(4);
    like
}

/// The arm's unknown that carries most of the uniform scale `v` (the largest `|v_j|·‖col_j‖`
/// among the parametrisation's `m`), and the scale's combination for it: at a perfect fit,
/// `col_j = −Σ_k (v_k/v_j)·col_k`.
fn scale_unknown(
    v: &DVector<f64>,
    norms: &[f64],
    m: usize,
    names: &[String],
) -> Option<(usize, Vec<(String, f64)>)> {
    let (j, size) = (0..m)
        .map(|j| (j, v[j].abs() * norms[j]))
        .max_by(|a, b| a.1.total_cmp(&b.1))?;
    if size <= 0.0 || !size.is_finite() {
        return None;
    }
    let like = largest(
        (0..v.len())
            .filter(|&k| k != j)
            .map(|k| (names[k].clone(), -v[k] / v[j])),
    );
    Some((j, like))
}

/// An identification after the run-time elimination, with the kind's full setup vector.
pub struct Eliminated<R: ErrorModel> {
    /// The identification of the kept unknowns (its `estimate` is the full `ε*`).
    pub identification: Identification<R>,
    /// What was kept and dropped.
    pub elimination: Elimination,
    /// All of the kind's setup unknowns at the estimate (dropped ones at their start).
    pub setup: Vec<f64>,
}

/// [`eliminate`], then the identification of the kept unknowns ([`identify_source`]); the
/// dropped ones keep their starting values (`params.initial()`, `kind.setup_initial()`).
pub fn identify_eliminating<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    params: &dyn Parametrisation<R>,
    options: &IdentifyOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Eliminated<R>, Error> {
    let elimination = eliminate(set, kind, params, options)?;
    let sub = Subset::new(params, elimination.free_params.clone(), params.initial())?;
    let fixed = FixedSetup::new(kind, elimination.free_setup.clone(), kind.setup_initial())?;
    let identification = identify_source(set, &fixed, &sub, options, progress)?;
    let free: Vec<f64> = identification.setup.iter().map(|u| u.value).collect();
    let setup = fixed.full(&free);
    Ok(Eliminated {
        identification,
        elimination,
        setup,
    })
}
