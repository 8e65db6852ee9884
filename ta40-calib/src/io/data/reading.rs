//! What a measured row holds: a full pose, a point, a distance from a pivot (ballbar) or a
//! contact with a plane (a touch probe: the joints where the probe touched, no coordinates).

use std::fmt;
use ta40_model::Measurement;

/// The reading of every row of a set (one per set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Reading {
    /// Position and orientation of the tool (`x,y,z,qw,qx,qy,qz`).
    Pose,
    /// Position of the tool point or of one target (`x,y,z`).
    Position,
    /// Distance from a fixed pivot to the tool point or a target (`distance`), e.g. a
    /// telescoping ballbar.
    Distance,
    /// The tool point or a target touches a fixed plane (`plane`: which one); no coordinates.
    Contact,
}

impl Reading {
    /// The name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Reading::Pose => "full-pose",
            Reading::Position => "position-only",
            Reading::Distance => "distance",
            Reading::Contact => "plane-contact",
        }
    }

    /// The generated observation closest to the reading: the full pose for [`Reading::Pose`],
    /// the position for every other reading (no orientation measured).
    pub fn observation(self) -> Measurement {
        match self {
            Reading::Pose => Measurement::Pose,
            Reading::Position | Reading::Distance | Reading::Contact => Measurement::Position,
        }
    }

    /// Whether rows hold measured coordinates `x, y, z`.
    pub fn has_position(self) -> bool {
        matches!(self, Reading::Pose | Reading::Position)
    }
}

impl From<Measurement> for Reading {
    fn from(m: Measurement) -> Self {
        match m {
            Measurement::Pose => Reading::Pose,
            Measurement::Position => Reading::Position,
        }
    }
}

impl fmt::Display for Reading {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
