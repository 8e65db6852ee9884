//! The run-time target families the model compiler proves for every arm: how many unknowns
//! (the arm's errors plus the targets' offsets) position measurements of targets on the tool
//! determine, by where the targets are. The runtime's elimination on the actual data
//! must reach the family's count; fewer means the data (not the geometry) falls short.

/// Counts proven at compile time (numerical rank of the stacked rows over the proof's
/// configurations, on the nominal chain), each including the targets' offsets (3 per target).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TargetFamilies {
    /// One target on the last joint's axis.
    pub on_last_axis: usize,
    /// One target off the last joint's axis.
    pub off_axis: usize,
    /// Three targets in general position.
    pub three: usize,
}

/// Which family a set of run-time targets belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TargetFamily {
    /// One target on the last joint's axis.
    OnLastAxis,
    /// One target off the last joint's axis.
    OffAxis,
    /// Three targets not on one line.
    Three,
}

impl TargetFamilies {
    /// The proven count of `family`.
    pub fn count(&self, family: TargetFamily) -> usize {
        match family {
            TargetFamily::OnLastAxis => self.on_last_axis,
            TargetFamily::OffAxis => self.off_axis,
            TargetFamily::Three => self.three,
        }
    }
}

impl TargetFamily {
    /// The name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            TargetFamily::OnLastAxis => "one target on the last joint's axis",
            TargetFamily::OffAxis => "one target off the last joint's axis",
            TargetFamily::Three => "three targets in general position",
        }
    }
}
