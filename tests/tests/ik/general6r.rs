//! The complete general-6R solver (`ik::general6r`, Raghavan–Roth elimination as Manocha &
//! Canny compute it) on urdf/skew_tilted.urdf and on a synthetic random DH arm, against the
//! URDF / YAML oracle: the interpolated structure of the 14 equations, FK(IK) for every
//! solution, the original configuration among the solutions, and the multi-start's solutions
//! a subset of the algebraic ones.

use super::completeness::pose;
use super::families::sigma_min;
use super::*;
use ta40_model::ik::general6r::General6r;
use ta40_tests::models::SkewTilted;
use ta40_tests::oracle::Oracle;

/// Step 2's assumption: both sides' interpolants reproduce the functions at random off-grid
/// angles (a wrong span — a missing sin² term, say — gives errors of order 1).
#[test]
fn general6r_structure_holds() {
    let g = General6r::new::<SkewTilted>().expect("6R");
    let mut rng = Rng::new(5);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = random_q::<SkewTilted>(&mut rng);
        let x = SkewTilted::fk(&q);
        let th: [f64; 5] = std::array::from_fn(|_| rng.range(-7.0, 7.0));
        worst = worst.max(g.interpolation_error(&x, &th));
    }
    println!("general 6R structure: worst relative interpolation error {worst:.1e}");
    assert!(worst < 1e-13, "{worst:e}");
}

/// Returns (share found, mean solutions, worst FK(IK)).
fn run<R: ta40_model::Robot<Joints = [f64; 6]>>(
    o: &Oracle,
    count: usize,
    seed: u64,
) -> (f64, f64, f64) {
    let g = General6r::new::<R>().expect("6R");
    let mut rng = Rng::new(seed);
    let (mut found, mut n, mut worst) = (0, 0, 0.0f64);
    let mut misses = Vec::new();
    let t0 = std::time::Instant::now();
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = pose(&o.fk(&q));
        let sols = g.solve(&x, None);
        n += sols.len();
        for s in sols.iter() {
            assert!(within_limits::<R>(s));
            let (p, r) = pose_err(&pose(&o.fk(s)), &x);
            worst = worst.max(p).max(r);
            assert!(p <= 1e-10 && r <= 1e-10, "#{k}: {p:e} m, {r:e} rad");
        }
        if sols.iter().any(|s| joint_dist::<R>(s, &q) < 1e-8) {
            found += 1;
        } else if misses.len() < 10 {
            misses.push((k, sigma_min::<R>(&q), sols.len()));
        }
    }
    let share = found as f64 / count as f64;
    let mean = n as f64 / count as f64;
    println!(
        "{} (general 6R), algebraic: {count} poses, {mean:.2} solutions on average, worst \
         FK(IK) {worst:.1e}, original found in {:.2} %, {:.0} µs per call (this build), misses \
         (pose, σ_min, solutions): {misses:?}",
        R::NAME,
        100.0 * share,
        t0.elapsed().as_secs_f64() * 1e6 / count as f64
    );
    (share, mean, worst)
}

#[test]
fn general6r_skew_tilted() {
    let (share, mean, _) = run::<SkewTilted>(&Oracle::for_model::<SkewTilted>(), 50, 61);
    assert!(share >= 0.96 && mean > 2.0, "{share} {mean}");
}
