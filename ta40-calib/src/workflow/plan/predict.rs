//! What a planned set will deliver, before anything is measured: the covariance of the
//! unknowns `Cov(ε*) = (GᵀWG)⁻¹` (rows whitened by the tracker noise model's σ, so the unit
//! variance is 1 when the model is right) and its propagation to the tool.
//!
//! - σ of every unknown: `√Cov_jj`.
//! - model error over a set of configurations (working poses, or random ones): the calibrated
//!   model's tool position differs from the true arm's by `A_q·(ε̂* − ε*)` to first order, so
//!   its expected RMS is `√(mean_q trace(A_q Cov A_qᵀ))` (`A_q`: the position rows of `G_e`).
//! - held-out RMS of `‖Δp‖` against fresh measurements: the model error and the tracker's
//!   independent noise, `√(mean_q [trace(A_q Cov A_qᵀ) + 3σ_p(q)²])`; the orientation likewise
//!   with the rotation rows and `3σ_r²` (full pose).

use super::criteria::position_rows;
use super::rows::NoiseSpec;
use nalgebra::DMatrix;
use ta40_model::{ErrorModel, FixedMatrix, Measurement};

/// Predicted accuracy of a calibration from a set of poses.
#[derive(Debug, Clone, PartialEq)]
pub struct Prediction {
    /// σ of each unknown (m or rad), in the kind's parameter order.
    pub sigma: Vec<f64>,
    /// RMS model position error over the working configurations (m), when given.
    pub working_rms: Option<f64>,
    /// RMS model position error over the random configurations (m).
    pub random_rms: f64,
    /// RMS `‖Δp‖` of held-out measurements at the random configurations (m).
    pub holdout_position: f64,
    /// RMS `‖δφ‖` of held-out measurements (rad), full pose only.
    pub holdout_orientation: Option<f64>,
}

/// `mean_q trace(A_q C A_qᵀ)` over `qs` for the position rows of observation `obs`.
pub fn mean_position_variance<R: ErrorModel>(
    cov: &DMatrix<f64>,
    obs: Measurement,
    qs: &[R::Joints],
) -> f64 {
    let mut sum = 0.0;
    for q in qs {
        let a = position_rows::<R>(q, obs);
        sum += (&a * cov).component_mul(&a).sum();
    }
    sum / qs.len().max(1) as f64
}

fn mean_rotation_variance<R: ErrorModel>(cov: &DMatrix<f64>, qs: &[R::Joints]) -> f64 {
    let mut sum = 0.0;
    for q in qs {
        let g = R::independent_jacobian_pose(q);
        let p = g.as_slice().len() / 6;
        let b = DMatrix::from_column_slice(6, p, g.as_slice())
            .rows(3, 3)
            .into_owned();
        sum += (&b * cov).component_mul(&b).sum();
    }
    sum / qs.len().max(1) as f64
}

/// The prediction for covariance `cov` of the unknowns of observation `obs`.
pub fn predict<R: ErrorModel>(
    cov: &DMatrix<f64>,
    obs: Measurement,
    noise: &NoiseSpec,
    working: Option<&[R::Joints]>,
    random: &[R::Joints],
) -> Prediction {
    let random_var = mean_position_variance::<R>(cov, obs, random);
    let noise_var = random
        .iter()
        .map(|q| {
            let (sp, _) = noise.sigmas(&R::fk(q).translation.vector);
            3.0 * sp * sp
        })
        .sum::<f64>()
        / random.len().max(1) as f64;
    let sr = noise.noise.orientation_sigma();
    Prediction {
        sigma: cov.diagonal().iter().map(|v| v.max(0.0).sqrt()).collect(),
        working_rms: working.map(|w| mean_position_variance::<R>(cov, obs, w).sqrt()),
        random_rms: random_var.sqrt(),
        holdout_position: (random_var + noise_var).sqrt(),
        holdout_orientation: (obs == Measurement::Pose)
            .then(|| (mean_rotation_variance::<R>(cov, random) + 3.0 * sr * sr).sqrt()),
    }
}
