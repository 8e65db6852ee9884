//! The end-effector error of one measurement against a model pose (the error model of docs/design.md):
//! `ΔX = [Δp; δφ]` with `Δp = p_measured − p_model` and `R_measured = exp([δφ]×)·R_model`, i.e.
//! `δφ = log(R_measured·R_modelᵀ)` as a world-frame rotation vector.

use crate::io::data::Sample;
use nalgebra::{Isometry3, Vector3};
use ta40_model::{Measurement, Robot};

/// `ΔX` of one pose; `orientation` is `None` for position-only use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// `Δp` (m), world frame.
    pub position: Vector3<f64>,
    /// `δφ` (rad), world frame.
    pub orientation: Option<Vector3<f64>>,
}

impl Residual {
    /// Measured minus model for `kind` (a full-pose sample used as position-only gives no
    /// orientation part). A position-only sample never has one.
    pub fn of<R: Robot>(sample: &Sample<R>, kind: Measurement, model: &Isometry3<f64>) -> Self {
        let position = sample.position - model.translation.vector;
        let orientation = match kind {
            Measurement::Pose => sample
                .rotation()
                .map(|r| (r * model.rotation.inverse()).scaled_axis()),
            Measurement::Position => None,
        };
        Residual {
            position,
            orientation,
        }
    }

    /// `‖Δp‖` (m).
    pub fn position_error(&self) -> f64 {
        self.position.norm()
    }

    /// `‖δφ‖` (rad), the angle between measured and model orientation.
    pub fn orientation_error(&self) -> Option<f64> {
        self.orientation.map(|o| o.norm())
    }
}
