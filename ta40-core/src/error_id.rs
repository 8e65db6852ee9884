//! Names of the generalized errors (source §2.4): frame index 0…n and component x, y, z, s, r, p.

use core::fmt;

/// Error component in the source's order: translations along x, y, z of frame i, then
/// `s` = rotation about y, `r` = rotation about z, `p` = rotation about x (read off Eq. 2.4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum ErrorComponent {
    /// Translation along x_i.
    X,
    /// Translation along y_i.
    Y,
    /// Translation along z_i.
    Z,
    /// Rotation about y_i.
    S,
    /// Rotation about z_i.
    R,
    /// Rotation about x_i.
    P,
}

impl ErrorComponent {
    /// All six, in vector order (index k of `6·i + k`).
    pub const ALL: [ErrorComponent; 6] = [Self::X, Self::Y, Self::Z, Self::S, Self::R, Self::P];

    /// Position k = 0..6 within a frame's six errors.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Inverse of [`ErrorComponent::index`]: `None` for k ≥ 6.
    pub const fn from_index(k: usize) -> Option<Self> {
        if k < 6 {
            Some(Self::ALL[k])
        } else {
            None
        }
    }

    /// `'x'`, `'y'`, `'z'`, `'s'`, `'r'`, `'p'`.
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

    /// Inverse of [`ErrorComponent::letter`].
    pub const fn from_letter(c: char) -> Option<Self> {
        match c {
            'x' => Some(Self::X),
            'y' => Some(Self::Y),
            'z' => Some(Self::Z),
            's' => Some(Self::S),
            'r' => Some(Self::R),
            'p' => Some(Self::P),
            _ => None,
        }
    }

    /// True for s, r, p (radians); false for x, y, z (metres).
    pub const fn is_rotation(self) -> bool {
        match self {
            Self::X | Self::Y | Self::Z => false,
            Self::S | Self::R | Self::P => true,
        }
    }

    /// Unit of the error: `"m"` or `"rad"`.
    pub const fn unit(self) -> &'static str {
        if self.is_rotation() {
            "rad"
        } else {
            "m"
        }
    }

    /// The frame axis (0 = x, 1 = y, 2 = z) along which this error translates or about which it
    /// rotates: x→x, y→y, z→z, p→x, s→y, r→z.
    pub const fn axis(self) -> usize {
        match self {
            Self::X | Self::P => 0,
            Self::Y | Self::S => 1,
            Self::Z | Self::R => 2,
        }
    }

    /// Index of this component of `frame` in the frame-major vector that has every frame
    /// 0…n: `6·frame + k`.
    pub const fn at(self, frame: usize) -> usize {
        6 * frame + self.index()
    }

    /// Inverse of [`ErrorComponent::at`]: the component of entry `full` of the frame-major
    /// vector (its frame is [`ErrorComponent::frame_of`]).
    pub const fn of(full: usize) -> Self {
        Self::ALL[full % 6]
    }

    /// The frame of entry `full` of the frame-major vector.
    pub const fn frame_of(full: usize) -> usize {
        full / 6
    }
}

/// One generalized error `ε_{c,i}`: component `c` of frame `i`'s error transform `E_i`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ErrorId {
    /// Frame i = 0…n (0 = the base's error `E_0`).
    pub frame: u16,
    /// Which of the frame's six errors.
    pub component: ErrorComponent,
}

impl ErrorId {
    /// `ε_{component, frame}`.
    pub const fn new(frame: u16, component: ErrorComponent) -> Self {
        ErrorId { frame, component }
    }

    /// The id of entry `index` of the frame-major vector of a model with (`base_errors`) or
    /// without `E_0`.
    pub const fn from_index(index: usize, base_errors: bool) -> Self {
        let frame = index / 6 + if base_errors { 0 } else { 1 };
        ErrorId::new(frame as u16, ErrorComponent::ALL[index % 6])
    }

    /// Index in the full frame-major vector of a model with (`base_errors`) or without `E_0`;
    /// `None` for a frame-0 error of a model without base errors (it has no such entry).
    pub const fn index(self, base_errors: bool) -> Option<usize> {
        let f = self.frame as usize;
        if base_errors {
            Some(6 * f + self.component.index())
        } else if f == 0 {
            None
        } else {
            Some(6 * (f - 1) + self.component.index())
        }
    }

    /// The source's name, e.g. `εy3` (as [`fmt::Display`]).
    pub fn name(self) -> String {
        self.to_string()
    }

    /// Parses a name such as `εy3` (or the ASCII form `ey3`).
    pub fn parse(s: &str) -> Option<Self> {
        let rest = s.strip_prefix('ε').or_else(|| s.strip_prefix('e'))?;
        let mut chars = rest.chars();
        let c = ErrorComponent::from_letter(chars.next()?)?;
        let digits = chars.as_str();
        // `parse` alone would accept "+3".
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        Some(ErrorId::new(digits.parse().ok()?, c))
    }
}

impl fmt::Display for ErrorId {
    /// The source's name, e.g. `εy3`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ε{}{}", self.component.letter(), self.frame)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_indices() {
        let id = ErrorId::new(3, ErrorComponent::S);
        assert_eq!(id.to_string(), "εs3");
        assert_eq!(ErrorId::parse("εs3"), Some(id));
        assert_eq!(ErrorId::parse("es3"), Some(id));
        assert_eq!(ErrorId::parse("eq3"), None);
        assert_eq!(ErrorId::parse("ex+3"), None);
        assert_eq!(ErrorId::parse("ex"), None);
        assert_eq!(id.index(true), Some(21));
        assert_eq!(id.index(false), Some(15));
        assert_eq!(ErrorId::from_index(21, true), id);
        assert_eq!(ErrorId::from_index(15, false), id);
    }

    #[test]
    fn frame_zero_without_base_errors_has_no_index() {
        assert_eq!(ErrorId::new(0, ErrorComponent::X).index(false), None);
        assert_eq!(ErrorId::new(0, ErrorComponent::X).index(true), Some(0));
    }

    #[test]
    fn components() {
        for (k, c) in ErrorComponent::ALL.into_iter().enumerate() {
            assert_eq!(ErrorComponent::from_index(k), Some(c));
            assert_eq!(ErrorComponent::from_letter(c.letter()), Some(c));
            assert_eq!(c.is_rotation(), k >= 3);
        }
        assert_eq!(ErrorComponent::from_index(6), None);
        assert_eq!(ErrorComponent::P.axis(), 0);
        assert_eq!(ErrorComponent::S.axis(), 1);
        assert_eq!(ErrorComponent::R.axis(), 2);
    }
}
