//! Exchanges for the criteria without a determinant lemma — E-optimal, O4 and test-pose:
//! started from the D-optimal design, each round ranks every allowed candidate by the
//! criterion's first-order gain, evaluates the exact criterion for every exchange of a
//! shortlisted candidate against a design pose, and makes the best one, until none improves.
//!
//! First-order gains of adding rows `X` to `M` (`v_min`, `v_max` the extreme eigenvectors):
//! E: `‖X v_min‖²`; O4 = `λ_min/√λ_max`: `‖X v_min‖²/√λ_max − λ_min‖X v_max‖²/(2λ_max^{3/2})`;
//! test-pose `trace(W_t M⁻¹)`: `trace(X M⁻¹W_tM⁻¹ Xᵀ)` (its decrease). This is the
//! "exchange on a shortlist" heuristic of Fedorov-type algorithms for criteria other than D
//! (Atkinson, Donev & Tobias 2007, *Optimum Experimental Designs, with SAS*, §12.6).

use super::constraints::Separation;
use super::criteria::{Criterion, TestWeights};
use super::rows::CandidateRows;
use crate::Error;
use nalgebra::{DMatrix, SymmetricEigen};

/// Candidates whose exchanges are evaluated exactly per round.
pub const SHORTLIST: usize = 16;

/// The criterion of `M`, larger is better (`-inf` when it cannot be evaluated).
pub fn score(m: &DMatrix<f64>, c: Criterion, test: Option<&TestWeights>) -> f64 {
    match c {
        Criterion::D => super::criteria::log_det(m).unwrap_or(f64::NEG_INFINITY),
        Criterion::E | Criterion::O4 => {
            let e = m.symmetric_eigenvalues();
            let (lo, hi) = (e.min(), e.max());
            match c {
                Criterion::E => lo,
                _ if hi > 0.0 => lo / hi.sqrt(),
                _ => f64::NEG_INFINITY,
            }
        }
        Criterion::TestPose => match (m.clone().cholesky(), test) {
            (Some(ch), Some(t)) => -ch.inverse().component_mul(&t.matrix).sum(),
            _ => f64::NEG_INFINITY,
        },
    }
}

/// First-order gains of every candidate at information `m`.
fn gains(
    rows: &CandidateRows,
    m: &DMatrix<f64>,
    c: Criterion,
    test: Option<&TestWeights>,
) -> Vec<f64> {
    let n = rows.len();
    match c {
        Criterion::E | Criterion::O4 | Criterion::D => {
            let eig = SymmetricEigen::new(m.clone());
            let (imin, imax) = (eig.eigenvalues.imin(), eig.eigenvalues.imax());
            let (lmin, lmax) = (
                eig.eigenvalues[imin],
                eig.eigenvalues[imax].max(f64::MIN_POSITIVE),
            );
            let vmin = eig.eigenvectors.column(imin).into_owned();
            let vmax = eig.eigenvectors.column(imax).into_owned();
            (0..n)
                .map(|j| {
                    let xt = rows.view_t(j);
                    let a = xt.tr_mul(&vmin).norm_squared();
                    if c == Criterion::O4 {
                        a / lmax.sqrt()
                            - lmin * xt.tr_mul(&vmax).norm_squared() / (2.0 * lmax.powf(1.5))
                    } else {
                        a
                    }
                })
                .collect()
        }
        Criterion::TestPose => {
            let (Some(ch), Some(t)) = (m.clone().cholesky(), test) else {
                return vec![0.0; n];
            };
            let minv = ch.inverse();
            let b = &minv * &t.matrix * &minv;
            (0..n)
                .map(|j| {
                    let xt = rows.view_t(j);
                    (&b * xt).component_mul(&xt).sum()
                })
                .collect()
        }
    }
}

/// Exchanges from `start` for criterion `c` (see the module documentation): the design and
/// the number of exchanges made.
pub fn refine(
    rows: &CandidateRows,
    start: &[usize],
    c: Criterion,
    test: Option<&TestWeights>,
    sep: Option<&Separation>,
    max_rounds: usize,
) -> Result<(Vec<usize>, usize), Error> {
    if c == Criterion::TestPose && test.is_none() {
        return Err(Error::invalid(
            "criterion",
            "test-pose needs working configurations",
        ));
    }
    let mut design = start.to_vec();
    let mut member = vec![false; rows.len()];
    design.iter().for_each(|&d| member[d] = true);
    let mut m = rows.information(&design);
    let mut current = score(&m, c, test);
    let mut made = 0;
    while made < max_rounds {
        let g = gains(rows, &m, c, test);
        let mut order: Vec<usize> = (0..rows.len()).filter(|&j| !member[j]).collect();
        let l = SHORTLIST.min(order.len());
        if l == 0 {
            break;
        }
        order.select_nth_unstable_by(l - 1, |&a, &b| g[b].total_cmp(&g[a]));
        order.truncate(l);
        order.sort_unstable_by(|&a, &b| g[b].total_cmp(&g[a]).then(a.cmp(&b)));
        let mut best: Option<(f64, usize, usize)> = None;
        for &a in &order {
            let xa = rows.view_t(a);
            let mut plus = m.clone();
            plus.gemm(1.0, &xa, &xa.transpose(), 1.0);
            for (pos, &r) in design.iter().enumerate() {
                if let Some(s) = sep {
                    if design.iter().any(|&d| d != r && s.near(a, d)) {
                        continue;
                    }
                }
                let xr = rows.view_t(r);
                let mut trial = plus.clone();
                trial.gemm(-1.0, &xr, &xr.transpose(), 1.0);
                let v = score(&trial, c, test);
                if best.is_none_or(|(b, _, _)| v > b) {
                    best = Some((v, a, pos));
                }
            }
        }
        match best {
            Some((v, a, pos)) if v > current + 1e-12 * current.abs().max(f64::MIN_POSITIVE) => {
                let r = design[pos];
                design[pos] = a;
                member[r] = false;
                member[a] = true;
                m = rows.information(&design);
                current = v;
                made += 1;
            }
            _ => break,
        }
    }
    design.sort_unstable();
    Ok((design, made))
}
