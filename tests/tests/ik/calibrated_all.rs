//! Every solution of the calibrated arm (`CalibratedIk::solve_all`: continuation of the nominal
//! family's analytic solutions to the errored chain). Oracles independent of the solver: the
//! generated `fk_with_errors` for FK(IK), and a 64-start numerical multi-start on the errored
//! chain for the solutions themselves. Arms: UR5 (UR type), KR 16 (published geometry,
//! tests/ik_kr16.dh.yaml) and TA-40 (spherical wrists), errors σ 0.1 / 0.5 / 1 mm and mrad.
//!
//! CI (debug build): 150 configurations per arm and σ, 6 multi-start poses per arm. The
//! 10,000-configuration and 300-pose figures are the ignored tests `calibrated_all_10k` and
//! `calibrated_all_superset_300`:
//! `cargo test --release -p ta40-tests --test ik calibrated_all_ -- --ignored --nocapture`.

use super::calibrated::random_eps;
use super::*;
use ta40_model::ik::{branch_of, solve_with, Certificate};

/// Figures of one arm and σ.
struct Figures {
    share: f64,
    mean: f64,
    certified: f64,
    worst: f64,
    micros: f64,
}

/// `count` configurations of the calibrated arm (errors σ m / rad), targets from
/// `fk_with_errors`, solved without a seed: every solution checked on `fk_with_errors` (≤ 1e-10
/// m and rad) and inside the limits; the share whose original configuration is among them.
fn completeness<R: ErrorModel + AnalyticIk<Joints = [f64; 6]>>(
    count: usize,
    sigma: f64,
    seed: u64,
) -> Figures {
    let mut rng = Rng::new(seed);
    let eps = random_eps::<R>(&mut rng, sigma, sigma);
    let ik = CalibratedIk::<R>::new(&eps).expect("6 joints");
    let (mut found, mut n, mut cert, mut worst) = (0usize, 0usize, 0usize, 0.0f64);
    let mut misses = Vec::new();
    let mut elapsed = 0.0;
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let target = R::fk_with_errors(&q, &eps);
        let t0 = std::time::Instant::now();
        let sols = ik.solve_all(&target, None);
        elapsed += t0.elapsed().as_secs_f64();
        n += sols.len();
        for s in sols.iter() {
            assert!(
                within_limits::<R>(&s.q),
                "{} #{k}: {:?} outside",
                R::NAME,
                s.q
            );
            let (p, o) = pose_err(&R::fk_with_errors(&s.q, &eps), &target);
            worst = worst.max(p).max(o);
            assert!(
                p <= 1e-10 && o <= 1e-10,
                "{} #{k}: {p:e} m {o:e} rad",
                R::NAME
            );
            cert += usize::from(matches!(s.certificate, Certificate::Tracked { .. }));
        }
        if sols.iter().any(|s| joint_dist::<R>(&s.q, &q) < 1e-7) {
            found += 1;
        } else if misses.len() < 10 {
            misses.push((k, super::families::sigma_min::<R>(&q), sols.len(), q));
        }
    }
    let f = Figures {
        share: found as f64 / count as f64,
        mean: n as f64 / count as f64,
        certified: cert as f64 / n.max(1) as f64,
        worst,
        micros: 1e6 * elapsed / count as f64,
    };
    println!(
        "{} σ {sigma:e}: {found}/{count} originals found ({:.3} %), {:.2} solutions, {:.2} % certified, worst FK(IK) {:.1e}, {:.1} µs/call; misses (k, σ_min, solutions, q): {misses:?}",
        R::NAME, 100.0 * f.share, f.mean, 100.0 * f.certified, f.worst, f.micros
    );
    f
}

/// On `poses` configurations of the calibrated arm (σ = 1 mm / mrad): every distinct solution
/// (1e-6 rad) of a 64-start numerical multi-start on the errored chain, verified on
/// `fk_with_errors`, is among `solve_all`'s. Returns (multi-start solutions, missing).
fn superset<R: ErrorModel + AnalyticIk<Joints = [f64; 6]>>(
    poses: usize,
    seed: u64,
) -> (usize, usize) {
    let mut rng = Rng::new(seed);
    let eps = random_eps::<R>(&mut rng, 1e-3, 1e-3);
    let ik = CalibratedIk::<R>::new(&eps).expect("6 joints");
    let opts = IkOptions {
        position_tolerance: 1e-12,
        orientation_tolerance: 1e-12,
        restarts: 0,
        ..IkOptions::default()
    };
    let (mut total, mut missing) = (0, 0);
    for k in 0..poses {
        let q = random_q::<R>(&mut rng);
        let target = R::fk_with_errors(&q, &eps);
        let sols = ik.solve_all(&target, None);
        let mut distinct: Vec<[f64; 6]> = Vec::new();
        for _ in 0..64 {
            let start = random_q::<R>(&mut rng);
            let eval = |q: &[f64; 6]| ik.chain.fk_and_jacobian(q);
            let Ok(s) = solve_with(
                R::joints(),
                eval,
                &IkTarget::Pose(target),
                &opts,
                Some(&start),
            ) else {
                continue;
            };
            let (p, o) = pose_err(&R::fk_with_errors(&s.q, &eps), &target);
            if p <= 1e-10 && o <= 1e-10 && !distinct.iter().any(|d| joint_dist::<R>(d, &s.q) < 1e-6)
            {
                distinct.push(s.q);
            }
        }
        for d in &distinct {
            total += 1;
            if !sols.iter().any(|s| joint_dist::<R>(&s.q, d) < 1e-6) {
                missing += 1;
                println!(
                    "{} pose #{k}: multi-start solution {d:?} missing (σ_min {:.2e})",
                    R::NAME,
                    super::families::sigma_min::<R>(d)
                );
            }
        }
    }
    println!(
        "{}: {total} multi-start solutions on {poses} poses, {missing} missing",
        R::NAME
    );
    (total, missing)
}

/// The branch flags of a certified solution are those of the nominal solution it continues
/// (the nearest nominal one), wherever neither is on a flag's singular surface.
fn branches_follow_the_nominal_solver<R: ErrorModel + AnalyticIk<Joints = [f64; 6]>>(
    count: usize,
    seed: u64,
) {
    let mut rng = Rng::new(seed);
    let eps = random_eps::<R>(&mut rng, 1e-3, 1e-3);
    let ik = CalibratedIk::<R>::new(&eps).expect("6 joints");
    let reach = ik::reach::<R>();
    let mut compared = 0;
    for _ in 0..count {
        let q = random_q::<R>(&mut rng);
        let target = R::fk_with_errors(&q, &eps);
        let nominal = R::ik_starts(&target, 0.0).expect("analytic");
        for s in ik.solve_all(&target, None).iter() {
            if !matches!(s.certificate, Certificate::Tracked { .. }) {
                continue;
            }
            let Some(n) = nominal
                .iter()
                .min_by(|a, b| joint_dist::<R>(a, &s.q).total_cmp(&joint_dist::<R>(b, &s.q)))
            else {
                continue;
            };
            let b = branch_of::<R>(n, reach);
            let clear = |b: ta40_model::ik::Branch| b.shoulder != 0 && b.elbow != 0 && b.wrist != 0;
            if clear(b) && clear(s.branch) && joint_dist::<R>(n, &s.q) < 0.05 {
                assert_eq!(b, s.branch, "{}: {:?} from {n:?}", R::NAME, s.q);
                compared += 1;
            }
        }
    }
    assert!(compared > count, "{}: only {compared} compared", R::NAME);
}

#[test]
fn calibrated_all_solutions_are_exact_and_complete() {
    for (i, sigma) in [1e-4, 5e-4, 1e-3].into_iter().enumerate() {
        let s = 700 + 10 * i as u64;
        for f in [
            completeness::<Ur5>(150, sigma, s),
            completeness::<Kr16>(150, sigma, s + 1),
            completeness::<Ta40>(150, sigma, s + 2),
        ] {
            assert!(f.share >= 0.99, "found {:.2} %", 100.0 * f.share);
            assert!(f.worst <= 1e-10 && f.mean >= 1.0 && f.certified > 0.5);
        }
    }
}

#[test]
fn calibrated_all_contains_every_multistart_solution() {
    for (total, missing) in [
        superset::<Ur5>(6, 731),
        superset::<Kr16>(6, 732),
        superset::<Ta40>(6, 733),
    ] {
        assert!(total > 0 && missing == 0, "{missing} of {total} missing");
    }
}

#[test]
fn calibrated_branches_follow_the_nominal_solver() {
    branches_follow_the_nominal_solver::<Ur5>(40, 741);
    branches_follow_the_nominal_solver::<Kr16>(40, 742);
    branches_follow_the_nominal_solver::<Ta40>(40, 743);
}

#[test]
#[ignore = "release figures: 10,000 configurations per arm and σ"]
fn calibrated_all_10k() {
    for (i, sigma) in [1e-4, 5e-4, 1e-3].into_iter().enumerate() {
        let s = 800 + 10 * i as u64;
        for f in [
            completeness::<Ur5>(10_000, sigma, s),
            completeness::<Kr16>(10_000, sigma, s + 1),
            completeness::<Ta40>(10_000, sigma, s + 2),
        ] {
            assert!(f.share >= 0.9999, "found {:.3} %", 100.0 * f.share);
        }
    }
}

#[test]
#[ignore = "release figures: 300 poses per arm, 64 starts each"]
fn calibrated_all_superset_300() {
    for (total, missing) in [
        superset::<Ur5>(300, 831),
        superset::<Kr16>(300, 832),
        superset::<Ta40>(300, 833),
    ] {
        assert!(missing == 0, "{missing} of {total} missing");
    }
}
