//! Robust losses for iteratively reweighted least squares (IRLS).
//!
//! A pose's residual is measured by `u = sqrt(‖W·ΔX‖² / rows)`: its whitened error (in units of
//! the declared σ) per row, so `u ≈ 1` for a pose that fits to the noise. The loss `ρ(u)` gives
//! the pose weight `w(u) = ρ'(u)/u` used in the next linearisation.

use serde::{Deserialize, Serialize};

/// The loss applied to each pose's whitened residual.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(tag = "loss", rename_all = "lowercase", deny_unknown_fields)]
pub enum RobustLoss {
    /// Least squares, `ρ = u²/2`.
    #[default]
    None,
    /// Huber: quadratic up to `k`, linear beyond (`k` in units of σ; 2 is a good default).
    Huber { k: f64 },
    /// Cauchy (Lorentzian): `ρ = c²/2·ln(1 + (u/c)²)`; strongly discounts gross outliers.
    Cauchy { c: f64 },
}

impl RobustLoss {
    /// IRLS weight `ρ'(u)/u` of a pose with whitened residual `u ≥ 0`.
    pub fn weight(&self, u: f64) -> f64 {
        match *self {
            RobustLoss::None => 1.0,
            RobustLoss::Huber { k } => {
                if u <= k {
                    1.0
                } else {
                    k / u
                }
            }
            RobustLoss::Cauchy { c } => 1.0 / (1.0 + (u / c).powi(2)),
        }
    }

    /// `ρ(u)`.
    pub fn rho(&self, u: f64) -> f64 {
        match *self {
            RobustLoss::None => 0.5 * u * u,
            RobustLoss::Huber { k } => {
                if u <= k {
                    0.5 * u * u
                } else {
                    k * (u - 0.5 * k)
                }
            }
            RobustLoss::Cauchy { c } => 0.5 * c * c * (u / c).powi(2).ln_1p(),
        }
    }

    pub fn is_none(&self) -> bool {
        matches!(self, RobustLoss::None)
    }

    pub(crate) fn check(&self) -> Result<(), crate::Error> {
        let t = match *self {
            RobustLoss::None => return Ok(()),
            RobustLoss::Huber { k } => k,
            RobustLoss::Cauchy { c } => c,
        };
        if t.is_finite() && t > 0.0 {
            Ok(())
        } else {
            Err(crate::Error::invalid(
                "robust loss",
                format!("the threshold must be positive, not {t}"),
            ))
        }
    }
}
