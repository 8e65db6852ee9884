//! Identifiability of a data set: singular values of the scaled stacked `G`, condition number,
//! observability indices, and the parameters a rank-deficient set cannot determine.
//!
//! With `σ_1 ≥ … ≥ σ_m` the singular values of the weighted, column-scaled stacked independent
//! Jacobian (m parameters) over N poses:
//!
//! | index | definition | larger is better? |
//! |---|---|---|
//! | O1 (Borm–Menq) | `(σ_1⋯σ_m)^(1/m) / √N` | yes |
//! | O2 (condition number) | `σ_1 / σ_m` | no: smaller is better |
//! | O3 (minimum singular value) | `σ_m` | yes |
//! | O4 (noise amplification) | `σ_m² / σ_1` | yes |
//!
//! ```
//! use ta40_calib::diagnostics::{observability, Observability};
//! let o: Observability = observability(&[4.0, 2.0, 1.0], 3);
//! assert!((o.o1 - 2.0 / 3f64.sqrt()).abs() < 1e-15);
//! assert_eq!((o.o2, o.o3, o.o4), (4.0, 1.0, 0.25));
//! ```

/// The rank test's error (defined with the crate's error type, which wraps it).
pub use crate::error::rank::{RankDeficiency, Unidentifiable};
use crate::io::data::MeasurementSet;
use crate::model::param::{Geometric, Parametrisation};
use crate::solve::robust::RobustLoss;
use crate::solve::system::{assemble, ColumnScaling, Factor, Weights};
use crate::{kind::kind_name, Error};
use ta40_model::{ErrorModel, Measurement};

/// Singular values below this fraction of the largest count as zero (rank deficiency).
pub const DEFAULT_RANK_TOLERANCE: f64 = 1e-8;

/// Null-space components above this mark a parameter as not identifiable.
pub const NULL_SPACE_THRESHOLD: f64 = 0.1;

/// The observability indices of a set of singular values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Observability {
    /// Borm–Menq: geometric mean of the singular values over `√N`.
    pub o1: f64,
    /// Condition number `σ_max/σ_min`.
    pub o2: f64,
    /// Smallest singular value.
    pub o3: f64,
    /// Noise amplification index `σ_min²/σ_max`.
    pub o4: f64,
}

/// O1–O4 from singular values (any order) and the number of poses N.
pub fn observability(singular_values: &[f64], poses: usize) -> Observability {
    let m = singular_values.len().max(1) as f64;
    let smax = singular_values.iter().copied().fold(0.0, f64::max);
    let smin = singular_values
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min)
        .min(smax);
    let log_mean = singular_values.iter().map(|s| s.ln()).sum::<f64>() / m;
    Observability {
        o1: log_mean.exp() / (poses.max(1) as f64).sqrt(),
        o2: smax / smin,
        o3: smin,
        o4: smin * smin / smax,
    }
}

/// The conditioning of an identification problem at one linearisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    /// The observation the unknowns belong to.
    pub kind: Measurement,
    /// The unknowns' names, in column order.
    pub names: Vec<String>,
    /// Number of measured configurations.
    pub poses: usize,
    /// Number of rows of the stacked system.
    pub rows: usize,
    /// Singular values of the weighted, scaled stacked G, descending.
    pub singular_values: Vec<f64>,
    /// Column scale factors D (G's column norms for unit-norm scaling).
    pub column_scale: Vec<f64>,
    /// `σ_max/σ_min` (same as `observability.o2`).
    pub condition_number: f64,
    /// The observability indices O1–O4.
    pub observability: Observability,
    /// Numerical rank (equal to the parameter count: a deficient set is an error).
    pub rank: usize,
}

impl Diagnostics {
    /// Builds the diagnostics of a factor, or the rank-deficiency error.
    pub(crate) fn from_factor(
        f: &Factor,
        kind: Measurement,
        names: Vec<String>,
        poses: usize,
        rows: usize,
        rank_tolerance: f64,
    ) -> Result<Self, RankDeficiency> {
        let rank = f.rank(rank_tolerance);
        if rank < names.len() {
            let w = f.null_weights(rank);
            let mut unidentifiable: Vec<Unidentifiable> = names
                .iter()
                .zip(&w)
                .filter(|(_, &w)| w > NULL_SPACE_THRESHOLD)
                .map(|(name, &weight)| Unidentifiable {
                    name: name.clone(),
                    weight,
                })
                .collect();
            unidentifiable.sort_by(|a, b| b.weight.total_cmp(&a.weight));
            return Err(RankDeficiency {
                kind: kind_name(kind),
                poses,
                rows,
                parameters: names.len(),
                rank,
                singular_values: f.s.clone(),
                unidentifiable,
            });
        }
        let observability = observability(&f.s, poses);
        Ok(Diagnostics {
            kind,
            names,
            poses,
            rows,
            singular_values: f.s.clone(),
            column_scale: f.scale.clone(),
            condition_number: observability.o2,
            observability,
            rank,
        })
    }
}

/// Options of [`analyze`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeOptions {
    /// Declared measurement σ (row weights).
    pub weights: Weights,
    /// Column scaling before the SVD.
    pub scaling: ColumnScaling,
    /// Relative singular-value threshold of the rank test.
    pub rank_tolerance: f64,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        AnalyzeOptions {
            weights: Weights::default(),
            scaling: ColumnScaling::default(),
            rank_tolerance: DEFAULT_RANK_TOLERANCE,
        }
    }
}

/// Diagnostics of `set` for measurement `kind` at the nominal model (only the joint values and
/// per-row σ matter: this plans a campaign before anything is measured).
pub fn analyze<R: ErrorModel>(
    set: &MeasurementSet<R>,
    kind: Measurement,
    options: &AnalyzeOptions,
) -> Result<Diagnostics, Error> {
    options.weights.check()?;
    let params = Geometric { observation: kind };
    let theta = vec![0.0; R::independent_count(kind)];
    // Orientation residuals are not needed: the rows of G do not depend on them.
    let weighting = crate::system::Weighting {
        weights: &options.weights,
        robust: RobustLoss::None,
        scale: 1.0,
    };
    let a = assemble(set, &kind, &params, &theta, &weighting, true)?;
    let tri = a
        .tri
        .as_ref()
        .ok_or_else(|| Error::Numerical("the system was assembled without its Jacobian".into()))?;
    let f = Factor::new(tri, options.scaling)?;
    Ok(Diagnostics::from_factor(
        &f,
        kind,
        (0..R::independent_count(kind))
            .map(|j| Parametrisation::<R>::name(&params, j))
            .collect(),
        set.len(),
        a.rows,
        options.rank_tolerance,
    )?)
}
