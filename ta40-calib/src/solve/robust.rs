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
    /// Huber: quadratic up to `k`, linear beyond (`k` in units of σ; the default,
    /// [`DEFAULT_LOSS`], takes `k` = [`DEFAULT_THRESHOLD`] = 3, which no clean pose reaches).
    Huber {
        /// The threshold, in units of σ.
        k: f64,
    },
    /// Cauchy (Lorentzian): `ρ = c²/2·ln(1 + (u/c)²)`; strongly discounts gross outliers.
    Cauchy {
        /// The scale, in units of σ.
        c: f64,
    },
    /// Hampel's three-part redescender (Hampel et al., *Robust Statistics*, 1986, §2.6):
    /// `ψ(u) = u` up to `a`, `a` up to `b`, falling linearly to 0 at `c`, 0 beyond. Poses within
    /// `a` keep weight 1, poses beyond `c` have none: a gross outlier has no pull at all. Not
    /// convex, so it is only used from a fit that is already robust (the Huber fit,
    /// [`redescending_after`]).
    Hampel {
        /// End of the quadratic part, in units of σ.
        a: f64,
        /// End of the constant-influence part.
        b: f64,
        /// Where the influence reaches 0.
        c: f64,
    },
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
            RobustLoss::Hampel { a, b, c } => {
                if u <= a {
                    1.0
                } else if u <= b {
                    a / u
                } else if u < c {
                    a * (c - u) / ((c - b) * u)
                } else {
                    0.0
                }
            }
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
            RobustLoss::Hampel { a, b, c } => {
                let plateau = a * b - 0.5 * a * a;
                if u <= a {
                    0.5 * u * u
                } else if u <= b {
                    a * u - 0.5 * a * a
                } else if u < c {
                    plateau + 0.5 * a * (c - b) * (1.0 - ((c - u) / (c - b)).powi(2))
                } else {
                    plateau + 0.5 * a * (c - b)
                }
            }
        }
    }

    /// Whether this is least squares.
    pub fn is_none(&self) -> bool {
        matches!(self, RobustLoss::None)
    }

    pub(crate) fn check(&self) -> Result<(), crate::Error> {
        let t = match *self {
            RobustLoss::None => return Ok(()),
            RobustLoss::Huber { k } => k,
            RobustLoss::Cauchy { c } => c,
            RobustLoss::Hampel { a, b, c } => {
                if !(a < b && b < c) {
                    return Err(crate::Error::invalid(
                        "robust loss",
                        format!("Hampel needs a < b < c, not {a}, {b}, {c}"),
                    ));
                }
                a
            }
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

/// Median of the χ² distribution with n = 1…6 degrees of freedom.
const CHI2_MEDIAN: [f64; 6] = [
    0.454_936_423,
    1.386_294_361,
    2.365_973_884,
    3.356_694_001,
    4.351_460_191,
    5.348_120_627,
];

/// Smallest robust scale (in units of the declared σ): noiseless data would otherwise give 0.
pub const MIN_SCALE: f64 = 1e-6;

/// The robust σ of a fit, in units of the declared σ: the median of the per-pose RMS whitened
/// residuals `u_i` divided by the median of `sqrt(χ²_rows/rows)` (what it is for Gaussian noise
/// of the declared σ), and by `sqrt(1 − parameters/total rows)` for the degrees of freedom the
/// fit used up. 1 when the declared σ are right; unaffected by up to half of the poses being
/// gross outliers. Never below [`MIN_SCALE`].
pub fn robust_scale(u: &[f64], rows: usize, used_fraction: f64) -> f64 {
    let finite: Vec<f64> = u.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() || rows == 0 {
        return 1.0;
    }
    let median = median(finite);
    let reference = (CHI2_MEDIAN[rows.clamp(1, 6) - 1] / rows.clamp(1, 6) as f64).sqrt();
    let dof = (1.0 - used_fraction.clamp(0.0, 0.99)).sqrt();
    (median / reference / dof).max(MIN_SCALE)
}

/// Median of a non-empty list (the mean of the middle two for an even count).
fn median(mut v: Vec<f64>) -> f64 {
    let n = v.len();
    let cmp = |a: &f64, b: &f64| a.total_cmp(b);
    let (_, &mut hi, _) = v.select_nth_unstable_by(n / 2, cmp);
    if n % 2 == 1 {
        hi
    } else {
        let lo = v[..n / 2].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (lo + hi)
    }
}

/// The default loss: Huber with `k` = [`DEFAULT_THRESHOLD`] robust σ. On clean data no pose
/// reaches it (every weight is 1: the least-squares fit), a gross outlier's influence is bounded.
pub const DEFAULT_LOSS: RobustLoss = RobustLoss::Huber {
    k: DEFAULT_THRESHOLD,
};

/// The redescending stage after a robust `loss`: Hampel with `(a, b, c) = (k, 2k, 3k)` after
/// Huber with threshold `k` (the default: 3, 6, 9 robust σ), `None` after any other loss
/// (Cauchy already redescends, least squares is not robust). Huber's influence stays `k` however
/// far a pose is, so 5 % of gross errors still pull the Huber fit by about `k`σ each; the
/// Hampel step from that fit keeps the least-squares weight of every pose within `k` and drops
/// the gross ones, giving the fit of the clean poses.
pub fn redescending_after(loss: RobustLoss) -> Option<RobustLoss> {
    match loss {
        RobustLoss::Huber { k } => Some(RobustLoss::Hampel {
            a: k,
            b: 2.0 * k,
            c: 3.0 * k,
        }),
        _ => None,
    }
}

/// Default outlier threshold: a pose whose RMS standardised residual `u_i/ŝ` exceeds it is
/// flagged. For Gaussian noise a clean pose exceeds 3 with probability `P(χ²_6 > 54)` ≈ 7e-10
/// (full pose) or `P(χ²_3 > 27)` ≈ 6e-6 (position only).
pub const DEFAULT_THRESHOLD: f64 = 3.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_of_gaussian_rms_is_one_and_ignores_outliers() {
        // u = sqrt(χ²_6/6) at its median is the reference: scale 1.
        let m = (CHI2_MEDIAN[5] / 6.0).sqrt();
        let mut u = vec![m; 101];
        assert!((robust_scale(&u, 6, 0.0) - 1.0).abs() < 1e-12);
        // 40 % gross outliers on one side do not move the median past the clean values.
        for v in u.iter_mut().take(40) {
            *v = 1e6;
        }
        assert!((robust_scale(&u, 6, 0.0) - 1.0).abs() < 1e-12);
        assert_eq!(robust_scale(&[0.0; 5], 3, 0.0), MIN_SCALE);
        assert_eq!(median(vec![1.0, 3.0, 2.0, 4.0]), 2.5);
    }

    #[test]
    fn hampel_weight_is_psi_over_u_and_rho_its_integral() {
        let l = redescending_after(DEFAULT_LOSS).unwrap();
        assert_eq!(
            l,
            RobustLoss::Hampel {
                a: 3.0,
                b: 6.0,
                c: 9.0
            }
        );
        assert!(l.check().is_ok());
        assert_eq!(l.weight(2.9), 1.0);
        assert_eq!(l.weight(4.0), 0.75);
        assert!((l.weight(7.5) - 3.0 * 1.5 / (3.0 * 7.5)).abs() < 1e-15);
        assert_eq!(l.weight(9.0), 0.0);
        assert_eq!(l.weight(1e9), 0.0);
        // ρ' = u·w(u) by central differences, continuous at the knots.
        for u in [0.5, 2.99, 3.01, 4.0, 5.99, 6.01, 7.0, 8.99, 9.5, 20.0] {
            let h = 1e-6;
            let d = (l.rho(u + h) - l.rho(u - h)) / (2.0 * h);
            assert!((d - u * l.weight(u)).abs() < 1e-6, "u = {u}: {d}");
        }
        assert!(RobustLoss::Hampel {
            a: 3.0,
            b: 2.0,
            c: 9.0
        }
        .check()
        .is_err());
        assert_eq!(redescending_after(RobustLoss::Cauchy { c: 2.0 }), None);
    }
}
