//! The design criteria, as functions of the information matrix `M` of the weighted,
//! column-scaled rows ([`super::rows`]).
//!
//! | criterion | value | maximised / minimised | source |
//! |---|---|---|---|
//! | `d` (D-optimal, O1) | `log det M` | max | Kiefer & Wolfowitz 1959; Borm & Menq 1991 (O1 ∝ det^(1/p)) |
//! | `e` (E-optimal, O3) | `λ_min(M)` = σ_min² | max | Driels & Pathre 1990 (the smallest singular value) |
//! | `o4` (noise amplification) | `λ_min/√λ_max` = σ_min²/σ_max | max | Nahvi & Hollerbach 1996 |
//! | `test-pose` | `√(mean_w trace(A_w·Cov·A_wᵀ))` | min | Klimchik et al. (test-pose approach) |
//!
//! σ are the singular values of the stacked weighted, scaled rows (`σ_i² = λ_i(M)`). The
//! test-pose value is the expected RMS tool-position error of the calibrated model over the
//! working configurations w, from the predicted covariance `Cov(ε*) = S⁻¹M⁻¹S⁻¹` (unit noise
//! variance: the rows are whitened by the tracker's σ) propagated through the position rows
//! `A_w` of `G_e` at each working pose.

use super::rows::CandidateRows;
use nalgebra::{DMatrix, SymmetricEigen};
use ta40_model::{ErrorModel, FixedMatrix, Measurement};

/// What a plan maximises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
pub enum Criterion {
    /// D-optimal: `log det M` (the determinant of the information; O1).
    D,
    /// E-optimal: the smallest eigenvalue of `M` (the smallest singular value squared, O3).
    E,
    /// Noise amplification index O4 = `σ_min²/σ_max`.
    O4,
    /// The expected RMS tool-position error over the working configurations.
    TestPose,
}

impl Criterion {
    /// The option's spelling.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::D => "d",
            Criterion::E => "e",
            Criterion::O4 => "o4",
            Criterion::TestPose => "test-pose",
        }
    }
}

/// `W_t = mean_w (A_w S⁻¹)ᵀ(A_w S⁻¹)`: the test-pose criterion is `trace(W_t M⁻¹)` (m²).
#[derive(Debug, Clone)]
pub struct TestWeights {
    /// The `p × p` matrix `W_t`.
    pub matrix: DMatrix<f64>,
    /// Number of working configurations.
    pub poses: usize,
}

/// The tool-position rows `A` (3 × p, metres per unit of ε*) of observation `obs` at `q`.
pub fn position_rows<R: ErrorModel>(q: &R::Joints, obs: Measurement) -> DMatrix<f64> {
    match obs {
        Measurement::Pose => {
            let g = R::independent_jacobian_pose(q);
            let p = g.as_slice().len() / 6;
            DMatrix::from_column_slice(6, p, g.as_slice())
                .rows(0, 3)
                .into_owned()
        }
        Measurement::Position => {
            let g = R::independent_jacobian_position(q);
            let p = g.as_slice().len() / 3;
            DMatrix::from_column_slice(3, p, g.as_slice())
        }
    }
}

impl TestWeights {
    /// `W_t` over working configurations `working` for the unknowns of observation `obs`, in
    /// the columns scaled by `scale` (the candidates' [`CandidateRows::scale`]).
    pub fn build<R: ErrorModel>(working: &[R::Joints], obs: Measurement, scale: &[f64]) -> Self {
        let p = scale.len();
        let mut w = DMatrix::zeros(p, p);
        for q in working {
            let mut a = position_rows::<R>(q, obs);
            for (c, s) in scale.iter().enumerate() {
                a.column_mut(c).unscale_mut(*s);
            }
            w.gemm_tr(1.0, &a, &a, 1.0);
        }
        w.unscale_mut(working.len().max(1) as f64);
        TestWeights {
            matrix: w,
            poses: working.len(),
        }
    }
}

/// All criterion values of one information matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Values {
    /// `log det M` (scaled units; `-inf` when singular).
    pub log_det: f64,
    /// `λ_min(M)`.
    pub lambda_min: f64,
    /// `λ_max(M)`.
    pub lambda_max: f64,
    /// `λ_min/√λ_max`.
    pub o4: f64,
    /// `√trace(W_t M⁻¹)` (m), when working configurations are given.
    pub test_pose: Option<f64>,
}

impl Values {
    /// The criterion's value, oriented so that larger is better.
    pub fn score(&self, c: Criterion) -> f64 {
        match c {
            Criterion::D => self.log_det,
            Criterion::E => self.lambda_min,
            Criterion::O4 => self.o4,
            Criterion::TestPose => -self.test_pose.unwrap_or(f64::INFINITY),
        }
    }

    /// The criterion's value as reported (test-pose in metres).
    pub fn value(&self, c: Criterion) -> f64 {
        match c {
            Criterion::TestPose => self.test_pose.unwrap_or(f64::INFINITY),
            _ => self.score(c),
        }
    }
}

/// `log det M` by Cholesky, `None` when `M` is not positive definite.
pub fn log_det(m: &DMatrix<f64>) -> Option<f64> {
    let c = m.clone().cholesky()?;
    Some(2.0 * c.l_dirty().diagonal().iter().map(|v| v.ln()).sum::<f64>())
}

/// The criterion values of `M` (`test`: the working poses' weights, if any).
pub fn values(m: &DMatrix<f64>, test: Option<&TestWeights>) -> Values {
    let eig = SymmetricEigen::new(m.clone());
    let lambda_min = eig.eigenvalues.min();
    let lambda_max = eig.eigenvalues.max();
    let chol = m.clone().cholesky();
    let log_det = chol.as_ref().map_or(f64::NEG_INFINITY, |c| {
        2.0 * c.l_dirty().diagonal().iter().map(|v| v.ln()).sum::<f64>()
    });
    let test_pose = test.map(|t| match &chol {
        Some(c) => (c.inverse().component_mul(&t.matrix).sum()).max(0.0).sqrt(),
        None => f64::INFINITY,
    });
    Values {
        log_det,
        lambda_min,
        lambda_max,
        o4: if lambda_max > 0.0 {
            lambda_min / lambda_max.sqrt()
        } else {
            0.0
        },
        test_pose,
    }
}

/// The criterion values of a design of candidate indices.
pub fn design_values(rows: &CandidateRows, design: &[usize], test: Option<&TestWeights>) -> Values {
    values(&rows.information(design), test)
}
