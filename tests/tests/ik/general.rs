//! The general 6R (urdf/skew_tilted.urdf: no intersecting or parallel consecutive axes, no
//! analytic solver) through `ik::solve_all`, the numerical multi-start that returns several
//! branches: every returned solution reproduces the target through the URDF oracle to 1e-10,
//! and the share of targets whose original configuration is among the solutions is measured
//! (a multi-start gives no completeness guarantee; the figure is the test's output).

use super::completeness::pose;
use super::families::sigma_min;
use super::*;
use ta40_model::ik::solve_all;
use ta40_tests::models::SkewTilted;
use ta40_tests::oracle::Oracle;

/// Starts per call.
const STARTS: usize = 64;

/// Returns (share found, mean solutions).
fn general(count: usize, seed: u64) -> (f64, f64) {
    const { assert!(!SkewTilted::HAS_ANALYTIC_IK) };
    let o = Oracle::for_model::<SkewTilted>();
    let mut rng = Rng::new(seed);
    let opts = IkOptions::default();
    let (mut found, mut n, mut worst) = (0, 0, 0.0f64);
    let mut misses = Vec::new();
    let t0 = std::time::Instant::now();
    for k in 0..count {
        let q = random_q::<SkewTilted>(&mut rng);
        let x = pose(&o.fk(&q));
        // No seed: the original configuration must be found from the random starts alone.
        let sols = solve_all::<SkewTilted>(&x, &opts, STARTS, None);
        n += sols.len();
        for s in sols.iter() {
            assert!(within_limits::<SkewTilted>(s));
            let (p, r) = pose_err(&pose(&o.fk(s)), &x);
            worst = worst.max(p).max(r);
            assert!(p <= 1e-10 && r <= 1e-10, "#{k}: {p:e} m, {r:e} rad");
        }
        if sols.iter().any(|s| joint_dist::<SkewTilted>(s, &q) < 1e-8) {
            found += 1;
        } else if misses.len() < 10 {
            misses.push((k, sigma_min::<SkewTilted>(&q), sols.len()));
        }
    }
    let share = found as f64 / count as f64;
    let mean = n as f64 / count as f64;
    println!(
        "skew_tilted (general 6R), multi-start ({STARTS} starts): {count} poses, {mean:.2} solutions \
         on average, worst FK(IK) {worst:.1e}, original found in {:.2} %, {:.0} µs per call \
         (this build), first misses (pose, σ_min, solutions): {misses:?}",
        100.0 * share,
        t0.elapsed().as_secs_f64() * 1e6 / count as f64
    );
    (share, mean)
}

#[test]
fn general_6r_gets_several_branches_from_the_multi_start() {
    // 25 poses (a debug build runs ta40-model unoptimised: ~0.1 s per call).
    let (share, mean) = general(25, 61);
    // Measured at 10,000 (general_10k, release): 97.3 % found, 2.83 solutions on average, about
    // 6 ms per call. A loose floor here so that a regression to one branch fails.
    assert!(mean > 1.5 && share > 0.5, "{share} {mean}");
}

#[test]
#[ignore = "10,000 configurations: run in release"]
fn general_10k() {
    general(10_000, 61);
}
