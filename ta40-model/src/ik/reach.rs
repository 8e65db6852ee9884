//! The arm's reach, the length the IK tolerances are relative to.

use crate::{FixedVector, Robot};
use ta40_core::SplitMix64;

/// The reach of `R` (m): the largest distance of the tool point from the origin of DH frame 0
/// (`R::base()`) over the 64 configurations the model compiler samples (the same seeds as its
/// FK check, so it equals the generated `IK_REACH`), never below 1e-9·the largest DH length.
/// It measures the arm, not its table: nearly parallel axes with kilometre DH offsets that
/// cancel in the chain give the reach of the arm they describe.
pub fn reach<R: Robot>() -> f64 {
    let o0 = R::base().translation.vector;
    let mut r = 0.0f64;
    for k in 0..64u64 {
        let mut s = SplitMix64::new(k.wrapping_mul(0x2545_f491_4f6c_dd1d) ^ 0x5851_f42d_4c95_7f2d);
        let mut q = R::Joints::zeros();
        for (v, j) in q.as_mut().iter_mut().zip(R::joints()) {
            *v = s.uniform(j.kind.sample_range(j.limits));
        }
        r = r.max((R::fk(&q).translation.vector - o0).norm());
    }
    let l = R::dh()
        .iter()
        .map(|row| row.a.abs().max(row.d.abs()))
        .fold(0.0f64, f64::max);
    let floor = 1e-9 * l;
    if r.is_finite() && r > floor {
        r
    } else {
        floor.max(f64::MIN_POSITIVE)
    }
}
