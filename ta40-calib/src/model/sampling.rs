//! Seeded sampling shared by the simulation and the experiment planning: reproducible random
//! streams and configurations drawn within the joint ranges.
//!
//! The range of a joint without limits is ta40-core's ([`JointKind::sample_range`](ta40_model::JointKind::sample_range)), the
//! same as the model compiler's proof and the IK restarts use.

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ta40_model::{FixedVector, Robot};

/// A reproducible generator for `seed` and `stream`.
pub fn rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    r.set_stream(stream);
    r
}

/// The range a joint is drawn from: its limits, or without them
/// [`ta40_model::CONTINUOUS_REVOLUTE_RANGE`] / [`ta40_model::UNLIMITED_PRISMATIC_RANGE`]
/// ([`JointKind::sample_range`](ta40_model::JointKind::sample_range)).
pub fn joint_range(j: &ta40_model::JointSpec) -> (f64, f64) {
    j.kind.sample_range(j.limits)
}

/// A configuration drawn uniformly within the joint ranges.
pub fn random_configuration<R: Robot>(rng: &mut impl Rng) -> R::Joints {
    let mut q = R::Joints::zeros();
    for (v, j) in q.as_mut().iter_mut().zip(R::joints()) {
        let (lo, hi) = joint_range(j);
        *v = if hi > lo {
            rng.random_range(lo..=hi)
        } else {
            lo
        };
    }
    q
}
