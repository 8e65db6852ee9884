//! Too few rows for the unknowns: no redundancy, σ undefined.

use std::fmt;
use ta40_model::Measurement;

/// Recommended rows per parameter.
pub const RECOMMENDED_RATIO: usize = 3;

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
