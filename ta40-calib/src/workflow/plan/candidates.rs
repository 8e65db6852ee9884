//! Candidate configurations: drawn at random within the joint limits (less the margins), or
//! read from a CSV of allowed configurations.
//!
//! A configuration CSV has the measurement CSV's joint columns `q1 … qn` (any order,
//! case-insensitive; rad or m); the measurement columns (`x, y, z, qw, qx, qy, qz, sigma_p,
//! sigma_r`) may be present and are ignored, so a previous measurement file can serve. It is
//! read with the measurements' tokenizer: `#` comments and blank lines are skipped, and errors
//! name the file and the 1-based line.

use super::constraints::joint_ranges;
use crate::io::data::tokenizer::{csv_lines, parse_number};
use crate::io::data::{DataError, DataErrorKind, Location, MAX_ABS_VALUE};
use crate::io::message::{echo, echo_bytes};
use crate::model::sampling::rng;
use crate::Error;
use rand::RngExt;
use std::path::Path;
use ta40_model::{FixedVector, Robot};

/// Stream of the seed the random candidates are drawn from.
pub const CANDIDATE_STREAM: u64 = 0x706c_616e; // "plan"

/// `m` configurations uniform within the joint limits narrowed by `margin` (stream
/// [`CANDIDATE_STREAM`] of `seed`).
pub fn random<R: Robot>(m: usize, margin: f64, seed: u64) -> Result<Vec<R::Joints>, Error> {
    super::check_candidate_count(m)?;
    let ranges = joint_ranges::<R>(margin)?;
    let mut r = rng(seed, CANDIDATE_STREAM);
    Ok((0..m)
        .map(|_| {
            let mut q = R::Joints::zeros();
            for (v, &(lo, hi)) in q.as_mut().iter_mut().zip(&ranges) {
                *v = if hi > lo { r.random_range(lo..=hi) } else { lo };
            }
            q
        })
        .collect())
}

const IGNORED: [&str; 9] = ["x", "y", "z", "qw", "qx", "qy", "qz", "sigma_p", "sigma_r"];

/// Reads a configuration CSV (see the module documentation).
pub fn read<R: Robot>(path: &Path) -> Result<Vec<R::Joints>, Error> {
    // MAX_CANDIDATES rows of a few hundred bytes each at most.
    const MAX_BYTES: u64 = 256 << 20;
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(
        &mut std::io::Read::take(
            std::fs::File::open(path).map_err(|e| Error::io(path, e))?,
            MAX_BYTES + 1,
        ),
        &mut bytes,
    )
    .map_err(|e| Error::io(path, e))?;
    if bytes.len() as u64 > MAX_BYTES {
        return Err(Error::invalid(
            "candidates",
            format!("{}: larger than {} MiB", path.display(), MAX_BYTES >> 20),
        ));
    }
    parse::<R>(&bytes).map_err(|e| match e {
        Error::Data { source, .. } => Error::Data {
            path: Some(path.to_path_buf()),
            source,
        },
        e => Error::InFile {
            path: path.to_path_buf(),
            line: None,
            source: Box::new(e),
        },
    })
}

/// [`read`] on text in memory (errors name the line, not the file).
pub fn parse<R: Robot>(bytes: &[u8]) -> Result<Vec<R::Joints>, Error> {
    let at = |line: u64, kind: DataErrorKind| {
        Error::from(DataError {
            location: Location::Line(line),
            kind,
        })
    };
    let mut lines = csv_lines(bytes);
    let Some((hline, header)) = lines.next() else {
        return Err(at(1, DataErrorKind::NoHeader));
    };
    let mut joint_of: Vec<Option<usize>> = Vec::with_capacity(header.len());
    let mut names = Vec::with_capacity(header.len());
    let mut seen = vec![false; R::DOF];
    let mut others: Vec<String> = Vec::new();
    for field in &header {
        let name = String::from_utf8_lossy(field).to_lowercase();
        let joint = name
            .strip_prefix('q')
            .and_then(|k| k.parse::<usize>().ok())
            .filter(|&k| k >= 1 && name == format!("q{k}"));
        match joint {
            Some(k) if k <= R::DOF => {
                if seen[k - 1] {
                    return Err(at(hline, DataErrorKind::DuplicateColumn(echo(&name))));
                }
                seen[k - 1] = true;
                joint_of.push(Some(k - 1));
            }
            Some(k) => {
                return Err(at(
                    hline,
                    DataErrorKind::WrongJointCount {
                        robot: R::NAME,
                        expected: R::DOF,
                        found: header.len(),
                        highest: k,
                    },
                ))
            }
            None if IGNORED.contains(&name.as_str()) => {
                if others.contains(&name) {
                    return Err(at(hline, DataErrorKind::DuplicateColumn(echo(&name))));
                }
                others.push(name.clone());
                joint_of.push(None);
            }
            None => {
                return Err(at(
                    hline,
                    DataErrorKind::UnknownColumn {
                        column: echo_bytes(field),
                        joints: format!("q1..q{}", R::DOF),
                    },
                ))
            }
        }
        names.push(name);
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(at(
            hline,
            DataErrorKind::MissingColumn(format!("q{}", k + 1)),
        ));
    }
    let mut out = Vec::new();
    for (line, rec) in lines {
        if rec.len() != header.len() {
            return Err(at(
                line,
                DataErrorKind::WrongFieldCount {
                    expected: header.len(),
                    found: rec.len(),
                },
            ));
        }
        let mut q = R::Joints::zeros();
        for ((field, j), name) in rec.iter().zip(&joint_of).zip(&names) {
            let Some(j) = j else { continue };
            let v = parse_number(field, name).map_err(|k| at(line, k))?;
            if v.abs() > MAX_ABS_VALUE {
                return Err(at(
                    line,
                    DataErrorKind::OutOfRange {
                        column: name.clone(),
                        value: v,
                        limit: MAX_ABS_VALUE,
                    },
                ));
            }
            q.as_mut()[*j] = v;
        }
        out.push(q);
        super::check_candidate_count(out.len())?;
    }
    if out.is_empty() {
        return Err(Error::invalid(
            "configurations",
            "the file has no data rows after its header",
        ));
    }
    Ok(out)
}
