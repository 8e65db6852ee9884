//! Measurement sets: joint values and the measured tool pose (or position) per row, with a
//! line-checked CSV loader and a loss-free writer.
//!
//! # CSV format
//!
//! The measurement CSV is specified once, in the repository's `docs/formats.md` ("Measurement
//! CSV"): one header line naming the columns (any order, case-insensitive) — the joints
//! `q1` … `qn` (or the description's joint names), the measured position `x, y, z`, optionally
//! the orientation `qw, qx, qy, qz`, per-row σ, the run-time target, ballbar distances or plane
//! contacts, and the load — then one line per measured configuration, in metres and radians. With the quaternion columns the set
//! is a full-pose set ([`Measurement::Pose`]), without them a position-only set; with
//! `distance` a distance set, with `plane` a plane-contact set ([`Reading`]).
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

//!
//! The module's files: `tokenizer.rs` (lines and fields:
//! shared with `compensate`'s target files), `schema.rs` (the header's columns and one row),
//! `source.rs` (sets in memory or streamed from a file, [`Samples`]).

mod limit_summary;
mod load;
mod reading;
mod schema;
mod source;
pub(crate) mod tokenizer;

/// The data errors (defined with the crate's error type, which wraps them).
pub use crate::error::data::{DataError, DataErrorKind, Location};
pub use limit_summary::summarise_limits;
pub use load::{Load, GRAVITY, MAX_LOAD, WRENCH_COLUMNS};
pub use reading::Reading;
pub use schema::joint_columns;
use source::convert_sample;
pub use source::{CsvSource, Samples, Transformed, Visitor};

use crate::io::output::{self, Overwrite};
use crate::Error;
use nalgebra::{Isometry3, Quaternion, UnitQuaternion, Vector3};
use schema::Header;
use std::fmt;
use std::io::{self, Write};
use std::path::Path;
use ta40_model::{Measurement, Robot};
use tokenizer::csv_lines;

/// Largest accepted deviation of a measured quaternion's norm from 1 (the same as a stored one's).
pub use crate::io::transform::QUATERNION_NORM_TOLERANCE;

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
    /// Which target on the tool was measured (0-based; the CSV's `target` column is 1-based).
    pub target: u16,
    /// Which fixed pivot or plane (0-based; the CSV's `pivot` / `plane` column is 1-based).
    pub station: u16,
    /// The measured distance from the pivot (m), `Some` exactly in a distance set; the
    /// position is then unused (zero).
    pub distance: Option<f64>,
    /// The load the row was measured under (payload, wrench), if recorded.
    pub load: Option<Load>,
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
            target: 0,
            station: 0,
            distance: None,
            load: None,
        }
    }

    /// A distance sample (a ballbar reading `distance` from pivot 0).
    pub fn distance(q: R::Joints, distance: f64) -> Self {
        Sample {
            distance: Some(distance),
            ..Sample::position(q, Vector3::zeros())
        }
    }

    /// A contact sample: the target touched plane 0 at `q`.
    pub fn contact(q: R::Joints) -> Self {
        Sample::position(q, Vector3::zeros())
    }

    /// The same sample of another target (0-based).
    pub fn with_target(self, target: u16) -> Self {
        Sample { target, ..self }
    }

    /// The same sample at another pivot or plane (0-based).
    pub fn with_station(self, station: u16) -> Self {
        Sample { station, ..self }
    }

    /// A full-pose sample.
    pub fn pose(q: R::Joints, pose: &Isometry3<f64>) -> Self {
        Sample {
            orientation: Some(*pose.rotation.quaternion()),
            ..Sample::position(q, pose.translation.vector)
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
            && self.target == o.target
            && self.station == o.station
            && self.distance == o.distance
            && self.load == o.load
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
            .field("target", &self.target)
            .field("station", &self.station)
            .field("distance", &self.distance)
            .field("load", &self.load)
            .finish()
    }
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
    reading: Reading,
    samples: Vec<Sample<R>>,
}

impl<R: Robot> Clone for MeasurementSet<R> {
    fn clone(&self) -> Self {
        MeasurementSet {
            reading: self.reading,
            samples: self.samples.clone(),
        }
    }
}
impl<R: Robot> PartialEq for MeasurementSet<R> {
    fn eq(&self, o: &Self) -> bool {
        self.reading == o.reading && self.samples == o.samples
    }
}
impl<R: Robot> fmt::Debug for MeasurementSet<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MeasurementSet")
            .field("robot", &R::NAME)
            .field("reading", &self.reading)
            .field("samples", &self.samples)
            .finish()
    }
}

fn kind_label(kind: Measurement) -> &'static str {
    crate::io::kind::kind_name(kind)
}

/// Checks one sample against the set's reading (everything finite, unit quaternion, σ > 0,
/// a distance exactly in a distance set).
fn check_sample<R: Robot>(reading: Reading, s: &Sample<R>) -> Result<(), DataErrorKind> {
    let kind = reading.observation();
    match (reading, s.distance) {
        (Reading::Distance, None) => {
            return Err(DataErrorKind::ReadingMismatch {
                has: "has no",
                reading: reading.name(),
            })
        }
        (Reading::Distance, Some(d)) if !(d.is_finite() && d >= 0.0) => {
            return Err(DataErrorKind::NotADistance { value: d })
        }
        (Reading::Pose | Reading::Position | Reading::Contact, Some(_)) => {
            return Err(DataErrorKind::ReadingMismatch {
                has: "has",
                reading: reading.name(),
            })
        }
        _ => {}
    }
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
    if let Some(l) = &s.load {
        l.check()
            .map_err(|(column, value)| DataErrorKind::InvalidLoad { column, value })?;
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
        Self::empty_of(kind.into())
    }

    /// An empty set of the given reading.
    pub fn empty_of(reading: Reading) -> Self {
        MeasurementSet {
            reading,
            samples: Vec::new(),
        }
    }

    /// A set of any reading from samples, each checked as by [`Self::new`] (a distance
    /// exactly in a [`Reading::Distance`] set).
    pub fn with_reading(reading: Reading, samples: Vec<Sample<R>>) -> Result<Self, DataError> {
        for (i, s) in samples.iter().enumerate() {
            check_sample(reading, s).map_err(|kind| DataError {
                location: Location::Sample(i),
                kind,
            })?;
        }
        Ok(MeasurementSet { reading, samples })
    }

    /// A set from samples, each checked: finite values, an orientation exactly when `kind` is
    /// [`Measurement::Pose`], unit quaternions, positive σ.
    pub fn new(kind: Measurement, samples: Vec<Sample<R>>) -> Result<Self, DataError> {
        Self::with_reading(kind.into(), samples)
    }

    /// Appends a checked sample.
    pub fn push(&mut self, sample: Sample<R>) -> Result<(), DataError> {
        check_sample(self.reading, &sample).map_err(|kind| DataError {
            location: Location::Sample(self.samples.len()),
            kind,
        })?;
        self.samples.push(sample);
        Ok(())
    }

    /// Full pose or position only (the observation of [`Self::reading`]).
    pub fn kind(&self) -> Measurement {
        self.reading.observation()
    }

    /// What every row holds.
    pub fn reading(&self) -> Reading {
        self.reading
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
            reading: self.reading,
            samples: indices.iter().map(|&i| self.samples[i]).collect(),
        }
    }

    /// The same rows without orientations (a position-only set).
    pub fn positions_only(&self) -> Self {
        MeasurementSet {
            reading: match self.reading {
                Reading::Pose => Reading::Position,
                r => r,
            },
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
            reading: self.reading,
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
            reading: self.reading,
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
            check_sample(header.reading(), &s).map_err(at)?;
            warnings.extend(limit_warnings_of(samples.len(), Some(line), &s));
            samples.push(s);
            numbers.push(line);
        }
        Ok(Loaded {
            set: MeasurementSet {
                reading: header.reading(),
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
        let reading = self.reading;
        let sig_p = self.samples.iter().any(|s| s.sigma_position.is_some());
        let sig_r = self.samples.iter().any(|s| s.sigma_orientation.is_some());
        let target = self.samples.iter().any(|s| s.target != 0);
        let station = reading == Reading::Contact || self.samples.iter().any(|s| s.station != 0);
        let mut head: Vec<String> = (1..=R::DOF).map(|i| format!("q{i}")).collect();
        match reading {
            Reading::Pose => head.extend(["x", "y", "z", "qw", "qx", "qy", "qz"].map(String::from)),
            Reading::Position => head.extend(["x", "y", "z"].map(String::from)),
            Reading::Distance => head.push("distance".into()),
            Reading::Contact => {}
        }
        if target {
            head.push("target".into());
        }
        if station {
            head.push(
                if reading == Reading::Contact {
                    "plane"
                } else {
                    "pivot"
                }
                .into(),
            );
        }
        if sig_p {
            head.push("sigma_p".into());
        }
        if sig_r {
            head.push("sigma_r".into());
        }
        let payload = self
            .samples
            .iter()
            .any(|s| s.load.is_some_and(|l| l.payload_kg.is_some()));
        let wrench = self
            .samples
            .iter()
            .any(|s| s.load.is_some_and(|l| l.wrench.is_some()));
        if payload {
            head.push("payload_kg".into());
        }
        if wrench {
            head.extend(WRENCH_COLUMNS.map(String::from));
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
            if reading.has_position() {
                s.position.iter().for_each(|&v| put(v));
            }
            if let Some(qt) = &s.orientation {
                [qt.w, qt.i, qt.j, qt.k].into_iter().for_each(&mut put);
            }
            if let Some(d) = s.distance {
                put(d);
            }
            if target {
                line.push_str(&format!(",{}", u32::from(s.target) + 1));
            }
            if station {
                line.push_str(&format!(",{}", u32::from(s.station) + 1));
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
            if payload {
                opt(s.load.and_then(|l| l.payload_kg));
            }
            if wrench {
                let w = s.load.and_then(|l| l.wrench);
                (0..6).for_each(|k| opt(w.map(|w| w[k])));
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
