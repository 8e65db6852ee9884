//! The general 6R (urdf/skew_tilted.urdf: no intersecting or parallel consecutive axes) through
//! its generated analytic IK — the complete Raghavan–Roth / Manocha–Canny elimination of
//! `ik::general6r` — and, for comparison, the numerical multi-start `ik::solve_all` that was
//! its answer before: every returned solution reproduces the target through the URDF oracle to
//! 1e-10, and the share of targets whose original configuration is among the solutions is
//! measured (no seed: the solver must find it on its own).

use super::completeness::pose;
use super::families::sigma_min;
use super::*;
use ta40_model::ik::{solve_all, IkFamily};
use ta40_tests::models::SkewTilted;
use ta40_tests::oracle::Oracle;

/// Starts per multi-start call.
const STARTS: usize = 64;

/// Share found, mean number of solutions, worst FK(IK) (m or rad).
pub(super) struct Figures {
    pub share: f64,
    pub mean: f64,
    pub worst: f64,
}

/// `count` random configurations of `R` inside the limits, targets from `o`, solved by `ik`
/// without a seed; checks every solution through `o` (see the module) and prints the figures
/// and the misses (pose, σ_min at the original configuration, solutions returned).
pub(super) fn run<R: Robot<Joints = [f64; 6]>>(
    what: &str,
    o: &Oracle,
    count: usize,
    seed: u64,
    ik: impl Fn(&Isometry3<f64>) -> ta40_model::ik::Solutions<[f64; 6]>,
) -> Figures {
    let mut rng = Rng::new(seed);
    let (mut found, mut n, mut worst) = (0, 0, 0.0f64);
    let mut misses = Vec::new();
    let t0 = std::time::Instant::now();
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = pose(&o.fk(&q));
        let sols = ik(&x);
        n += sols.len();
        for s in sols.iter() {
            assert!(within_limits::<R>(s), "#{k}: {s:?} outside the limits");
            let (p, r) = pose_err(&pose(&o.fk(s)), &x);
            worst = worst.max(p).max(r);
            assert!(p <= 1e-10 && r <= 1e-10, "#{k}: {p:e} m, {r:e} rad");
        }
        if sols.iter().any(|s| joint_dist::<R>(s, &q) < 1e-8) {
            found += 1;
        } else if misses.len() < 20 {
            misses.push((k, sigma_min::<R>(&q), sols.len()));
        }
    }
    let f = Figures {
        share: found as f64 / count as f64,
        mean: n as f64 / count as f64,
        worst,
    };
    println!(
        "{} {what}: {count} poses, {:.2} solutions on average, worst FK(IK) {worst:.1e}, \
         original found in {:.2} %, {:.0} µs per call (this build), misses (pose, σ_min, \
         solutions): {misses:?}",
        R::NAME,
        f.mean,
        100.0 * f.share,
        t0.elapsed().as_secs_f64() * 1e6 / count as f64
    );
    f
}

fn algebraic(count: usize, seed: u64) -> Figures {
    const { assert!(SkewTilted::HAS_ANALYTIC_IK) };
    assert!(matches!(SkewTilted::IK_FAMILY, IkFamily::General));
    let o = Oracle::for_model::<SkewTilted>();
    run::<SkewTilted>("(general 6R, elimination)", &o, count, seed, |x| {
        SkewTilted::ik_analytic(x, None).expect("generated")
    })
}

fn multistart(count: usize, seed: u64) -> Figures {
    let o = Oracle::for_model::<SkewTilted>();
    let opts = IkOptions::default();
    run::<SkewTilted>("(general 6R, 64-start multi-start)", &o, count, seed, |x| {
        solve_all::<SkewTilted>(x, &opts, STARTS, None)
    })
}

#[test]
fn general_6r_is_solved_completely() {
    // 50 poses in the debug build (~20 ms per call unoptimised).
    let f = algebraic(50, 61);
    // Measured at 10,000 (general_10k, release): see docs/ik.md. All 50 here are found; a
    // regression that loses branches or the original configuration fails.
    assert!(f.share >= 0.98 && f.mean > 2.0, "{} {}", f.share, f.mean);
}

#[test]
fn general_6r_gets_several_branches_from_the_multi_start() {
    // 25 poses (a debug build runs ta40-model unoptimised: ~0.1 s per call).
    let f = multistart(25, 61);
    // Measured at 10,000 (multistart_10k, release): 97.3 % found, 2.83 solutions on average,
    // about 6 ms per call. A loose floor here so that a regression to one branch fails.
    assert!(f.mean > 1.5 && f.share > 0.5, "{} {}", f.share, f.mean);
}

#[test]
#[ignore = "10,000 configurations: run in release"]
fn general_10k() {
    let f = algebraic(10_000, 61);
    assert!(
        f.share >= 0.999 && f.worst <= 1e-10,
        "{} {}",
        f.share,
        f.worst
    );
}

#[test]
#[ignore = "10,000 configurations, ~6 ms each: run in release"]
fn multistart_10k() {
    multistart(10_000, 61);
}
