//! The numerical fold after the analytic rules, for models with coupled (mimic) joints.
//!
//! The elimination rules (docs/design.md) are column identities that hold at every row configuration, so
//! they stay valid when some rows follow others; but a coupling restricts the configurations
//! and can add identities the rules do not know. A parallel-link finger (`θ_b = −θ_a` about
//! parallel axes) keeps frame b's orientation constant relative to frame a−1, so frame b's
//! translation columns are constant combinations of frame a−1's.
//!
//! Such identities are found on the stacked Jacobian of the coupled system (configurations
//! drawn apart from the proof's, so the proof in [`super::check_identifiability`] re-checks
//! `J_e = G_e·M` on data the fold never saw): kept columns are visited from the tip down and a
//! column in the span of those already kept above it (relative least-squares residual below
//! [`SPAN_RTOL`]) is removed, its least-squares coefficients folded into their rows exactly as
//! an analytic rule folds (`ε*_k += a_k·ε*_c`). Removing base-side errors first is the analytic
//! sweep's convention too. The coefficients are constants: one solve over all configurations,
//! which is an identity for every configuration only if the residual vanishes on all of them.

use super::{characteristic_length, rank::stacked_from, Measurement, Reduction, COEF_EPS};
use crate::dh::DhModel;
use nalgebra::DMatrix;
use ta40_core::ErrorComponent;

/// A kept column whose least-squares residual, relative to its own norm, is below this is in
/// the span of the others (exact identities leave ~1e-14; [`super::RANK_RTOL`] is 1e-9).
pub const SPAN_RTOL: f64 = 1e-9;

/// First sample of the fold's configurations: far from the proof's `0..configs`.
const FOLD_SAMPLES: u64 = 1 << 40;

/// The analytic reduction `red` with the coupling's extra redundancies folded away.
pub fn fold_coupled(model: &DhModel, red: Reduction, params: usize) -> Reduction {
    let kind: Measurement = red.kind;
    let len = characteristic_length(model);
    let configs = super::proof_configs(params, kind.rows());
    let raw = stacked_from(model, kind, FOLD_SAMPLES, configs, len);
    // Kept columns, each scaled to unit norm (rotations ÷ L first, as in the proof).
    let k = red.kept.len();
    let mut g = red.select_columns(&raw);
    let mut norms = vec![0.0; k];
    for (c, &i) in red.kept.iter().enumerate() {
        if ErrorComponent::of(i).is_rotation() {
            g.column_mut(c).scale_mut(1.0 / len);
        }
        let nrm = g.column(c).norm();
        norms[c] = nrm;
        if nrm > 0.0 {
            g.column_mut(c).scale_mut(1.0 / nrm);
        }
    }
    let gmax = norms.iter().cloned().fold(0.0, f64::max);
    // Tip first: `basis` holds the positions (in `kept`) of the columns kept so far.
    let mut basis: Vec<usize> = Vec::new();
    let mut removed: Vec<(usize, Vec<(usize, f64)>)> = Vec::new();
    for c in (0..k).rev() {
        let col = g.column(c).into_owned();
        if norms[c] <= super::rank::ZERO_COLUMN * gmax {
            removed.push((c, Vec::new())); // no effect at all under the coupling
            continue;
        }
        if basis.is_empty() {
            basis.push(c);
            continue;
        }
        let b: DMatrix<f64> = g.select_columns(basis.iter());
        let svd = b.clone().svd(true, true);
        let Ok(x) = svd.solve(&col, 1e-12) else {
            basis.push(c);
            continue;
        };
        let residual = (&b * &x - &col).norm();
        if residual <= SPAN_RTOL {
            // Back to the unscaled columns: G_c = Σ x_j·(n_c / n_j)·G_j (rotations ÷ L undone).
            let unit = |p: usize| {
                if ErrorComponent::of(red.kept[p]).is_rotation() {
                    1.0 / len
                } else {
                    1.0
                }
            };
            let coefs = basis
                .iter()
                .zip(x.iter())
                .map(|(&p, &v)| (p, v * norms[c] * unit(p) / (norms[p] * unit(c))))
                .filter(|&(_, v)| v.abs() >= COEF_EPS)
                .collect();
            removed.push((c, coefs));
        } else {
            basis.push(c);
        }
    }
    if removed.is_empty() {
        return red;
    }
    // ε*_p += a·ε*_c for each removed c (a removed column only folds into kept ones).
    let mut rows: Vec<Option<Vec<(usize, f64)>>> = red.rows.into_iter().map(Some).collect();
    for (c, coefs) in &removed {
        let src = rows[*c].take().unwrap_or_default();
        for &(p, a) in coefs {
            if let Some(dst) = rows[p].as_mut() {
                for &(i, v) in &src {
                    match dst.iter_mut().find(|(j, _)| *j == i) {
                        Some(e) => e.1 += a * v,
                        None => dst.push((i, a * v)),
                    }
                }
            }
        }
    }
    let mut kept = Vec::new();
    let mut out = Vec::new();
    for (p, row) in rows.into_iter().enumerate() {
        if let Some(mut row) = row {
            let i = red.kept[p];
            row.retain(|&(j, v)| j == i || v.abs() >= COEF_EPS);
            row.sort_by_key(|&(j, _)| j);
            kept.push(i);
            out.push(row);
        }
    }
    Reduction {
        kind,
        kept,
        rows: out,
    }
}
