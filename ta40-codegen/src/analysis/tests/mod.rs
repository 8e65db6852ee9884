//! Tests of the analysis module: finite differences, the identity J_e ε = G_e ε*, the counts of
//! the elimination's counts table on hand-built models, property tests over random DH tables, and a release timing.

mod models;
mod props;
mod special;
mod unit;

use super::*;
use crate::dh::DhModel;
use nalgebra::{DMatrix, DVector};

/// A small deterministic generator for test vectors.
pub(super) fn rng(seed: u64) -> ta40_core::SplitMix64 {
    ta40_core::SplitMix64::new(seed ^ 0x7a40_7a40_7a40_7a40)
}

/// A random full error vector with entries in ±`scale` (frame 0 zero with `relative_to_base`).
pub(super) fn random_eps(n: usize, relative_to_base: bool, scale: f64, seed: u64) -> Vec<f64> {
    let mut r = rng(seed);
    (0..6 * (n + 1))
        .map(|i| {
            let v = scale * (2.0 * r.next_unit() - 1.0);
            if relative_to_base && i < 6 {
                0.0
            } else {
                v
            }
        })
        .collect()
}

/// Relative difference `max|a − b| / max(max|a|, max|b|)` (0 when both are 0).
pub(super) fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let scale = a.amax().max(b.amax());
    if scale == 0.0 {
        0.0
    } else {
        (a - b).amax() / scale
    }
}

/// `max |(J_e ε − G_e ε*)[rows]| / max |(J_e ε)[rows]|` at `q`, nominal chain.
pub(super) fn identity_error(model: &DhModel, red: &Reduction, q: &[f64], eps: &[f64]) -> f64 {
    let j = error_jacobian(model, q, None);
    let rows = red.kind.rows();
    let lhs = (&j * DVector::from_column_slice(eps))
        .rows(0, rows)
        .into_owned();
    let g = red.select_columns(&j);
    let rhs = (g * DVector::from_vec(red.apply(eps)))
        .rows(0, rows)
        .into_owned();
    let scale = lhs.amax().max(rhs.amax());
    if scale == 0.0 {
        0.0
    } else {
        (lhs - rhs).amax() / scale
    }
}
