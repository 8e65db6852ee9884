//! The data cannot determine every unknown: the rank test's finding.

use std::fmt;

/// A parameter the data cannot determine, with its weight in the null space (0…1).
#[derive(Debug, Clone, PartialEq)]
pub struct Unidentifiable {
    /// The unknown's name (`εx0`, `δq2`, …).
    pub name: String,
    /// Its weight in the null space (0…1).
    pub weight: f64,
}

/// The stacked G of a data set does not have full column rank.
#[derive(Debug, Clone, PartialEq)]
pub struct RankDeficiency {
    /// The kind of data (`pose` or `position`).
    pub kind: &'static str,
    /// Number of measured configurations.
    pub poses: usize,
    /// Number of rows of the stacked system.
    pub rows: usize,
    /// Number of unknowns.
    pub parameters: usize,
    /// The numerical rank found.
    pub rank: usize,
    /// All singular values, descending (for a report).
    pub singular_values: Vec<f64>,
    /// The parameters with a component above [`NULL_SPACE_THRESHOLD`](crate::solve::diagnostics::NULL_SPACE_THRESHOLD) in the null space,
    /// largest first.
    pub unidentifiable: Vec<Unidentifiable>,
}

impl RankDeficiency {
    /// Names of the parameters that cannot be identified.
    pub fn names(&self) -> Vec<String> {
        self.unidentifiable.iter().map(|u| u.name.clone()).collect()
    }
}

impl fmt::Display for RankDeficiency {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rank-deficient data: {} poses ({} rows of {} data) determine only {} of the {} \
             parameters",
            self.poses, self.rows, self.kind, self.rank, self.parameters
        )?;
        if self.rows < self.parameters {
            write!(f, " (fewer rows than parameters: measure more poses)")?;
        }
        write!(f, "; cannot identify")?;
        for (i, u) in self.unidentifiable.iter().enumerate() {
            let sep = if i == 0 { " " } else { ", " };
            write!(f, "{sep}{} ({:.2})", u.name, u.weight)?;
        }
        write!(
            f,
            " [null-space weight in brackets; vary the joints that move these frames]"
        )
    }
}

impl std::error::Error for RankDeficiency {}
