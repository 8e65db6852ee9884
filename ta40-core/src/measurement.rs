//! What the generated error model observes at the end effector.
//!
//! The generated code is specialised per observation (its own kept set, its own straight-line
//! `G_e`); the calibration runtime builds every measurement kind (a pose, a point, a distance, a
//! plane contact, …) on one of these (see `ta40_calib::measure`).

/// The end-effector quantity a measurement kind is built on: the full tool pose (6 rows of `J_e`,
/// `ΔX = [Δp; δφ]`) or the position of the tool point (the top 3 rows, Section 2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measurement {
    /// Position and orientation of the tool frame.
    Pose,
    /// Position of the tool origin only.
    Position,
}

impl Measurement {
    /// Both, in the order the generated code emits them.
    pub const ALL: [Measurement; 2] = [Measurement::Pose, Measurement::Position];

    /// Rows of `ΔX` (and of `G_e`) per measured configuration.
    pub const fn rows(self) -> usize {
        match self {
            Measurement::Pose => 6,
            Measurement::Position => 3,
        }
    }

    /// Whether the orientation rows are part of it.
    pub const fn has_orientation(self) -> bool {
        match self {
            Measurement::Pose => true,
            Measurement::Position => false,
        }
    }

    /// `"pose"` / `"position"`: the name in files, options and messages.
    pub const fn name(self) -> &'static str {
        match self {
            Measurement::Pose => "pose",
            Measurement::Position => "position",
        }
    }

    /// Parses [`Measurement::name`] (also `position-only` / `position_only`).
    pub fn parse(s: &str) -> Option<Measurement> {
        match s.trim() {
            "pose" => Some(Measurement::Pose),
            "position" | "position-only" | "position_only" => Some(Measurement::Position),
            _ => None,
        }
    }
}

impl core::fmt::Display for Measurement {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for m in Measurement::ALL {
            assert_eq!(Measurement::parse(m.name()), Some(m));
        }
        assert_eq!(
            Measurement::parse("position-only"),
            Some(Measurement::Position)
        );
        assert_eq!(Measurement::parse("distance"), None);
    }
}
