//! Names of the generalized errors (source §2.4): frame index 0…n and component x, y, z, s, r, p.

use core::fmt;

/// Error component in the source's order: translations along x, y, z of frame i, then
/// `s` = rotation about y, `r` = rotation about z, `p` = rotation about x (read off Eq. 2.4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ErrorComponent {
    X,
    Y,
    Z,
    S,
    R,
    P,
}

impl ErrorComponent {
    /// All six, in vector order (index k of `6·i + k`).
    pub const ALL: [ErrorComponent; 6] = [Self::X, Self::Y, Self::Z, Self::S, Self::R, Self::P];

    /// Position within a frame's six errors.
    pub const fn index(self) -> usize {
        self as usize
    }

    pub const fn letter(self) -> char {
        match self {
            Self::X => 'x',
            Self::Y => 'y',
            Self::Z => 'z',
            Self::S => 's',
            Self::R => 'r',
            Self::P => 'p',
        }
    }

    /// True for s, r, p (radians); false for x, y, z (metres).
    pub const fn is_rotation(self) -> bool {
        matches!(self, Self::S | Self::R | Self::P)
    }
}

/// One generalized error `ε_{c,i}`: component `c` of frame `i`'s error transform `E_i`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ErrorId {
    pub frame: u8,
    pub component: ErrorComponent,
}

impl ErrorId {
    pub const fn new(frame: u8, component: ErrorComponent) -> Self {
        ErrorId { frame, component }
    }

    /// Index in the full frame-major vector of a model with (`base_errors`) or without E_0.
    pub const fn index(self, base_errors: bool) -> usize {
        let f = if base_errors {
            self.frame as usize
        } else {
            self.frame as usize - 1
        };
        6 * f + self.component.index()
    }

    /// The source's name, e.g. `εy3`.
    pub fn name(self) -> String {
        self.to_string()
    }

    /// Parses a name such as `εy3` (or the ASCII form `ey3`).
    pub fn parse(s: &str) -> Option<Self> {
        let rest = s.strip_prefix('ε').or_else(|| s.strip_prefix('e'))?;
        let mut chars = rest.chars();
        let c = match chars.next()? {
            'x' => ErrorComponent::X,
            'y' => ErrorComponent::Y,
            'z' => ErrorComponent::Z,
            's' => ErrorComponent::S,
            'r' => ErrorComponent::R,
            'p' => ErrorComponent::P,
            _ => return None,
        };
        let frame: u8 = chars.as_str().parse().ok()?;
        Some(ErrorId::new(frame, c))
    }
}

impl fmt::Display for ErrorId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ε{}{}", self.component.letter(), self.frame)
    }
}

/// What the measurements give: full pose (6 rows per pose) or position only (3 rows).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Measurement {
    Pose,
    Position,
}

impl Measurement {
    /// Rows of `ΔX` per measured configuration.
    pub const fn rows(self) -> usize {
        match self {
            Measurement::Pose => 6,
            Measurement::Position => 3,
        }
    }
}
