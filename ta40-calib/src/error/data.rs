//! Data errors: what is wrong with a row or the header, and where.

use std::fmt;

/// Where a data error is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line of the CSV input.
    Line(u64),
    /// 0-based index of a sample given to [`MeasurementSet::new`](crate::io::data::MeasurementSet::new) or [`MeasurementSet::push`](crate::io::data::MeasurementSet::push).
    Sample(usize),
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::Line(l) => write!(f, "line {l}"),
            Location::Sample(i) => write!(f, "sample {i}"),
        }
    }
}

/// What is wrong with a row or the header.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DataErrorKind {
    /// The input has no header line.
    #[error("empty input: no header line")]
    NoHeader,
    #[error("unknown column `{column}` (expected {joints}, then x, y, z (optionally qw, qx, qy, qz) or distance or plane; optionally target, pivot, sigma_p, sigma_r, payload_kg, fx..tz)")]
    /// A header names a column the format does not have.
    UnknownColumn {
        /// The column as written.
        column: String,
        /// How the robot's joint columns may be named (`q1..qN` or the description's names,
        /// each with its `q` number).
        joints: String,
    },
    #[error("duplicate column `{0}`")]
    /// A column named twice.
    DuplicateColumn(String),
    #[error("missing column `{0}`")]
    /// A required column is absent.
    MissingColumn(String),
    #[error("{found} joint columns (highest q{highest}), but {robot} has {expected} joints")]
    /// The joint columns do not match the robot's joints.
    WrongJointCount {
        /// The robot's name.
        robot: &'static str,
        /// Its number of joints.
        expected: usize,
        /// Joint columns in the header.
        found: usize,
        /// The highest `q` index in the header.
        highest: usize,
    },
    #[error("the orientation needs all of qw, qx, qy, qz")]
    /// Some but not all of qw, qx, qy, qz.
    IncompleteQuaternion,
    #[error("`sigma_r` needs the orientation columns qw, qx, qy, qz")]
    /// `sigma_r` without an orientation.
    SigmaWithoutOrientation,
    #[error("{found} fields, but the header has {expected}")]
    /// A row with another number of fields than the header.
    WrongFieldCount {
        /// Fields in the header.
        expected: usize,
        /// Fields in the row.
        found: usize,
    },
    #[error("column `{column}`: `{text}` is not a number")]
    /// A cell that is not a number.
    NotANumber {
        /// The column.
        column: String,
        /// The cell (capped and escaped).
        text: String,
    },
    #[error("column `{column}`: `{text}` is not finite")]
    /// A cell that is NaN or infinite.
    NonFinite {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    #[error("quaternion norm {norm} is not 1 (tolerance 1e-6)")]
    /// A quaternion whose norm is not 1 within 1e-6.
    NotUnitQuaternion {
        /// Its norm.
        norm: f64,
    },
    #[error("{column} = {value} must be positive")]
    /// A σ that is not positive.
    NonPositiveSigma {
        /// `sigma_p` or `sigma_r`.
        column: &'static str,
        /// The value.
        value: f64,
    },
    #[error("column `{column}`: {value:e} is outside ±{limit:e} (m or rad): not a measurement of an arm, and its square would overflow")]
    /// A value beyond what any arm measures (its square would overflow).
    OutOfRange {
        /// The column.
        column: String,
        /// The value.
        value: f64,
        /// The accepted magnitude.
        limit: f64,
    },
    #[error("{column} = {value:e} is below the smallest accepted σ 1e-12 (its weight 1/σ would overflow)")]
    /// A σ so small that its weight would overflow.
    SigmaTooSmall {
        /// `sigma_p` or `sigma_r`.
        column: &'static str,
        /// The value.
        value: f64,
    },
    #[error("{what} is not finite")]
    /// A non-finite value in a sample given to the library.
    NonFiniteValue {
        /// Which value.
        what: &'static str,
    },
    #[error("the sample {has} an orientation, but the set is a {kind} set")]
    /// A sample with (or without) an orientation in a set of the other kind.
    KindMismatch {
        /// `has` or `has no`.
        has: &'static str,
        /// The set's kind.
        kind: &'static str,
    },
    #[error("the sample {has} a distance, but the set is a {reading} set")]
    /// A sample with (or without) a distance in a set of another reading.
    ReadingMismatch {
        /// `has` or `has no`.
        has: &'static str,
        /// The set's reading.
        reading: &'static str,
    },
    #[error("distance {value} is not a length (expected a finite value ≥ 0, m)")]
    /// A distance that is negative or not finite.
    NotADistance {
        /// The value.
        value: f64,
    },
    #[error("a row holds one reading: the columns {0} cannot be combined (x, y, z: a point; distance: a ballbar reading; plane: a contact)")]
    /// Columns of two readings in one header.
    ConflictingReadings(String),
    #[error("column `{column}` needs {needs}")]
    /// A column that only makes sense with another.
    ColumnNeeds {
        /// The column.
        column: &'static str,
        /// What it needs.
        needs: &'static str,
    },
    #[error("column `{column}`: `{text}` is not a number from 1 to 65535")]
    /// A target, pivot or plane number that is not a positive integer.
    NotAnIndex {
        /// The column.
        column: String,
        /// The cell.
        text: String,
    },
    #[error("the wrench needs all of fx, fy, fz, tx, ty, tz")]
    /// Some but not all of the wrench columns.
    IncompleteWrench,
    #[error(
        "column `{column}`: {value:e} is not a valid load (finite, payload ≥ 0, magnitude ≤ 1e7)"
    )]
    /// A payload < 0 or a load value beyond any arm's.
    InvalidLoad {
        /// The column.
        column: &'static str,
        /// The value.
        value: f64,
    },
    #[error("the input could not be read: {0}")]
    /// The input could not be read.
    Read(String),
}

/// A data error with its place: `line 7: column `x`: `1,5` is not a number`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{location}: {kind}")]
pub struct DataError {
    /// Where.
    pub location: Location,
    /// What.
    pub kind: DataErrorKind,
}
