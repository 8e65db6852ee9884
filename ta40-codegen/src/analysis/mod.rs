//! Error model, identification Jacobian and redundancy elimination (source §2.4–2.7, corrected and
//! generalised and corrected as docs/design.md states), plus the numerical identifiability check the macro runs
//! before it emits code.
//!
//! * [`fk_with_errors`] and [`error_jacobian`]: the chain `T(q, ε) = B·E_0·A_1·E_1⋯A_n·E_n·T_tool`
//!   with the exact error transform `E_i = Trans(x, y, z)·Rot(exp([ω]×))`, `ω = (p, s, r)`, and its
//!   analytic Jacobian `J_e` (6 × 6(n+1)).
//! * [`eliminate`]: the analytic elimination rules giving the kept (independent) errors and the
//!   map `ε* = M ε` with `J_e ε = G_e ε*` (Eq. 2.5.6).
//! * for a model with coupled (mimic) joints, a numerical fold after the rules for the
//!   redundancies the coupling adds (`coupled`, [`SPAN_RTOL`]);
//! * [`check_identifiability`]: the numerical proof — rank of the stacked Jacobian over
//!   deterministic configurations — that the analytic count is right for this description.
//!
//! Everything here is plain runtime code on a [`DhModel`], so the generator, the tests and the
//! runtime oracle all share it.

mod coupled;
mod eliminate;
mod families;
mod jacobian;
mod rank;

#[cfg(test)]
mod tests;

pub use coupled::SPAN_RTOL;
pub use eliminate::{eliminate, COEF_EPS, ON_AXIS_TOL};
pub use families::target_families;
pub use jacobian::{error_jacobian, error_transform, fk_with_errors, left_jacobian_so3};
pub use rank::{
    characteristic_length, check_identifiability, proof_configs, RankCheck, MIN_PROOF_CONFIGS,
    RANK_RTOL,
};

use crate::dh::DhModel;

pub use ta40_core::{ErrorComponent, ErrorId, Measurement};

/// Which errors exist: the full vector has 6(n+1) entries frame-major (index 6·i + k, i = 0..=n);
/// with `relative_to_base` frame 0 has no errors (E_0 dropped): those 6 indices are simply not
/// parameters (the full vector keeps 6(n+1) slots; the caller maps).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ErrorSpace {
    /// Number of DH rows (coupled joints included: each row's frame has errors).
    pub n: usize,
    /// Whether `E_0` is left out (the attribute option `relative_to_base`).
    pub relative_to_base: bool,
}

impl ErrorSpace {
    /// The error space of `model`.
    pub fn of(model: &DhModel, relative_to_base: bool) -> ErrorSpace {
        ErrorSpace {
            n: model.rows(),
            relative_to_base,
        }
    }

    /// Length of the full vector, 6(n+1) (always, even with `relative_to_base`).
    pub fn len(&self) -> usize {
        6 * (self.n + 1)
    }

    /// Never true (there is always frame 0's slot block); for clippy's `len_without_is_empty`.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Whether full index `index` is a parameter.
    pub fn exists(&self, index: usize) -> bool {
        index < self.len() && !(self.relative_to_base && index < 6)
    }

    /// The existing full indices, ascending: 6(n+1) of them, or 6n with `relative_to_base`.
    pub fn existing(&self) -> Vec<usize> {
        (0..self.len()).filter(|&i| self.exists(i)).collect()
    }
}

/// The result of the analytic elimination for one measurement kind.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduction {
    /// The observation it is for.
    pub kind: Measurement,
    /// Kept (independent) full-vector indices, ascending (frame-major order preserved).
    pub kept: Vec<usize>,
    /// ε* = M ε: row j gives ε*_j as Σ coef·`ε[index]` over the full vector (includes
    /// `(kept[j], 1.0)`).
    pub rows: Vec<Vec<(usize, f64)>>,
}

impl Reduction {
    /// Number of independent errors.
    pub fn count(&self) -> usize {
        self.kept.len()
    }

    /// ε* = M ε for a full vector `eps` (length 6(n+1); entries that are not parameters are ignored
    /// only if the rows do not mention them, which [`eliminate`] guarantees).
    pub fn apply(&self, eps: &[f64]) -> Vec<f64> {
        self.rows
            .iter()
            .map(|row| row.iter().map(|&(i, c)| c * eps[i]).sum())
            .collect()
    }

    /// M as a dense `count × len` matrix.
    pub fn matrix(&self, len: usize) -> nalgebra::DMatrix<f64> {
        let mut m = nalgebra::DMatrix::zeros(self.kept.len(), len);
        for (j, row) in self.rows.iter().enumerate() {
            for &(i, c) in row {
                m[(j, i)] += c;
            }
        }
        m
    }

    /// `G_e`: the kept columns of a Jacobian (any number of rows, 6(n+1) columns).
    pub fn select_columns(&self, j: &nalgebra::DMatrix<f64>) -> nalgebra::DMatrix<f64> {
        j.select_columns(self.kept.iter())
    }

    /// Names of the kept errors, in order (`εx0, εy0, εs0, …`).
    pub fn names(&self) -> Vec<String> {
        self.kept.iter().map(|&i| error_name(i)).collect()
    }
}

/// `"εx0"`, `"εs3"`, …: index = 6·frame + k of the full vector (every frame 0…n).
pub fn error_name(index: usize) -> String {
    ErrorId::from_index(index, true).to_string()
}
