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

/// The error of too few rows and its ratio (defined with the crate's error type).
pub use crate::error::rows::{TooFewRows, RECOMMENDED_RATIO};
use ta40_model::Measurement;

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
