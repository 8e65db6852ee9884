//! The measurement CSV's columns: the header's mapping and one row as a [`Sample`].

use super::tokenizer::parse_number;
use super::{DataErrorKind, Reading, Sample};
use crate::io::message::{echo, echo_bytes};
use nalgebra::{Quaternion, Vector3};
use ta40_model::{FixedVector, Robot};

/// What a CSV column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Column {
    Joint(usize),
    Pos(usize),
    Quat(usize),
    SigmaP,
    SigmaR,
    Target,
    Pivot,
    Plane,
    Distance,
    /// `payload_kg`.
    Payload,
    /// `fx … tz`, 0…5.
    Wrench(usize),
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
            "target" => Column::Target,
            "pivot" => Column::Pivot,
            "plane" => Column::Plane,
            "distance" => Column::Distance,
            "payload_kg" => Column::Payload,
            _ if super::WRENCH_COLUMNS.contains(&name) => Column::Wrench(
                super::WRENCH_COLUMNS
                    .iter()
                    .position(|c| *c == name)
                    .unwrap_or(0),
            ),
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
pub(super) struct Header {
    columns: Vec<Column>,
    names: Vec<String>,
    reading: Reading,
}

/// Joint k (0-based) of `R` named `name` in the description: exactly, else ignoring ASCII case
/// when that names one joint only.
fn joint_named<R: Robot>(name: &str) -> Option<usize> {
    let joints = R::joints();
    if let Some(k) = joints.iter().position(|j| j.name == name) {
        return Some(k);
    }
    let mut like = joints
        .iter()
        .enumerate()
        .filter(|(_, j)| j.name.eq_ignore_ascii_case(name));
    match (like.next(), like.next()) {
        (Some((k, _)), None) => Some(k),
        _ => None,
    }
}

/// `q1..q8 or the joint names torso_lift_joint (q1), arm_1_joint (q2), …`: how joint columns
/// may be named for `R`, for messages.
pub fn joint_columns<R: Robot>() -> String {
    let names: Vec<String> = R::joints()
        .iter()
        .enumerate()
        .map(|(k, j)| format!("{} (q{})", j.name, k + 1))
        .collect();
    format!("q1..q{} or the joint names {}", R::DOF, names.join(", "))
}

impl Header {
    pub(super) fn parse<R: Robot>(rec: &[&[u8]]) -> Result<Header, DataErrorKind> {
        let mut columns = Vec::with_capacity(rec.len());
        let mut names = Vec::with_capacity(rec.len());
        for field in rec {
            // A joint may be named as in the description (any order): `torso_lift_joint`.
            let col = std::str::from_utf8(field).ok().and_then(|n| {
                Column::parse(&n.to_lowercase()).or_else(|| joint_named::<R>(n).map(Column::Joint))
            });
            let col = col.ok_or_else(|| DataErrorKind::UnknownColumn {
                column: echo_bytes(field),
                joints: joint_columns::<R>(),
            })?;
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
        let has = |c: Column| columns.contains(&c);
        let pos = (0..3).filter(|&k| has(Column::Pos(k))).count();
        let readings: Vec<&str> = [
            (pos > 0, "x, y, z"),
            (has(Column::Distance), "distance"),
            (has(Column::Plane), "plane"),
        ]
        .into_iter()
        .filter_map(|(present, name)| present.then_some(name))
        .collect();
        if readings.len() > 1 {
            return Err(DataErrorKind::ConflictingReadings(readings.join(" and ")));
        }
        if readings.is_empty() || pos > 0 {
            for (k, n) in ["x", "y", "z"].iter().enumerate() {
                if !has(Column::Pos(k)) {
                    return Err(DataErrorKind::MissingColumn((*n).into()));
                }
            }
        }
        if has(Column::Pivot) && !has(Column::Distance) {
            return Err(DataErrorKind::ColumnNeeds {
                column: "pivot",
                needs: "the `distance` column (a pivot is the fixed end of a ballbar)",
            });
        }
        let quats = columns
            .iter()
            .filter(|c| matches!(c, Column::Quat(_)))
            .count();
        if quats != 0 && quats != 4 {
            return Err(DataErrorKind::IncompleteQuaternion);
        }
        let has_quat = quats == 4;
        if has_quat && pos == 0 {
            return Err(DataErrorKind::ColumnNeeds {
                column: "qw",
                needs: "the position columns x, y, z",
            });
        }
        let reading = if has_quat {
            Reading::Pose
        } else if pos > 0 {
            Reading::Position
        } else if has(Column::Distance) {
            Reading::Distance
        } else {
            Reading::Contact
        };
        let wrenches = columns
            .iter()
            .filter(|c| matches!(c, Column::Wrench(_)))
            .count();
        if wrenches != 0 && wrenches != 6 {
            return Err(DataErrorKind::IncompleteWrench);
        }
        if columns.contains(&Column::SigmaR) && !has_quat {
            return Err(DataErrorKind::SigmaWithoutOrientation);
        }
        Ok(Header {
            columns,
            names,
            reading,
        })
    }

    pub(super) fn reading(&self) -> Reading {
        self.reading
    }

    pub(super) fn row<R: Robot>(&self, rec: &[&[u8]]) -> Result<Sample<R>, DataErrorKind> {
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
        let (mut target, mut station, mut distance) = (0, 0, None);
        let (mut payload, mut wrench) = (None, [None; 6]);
        for ((field, col), name) in rec.iter().zip(&self.columns).zip(&self.names) {
            let optional = matches!(
                col,
                Column::SigmaP | Column::SigmaR | Column::Payload | Column::Wrench(_)
            );
            if optional && field.is_empty() {
                continue;
            }
            if let Column::Target | Column::Pivot | Column::Plane = col {
                let k = parse_index(field, name)?;
                match col {
                    Column::Target => target = k,
                    _ => station = k,
                }
                continue;
            }
            let v = parse_number(field, name)?;
            match *col {
                Column::Joint(k) => q.as_mut()[k] = v,
                Column::Pos(k) => p[k] = v,
                Column::Quat(k) => quat[k] = v,
                Column::SigmaP => sp = Some(v),
                Column::SigmaR => sr = Some(v),
                Column::Distance => distance = Some(v),
                Column::Target | Column::Pivot | Column::Plane => {}
                Column::Payload => payload = Some(v),
                Column::Wrench(k) => wrench[k] = Some(v),
            }
        }
        // A wrench is all six cells or none (empty cells: no wrench on this row).
        let given = wrench.iter().filter(|w| w.is_some()).count();
        if given != 0 && given != 6 {
            return Err(DataErrorKind::IncompleteWrench);
        }
        let wrench = (given == 6).then(|| wrench.map(|w| w.unwrap_or(0.0)));
        let load = (payload.is_some() || wrench.is_some()).then_some(super::Load {
            payload_kg: payload,
            wrench,
        });
        Ok(Sample {
            q,
            position: Vector3::from(p),
            orientation: (self.reading == Reading::Pose)
                .then(|| Quaternion::new(quat[0], quat[1], quat[2], quat[3])),
            sigma_position: sp,
            sigma_orientation: sr,
            target,
            station,
            distance,
            load,
        })
    }
}

/// A 1-based target, pivot or plane number as the 0-based index.
fn parse_index(field: &[u8], name: &str) -> Result<u16, DataErrorKind> {
    std::str::from_utf8(field)
        .ok()
        .and_then(|t| t.parse::<u16>().ok())
        .filter(|&k| k >= 1)
        .map(|k| k - 1)
        .ok_or_else(|| DataErrorKind::NotAnIndex {
            column: name.into(),
            text: crate::io::message::echo_bytes(field),
        })
}
