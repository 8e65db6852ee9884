//! Declared measurement standard deviations: every measurement kind weights its rows by `1/σ`.

use crate::Error;
use serde::{Deserialize, Serialize};

/// Declared measurement standard deviations (per coordinate); rows are weighted by `1/σ`.
/// A row's own `sigma_p`/`sigma_r` (see [`crate::io::data`]) takes precedence.
///
/// Their ratio sets the relative weight of position and orientation; their absolute size only
/// matters for the step tolerance and the robust-loss thresholds, since the reported standard
/// deviations are scaled by the a-posteriori `σ̂`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Weights {
    /// σ of each position coordinate (m).
    pub position: f64,
    /// σ of each orientation component (rad).
    pub orientation: f64,
}

impl Default for Weights {
    /// 10 µm and 10 µrad: a laser tracker at a few metres.
    fn default() -> Self {
        Weights {
            position: 1e-5,
            orientation: 1e-5,
        }
    }
}

impl Weights {
    pub(crate) fn check(&self) -> Result<(), Error> {
        for (what, v) in [
            ("position", self.position),
            ("orientation", self.orientation),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::invalid(
                    "weights",
                    format!("the {what} σ must be positive, not {v}"),
                ));
            }
        }
        Ok(())
    }
}
