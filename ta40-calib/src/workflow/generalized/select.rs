//! Identifiability and term selection of the expanded model.
//!
//! The regressor of term t is `W·G_e(q)·M·e_t·φ_t(q, w)` (rows whitened by their σ), stacked
//! over the samples beside the geometric columns `W·G_e`: on the nominal chain for the rank
//! test (a structural property, as the compiler's proof), at the geometric estimate for the
//! selection. Every column is scaled to unit norm, so the thresholds are relative.
//!
//! 1. **Redundancy** (numerical rank): the geometric columns are factored by nalgebra's QR; the
//!    candidates are then taken in order, each projected out of the span of the columns kept so
//!    far (twice, for orthogonality to rounding). A candidate whose remainder is below
//!    [`SelectOptions::rank_tolerance`] of its norm adds no rank: it is a combination of kept
//!    columns (a constant term and a joint offset, a `cos q_i` term and a geometric error of the
//!    next frame, two weights at coincident points, a moment that is identically zero) and is
//!    removed, named with the kept columns it duplicates (from the triangular factor,
//!    `x = R⁻¹·Qᵀc`).
//! 2. **Selection** (significance, never overfitting): forward stepwise over the remaining
//!    candidates; at each step the candidate that lowers the weighted sum of squares most is
//!    added if its partial t statistic `sqrt(ΔSS / (SS_new/dof))` — σ̂ from the factorisation of
//!    the current fit — reaches [`SelectOptions::threshold`] (default 4: a pure-noise candidate
//!    passes with probability 6·10⁻⁵ per test), else the selection stops. On data the
//!    geometric model explains (a rigid arm), nothing passes.

use super::basis::{Context, Term};
use super::Generalized;
use crate::io::data::MeasurementSet;
use crate::model::measure::MeasurementKind;
use crate::solve::system::Weights;
use crate::Error;
use nalgebra::{DMatrix, DVector};
use ta40_model::{ErrorModel, Measurement};

/// Default [`SelectOptions::threshold`].
pub const DEFAULT_THRESHOLD: f64 = 4.0;
/// Default [`SelectOptions::rank_tolerance`].
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-6;

/// Options of [`select`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelectOptions {
    /// A candidate whose unit-norm column keeps less than this of its norm outside the span of
    /// the columns before it is redundant.
    pub rank_tolerance: f64,
    /// Smallest partial t statistic of a selected term.
    pub threshold: f64,
    /// At most this many terms (also bounded by a tenth of the rows).
    pub max_terms: usize,
}

impl Default for SelectOptions {
    fn default() -> Self {
        SelectOptions {
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
            threshold: DEFAULT_THRESHOLD,
            max_terms: 200,
        }
    }
}

/// A candidate removed because it duplicates kept columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Redundant {
    /// The term.
    pub term: Term,
    /// The kept columns it is a combination of, largest first (coefficients of the unit-norm
    /// columns); empty: the column is zero (the term has no effect).
    pub combination: Vec<(String, f64)>,
}

/// A selected term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Selected {
    /// The term.
    pub term: Term,
    /// Its partial t statistic when it was added.
    pub t: f64,
}

/// The result of [`select`].
#[derive(Debug, Clone)]
pub struct Selection {
    /// Number of candidates.
    pub candidates: usize,
    /// Removed by the rank test, in candidate order.
    pub redundant: Vec<Redundant>,
    /// Selected, in the order they were added.
    pub selected: Vec<Selected>,
    /// The threshold used.
    pub threshold: f64,
    /// The largest t statistic of a candidate left out (0 when none was left).
    pub best_rejected: f64,
    /// The parametrisation of the geometric errors and the selected terms.
    pub parametrisation: Generalized,
}

/// Whitened, stacked columns at the geometric estimate `geometric` (ε* of `observation`).
struct Stack {
    a: DMatrix<f64>,
    c: DMatrix<f64>,
    b: DVector<f64>,
}

fn stack<R: ErrorModel>(
    set: &MeasurementSet<R>,
    observation: Measurement,
    terms: &[Term],
    directions: &[Vec<f64>],
    geometric: &[f64],
    weights: &Weights,
) -> Result<Stack, Error> {
    let eps = R::expand_dyn(observation, geometric).ok_or_else(|| {
        Error::invalid(
            "geometric estimate",
            format!("{} values for {observation} ε*", geometric.len()),
        )
    })?;
    let rows = observation.rows();
    let n = set.len() * rows;
    let pk = geometric.len();
    let mut a = DMatrix::zeros(n, pk);
    let mut c = DMatrix::zeros(n, terms.len());
    let mut b = DVector::zeros(n);
    for (i, s) in set.iter().enumerate() {
        let model = R::fk_with_errors(&s.q, &eps);
        let sr = MeasurementKind::<R>::sample_rows(&observation, s, &model, &[], weights);
        let g = R::independent_jacobian_dyn(observation, &s.q, &eps);
        let ctx = Context::<R>::of(s);
        for (t, (term, dir)) in terms.iter().zip(directions).enumerate() {
            let phi = ctx.value(term);
            if phi == 0.0 {
                continue;
            }
            let col = &g * DVector::from_column_slice(dir);
            for r in 0..rows {
                c[(i * rows + r, t)] = sr.weight[r] * col[r] * phi;
            }
        }
        for r in 0..rows {
            let w = sr.weight[r];
            b[i * rows + r] = w * sr.residual[r];
            for k in 0..pk {
                a[(i * rows + r, k)] = w * g[(r, k)];
            }
        }
    }
    Ok(Stack { a, c, b })
}

/// Scales the columns to unit norm; returns whether each column was non-zero.
fn unit_columns(m: &mut DMatrix<f64>) -> Vec<bool> {
    (0..m.ncols())
        .map(|j| {
            let d = m.column(j).norm();
            if d > 0.0 {
                m.column_mut(j).unscale_mut(d);
            }
            d > 0.0
        })
        .collect()
}

/// Removes the redundant candidates and selects the significant ones (see the module
/// documentation). `geometric` is the geometric estimate `ε*` the columns are evaluated at (the
/// converged geometric identification of the same set).
pub fn select<R: ErrorModel>(
    set: &MeasurementSet<R>,
    observation: Measurement,
    candidates: &[Term],
    geometric: &[f64],
    weights: &Weights,
    options: &SelectOptions,
) -> Result<Selection, Error> {
    if !(options.rank_tolerance > 0.0 && options.rank_tolerance < 1.0) {
        return Err(Error::invalid("rank tolerance", "must be in (0, 1)"));
    }
    if !(options.threshold.is_finite() && options.threshold > 0.0) {
        return Err(Error::invalid("selection threshold", "must be positive"));
    }
    crate::solve::redundancy::check(
        observation,
        set.len(),
        set.len() * observation.rows(),
        geometric.len(),
    )?;
    let all = Generalized::new::<R>(observation, candidates.to_vec())?;
    // The rank is structural: on the nominal chain, where `J_e·e_t = G_e·M·e_t` holds exactly
    // (at the estimate only to first order in ε, which would hide exact duplicates).
    let zero = vec![0.0; geometric.len()];
    let nominal = stack(
        set,
        observation,
        candidates,
        &all.directions,
        &zero,
        weights,
    )?;
    let Stack { mut a, mut c, .. } = nominal;
    let (n, pk, k) = (a.nrows(), a.ncols(), c.ncols());
    unit_columns(&mut a);
    let nonzero = unit_columns(&mut c);
    let names: Vec<String> = R::kept(observation)
        .iter()
        .map(|id| id.to_string())
        .chain(candidates.iter().map(Term::to_string))
        .collect();

    // 1. Rank: an orthonormal basis of the kept columns, geometric first.
    let qr = a.clone().qr();
    let mut q = DMatrix::zeros(n, pk + k);
    q.columns_mut(0, pk).copy_from(&qr.q().columns(0, pk));
    let mut r = DMatrix::zeros(pk + k, pk + k);
    r.view_mut((0, 0), (pk, pk)).copy_from(&qr.r());
    let mut kept_cols: Vec<usize> = (0..pk).collect();
    let mut redundant = Vec::new();
    let mut accepted = Vec::new();
    for t in 0..k {
        let term = candidates[t];
        if !nonzero[t] {
            redundant.push(Redundant {
                term,
                combination: Vec::new(),
            });
            continue;
        }
        let m = kept_cols.len();
        let basis = q.columns(0, m);
        let mut rest = c.column(t).into_owned();
        let mut coef = DVector::zeros(m);
        for _ in 0..2 {
            let d = basis.tr_mul(&rest);
            rest -= basis * &d;
            coef += d;
        }
        let norm = rest.norm();
        if norm < options.rank_tolerance {
            let tri = r.view((0, 0), (m, m)).upper_triangle();
            let x = tri.solve_upper_triangular(&coef).unwrap_or(coef);
            let largest = x.amax().max(f64::MIN_POSITIVE);
            let mut combination: Vec<(String, f64)> = x
                .iter()
                .enumerate()
                .filter(|(_, v)| v.abs() > 0.05 * largest)
                .map(|(j, &v)| (names[kept_cols[j]].clone(), v))
                .collect();
            combination.sort_by(|x, y| y.1.abs().total_cmp(&x.1.abs()));
            combination.truncate(4);
            redundant.push(Redundant { term, combination });
            continue;
        }
        q.column_mut(m).copy_from(&(rest / norm));
        r.view_mut((0, m), (m, 1)).copy_from(&coef);
        r[(m, m)] = norm;
        kept_cols.push(pk + t);
        accepted.push(t);
    }

    // 2. Forward selection against the geometric span, linearised at the geometric estimate.
    let Stack { mut a, mut c, b } = stack(
        set,
        observation,
        candidates,
        &all.directions,
        geometric,
        weights,
    )?;
    unit_columns(&mut a);
    unit_columns(&mut c);
    let geo = a.qr().q();
    let project = |v: &DVector<f64>| v - &geo * geo.tr_mul(v);
    let mut res = project(&b);
    let mut cand: Vec<(usize, DVector<f64>)> = accepted
        .iter()
        .map(|&t| (t, project(&c.column(t).into_owned())))
        .collect();
    let mut dof = n.saturating_sub(pk) as f64;
    let limit = options.max_terms.min(n / 10);
    let mut selected = Vec::new();
    let mut best_rejected = 0.0;
    while !cand.is_empty() {
        let mut best: Option<(usize, f64)> = None;
        for (j, (_, v)) in cand.iter().enumerate() {
            let den = v.norm_squared();
            if den < options.rank_tolerance * options.rank_tolerance {
                continue;
            }
            let score = v.dot(&res).powi(2) / den;
            if best.is_none_or(|(_, s)| score > s) {
                best = Some((j, score));
            }
        }
        let Some((j, score)) = best else { break };
        let ss = (res.norm_squared() - score).max(0.0);
        let t_stat = if dof > 1.0 && ss > 0.0 {
            (score / (ss / (dof - 1.0))).sqrt()
        } else {
            0.0
        };
        if t_stat < options.threshold || selected.len() >= limit {
            best_rejected = t_stat;
            break;
        }
        let (t, v) = cand.swap_remove(j);
        let u = &v / v.norm();
        res -= &u * u.dot(&res);
        for (_, w) in cand.iter_mut() {
            let d = u.dot(w);
            w.axpy(-d, &u, 1.0);
        }
        dof -= 1.0;
        selected.push(Selected {
            term: candidates[t],
            t: t_stat,
        });
    }
    let parametrisation =
        Generalized::new::<R>(observation, selected.iter().map(|s| s.term).collect())?;
    Ok(Selection {
        candidates: k,
        redundant,
        selected,
        threshold: options.threshold,
        best_rejected,
        parametrisation,
    })
}
