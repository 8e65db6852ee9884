//! Plausibility of a data set against the nominal model, before any identification: data in
//! the wrong units or frame fits "converged" to nonsense (link errors of hundreds of metres), so
//! such data is an error that says what is likely wrong and how to fix it.
//!
//! Checks, in order:
//! 1. **joint values** ([`check_joints`]): when at least [`FAR_ROWS_FRACTION`] of the rows have a
//!    revolute joint more than [`FAR_BEYOND_LIMITS`] rad outside its limits (or beyond ±2π for a
//!    joint without limits), the joints look like degrees if converting them puts nearly every
//!    row inside (`--angle-unit deg`), otherwise they are wrong in another way. Fewer such rows
//!    are left to the robust identification, which flags them as outliers. A set of at least
//!    [`MIN_ROWS_FOR_SPAN`] rows whose revolute joints all stay within ±2π° (0.11 rad) is an
//!    error too (radians read as degrees, or no motion to calibrate from).
//! 2. **length scale** ([`check_scale`], frame-independent, so before a registration): the
//!    spread of the measured positions about their centroid against that of the nominal model's.
//!    Small geometric errors change it by well under 1 %; a ratio near 1000, 100 or 39.4 means
//!    millimetres, centimetres or inches (`--length-unit mm|cm|in`), near 0.001 a conversion
//!    applied twice; any other ratio beyond [`MAX_SPREAD_RATIO`] is an error too.
//! 3. **misfit** ([`check_misfit`], after the registration when one is asked for): the median
//!    position misfit of the nominal model above [`MAX_MEDIAN_MISFIT`] (a tracker frame without
//!    `--register`, or the wrong description), the median orientation misfit above
//!    [`MAX_MEDIAN_ANGLE`] (e.g. quaternions written x, y, z, w under w, x, y, z names); the
//!    medians are taken over at most [`MISFIT_SAMPLE`] poses (every k-th of a larger set).
//!
//! The medians make one corrupted row (the robust fit's business) no reason to refuse a set.

use crate::error::{Fix, Setting};
use crate::io::data::{Sample, Samples};
use crate::Error;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use ta40_model::{JointKind, Measurement, Robot};

/// A revolute joint this far outside its limits (rad) is "far" outside.
pub const FAR_BEYOND_LIMITS: f64 = 0.5;
/// Rows with a joint far outside its limits, as a fraction of all rows, that make the set
/// implausible (fewer are outliers for the robust fit).
pub const FAR_ROWS_FRACTION: f64 = 0.1;
/// Sets with at least this many rows must move some revolute joint by more than 2π/180 rad.
pub const MIN_ROWS_FOR_SPAN: usize = 10;
/// Largest accepted ratio of measured to nominal position spread (or its inverse).
pub const MAX_SPREAD_RATIO: f64 = 1.2;
/// Largest accepted median position misfit of the nominal model (m).
pub const MAX_MEDIAN_MISFIT: f64 = 0.05;
/// Largest accepted median orientation misfit of the nominal model (rad, ≈ 5.7°).
pub const MAX_MEDIAN_ANGLE: f64 = 0.1;

/// The misfit medians use at most this many poses (every k-th of a larger set).
pub const MISFIT_SAMPLE: usize = 100_000;

/// A refit with the tool point free ([`crate::tool_offset`]) explains a misfit when its median
/// is below this fraction of the nominal one (and of [`MAX_MEDIAN_MISFIT`]).
pub const TOOL_OFFSET_EXPLAINS: f64 = 0.2;

/// Length units the data may be converted from ([`Setting::LengthUnit`]), metres per unit.
pub const LENGTH_UNITS: [(&str, f64); 3] = [("mm", 1e-3), ("cm", 1e-2), ("in", 0.0254)];

fn implausible(message: String) -> Error {
    Error::Implausible { message, fix: None }
}

/// Implausible data with the setting that would fix it.
fn fixable(message: String, setting: Setting, value: Option<&'static str>) -> Error {
    Error::Implausible {
        message,
        fix: Some(Fix { setting, value }),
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

/// The whole turns `k_j` that bring every revolute joint of `q` that is far outside its limits
/// back within them (`q_j − 2π·k_j`; 0 for the others), if they do and one is not 0. Data off by
/// whole turns has the same `k` on every row; degrees read as radians do not.
fn whole_turns_off<R: Robot>(q: &[f64]) -> Option<Vec<i64>> {
    let tau = std::f64::consts::TAU;
    let mut k = vec![0i64; q.len()];
    for (i, (j, &v)) in R::joints().iter().zip(q).enumerate() {
        if j.kind != JointKind::Revolute || beyond(j.limits, v) <= FAR_BEYOND_LIMITS {
            continue;
        }
        let (lo, hi) = j.limits?;
        let turns = ((v - 0.5 * (lo + hi)) / tau).round();
        if beyond(j.limits, v - tau * turns) > FAR_BEYOND_LIMITS || turns.abs() > 1e6 {
            return None;
        }
        k[i] = turns as i64;
    }
    k.iter().any(|&t| t != 0).then_some(k)
}

/// Check 1 (see the module documentation). `lines`: the CSV line of each sample when the
/// source does not give it (may be empty).
pub fn check_joints<R: Robot>(set: &dyn Samples<R>, lines: &[u64]) -> Result<(), Error> {
    let n = set.len();
    let (mut far_rows, mut first, mut as_degrees, mut largest) = (0usize, None, 0usize, 0.0f64);
    let (mut as_turns, mut first_q, mut all_same) = (0usize, None::<R::Joints>, true);
    let mut turns: Option<Vec<i64>> = None;
    set.for_each(&mut |i, line, s| {
        match &first_q {
            None => first_q = Some(s.q),
            Some(q) => all_same &= q.as_ref() == s.q.as_ref(),
        }
        if let Some(k) = whole_turns_off::<R>(s.q.as_ref()) {
            if turns.get_or_insert_with(|| k.clone()) == &k {
                as_turns += 1;
            }
        }
        if let Some((k, v)) = far_joint::<R>(s.q.as_ref(), 1.0) {
            far_rows += 1;
            if first.is_none() {
                first = Some((line.or_else(|| lines.get(i).copied()), i, k, v));
            }
        }
        if far_joint::<R>(s.q.as_ref(), std::f64::consts::PI / 180.0).is_none() {
            as_degrees += 1;
        }
        for (j, v) in R::joints().iter().zip(s.q.as_ref()) {
            if j.kind == JointKind::Revolute {
                largest = largest.max(v.abs());
            }
        }
        Ok(())
    })?;
    // Every revolute joint within ±2π° (0.11 rad) of zero: radians read as degrees (or no motion).
    let tiny = std::f64::consts::TAU.to_radians();
    if n >= MIN_ROWS_FOR_SPAN && largest > 0.0 && largest < tiny {
        return Err(fixable(
            format!(
                "every revolute joint value of the {n} rows is within ±{largest:.4} rad: a \
                 calibration needs configurations spread over the workspace; if the file is in \
                 radians, the angle unit is rad"
            ),
            Setting::AngleUnit,
            Some("rad"),
        ));
    }
    if n >= MIN_ROWS_FOR_SPAN && all_same {
        return Err(implausible(format!(
            "all {n} rows have the same joint values: a calibration needs configurations \
             spread over the workspace (is the joint columns' logging stuck?)"
        )));
    }
    let Some((line, i, k, v)) = first else {
        return Ok(());
    };
    if (far_rows as f64) < FAR_ROWS_FRACTION * n as f64 {
        return Ok(());
    }
    let joint = &R::joints()[k];
    let limits = joint
        .limits
        .map(|(lo, hi)| format!("limits [{lo:.3}, {hi:.3}] rad"))
        .unwrap_or_else(|| "no limits".into());
    let place = line
        .map(|l| format!("line {l}"))
        .unwrap_or_else(|| format!("sample {i}"));
    let example = format!(
        "{far_rows} of {n} rows have a revolute joint more than {FAR_BEYOND_LIMITS} rad outside \
         its limits (first: {place}: q{} = {v} rad, {limits})",
        k + 1,
    );
    if as_turns as f64 >= 0.95 * n as f64 {
        return Err(implausible(format!(
            "joint values look shifted by whole turns: {example}; less or more a multiple of \
             2π, {as_turns} of {n} rows are within the limits: give each joint's angle within \
             its limits (an encoder that counts turns?)"
        )));
    }
    if as_degrees as f64 >= 0.95 * n as f64 {
        Err(fixable(
            format!(
                "joint values look like degrees: {example}; read as degrees, {as_degrees} of {n} \
                 rows are within the limits; the angle unit is deg"
            ),
            Setting::AngleUnit,
            Some("deg"),
        ))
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
pub fn spread_ratio<R: Robot>(set: &dyn Samples<R>) -> Result<Option<f64>, Error> {
    // Two passes: the centroids, then the spreads about them (no cancellation).
    let (mut cm, mut cn, mut n) = (Vector3::zeros(), Vector3::zeros(), 0usize);
    set.for_each(&mut |_, _, s| {
        cm += s.position;
        cn += R::fk(&s.q).translation.vector;
        n += 1;
        Ok(())
    })?;
    if n < 2 {
        return Ok(None);
    }
    let (cm, cn) = (cm / n as f64, cn / n as f64);
    let (mut sm, mut sn) = (0.0, 0.0);
    set.for_each(&mut |_, _, s| {
        sm += (s.position - cm).norm_squared();
        sn += (R::fk(&s.q).translation.vector - cn).norm_squared();
        Ok(())
    })?;
    Ok((sn > 0.0 && sm.is_finite()).then(|| (sm / sn).sqrt()))
}

/// Check 2 (see the module documentation).
pub fn check_scale<R: Robot>(set: &dyn Samples<R>) -> Result<(), Error> {
    scale_check(set, true)
}

/// Checks 1 and 2 for a campaign, whose positions are of targets away from the compiled tool
/// point: the joints as in [`check_joints`] (they do not depend on the tool point), and of the
/// length scale only a ratio near a unit's factor (1000, 100, 39.4 or their inverses), which a
/// target offset of a fraction of the arm's reach cannot produce.
pub fn check_campaign_units<R: Robot>(
    set: &dyn Samples<R>,
    lines: &[u64],
    has_position: bool,
) -> Result<(), Error> {
    check_joints(set, lines)?;
    if has_position {
        scale_check(set, false)?;
    }
    Ok(())
}

/// Check 2; `strict`: any ratio beyond [`MAX_SPREAD_RATIO`] is an error, otherwise only one
/// near a unit's factor.
fn scale_check<R: Robot>(set: &dyn Samples<R>, strict: bool) -> Result<(), Error> {
    let Some(ratio) = spread_ratio(set)? else {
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
        return Err(fixable(
            format!("positions look like {name}: {what}; the length unit is {unit}"),
            Setting::LengthUnit,
            Some(unit),
        ));
    }
    if LENGTH_UNITS.iter().any(|(_, m)| near(1.0 / m)) {
        return Err(fixable(
            format!(
                "positions look converted twice (or given in kilometres): {what}; the data must \
                 be in metres (the length unit is m if the file is in metres)"
            ),
            Setting::LengthUnit,
            Some("m"),
        ));
    }
    if !strict {
        return Ok(());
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
    set: &dyn Samples<R>,
    kind: Measurement,
    registered: bool,
) -> Result<(), Error> {
    // Per pose: the position misfit, the orientation misfit as read and with x, y, z, w order,
    // for the medians — of at most MISFIT_SAMPLE poses evenly spread over the set.
    let stride = set.len().div_ceil(MISFIT_SAMPLE).max(1);
    let (mut position, mut measured, mut swapped) = (Vec::new(), Vec::new(), Vec::new());
    let (mut poses, mut points) = (Vec::new(), Vec::new());
    let angle = |q: Quaternion<f64>, m: &UnitQuaternion<f64>| {
        UnitQuaternion::from_quaternion(q).angle_to(m)
    };
    set.for_each(&mut |i, _, s: &Sample<R>| {
        if i % stride != 0 {
            return Ok(());
        }
        let m = R::fk(&s.q);
        position.push((s.position - m.translation.vector).norm());
        poses.push(m);
        points.push(s.position);
        if let Some(q) = s.orientation {
            measured.push(angle(q, &m.rotation));
            // Written x, y, z, w under the names w, x, y, z: the stored (w, x, y, z) is (x, y, z, w).
            swapped.push(angle(Quaternion::new(q.k, q.w, q.i, q.j), &m.rotation));
        }
        Ok(())
    })?;
    let misfit = median(position);
    if misfit > MAX_MEDIAN_MISFIT {
        // An unknown tool offset that explains the misfit is the likely cause: say so first.
        let offset = crate::tool_offset::fit_tool_offset(&poses, &points, registered)
            .filter(|f| f.median < TOOL_OFFSET_EXPLAINS * misfit.min(MAX_MEDIAN_MISFIT));
        if let Some(f) = offset {
            let r = f.offset;
            return Err(fixable(
                format!(
                    "the nominal model misses the measured positions by {misfit:.3} m (median), \
                     but a point at ({:.4}, {:.4}, {:.4}) m in the tool frame fits them to {:.4} m \
                     (median{}): the measured point is not the compiled tool point; the target \
                     is unknown (or give its offset)",
                    r.x,
                    r.y,
                    r.z,
                    f.median,
                    if registered {
                        ", registration refitted"
                    } else {
                        ""
                    }
                ),
                Setting::Target,
                Some("unknown"),
            ));
        }
        if registered {
            return Err(implausible(format!(
                "after registration the nominal model still misses the measured positions by \
                 {misfit:.3} m (median): not a small geometric error; check the description, \
                 the joint order and signs, and the units"
            )));
        }
        return Err(fixable(
            format!(
                "the nominal model misses the measured positions by {misfit:.3} m (median): if \
                 the data is in a tracker's frame, register it; otherwise check the \
                 description, the joint order and the units"
            ),
            Setting::Register,
            None,
        ));
    }
    if kind != Measurement::Pose {
        return Ok(());
    }
    if measured.is_empty() {
        return Ok(());
    }
    let misfit = median(measured);
    if misfit <= MAX_MEDIAN_ANGLE {
        return Ok(());
    }
    let swapped = median(swapped);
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
    set: &dyn Samples<R>,
    lines: &[u64],
) -> Result<(), Error> {
    check_joints(set, lines)?;
    check_scale(set)
}
