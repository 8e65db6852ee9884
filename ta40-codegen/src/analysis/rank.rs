//! The numerical identifiability proof the macro runs after the analytic elimination.
//!
//! Stacked identification Jacobian over `configs` deterministic configurations
//! ([`DhModel::sample_q`]`(0..configs)`, within the joint limits), evaluated on the nominal chain:
//! * rows: pose → all 6 rows of each `J_e`, with the 3 orientation rows multiplied by the arm's
//!   [`characteristic_length`] `L` (so that they are in metres like the position rows); position →
//!   the top 3 rows;
//! * columns: the existing errors only (6(n+1), or 6n with `relative_to_base`), rotation errors
//!   measured in units of `L` (their columns divided by `L`, so that all are dimensionless), each scaled to unit
//!   Euclidean norm — but never amplified by more than `1 / `[`COLUMN_FLOOR`] relative to the
//!   largest column, and set to exactly zero below [`ZERO_COLUMN`] of it. A column's rounding
//!   noise is ~1e-16 of the *largest* column, so a column of relative norm ν normalised to 1 carries
//!   noise ~1e-16/ν: at ν = 1.7e-12 (a foot 1.7e-12 m off a line because π/2 was rounded) that is
//!   1e-4, which would count as a false extra rank. With the floor the noise stays ≤ ~1e-11,
//!   two orders under [`RANK_RTOL`]; all thresholds are relative, so the proof does not depend on
//!   the arm's size;
//! * numerical rank: the number of singular values (nalgebra SVD, after a Householder QR that
//!   reduces the tall stack to its square R factor — same singular values) greater than
//!   [`RANK_RTOL`]` · σ_max`.
//!
//! The proof holds when the rank of the stacked full Jacobian equals the analytic count and the
//! stacked `G_e` (the kept columns) has full column rank. It also re-checks the identity
//! `J_e = G_e·M` column by column on the stacked matrices (Eq. 2.5.6 for every ε).

use super::{error_jacobian, error_name, ErrorSpace, Measurement, Reduction};
use crate::dh::{DhModel, JointKind};
use nalgebra::DMatrix;
use ta40_core::ErrorComponent;

/// Relative tolerance of the numerical rank: σ counts when `σ > RANK_RTOL · σ_max` (columns unit
/// norm). Exact redundancies give σ/σ_max ≲ 1e-15; over 3000 random and special-value DH tables
/// (the property-test generators, n ≤ 8) the smallest σ/σ_max of a kept `G_e` was 3.5e-3, and the
/// models of the counts table in docs/design.md are all above 1e-2 — six orders of margin on either side.
pub const RANK_RTOL: f64 = 1e-9;

/// Columns with a norm below this fraction of the largest are treated as exactly zero: their
/// effect is indistinguishable from the rounding of the others.
pub const ZERO_COLUMN: f64 = 1e-9;

/// Columns are scaled to unit norm, but by at most `1 / (COLUMN_FLOOR · largest norm)`: a column
/// below this fraction of the largest keeps its relative size from there on.
pub const COLUMN_FLOOR: f64 = 1e-5;

/// Configurations the proof stacks for a model with `params` error parameters and `rows` rows per
/// configuration: at least [`MIN_PROOF_CONFIGS`], and at least twice as many rows as parameters
/// (a 22-joint arm has 138 parameters: 30 position-only configurations would give 90 rows).
pub fn proof_configs(params: usize, rows: usize) -> usize {
    MIN_PROOF_CONFIGS.max((2 * params).div_ceil(rows.max(1)) + 4)
}

/// The fewest configurations the compile-time proof stacks.
pub const MIN_PROOF_CONFIGS: usize = 30;

/// Largest relative residual of `J_e = G_e·M` (stacked) that still counts as rounding.
const IDENTITY_TOL: f64 = 1e-9;

/// Outcome of [`check_identifiability`] for one measurement kind.
#[derive(Debug, Clone, PartialEq)]
pub struct RankCheck {
    /// The observation checked.
    pub kind: Measurement,
    /// Number of independent errors the analytic rules keep (`reduction.kept.len()`).
    pub analytic: usize,
    /// Numerical rank of the stacked full Jacobian restricted to the existing errors.
    pub numerical_rank: usize,
    /// Numerical rank of the stacked `G_e` (kept columns).
    pub g_rank: usize,
    /// Smallest singular value of the stacked, column-normalised `G_e` (dimensionless; compare with
    /// its largest, ≤ √count, to get the conditioning).
    pub smallest_singular_value_g: f64,
    /// Full indices of the columns concerned when they disagree (empty when the check passes):
    /// kept columns in a null vector of `G_e`, removed columns outside its range, and columns whose
    /// fold coefficients do not reproduce them.
    pub suspects: Vec<usize>,
    /// Number of configurations stacked.
    pub configs: usize,
    /// Largest `|J_e − G_e·M|` over the stacked matrices, relative to the largest `|J_e|` entry.
    pub identity_residual: f64,
}

impl RankCheck {
    /// The proof holds: numerical rank = analytic count = rank of `G_e`, and `J_e = G_e·M`.
    pub fn is_ok(&self) -> bool {
        self.numerical_rank == self.analytic
            && self.g_rank == self.analytic
            && self.identity_residual <= IDENTITY_TOL
    }

    /// A compile-error message naming the description, the kind, both numbers and the errors
    /// concerned.
    pub fn message(&self, description: &str) -> String {
        let names: Vec<String> = self.suspects.iter().map(|&i| error_name(i)).collect();
        let mut m = format!(
            "{description}: {} measurement: the redundancy elimination keeps {} independent errors \
             but the stacked identification Jacobian over {} configurations has numerical rank {} \
             (rank of G_e {}, smallest singular value {:.3e})",
            self.kind.name(),
            self.analytic,
            self.configs,
            self.numerical_rank,
            self.g_rank,
            self.smallest_singular_value_g,
        );
        if self.identity_residual > IDENTITY_TOL {
            m += &format!(
                "; J_e = G_e·M fails (relative residual {:.3e})",
                self.identity_residual
            );
        }
        if !names.is_empty() {
            m += &format!("; errors concerned: {}", names.join(", "));
        }
        m
    }
}

/// A length typical of the arm, used to make rotation and translation comparable:
/// Σ(|a_i| + |d_i|) + the prismatic strokes (largest |limit|) + |tool offset|, or 1 m if that is 0.
pub fn characteristic_length(model: &DhModel) -> f64 {
    let links: f64 = model
        .joints
        .iter()
        .map(|j| {
            let stroke = match j.kind {
                JointKind::Prismatic => {
                    let (lo, hi) = j.sample_range();
                    lo.abs().max(hi.abs())
                }
                JointKind::Revolute => 0.0,
            };
            j.a.abs() + j.d.abs() + stroke
        })
        .sum();
    let l = links + model.tool.translation.vector.norm();
    // Any positive length will do (an arm scaled by 1e-9 has L ≈ 2e-9): only an arm with no
    // length at all falls back to 1 m.
    if l > 0.0 && l.is_finite() {
        l
    } else {
        1.0
    }
}

/// The stacked nominal Jacobian over `configs` configurations: `rows` rows per configuration
/// (orientation rows scaled by `len`), all 6(n+1) columns.
fn stacked(model: &DhModel, kind: Measurement, configs: usize, len: f64) -> DMatrix<f64> {
    stacked_from(model, kind, 0, configs, len)
}

/// [`stacked`] over the samples `first..first + configs` ([`DhModel::sample_q`]).
pub(super) fn stacked_from(
    model: &DhModel,
    kind: Measurement,
    first: u64,
    configs: usize,
    len: f64,
) -> DMatrix<f64> {
    let r = kind.rows();
    let cols = 6 * (model.rows() + 1);
    let mut s = DMatrix::zeros(r * configs, cols);
    for k in 0..configs {
        let q = model.sample_q(first + k as u64);
        let mut j = error_jacobian(model, &q, None);
        if kind.has_orientation() {
            j.rows_mut(3, 3).scale_mut(len);
        }
        s.view_mut((r * k, 0), (r, cols)).copy_from(&j.rows(0, r));
    }
    s
}

/// Scales every column to unit norm, amplifying none by more than `1/COLUMN_FLOOR` relative to
/// the largest; numerically zero columns become exactly zero.
pub(super) fn normalise_columns(m: &mut DMatrix<f64>) {
    let norms: Vec<f64> = m.column_iter().map(|c| c.norm()).collect();
    let max = norms.iter().cloned().fold(0.0, f64::max);
    for (mut c, &nrm) in m.column_iter_mut().zip(&norms) {
        if nrm > ZERO_COLUMN * max && nrm > 0.0 {
            c /= nrm.max(COLUMN_FLOOR * max);
        } else {
            c.fill(0.0);
        }
    }
}

/// Singular values (any order), their maximum, and the numerical rank.
pub(super) fn rank_of(sv: &nalgebra::DVector<f64>) -> (usize, f64) {
    let max = sv.iter().cloned().fold(0.0, f64::max);
    let rank = sv
        .iter()
        .filter(|&&s| s > RANK_RTOL * max && s > 0.0)
        .count();
    (rank, max)
}

/// Compile-time identifiability proof: stack J (pose: 6 rows; position: top 3 rows) over `configs`
/// (≥ 30 for the proof) deterministic configurations, scale as described in the module
/// documentation, and compare numerical ranks with the analytic count. Ok when
/// `numerical_rank == analytic == g_rank` (see [`RankCheck::is_ok`]).
pub fn check_identifiability(
    model: &DhModel,
    red: &Reduction,
    relative_to_base: bool,
    configs: usize,
) -> RankCheck {
    let space = ErrorSpace::of(model, relative_to_base);
    let existing = space.existing();
    let kind = red.kind;
    let len = characteristic_length(model);
    let raw = stacked(model, kind, configs, len);

    // Identity J_e = G_e·M on the stacked matrices, every existing column.
    let g_raw = red.select_columns(&raw);
    let rebuilt = &g_raw * red.matrix(space.len());
    let scale = raw.amax().max(f64::MIN_POSITIVE);
    let mut suspects = Vec::new();
    let mut identity_residual: f64 = 0.0;
    for &i in &existing {
        let r = (raw.column(i) - rebuilt.column(i)).amax() / scale;
        if r > IDENTITY_TOL {
            suspects.push(i);
        }
        identity_residual = identity_residual.max(r);
    }

    // Columns ordered [kept | removed]: one Householder QR, A = Q·R, gives both spectra, since
    // σ(A) = σ(R) and the kept block G = Q₁·R₁₁ (R₁₁ = the leading k × k block). Reducing the tall
    // stack to a square R first keeps the (unoptimised, in a dev build) proc macro fast.
    let k = red.kept.len();
    let removed: Vec<usize> = existing
        .iter()
        .copied()
        .filter(|i| red.kept.binary_search(i).is_err())
        .collect();
    let order: Vec<usize> = red.kept.iter().chain(&removed).copied().collect();
    let mut a = raw.select_columns(order.iter());
    // Rotation errors in units of L (their columns ÷ L) so that every column is dimensionless
    // before the relative zero and floor thresholds: a rotation's position rows scale with the
    // arm, and an arm of 1e-9 m must not look like one whose rotations do nothing.
    for (mut c, &i) in a.column_iter_mut().zip(&order) {
        if ErrorComponent::of(i).is_rotation() {
            c /= len;
        }
    }
    normalise_columns(&mut a);
    let r = if a.nrows() > a.ncols() { a.qr().r() } else { a };
    let (numerical_rank, _) = rank_of(&r.clone().singular_values());
    let r11 = r.view((0, 0), (k.min(r.nrows()), k)).into_owned();
    let sv = r11.clone().singular_values();
    let (g_rank, _) = rank_of(&sv);
    let smallest_singular_value_g = if k == 0 || r11.nrows() < k {
        0.0
    } else {
        sv.iter().cloned().fold(f64::INFINITY, f64::min)
    };

    if numerical_rank != k || g_rank != k {
        let short = r11.nrows() < k;
        let svd = r11.svd(true, true);
        let (u, v_t) = (svd.u.as_ref().unwrap(), svd.v_t.as_ref().unwrap());
        let g_max = svd.singular_values.iter().cloned().fold(0.0, f64::max);
        let small = |s: f64| s <= RANK_RTOL * g_max;
        // Kept columns taking part in a null vector of G_e (V of R₁₁ is V of G_e).
        for (row, &s) in v_t.row_iter().zip(svd.singular_values.iter()) {
            if small(s) {
                for (j, &v) in row.iter().enumerate() {
                    if v.abs() > 1e-6 {
                        suspects.push(red.kept[j]);
                    }
                }
            }
        }
        if short {
            // Fewer rows than kept columns: every kept column is in a null vector.
            suspects.extend(&red.kept);
        }
        // Removed columns outside G_e's range: residual ‖R₁₂ − UUᵀR₁₂‖² + ‖R₂₂‖² (Q orthonormal).
        let range: Vec<usize> = (0..svd.singular_values.len())
            .filter(|&i| !small(svd.singular_values[i]))
            .collect();
        let basis = u.select_columns(range.iter());
        let top = k.min(r.nrows());
        for (pos, &i) in removed.iter().enumerate() {
            let col = r.column(k + pos);
            let c12 = col.rows(0, top);
            let inside = (c12 - &basis * (basis.transpose() * c12)).norm_squared();
            let outside = col.rows(top, r.nrows() - top).norm_squared();
            if (inside + outside).sqrt() > 1e-6 {
                suspects.push(i);
            }
        }
    }
    suspects.sort_unstable();
    suspects.dedup();

    RankCheck {
        kind,
        analytic: red.kept.len(),
        numerical_rank,
        g_rank,
        smallest_singular_value_g,
        suspects,
        configs,
        identity_residual,
    }
}
