//! Several IK branches of any arm numerically: the numerical solver ([`solve`]) from many
//! deterministic starts, the distinct converged configurations kept. It was the general 6R's
//! answer before the complete elimination ([`super::general6r`]), which the tests and the
//! benchmark now compare it with.
//!
//! This is a multi-start, not a search with a completeness guarantee: a branch is found when one
//! of the starts lies in its basin of attraction. The tests state the measured share of targets
//! whose original configuration is found (tests/tests/ik/general.rs).

use super::numerical::{random_q, solve, IkOptions, IkTarget};
use super::solutions::{Solutions, MAX_SOLUTIONS};
use crate::Robot;
use crate::SplitMix64;
use core::f64::consts::{PI, TAU};
use nalgebra::Isometry3;

/// Two converged configurations closer than this (max-abs, joint units; revolute angles modulo
/// 2π) are one branch.
const SAME_BRANCH: f64 = 1e-6;

/// Up to [`MAX_SOLUTIONS`] distinct exact solutions for the tool pose `target` from `seed` (if
/// any) and `starts` deterministic pseudo-random starts inside the limits (`opts.rng_seed`),
/// each run without restarts; nearest to `seed` first when one is given. Every returned
/// solution meets `opts`' tolerances (an unreachable target gives an empty list).
pub fn solve_all<R: Robot>(
    target: &Isometry3<f64>,
    opts: &IkOptions,
    starts: usize,
    seed: Option<&R::Joints>,
) -> Solutions<R::Joints> {
    let mut out = Solutions::new();
    let single = IkOptions {
        restarts: 0,
        ..*opts
    };
    let mut rng = SplitMix64::new(opts.rng_seed);
    let goal = IkTarget::Pose(*target);
    let same = |a: &R::Joints, b: &R::Joints| {
        a.as_ref()
            .iter()
            .zip(b.as_ref())
            .zip(R::joints())
            .all(|((x, y), j)| {
                let d = x - y;
                let d = if j.kind.is_periodic() {
                    (d + PI).rem_euclid(TAU) - PI
                } else {
                    d
                };
                d.abs() <= SAME_BRANCH
            })
    };
    for k in 0..starts + usize::from(seed.is_some()) {
        let q0: R::Joints = match (k, seed) {
            (0, Some(s)) => *s,
            _ => random_q(R::joints(), &mut rng),
        };
        if let Ok(s) = solve::<R>(&goal, &single, Some(&q0)) {
            if !out.iter().any(|p| same(p, &s.q)) {
                out.push(s.q);
                if out.len() == MAX_SOLUTIONS {
                    break;
                }
            }
        }
    }
    if let Some(s) = seed {
        out.sort_by_distance(s);
    }
    out
}
