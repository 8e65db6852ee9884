//! The direction of a continuum of IK solutions at a singular configuration.
//!
//! Where the target leaves joints free (the wrist's axes 4 and 6 aligned, the wrist centre on
//! axis 1, axis 6 parallel to a UR arm's axes 2–4), the analytic solvers return one
//! representative and flag it ([`super::Solutions::free_joints`]). The whole continuum passes
//! through that representative along the null space of the geometric Jacobian: `J·ṫ = 0` for
//! its tangent `ṫ`. The tangent is the right singular vector of the smallest singular value of
//! `J` with the position rows divided by the arm's characteristic length (so that metres and
//! radians weigh alike).

use super::geometric_jacobian;
use crate::{FixedVector, Robot};
use nalgebra::DMatrix;

/// Singular value (relative to the largest) below which a Jacobian has a null direction.
pub const NULL_RELATIVE: f64 = 1e-7;

/// The unit tangent of the continuum of solutions through `q` (the Jacobian's null direction,
/// its largest component positive), or `None` when `q` is not singular (every singular value of
/// the scaled Jacobian above [`NULL_RELATIVE`] times the largest) or the arm has more joints
/// than pose coordinates (a redundant arm always has a null space; this is for 6-DOF arms).
///
/// At an aligned wrist this is `(0, 0, 0, 1, 0, ∓1)/√2` — moving θ4 and θ6 against each other
/// keeps the tool where it is, exactly; elsewhere the continuum is curved and the tangent is its
/// first-order direction (re-solve with a seed moved along it for another representative).
pub fn continuum_tangent<R: Robot>(q: &R::Joints) -> Option<R::Joints> {
    let n = R::DOF;
    if n > 6 {
        return None;
    }
    let length = R::dh()
        .iter()
        .map(|r| r.a.abs().max(r.d.abs()))
        .fold(0.0, f64::max)
        .max(1e-3);
    let (_, j) = geometric_jacobian::<R>(q);
    let m = DMatrix::from_fn(6, n, |r, c| {
        let v = j.cols[c][r];
        if r < 3 {
            v / length
        } else {
            v
        }
    });
    let svd = m.svd(false, true);
    let v_t = svd.v_t?;
    let (imin, smin) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))?;
    let smax = svd.singular_values.max();
    if smax.is_nan() || smax <= 0.0 || *smin > NULL_RELATIVE * smax {
        return None;
    }
    let row = v_t.row(imin);
    let big = row
        .iter()
        .cloned()
        .max_by(|a, b| a.abs().total_cmp(&b.abs()))?;
    let sign = big.signum();
    let mut t = R::Joints::zeros();
    for (o, v) in t.as_mut().iter_mut().zip(row.iter()) {
        *o = sign * v;
    }
    Some(t)
}
