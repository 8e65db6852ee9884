//! Seeded joint-space sampling shared by the tests and benches.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ta40_model::{FixedVector, JointKind, JointSpec, Robot};

/// Range sampled for a revolute joint without limits: two full turns, ±2π.
pub const CONTINUOUS_RANGE: (f64, f64) = (-std::f64::consts::TAU, std::f64::consts::TAU);

/// A reproducible generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// The range a joint is sampled in: its limits, or [`CONTINUOUS_RANGE`].
pub fn range(j: &JointSpec) -> (f64, f64) {
    match (j.limits, j.kind) {
        (Some(l), _) => l,
        (None, JointKind::Revolute) => CONTINUOUS_RANGE,
        (None, JointKind::Prismatic) => (-1.0, 1.0),
    }
}

/// A configuration uniformly inside the limits.
pub fn random_q<R: Robot>(rng: &mut impl rand::Rng) -> R::Joints {
    let mut q = R::Joints::zeros();
    for (qi, j) in q.as_mut().iter_mut().zip(R::joints()) {
        let (lo, hi) = range(j);
        *qi = rng.random_range(lo..=hi);
    }
    q
}

/// `n` configurations from `seed`.
pub fn random_qs<R: Robot>(seed: u64, n: usize) -> Vec<R::Joints> {
    let mut r = rng(seed);
    (0..n).map(|_| random_q::<R>(&mut r)).collect()
}
