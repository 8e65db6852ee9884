//! Plausibility of a data set against the nominal model, before any identification: data in
//! the wrong units or frame fits "converged" to nonsense (link errors of hundreds of metres), so
//! such data is an error that says what is likely wrong and how to fix it.
//!
//! Checks, in order:
//! 1. **joint values** ([`check_joints`]): when at least [`FAR_ROWS_FRACTION`] of the rows have a
//!    revolute joint more than [`FAR_BEYOND_LIMITS`] rad outside its limits (or beyond ±2π for a
//!    joint without limits), the joints look like degrees if converting them puts nearly every
//!    row inside (`--angle-unit deg`), otherwise they are wrong in another way. Fewer such rows
//!    are left to the robust identification, which flags them as outliers.
//! 2. **length scale** ([`check_scale`], frame-independent, so before a registration): the
//!    spread of the measured positions about their centroid against that of the nominal model's.
//!    Small geometric errors change it by well under 1 %; a ratio near 1000, 100 or 39.4 means
//!    millimetres, centimetres or inches (`--length-unit mm|cm|in`), near 0.001 a conversion
//!    applied twice; any other ratio beyond [`MAX_SPREAD_RATIO`] is an error too.
//! 3. **misfit** ([`check_misfit`], after the registration when one is asked for): the median
//!    position misfit of the nominal model above [`MAX_MEDIAN_MISFIT`] (a tracker frame without
//!    `--register`, or the wrong description), the median orientation misfit above
//!    [`MAX_MEDIAN_ANGLE`] (e.g. quaternions written x, y, z, w under w, x, y, z names).
//!
//! The medians make one corrupted row (the robust fit's business) no reason to refuse a set.

use crate::data::MeasurementSet;
use crate::Error;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use ta40_model::{JointKind, Measurement, Robot};

/// A revolute joint this far outside its limits (rad) is "far" outside.
pub const FAR_BEYOND_LIMITS: f64 = 0.5;
/// Rows with a joint far outside its limits, as a fraction of all rows, that make the set
/// implausible (fewer are outliers for the robust fit).
pub const FAR_ROWS_FRACTION: f64 = 0.1;
/// Largest accepted ratio of measured to nominal position spread (or its inverse).
pub const MAX_SPREAD_RATIO: f64 = 1.2;
/// Largest accepted median position misfit of the nominal model (m).
pub const MAX_MEDIAN_MISFIT: f64 = 0.05;
/// Largest accepted median orientation misfit of the nominal model (rad, ≈ 5.7°).
pub const MAX_MEDIAN_ANGLE: f64 = 0.1;

/// Length units the command line converts (`--length-unit`), metres per unit.
pub const LENGTH_UNITS: [(&str, f64); 3] = [("mm", 1e-3), ("cm", 1e-2), ("in", 0.0254)];

fn implausible(message: String) -> Error {
    Error::Implausible(message)
}

/// `line 7` (from `lines`) or `sample 5`.
fn place(lines: &[u64], i: usize) -> String {
    match lines.get(i) {
        Some(l) => format!("line {l}"),
        None => format!("sample {i}"),
    }
}

/// How far `q` is outside the joint's range (0 inside); ±2π for a joint without limits.
fn beyond(limits: Option<(f64, f64)>, q: f64) -> f64 {
    let (lo, hi) = limits.unwrap_or((-std::f64::consts::TAU, std::f64::consts::TAU));
    (lo - q).max(q - hi).max(0.0)
}

/// The first far-outside joint of row `q` (index, value), revolute joints only.
fn far_joint<R: Robot>(q: &[f64], scale: f64) -> Option<(usize, f64)> {
    R::joints()
        .iter()
        .zip(q)
        .enumerate()
        .find(|(_, (j, &v))| {
            j.kind == JointKind::Revolute && beyond(j.limits, v * scale) > FAR_BEYOND_LIMITS
        })
        .map(|(k, (_, &v))| (k, v))
}

/// Check 1 (see the module documentation). `lines`: the CSV line of each sample (may be empty).
pub fn check_joints<R: Robot>(set: &MeasurementSet<R>, lines: &[u64]) -> Result<(), Error> {
    let far: Vec<(usize, usize, f64)> = set
        .iter()
        .enumerate()
        .filter_map(|(i, s)| far_joint::<R>(s.q.as_ref(), 1.0).map(|(k, v)| (i, k, v)))
        .collect();
    let n = set.len();
    if far.is_empty() || (far.len() as f64) < FAR_ROWS_FRACTION * n as f64 {
        return Ok(());
    }
    let (i, k, v) = far[0];
    let joint = &R::joints()[k];
    let limits = joint
        .limits
        .map(|(lo, hi)| format!("limits [{lo:.3}, {hi:.3}] rad"))
        .unwrap_or_else(|| "no limits".into());
    let as_degrees = set
        .iter()
        .filter(|s| far_joint::<R>(s.q.as_ref(), std::f64::consts::PI / 180.0).is_none())
        .count();
    let example = format!(
        "{} of {n} rows have a revolute joint more than {FAR_BEYOND_LIMITS} rad outside its \
         limits (first: {}: q{} = {v} rad, {limits})",
        far.len(),
        place(lines, i),
        k + 1,
    );
    if as_degrees as f64 >= 0.95 * n as f64 {
        Err(implausible(format!(
            "joint values look like degrees: {example}; read as degrees, {as_degrees} of {n} rows \
             are within the limits; pass --angle-unit deg"
        )))
    } else {
        Err(implausible(format!(
            "joint values far outside the limits: {example}; they are not degrees either \
             (converted, {as_degrees} of {n} rows are within the limits): check the joint order, \
             the units and the robot"
        )))
    }
}

/// Check 2: the spread of the measured positions about their centroid over the nominal
/// model's (rigid-invariant: no registration needed). `None` with fewer than two distinct
/// positions.
pub fn spread_ratio<R: Robot>(set: &MeasurementSet<R>) -> Option<f64> {
    let n = set.len();
    if n < 2 {
        return None;
    }
    let nominal: Vec<Vector3<f64>> = set.iter().map(|s| R::fk(&s.q).translation.vector).collect();
    let spread = |pts: &mut dyn Iterator<Item = Vector3<f64>>, c: Vector3<f64>| {
        pts.map(|p| (p - c).norm_squared()).sum::<f64>()
    };
    let cm = set.iter().map(|s| s.position).sum::<Vector3<f64>>() / n as f64;
    let cn = nominal.iter().sum::<Vector3<f64>>() / n as f64;
    let sm = spread(&mut set.iter().map(|s| s.position), cm);
    let sn = spread(&mut nominal.iter().copied(), cn);
    (sn > 0.0 && sm.is_finite()).then(|| (sm / sn).sqrt())
}

/// Check 2 (see the module documentation).
pub fn check_scale<R: Robot>(set: &MeasurementSet<R>) -> Result<(), Error> {
    let Some(ratio) = spread_ratio(set) else {
        return Ok(());
    };
    if (1.0 / MAX_SPREAD_RATIO..=MAX_SPREAD_RATIO).contains(&ratio) {
        return Ok(());
    }
    let what = format!(
        "the measured positions spread {ratio:.4}× as far as the nominal model's (small \
         geometric errors change this by well under 1 %)"
    );
    let near = |f: f64| (ratio * f).ln().abs() < 0.25f64.ln_1p();
    if let Some((unit, _)) = LENGTH_UNITS.iter().find(|(_, m)| near(*m)) {
        let name = match *unit {
            "mm" => "millimetres",
            "cm" => "centimetres",
            _ => "inches",
        };
        return Err(implausible(format!(
            "positions look like {name}: {what}; pass --length-unit {unit}"
        )));
    }
    if LENGTH_UNITS.iter().any(|(_, m)| near(1.0 / m)) {
        return Err(implausible(format!(
            "positions look converted twice (or given in kilometres): {what}; the data must be \
             in metres (drop --length-unit if the file is in metres)"
        )));
    }
    Err(implausible(format!(
        "{what}: not a small geometric error; check the units of x, y, z and of the joints, the \
         joint order and the robot"
    )))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

/// Check 3 on data in the world frame (registered when `registered`).
pub fn check_misfit<R: Robot>(
    set: &MeasurementSet<R>,
    kind: Measurement,
    registered: bool,
) -> Result<(), Error> {
    let poses: Vec<_> = set.iter().map(|s| (s, R::fk(&s.q))).collect();
    let misfit = median(
        poses
            .iter()
            .map(|(s, m)| (s.position - m.translation.vector).norm())
            .collect(),
    );
    if misfit > MAX_MEDIAN_MISFIT {
        return Err(implausible(if registered {
            format!(
                "after registration the nominal model still misses the measured positions by \
                 {misfit:.3} m (median): not a small geometric error; check the description, \
                 the joint order and signs, and the units"
            )
        } else {
            format!(
                "the nominal model misses the measured positions by {misfit:.3} m (median): if \
                 the data is in a tracker's frame, pass --register; otherwise check the \
                 description, the joint order and the units"
            )
        }));
    }
    if kind != Measurement::Pose {
        return Ok(());
    }
    let angle = |q: Quaternion<f64>, m: &UnitQuaternion<f64>| {
        UnitQuaternion::from_quaternion(q).angle_to(m)
    };
    let measured: Vec<_> = poses
        .iter()
        .filter_map(|(s, m)| s.orientation.map(|q| (q, m.rotation)))
        .collect();
    let misfit = median(measured.iter().map(|(q, m)| angle(*q, m)).collect());
    if misfit <= MAX_MEDIAN_ANGLE {
        return Ok(());
    }
    // Written x, y, z, w under the names w, x, y, z: the stored (w, x, y, z) is (x, y, z, w).
    let swapped = median(
        measured
            .iter()
            .map(|(q, m)| angle(Quaternion::new(q.k, q.w, q.i, q.j), m))
            .collect(),
    );
    let hint = if swapped <= MAX_MEDIAN_ANGLE {
        format!(
            "the quaternions look written in x, y, z, w order (read that way, the median misfit \
             is {swapped:.4} rad): name the columns in the file's order"
        )
    } else {
        "check the quaternion order (qw, qx, qy, qz), the tool frame and the description".into()
    };
    Err(implausible(format!(
        "the nominal model misses the measured orientations by {misfit:.3} rad (median): not a \
         small geometric error; {hint}"
    )))
}

/// Checks 1 and 2 (before any registration).
pub fn check_before_registration<R: Robot>(
    set: &MeasurementSet<R>,
    lines: &[u64],
) -> Result<(), Error> {
    check_joints(set, lines)?;
    check_scale(set)
}
