//! Redundancy rules of the identification: the stacked system needs more rows than
//! parameters. With rows = parameters the fit is exact whatever the noise, the residual is
//! zero and σ̂ = 0/0 is undefined (degrees of freedom 0); a useful calibration has several times
//! more rows than parameters.
//!
//! ```
//! use ta40_calib::redundancy::{check, minimum_poses, recommended_poses};
//! use ta40_model::Measurement;
//! // 30 parameters, 6 rows per full-pose measurement: 5 poses are not enough.
//! assert_eq!(minimum_poses(Measurement::Pose, 30), 6);
//! assert_eq!(recommended_poses(Measurement::Pose, 30), 15);
//! let e = check(Measurement::Pose, 5, 30, 30).unwrap_err();
//! assert!(e.to_string().contains("30 rows for 30 parameters"));
//! assert!(check(Measurement::Pose, 6, 36, 30).is_ok());
//! ```

use std::fmt;
use ta40_model::Measurement;

/// Recommended rows per parameter.
pub const RECOMMENDED_RATIO: usize = 3;

/// The fewest poses of `kind` that give more rows than `parameters`.
pub fn minimum_poses(kind: Measurement, parameters: usize) -> usize {
    parameters / kind.rows() + 1
}

/// Poses of `kind` for [`RECOMMENDED_RATIO`] times as many rows as parameters.
pub fn recommended_poses(kind: Measurement, parameters: usize) -> usize {
    (RECOMMENDED_RATIO * parameters)
        .div_ceil(kind.rows())
        .max(minimum_poses(kind, parameters))
}

/// A data set without redundancy: rows ≤ parameters.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TooFewRows {
    /// The observation identified.
    pub kind: Measurement,
    /// Measured configurations.
    pub poses: usize,
    /// Rows they give.
    pub rows: usize,
    /// Unknowns.
    pub parameters: usize,
}

impl fmt::Display for TooFewRows {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Rows per sample from the system itself: a run-time kind (targets, distances, contacts)
        // has its own, not the observation's.
        let per = if self.poses > 0 && self.rows % self.poses == 0 && self.rows > 0 {
            self.rows / self.poses
        } else {
            self.kind.rows()
        };
        let what = match (per, self.kind) {
            (6, Measurement::Pose) => "full pose".to_string(),
            (3, Measurement::Position) => "position only".to_string(),
            (3, Measurement::Pose) => "positions of targets".to_string(),
            (1, _) => "one reading".to_string(),
            (n, _) => format!("{n} coordinates"),
        };
        let min = self.parameters / per + 1;
        let recommended = (RECOMMENDED_RATIO * self.parameters).div_ceil(per).max(min);
        write!(
            f,
            "too few measurements: {} poses ({what}, {per} rows each) give {} rows for {} \
             parameters, and the identification needs more rows than parameters (with {} ≤ {} \
             there is no redundancy and σ is undefined); measure at least {min} poses ({} more), \
             {recommended} or more recommended ({}× the parameters in rows)",
            self.poses,
            self.rows,
            self.parameters,
            self.rows,
            self.parameters,
            min.saturating_sub(self.poses),
            RECOMMENDED_RATIO,
        )
    }
}

impl std::error::Error for TooFewRows {}

/// `Ok` when `rows` (from `poses` poses of `kind`) exceed `parameters`.
pub fn check(
    kind: Measurement,
    poses: usize,
    rows: usize,
    parameters: usize,
) -> Result<(), TooFewRows> {
    if rows > parameters {
        return Ok(());
    }
    Err(TooFewRows {
        kind,
        poses,
        rows,
        parameters,
    })
}
