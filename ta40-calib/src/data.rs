//! Measurement sets: joint values and the measured tool pose (or position) per row, with a
//! line-checked CSV loader and a loss-free writer.
//!
//! # CSV format
//!
//! One header line naming the columns, then one line per measured configuration. Columns may
//! come in any order; names are case-insensitive:
//!
//! | column | meaning | unit |
//! |---|---|---|
//! | `q1` … `qn` | joint values, all n joints of the robot | rad (revolute), m (prismatic) |
//! | `x`, `y`, `z` | measured tool position | m |
//! | `qw`, `qx`, `qy`, `qz` | measured tool orientation as a unit quaternion (all four or none) | – |
//! | `sigma_p` (optional) | standard deviation of each position coordinate of this row | m |
//! | `sigma_r` (optional, needs the quaternion) | standard deviation of each orientation component | rad |
//!
//! With the quaternion columns the set is a full-pose set ([`Measurement::Pose`]), without them a
//! position-only set. A sigma cell may be empty: that row then uses the identification's default
//! weight. Lines starting with `#` are comments; blank lines are skipped; fields are trimmed and
//! may be wrapped in double quotes (without commas inside). Values must be finite
//! numbers; the quaternion's norm must be 1 within 1e-6 (it is stored as written and normalised
//! where it is used, so that writing it back is exact).
//!
//! ```text
//! q1,q2,q3,q4,q5,q6,x,y,z,qw,qx,qy,qz
//! 0.1,0.2,-0.3,0.0,0.5,1.0,0.912,0.091,1.204,0.5,0.5,0.5,0.5
//! ```
//!
//! Errors name the line (1-based, counting every line of the input). Joints outside their limits
//! are not errors but [`LimitWarning`]s, returned with the set.
//!
//! ```
//! use ta40_calib::data::MeasurementSet;
//! use ta40_model::{Measurement, Ta40};
//! let text = "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0.99,0,1.075\n";
//! let loaded = MeasurementSet::<Ta40>::from_reader(text.as_bytes()).unwrap();
//! assert_eq!(loaded.set.kind(), Measurement::Position);
//! assert_eq!(loaded.set.len(), 1);
//! assert!(loaded.warnings.is_empty());
//!
//! let bad = "q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0.99,zero,1.075\n";
//! let err = MeasurementSet::<Ta40>::from_reader(bad.as_bytes()).unwrap_err();
//! assert_eq!(err.to_string(), "line 2: column `y`: `zero` is not a number");
//! ```

use crate::message::{echo, echo_bytes};
use crate::output::{self, Overwrite};
use crate::Error;
use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};
use std::fmt;
use std::io::{self, Write};
use std::path::Path;
use ta40_model::{FixedVector, Measurement, Robot};

/// Largest accepted deviation of a measured quaternion's norm from 1.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// One measured configuration.
pub struct Sample<R: Robot> {
    /// Joint values, chain order (rad or m).
    pub q: R::Joints,
    /// Measured tool position (m), in the frame the data was taken in.
    pub position: Vector3<f64>,
    /// Measured tool orientation as written (`Some` exactly in a full-pose set).
    pub orientation: Option<Quaternion<f64>>,
    /// Per-row σ of each position coordinate (m); `None` = the identification's default.
    pub sigma_position: Option<f64>,
    /// Per-row σ of each orientation component (rad); `None` = the default.
    pub sigma_orientation: Option<f64>,
}

impl<R: Robot> Sample<R> {
    /// A position-only sample.
    pub fn position(q: R::Joints, position: Vector3<f64>) -> Self {
        Sample {
            q,
            position,
            orientation: None,
            sigma_position: None,
            sigma_orientation: None,
        }
    }

    /// A full-pose sample.
    pub fn pose(q: R::Joints, pose: &Isometry3<f64>) -> Self {
        Sample {
            q,
            position: pose.translation.vector,
            orientation: Some(*pose.rotation.quaternion()),
            sigma_position: None,
            sigma_orientation: None,
        }
    }

    /// The measured orientation, normalised.
    pub fn rotation(&self) -> Option<UnitQuaternion<f64>> {
        self.orientation.map(UnitQuaternion::from_quaternion)
    }
}

impl<R: Robot> Clone for Sample<R> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<R: Robot> Copy for Sample<R> {}
impl<R: Robot> PartialEq for Sample<R> {
    fn eq(&self, o: &Self) -> bool {
        self.q == o.q
            && self.position == o.position
            && self.orientation == o.orientation
            && self.sigma_position == o.sigma_position
            && self.sigma_orientation == o.sigma_orientation
    }
}
impl<R: Robot> fmt::Debug for Sample<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Sample")
            .field("q", &self.q)
            .field("position", &self.position)
            .field("orientation", &self.orientation)
            .field("sigma_position", &self.sigma_position)
            .field("sigma_orientation", &self.sigma_orientation)
            .finish()
    }
}

/// Where a data error is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Location {
    /// 1-based line of the CSV input.
    Line(u64),
    /// 0-based index of a sample given to [`MeasurementSet::new`] or [`MeasurementSet::push`].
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
    #[error("unknown column `{0}` (expected q1..qN, x, y, z, optionally qw, qx, qy, qz, sigma_p, sigma_r)")]
    /// A header names a column the format does not have.
    UnknownColumn(String),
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

/// A joint value outside its limits (not an error: the arm may have been measured there).
#[derive(Debug, Clone, PartialEq)]
pub struct LimitWarning {
    /// 1-based CSV line, or `None` for samples not read from a file.
    pub line: Option<u64>,
    /// 0-based row index in the set.
    pub sample: usize,
    /// Joint name from the description.
    pub joint: &'static str,
    /// The joint value (rad or m).
    pub value: f64,
    /// The joint's limits.
    pub limits: (f64, f64),
}

impl fmt::Display for LimitWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "line {l}: ")?,
            None => write!(f, "sample {}: ", self.sample)?,
        }
        write!(
            f,
            "joint {} = {} is outside its limits [{}, {}]",
            self.joint, self.value, self.limits.0, self.limits.1
        )
    }
}

/// A set loaded from CSV, with the warnings the loader collected.
#[derive(Debug, Clone)]
pub struct Loaded<R: Robot> {
    /// The measurements.
    pub set: MeasurementSet<R>,
    /// Joints outside their limits.
    pub warnings: Vec<LimitWarning>,
    /// The 1-based line of each sample in the input.
    pub lines: Vec<u64>,
}

/// The measurements of one campaign: all rows of one kind (full pose or position only).
pub struct MeasurementSet<R: Robot> {
    kind: Measurement,
    samples: Vec<Sample<R>>,
}

impl<R: Robot> Clone for MeasurementSet<R> {
    fn clone(&self) -> Self {
        MeasurementSet {
            kind: self.kind,
            samples: self.samples.clone(),
        }
    }
}
impl<R: Robot> PartialEq for MeasurementSet<R> {
    fn eq(&self, o: &Self) -> bool {
        self.kind == o.kind && self.samples == o.samples
    }
}
impl<R: Robot> fmt::Debug for MeasurementSet<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MeasurementSet")
            .field("robot", &R::NAME)
            .field("kind", &self.kind)
            .field("samples", &self.samples)
            .finish()
    }
}

fn kind_label(kind: Measurement) -> &'static str {
    crate::kind::kind_name(kind)
}

/// Checks one sample against the set's kind (everything finite, unit quaternion, σ > 0).
fn check_sample<R: Robot>(kind: Measurement, s: &Sample<R>) -> Result<(), DataErrorKind> {
    if !s.q.as_ref().iter().all(|v| v.is_finite()) {
        return Err(DataErrorKind::NonFiniteValue {
            what: "a joint value",
        });
    }
    if !s.position.iter().all(|v| v.is_finite()) {
        return Err(DataErrorKind::NonFiniteValue {
            what: "the position",
        });
    }
    match (kind, &s.orientation) {
        (Measurement::Pose, None) => {
            return Err(DataErrorKind::KindMismatch {
                has: "has no",
                kind: kind_label(kind),
            })
        }
        (Measurement::Position, Some(_)) => {
            return Err(DataErrorKind::KindMismatch {
                has: "has",
                kind: kind_label(kind),
            })
        }
        (_, Some(qt)) => {
            if !qt.coords.iter().all(|v| v.is_finite()) {
                return Err(DataErrorKind::NonFiniteValue {
                    what: "the quaternion",
                });
            }
            let norm = qt.norm();
            if (norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE {
                return Err(DataErrorKind::NotUnitQuaternion { norm });
            }
        }
        _ => {}
    }
    if s.sigma_orientation.is_some() && s.orientation.is_none() {
        return Err(DataErrorKind::SigmaWithoutOrientation);
    }
    for (column, v) in [
        ("sigma_p", s.sigma_position),
        ("sigma_r", s.sigma_orientation),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(DataErrorKind::NonPositiveSigma { column, value: v });
            }
        }
    }
    check_ranges(s)
}

/// Largest magnitude of a joint value or position coordinate (m or rad) accepted: far beyond
/// any arm, and small enough that squared residuals summed over millions of rows stay finite.
pub const MAX_ABS_VALUE: f64 = 1e9;

/// Smallest σ accepted (m or rad): the rows are weighted by 1/σ, which must not overflow.
pub const MIN_SIGMA: f64 = 1e-12;

/// Magnitudes the identification can square and weight without overflow, naming the column.
fn check_ranges<R: Robot>(s: &Sample<R>) -> Result<(), DataErrorKind> {
    const XYZ: [&str; 3] = ["x", "y", "z"];
    let too_large = |column: String, value: f64| {
        Err(DataErrorKind::OutOfRange {
            column,
            value,
            limit: MAX_ABS_VALUE,
        })
    };
    for (k, &v) in s.q.as_ref().iter().enumerate() {
        if v.abs() > MAX_ABS_VALUE {
            return too_large(format!("q{}", k + 1), v);
        }
    }
    for (k, &v) in s.position.iter().enumerate() {
        if v.abs() > MAX_ABS_VALUE {
            return too_large(XYZ[k].into(), v);
        }
    }
    for (column, v) in [
        ("sigma_p", s.sigma_position),
        ("sigma_r", s.sigma_orientation),
    ] {
        if let Some(v) = v.filter(|&v| v < MIN_SIGMA) {
            return Err(DataErrorKind::SigmaTooSmall { column, value: v });
        }
    }
    Ok(())
}

fn limit_warnings_of<R: Robot>(i: usize, line: Option<u64>, s: &Sample<R>) -> Vec<LimitWarning> {
    R::joints()
        .iter()
        .zip(s.q.as_ref())
        .filter(|(j, &v)| !j.within_limits(v))
        .map(|(j, &v)| LimitWarning {
            line,
            sample: i,
            joint: j.name,
            value: v,
            limits: j.limits.unwrap_or((f64::NEG_INFINITY, f64::INFINITY)),
        })
        .collect()
}

impl<R: Robot> MeasurementSet<R> {
    /// An empty set of the given kind.
    pub fn empty(kind: Measurement) -> Self {
        MeasurementSet {
            kind,
            samples: Vec::new(),
        }
    }

    /// A set from samples, each checked: finite values, an orientation exactly when `kind` is
    /// [`Measurement::Pose`], unit quaternions, positive σ.
    pub fn new(kind: Measurement, samples: Vec<Sample<R>>) -> Result<Self, DataError> {
        for (i, s) in samples.iter().enumerate() {
            check_sample(kind, s).map_err(|kind| DataError {
                location: Location::Sample(i),
                kind,
            })?;
        }
        Ok(MeasurementSet { kind, samples })
    }

    /// Appends a checked sample.
    pub fn push(&mut self, sample: Sample<R>) -> Result<(), DataError> {
        check_sample(self.kind, &sample).map_err(|kind| DataError {
            location: Location::Sample(self.samples.len()),
            kind,
        })?;
        self.samples.push(sample);
        Ok(())
    }

    /// Full pose or position only.
    pub fn kind(&self) -> Measurement {
        self.kind
    }

    /// The samples, in order.
    pub fn samples(&self) -> &[Sample<R>] {
        &self.samples
    }

    /// An iterator over the samples.
    pub fn iter(&self) -> std::slice::Iter<'_, Sample<R>> {
        self.samples.iter()
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The joint values of every row.
    pub fn configurations(&self) -> Vec<R::Joints> {
        self.samples.iter().map(|s| s.q).collect()
    }

    /// The rows at `indices`, in that order.
    ///
    /// # Panics
    /// When an index is out of range.
    pub fn subset(&self, indices: &[usize]) -> Self {
        MeasurementSet {
            kind: self.kind,
            samples: indices.iter().map(|&i| self.samples[i]).collect(),
        }
    }

    /// The same rows without orientations (a position-only set).
    pub fn positions_only(&self) -> Self {
        MeasurementSet {
            kind: Measurement::Position,
            samples: self
                .samples
                .iter()
                .map(|s| Sample {
                    orientation: None,
                    sigma_orientation: None,
                    ..*s
                })
                .collect(),
        }
    }

    /// The measurements expressed in another frame: `p' = T·p`, `R' = R_T·R` (e.g. tracker →
    /// world with the inverse of a registration).
    pub fn transformed(&self, t: &Isometry3<f64>) -> Self {
        MeasurementSet {
            kind: self.kind,
            samples: self
                .samples
                .iter()
                .map(|s| Sample {
                    position: t.transform_point(&s.position.into()).coords,
                    orientation: s.rotation().map(|r| *(t.rotation * r).quaternion()),
                    ..*s
                })
                .collect(),
        }
    }

    /// The set converted to metres and radians from data in other units: positions, `sigma_p`
    /// and prismatic joint values are multiplied by `metres` (metres per unit of the data),
    /// revolute joint values and `sigma_r` by `radians` (radians per unit). Quaternions are
    /// unit-free.
    pub fn converted(&self, metres: f64, radians: f64) -> Self {
        MeasurementSet {
            kind: self.kind,
            samples: self
                .samples
                .iter()
                .map(|s| convert_sample(s, metres, radians))
                .collect(),
        }
    }

    /// Joints outside their limits.
    pub fn limit_warnings(&self) -> Vec<LimitWarning> {
        self.samples
            .iter()
            .enumerate()
            .flat_map(|(i, s)| limit_warnings_of(i, None, s))
            .collect()
    }

    /// Loads a CSV file (see the module documentation for the format).
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Loaded<R>, Error> {
        let path = path.as_ref();
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        Self::from_reader(io::BufReader::new(file)).map_err(|source| Error::Data {
            path: Some(path.to_path_buf()),
            source,
        })
    }

    /// Parses CSV from any reader. Never panics, whatever the bytes.
    pub fn from_reader(mut reader: impl io::Read) -> Result<Loaded<R>, DataError> {
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).map_err(|e| DataError {
            location: Location::Line(1),
            kind: DataErrorKind::Read(e.to_string()),
        })?;
        let mut lines = csv_lines(&bytes);
        let (header_line, fields) = lines.next().ok_or(DataError {
            location: Location::Line(1),
            kind: DataErrorKind::NoHeader,
        })?;
        let header = Header::parse::<R>(&fields).map_err(|kind| DataError {
            location: Location::Line(header_line),
            kind,
        })?;
        let mut samples = Vec::new();
        let mut warnings = Vec::new();
        let mut numbers = Vec::new();
        for (line, fields) in lines {
            let at = |kind| DataError {
                location: Location::Line(line),
                kind,
            };
            let s = header.row::<R>(&fields).map_err(at)?;
            check_sample(header.kind(), &s).map_err(at)?;
            warnings.extend(limit_warnings_of(samples.len(), Some(line), &s));
            samples.push(s);
            numbers.push(line);
        }
        Ok(Loaded {
            set: MeasurementSet {
                kind: header.kind(),
                samples,
            },
            warnings,
            lines: numbers,
        })
    }

    /// Writes the set as CSV to a new file (see [`Overwrite`]).
    pub fn write_csv(&self, path: impl AsRef<Path>, overwrite: Overwrite) -> Result<(), Error> {
        output::write_with(path.as_ref(), overwrite, |w| self.write_to(w))
    }

    /// Writes the CSV text. Loss-free: every `f64` is written in its shortest exact form, so
    /// reading the text back gives a set equal to this one, bit for bit.
    pub fn write_to(&self, mut w: impl Write) -> io::Result<()> {
        let pose = self.kind == Measurement::Pose;
        let sig_p = self.samples.iter().any(|s| s.sigma_position.is_some());
        let sig_r = self.samples.iter().any(|s| s.sigma_orientation.is_some());
        let mut head: Vec<String> = (1..=R::DOF).map(|i| format!("q{i}")).collect();
        head.extend(["x", "y", "z"].map(String::from));
        if pose {
            head.extend(["qw", "qx", "qy", "qz"].map(String::from));
        }
        if sig_p {
            head.push("sigma_p".into());
        }
        if sig_r {
            head.push("sigma_r".into());
        }
        writeln!(w, "{}", head.join(","))?;
        let mut line = String::new();
        for s in &self.samples {
            line.clear();
            let mut put = |v: f64| {
                if !line.is_empty() {
                    line.push(',');
                }
                line.push_str(&format!("{v:?}"));
            };
            s.q.as_ref().iter().for_each(|&v| put(v));
            s.position.iter().for_each(|&v| put(v));
            if let Some(qt) = &s.orientation {
                [qt.w, qt.i, qt.j, qt.k].into_iter().for_each(&mut put);
            }
            let mut opt = |v: Option<f64>| {
                line.push(',');
                if let Some(v) = v {
                    line.push_str(&format!("{v:?}"));
                }
            };
            if sig_p {
                opt(s.sigma_position);
            }
            if sig_r {
                opt(s.sigma_orientation);
            }
            writeln!(w, "{line}")?;
        }
        Ok(())
    }

    /// The CSV text as a string.
    pub fn to_csv_string(&self) -> String {
        let mut v = Vec::new();
        self.write_to(&mut v).expect("writing to a Vec cannot fail");
        String::from_utf8(v).expect("the CSV text is ASCII")
    }
}

/// What a CSV column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    Joint(usize),
    Pos(usize),
    Quat(usize),
    SigmaP,
    SigmaR,
}

impl Column {
    fn parse(name: &str) -> Option<Column> {
        Some(match name {
            "x" => Column::Pos(0),
            "y" => Column::Pos(1),
            "z" => Column::Pos(2),
            "qw" => Column::Quat(0),
            "qx" => Column::Quat(1),
            "qy" => Column::Quat(2),
            "qz" => Column::Quat(3),
            "sigma_p" => Column::SigmaP,
            "sigma_r" => Column::SigmaR,
            _ => {
                let k: usize = name.strip_prefix('q')?.parse().ok()?;
                // Only the canonical spelling `q7`, not `q07` or `q+7`.
                if k == 0 || name != format!("q{k}") {
                    return None;
                }
                Column::Joint(k - 1)
            }
        })
    }
}

/// The parsed header: one column kind per field and the field names for messages.
struct Header {
    columns: Vec<Column>,
    names: Vec<String>,
    has_quat: bool,
}

impl Header {
    fn parse<R: Robot>(rec: &[&[u8]]) -> Result<Header, DataErrorKind> {
        let mut columns = Vec::with_capacity(rec.len());
        let mut names = Vec::with_capacity(rec.len());
        for field in rec {
            let col = std::str::from_utf8(field)
                .ok()
                .and_then(|n| Column::parse(&n.to_lowercase()))
                .ok_or_else(|| DataErrorKind::UnknownColumn(echo_bytes(field)))?;
            let name = String::from_utf8_lossy(field).to_lowercase();
            if columns.contains(&col) {
                return Err(DataErrorKind::DuplicateColumn(echo(&name)));
            }
            columns.push(col);
            names.push(name);
        }
        let joints: Vec<usize> = columns
            .iter()
            .filter_map(|c| match c {
                Column::Joint(k) => Some(*k),
                _ => None,
            })
            .collect();
        let highest = joints.iter().map(|k| k + 1).max().unwrap_or(0);
        if joints.len() != R::DOF || highest > R::DOF {
            return Err(DataErrorKind::WrongJointCount {
                robot: R::NAME,
                expected: R::DOF,
                found: joints.len(),
                highest,
            });
        }
        for (k, n) in ["x", "y", "z"].iter().enumerate() {
            if !columns.contains(&Column::Pos(k)) {
                return Err(DataErrorKind::MissingColumn((*n).into()));
            }
        }
        let quats = columns
            .iter()
            .filter(|c| matches!(c, Column::Quat(_)))
            .count();
        if quats != 0 && quats != 4 {
            return Err(DataErrorKind::IncompleteQuaternion);
        }
        let has_quat = quats == 4;
        if columns.contains(&Column::SigmaR) && !has_quat {
            return Err(DataErrorKind::SigmaWithoutOrientation);
        }
        Ok(Header {
            columns,
            names,
            has_quat,
        })
    }

    fn kind(&self) -> Measurement {
        if self.has_quat {
            Measurement::Pose
        } else {
            Measurement::Position
        }
    }

    fn row<R: Robot>(&self, rec: &[&[u8]]) -> Result<Sample<R>, DataErrorKind> {
        if rec.len() != self.columns.len() {
            return Err(DataErrorKind::WrongFieldCount {
                expected: self.columns.len(),
                found: rec.len(),
            });
        }
        let mut q = R::Joints::zeros();
        let mut p = [0.0; 3];
        let mut quat = [0.0; 4];
        let (mut sp, mut sr) = (None, None);
        for ((field, col), name) in rec.iter().zip(&self.columns).zip(&self.names) {
            let optional = matches!(col, Column::SigmaP | Column::SigmaR);
            if optional && field.is_empty() {
                continue;
            }
            let v = parse_number(field, name)?;
            match *col {
                Column::Joint(k) => q.as_mut()[k] = v,
                Column::Pos(k) => p[k] = v,
                Column::Quat(k) => quat[k] = v,
                Column::SigmaP => sp = Some(v),
                Column::SigmaR => sr = Some(v),
            }
        }
        Ok(Sample {
            q,
            position: Vector3::from(p),
            orientation: self
                .has_quat
                .then(|| Quaternion::new(quat[0], quat[1], quat[2], quat[3])),
            sigma_position: sp,
            sigma_orientation: sr,
        })
    }
}

/// The data lines of CSV text: `(1-based line number, fields)`, skipping blank lines and `#`
/// comments. Fields are split at commas and trimmed; a field wrapped in double quotes loses
/// them (numbers and column names need no quoting, so quoted commas are not supported).
fn csv_lines(bytes: &[u8]) -> impl Iterator<Item = (u64, Vec<&[u8]>)> {
    let bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
    bytes
        .split(|&b| b == b'\n')
        .enumerate()
        .filter_map(|(i, line)| csv_fields(line).map(|f| (i as u64 + 1, f)))
}

/// The fields of one line (see [`csv_lines`]); `None` for a blank or comment line.
fn csv_fields(line: &[u8]) -> Option<Vec<&[u8]>> {
    let line = line.trim_ascii();
    if line.is_empty() || line[0] == b'#' {
        return None;
    }
    Some(
        line.split(|&b| b == b',')
            .map(|f| {
                let f = f.trim_ascii();
                match f {
                    [b'"', inner @ .., b'"'] => inner.trim_ascii(),
                    _ => f,
                }
            })
            .collect(),
    )
}

fn parse_number(field: &[u8], column: &str) -> Result<f64, DataErrorKind> {
    let text = || echo_bytes(field);
    let v: f64 = std::str::from_utf8(field)
        .ok()
        .and_then(|s| s.parse().ok())
        .ok_or_else(|| DataErrorKind::NotANumber {
            column: column.into(),
            text: text(),
        })?;
    if !v.is_finite() {
        return Err(DataErrorKind::NonFinite {
            column: column.into(),
            text: text(),
        });
    }
    Ok(v)
}

/// What [`Samples::for_each`] calls: `(index, line, sample)`.
pub type Visitor<'f, R> = dyn FnMut(usize, Option<u64>, &Sample<R>) -> Result<(), Error> + 'f;

/// Samples read in passes: a set in memory ([`MeasurementSet`]) or a CSV file read again per
/// pass ([`CsvSource`]), so that the identification's memory does not grow with the file.
pub trait Samples<R: Robot> {
    /// Full pose or position only.
    fn kind(&self) -> Measurement;
    /// Number of samples.
    fn len(&self) -> usize;
    /// True without samples.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Calls `f(index, line, sample)` for every sample in order (`line`: its CSV line, when
    /// known); stops at the first error.
    fn for_each(&self, f: &mut Visitor<'_, R>) -> Result<(), Error>;
}

impl<R: Robot> Samples<R> for MeasurementSet<R> {
    fn kind(&self) -> Measurement {
        self.kind
    }
    fn len(&self) -> usize {
        self.samples.len()
    }
    fn for_each(&self, f: &mut Visitor<'_, R>) -> Result<(), Error> {
        for (i, s) in self.samples.iter().enumerate() {
            f(i, None, s)?;
        }
        Ok(())
    }
}

/// Samples of another source in another frame (`p' = T·p`, `R' = R_T·R`).
pub struct Transformed<'a, R: Robot> {
    /// The source.
    pub inner: &'a dyn Samples<R>,
    /// `T`.
    pub transform: Isometry3<f64>,
}

impl<R: Robot> Samples<R> for Transformed<'_, R> {
    fn kind(&self) -> Measurement {
        self.inner.kind()
    }
    fn len(&self) -> usize {
        self.inner.len()
    }
    fn for_each(&self, f: &mut Visitor<'_, R>) -> Result<(), Error> {
        let t = self.transform;
        self.inner.for_each(&mut |i, line, s| {
            let moved = Sample {
                position: t.transform_point(&s.position.into()).coords,
                orientation: s.rotation().map(|r| *(t.rotation * r).quaternion()),
                ..*s
            };
            f(i, line, &moved)
        })
    }
}

/// A measurement CSV read line by line, again for every pass: memory independent of the file's
/// size. [`CsvSource::open`] reads it once, checking every line as
/// [`MeasurementSet::read_csv`] does (errors name the line), counting the samples and collecting
/// the first joint-limit warnings; values are converted to metres and radians with the given
/// factors (see [`MeasurementSet::converted`]). A file that changes between passes is an error.
pub struct CsvSource<R: Robot> {
    path: std::path::PathBuf,
    kind: Measurement,
    len: usize,
    metres: f64,
    radians: f64,
    /// The first [`CsvSource::MAX_WARNINGS`] joint-limit warnings.
    pub warnings: Vec<LimitWarning>,
    /// Number of joint values outside their limits.
    pub warning_count: usize,
    passes: std::cell::Cell<usize>,
    _robot: std::marker::PhantomData<fn() -> R>,
}

impl<R: Robot> CsvSource<R> {
    /// Warnings kept by [`CsvSource::open`].
    pub const MAX_WARNINGS: usize = 10;

    /// Passes over the file so far (the checking one included).
    pub fn passes(&self) -> usize {
        self.passes.get()
    }

    /// Opens and checks `path` (one full pass).
    pub fn open(path: impl AsRef<Path>, metres: f64, radians: f64) -> Result<Self, Error> {
        let path = path.as_ref().to_path_buf();
        let mut src = CsvSource {
            path,
            kind: Measurement::Position,
            len: 0,
            metres,
            radians,
            warnings: Vec::new(),
            warning_count: 0,
            passes: std::cell::Cell::new(0),
            _robot: std::marker::PhantomData,
        };
        let (kind, len) = src.pass(&mut |_, _, _| Ok(()), true)?;
        src.kind = kind;
        src.len = len;
        Ok(src)
    }

    /// One pass; with `first`, also the kind, the count and the warnings.
    fn pass(&mut self, f: &mut Visitor<'_, R>, first: bool) -> Result<(Measurement, usize), Error> {
        let mut warnings = Vec::new();
        let mut count = 0;
        let out = self.read(&mut |i, line, s| {
            if first {
                for w in limit_warnings_of(i, Some(line), s) {
                    count += 1;
                    if warnings.len() < Self::MAX_WARNINGS {
                        warnings.push(w);
                    }
                }
            }
            f(i, Some(line), s)
        })?;
        if first {
            self.warnings = warnings;
            self.warning_count = count;
        }
        Ok(out)
    }

    #[allow(clippy::type_complexity)]
    fn read(
        &self,
        f: &mut dyn FnMut(usize, u64, &Sample<R>) -> Result<(), Error>,
    ) -> Result<(Measurement, usize), Error> {
        use std::io::BufRead;
        self.passes.set(self.passes.get() + 1);
        let path = &self.path;
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        let mut reader = io::BufReader::with_capacity(1 << 16, file);
        let in_file = |line: u64, kind: DataErrorKind| Error::Data {
            path: Some(path.clone()),
            source: DataError {
                location: Location::Line(line),
                kind,
            },
        };
        let mut buf = Vec::new();
        let mut number = 0u64;
        let mut header: Option<Header> = None;
        let mut index = 0usize;
        let convert = (self.metres, self.radians) != (1.0, 1.0);
        loop {
            buf.clear();
            let n = reader
                .read_until(b'\n', &mut buf)
                .map_err(|e| in_file(number + 1, DataErrorKind::Read(e.to_string())))?;
            if n == 0 {
                break;
            }
            number += 1;
            let mut text: &[u8] = &buf;
            if number == 1 {
                text = text.strip_prefix(b"\xef\xbb\xbf").unwrap_or(text);
            }
            let Some(fields) = csv_fields(text) else {
                continue;
            };
            match &header {
                None => {
                    header = Some(Header::parse::<R>(&fields).map_err(|k| in_file(number, k))?);
                }
                Some(h) => {
                    let mut s = h.row::<R>(&fields).map_err(|k| in_file(number, k))?;
                    check_sample(h.kind(), &s).map_err(|k| in_file(number, k))?;
                    if convert {
                        s = convert_sample(&s, self.metres, self.radians);
                    }
                    f(index, number, &s)?;
                    index += 1;
                }
            }
        }
        let header = header.ok_or_else(|| in_file(1, DataErrorKind::NoHeader))?;
        if self.len != 0 && index != self.len {
            return Err(Error::invalid(
                "measurement file",
                format!(
                    "{}: {index} samples on this pass, {} when it was opened: the file changed",
                    path.display(),
                    self.len
                ),
            ));
        }
        Ok((header.kind(), index))
    }
}

impl<R: Robot> Samples<R> for CsvSource<R> {
    fn kind(&self) -> Measurement {
        self.kind
    }
    fn len(&self) -> usize {
        self.len
    }
    fn for_each(&self, f: &mut Visitor<'_, R>) -> Result<(), Error> {
        self.read(&mut |i, line, s| f(i, Some(line), s)).map(|_| ())
    }
}

/// One sample in metres and radians (see [`MeasurementSet::converted`]).
fn convert_sample<R: Robot>(s: &Sample<R>, metres: f64, radians: f64) -> Sample<R> {
    let mut q = s.q;
    for (v, j) in q.as_mut().iter_mut().zip(R::joints()) {
        *v *= match j.kind {
            ta40_model::JointKind::Revolute => radians,
            ta40_model::JointKind::Prismatic => metres,
        };
    }
    Sample {
        q,
        position: s.position * metres,
        sigma_position: s.sigma_position.map(|v| v * metres),
        sigma_orientation: s.sigma_orientation.map(|v| v * radians),
        ..*s
    }
}
