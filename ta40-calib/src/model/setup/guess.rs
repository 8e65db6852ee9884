//! First guesses of target offsets nobody measured (`targets: [unknown]`, `--target unknown`),
//! from the positions themselves, before the identification refines them with the arm.
//!
//! On the nominal model a target `t` at configuration `q_i` is at `R_i·t + o_i` (`R_i, o_i`
//! the tool pose). In the world frame `Σ‖R_i·t + o_i − p_i‖²` is linear in `t`, and since
//! `R_iᵀR_i = I` its least-squares solution is the mean of `R_iᵀ(p_i − o_i)` — closed form.
//! In a tracker's frame the unknown registration `X` multiplies every point: the guess
//! alternates the two closed forms, `X` by [`fit_rigid`] on the current offsets and `t` in
//! the world frame of that `X`, from the given offsets (zero for the unknown ones) until the
//! offsets move less than 1 nm (block coordinate descent on one least-squares cost: it never
//! increases). That needs tool orientations turned about two axes at least (about one axis,
//! the offset along it is a shift of the registration), which is checked.

use crate::io::data::Samples;
use crate::model::rigid::fit_rigid;
use crate::Error;
use nalgebra::{Isometry3, Matrix3, Vector3};
use ta40_model::ErrorModel;

/// Most alternations between the registration and the offsets.
const MAX_ROUNDS: usize = 500;
/// Offsets moving less than this (m) end the alternation.
const STEP: f64 = 1e-9;

/// The offsets with every `None` replaced by its first guess from `set`'s positions
/// (tracker frame when `register`); the known ones are kept.
pub fn guess_offsets<R: ErrorModel>(
    set: &dyn Samples<R>,
    offsets: &[Option<Vector3<f64>>],
    register: bool,
) -> Result<Vec<Vector3<f64>>, Error> {
    let mut t: Vec<Vector3<f64>> = offsets.iter().map(|o| o.unwrap_or_default()).collect();
    if offsets.iter().all(Option::is_some) {
        return Ok(t);
    }
    if !set.reading().has_position() {
        return Err(Error::invalid(
            "targets",
            format!(
                "an unknown target offset is first-guessed from measured positions; {} data has \
                 none: give the target's nominal offset",
                set.reading().name()
            ),
        ));
    }
    // (target, tool pose, measured point) of every sample.
    let mut rows: Vec<(usize, Isometry3<f64>, Vector3<f64>)> = Vec::new();
    set.for_each(&mut |i, _, s| {
        let k = usize::from(s.target);
        if k >= t.len() {
            return Err(Error::invalid(
                "measurements",
                format!("sample {i}: target {} does not exist", k + 1),
            ));
        }
        rows.push((k, R::fk(&s.q), s.position));
        Ok(())
    })?;
    for (k, o) in offsets.iter().enumerate() {
        if o.is_none() && register {
            check_spread(k, rows.iter().filter(|r| r.0 == k).map(|r| &r.1))?;
        }
    }
    let mut world_from_tracker = Isometry3::identity();
    for _ in 0..MAX_ROUNDS {
        if register {
            let nominal: Vec<_> = rows
                .iter()
                .map(|(k, m, _)| (m * nalgebra::Point3::from(t[*k])).coords)
                .collect();
            let measured: Vec<_> = rows.iter().map(|r| r.2).collect();
            world_from_tracker = fit_rigid(&nominal, &measured)?.transform.inverse();
        }
        let mut moved: f64 = 0.0;
        for (k, o) in offsets.iter().enumerate() {
            if o.is_some() {
                continue;
            }
            let (mut sum, mut n) = (Vector3::zeros(), 0usize);
            for (_, m, p) in rows.iter().filter(|r| r.0 == k) {
                let world = world_from_tracker * nalgebra::Point3::from(*p);
                sum += m.rotation.inverse() * (world.coords - m.translation.vector);
                n += 1;
            }
            let new = sum / n as f64;
            moved = moved.max((new - t[k]).norm());
            t[k] = new;
        }
        if !register || moved < STEP {
            return Ok(t);
        }
    }
    Err(Error::Numerical(format!(
        "the unknown target offsets and the tracker registration did not settle in {MAX_ROUNDS} \
         rounds (the tool orientations vary too little to tell them apart); give nominal offsets"
    )))
}

/// Target `k`'s poses turn the tool about two axes at least, so that its offset differs from a
/// registration: the mean of rotations about one axis keeps that axis (a singular value of 1),
/// rotations about two or more bring every singular value of the mean below 1.
fn check_spread<'a>(
    k: usize,
    poses: impl Iterator<Item = &'a Isometry3<f64>>,
) -> Result<(), Error> {
    let (mut sum, mut n) = (Matrix3::zeros(), 0usize);
    for m in poses {
        sum += m.rotation.to_rotation_matrix().matrix();
        n += 1;
    }
    if n < 3 {
        return Err(Error::invalid(
            "targets",
            format!(
                "target {}: {n} positions; an unknown offset needs at least 3",
                k + 1
            ),
        ));
    }
    if (sum / n as f64).svd(false, false).singular_values.max() > 0.999 {
        return Err(Error::invalid(
            "targets",
            format!(
                "target {}: the tool's orientation hardly changes over its samples, so an \
                 unknown offset cannot be told from the tool's position; give its nominal \
                 offset or measure poses that turn the tool",
                k + 1
            ),
        ));
    }
    Ok(())
}
