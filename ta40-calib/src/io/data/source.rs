//! Where samples come from: a set in memory, another source in another frame, or a CSV file
//! read again line by line for every pass (bounded memory).

use super::tokenizer::csv_fields;
use super::*;

/// What [`Samples::for_each`] calls: `(index, line, sample)`.
pub type Visitor<'f, R> = dyn FnMut(usize, Option<u64>, &Sample<R>) -> Result<(), Error> + 'f;

/// Samples read in passes: a set in memory ([`MeasurementSet`]) or a CSV file read again per
/// pass ([`CsvSource`]), so that the identification's memory does not grow with the file.
pub trait Samples<R: Robot> {
    /// Full pose or position only.
    fn kind(&self) -> Measurement;
    /// What every sample holds (by default the reading of [`Self::kind`]).
    fn reading(&self) -> Reading {
        self.kind().into()
    }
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
        self.reading.observation()
    }
    fn reading(&self) -> Reading {
        self.reading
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
    fn reading(&self) -> Reading {
        self.inner.reading()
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
    reading: Reading,
    len: usize,
    metres: f64,
    radians: f64,
    /// The first [`CsvSource::MAX_WARNINGS`] joint-limit warnings.
    pub warnings: Vec<LimitWarning>,
    /// Number of joint values outside their limits.
    pub warning_count: usize,
    passes: std::cell::Cell<usize>,
    /// The file as the first pass read it: size, modification time, checksum.
    fingerprint: std::cell::Cell<Option<Fingerprint>>,
    _robot: std::marker::PhantomData<fn() -> R>,
}

/// What identifies a file's content between passes: its size and modification time (checked
/// before a pass) and the FNV-1a checksum of its bytes (checked after): a file rewritten with
/// the same row count is caught before its rows mix with the first pass's statistics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Fingerprint {
    size: u64,
    modified: Option<std::time::SystemTime>,
    checksum: u64,
}

/// FNV-1a (64-bit) of `bytes` continued from `h`.
fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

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
            reading: Reading::Position,
            len: 0,
            metres,
            radians,
            warnings: Vec::new(),
            warning_count: 0,
            passes: std::cell::Cell::new(0),
            fingerprint: std::cell::Cell::new(None),
            _robot: std::marker::PhantomData,
        };
        let (reading, len) = src.pass(&mut |_, _, _| Ok(()), true)?;
        src.reading = reading;
        src.len = len;
        Ok(src)
    }

    /// One pass; with `first`, also the kind, the count and the warnings.
    fn pass(&mut self, f: &mut Visitor<'_, R>, first: bool) -> Result<(Reading, usize), Error> {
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
    ) -> Result<(Reading, usize), Error> {
        use std::io::BufRead;
        self.passes.set(self.passes.get() + 1);
        let path = &self.path;
        let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
        let meta = file.metadata().map_err(|e| Error::io(path, e))?;
        let (size, modified) = (meta.len(), meta.modified().ok());
        let changed = || {
            Error::invalid(
                "measurement file",
                format!(
                    "{}: the file changed while it was being read (it is read once per \
                     iteration); calibrate a copy that nothing writes to",
                    path.display()
                ),
            )
        };
        let before = self.fingerprint.get();
        if before.is_some_and(|b| (b.size, b.modified) != (size, modified)) {
            return Err(changed());
        }
        let mut checksum = FNV_OFFSET;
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
            checksum = fnv1a(checksum, &buf);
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
                    check_sample(h.reading(), &s).map_err(|k| in_file(number, k))?;
                    if convert {
                        s = convert_sample(&s, self.metres, self.radians);
                    }
                    f(index, number, &s)?;
                    index += 1;
                }
            }
        }
        let header = header.ok_or_else(|| in_file(1, DataErrorKind::NoHeader))?;
        let now = Fingerprint {
            size,
            modified,
            checksum,
        };
        match before {
            None => self.fingerprint.set(Some(now)),
            Some(b) if b != now => return Err(changed()),
            Some(_) => {}
        }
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
        Ok((header.reading(), index))
    }
}

impl<R: Robot> Samples<R> for CsvSource<R> {
    fn kind(&self) -> Measurement {
        self.reading.observation()
    }
    fn reading(&self) -> Reading {
        self.reading
    }
    fn len(&self) -> usize {
        self.len
    }
    fn for_each(&self, f: &mut Visitor<'_, R>) -> Result<(), Error> {
        self.read(&mut |i, line, s| f(i, Some(line), s)).map(|_| ())
    }
}

/// One sample in metres and radians (see [`MeasurementSet::converted`]).
pub(super) fn convert_sample<R: Robot>(s: &Sample<R>, metres: f64, radians: f64) -> Sample<R> {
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
        distance: s.distance.map(|v| v * metres),
        ..*s
    }
}
