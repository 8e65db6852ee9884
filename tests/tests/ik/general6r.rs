//! Cross-checks of the complete general-6R solver (`ik::general6r`): the interpolated
//! structure of the 14 Raghavan–Roth equations (step 2 of the method), a second general arm
//! (the synthetic random DH table tests/ik_general_random.dh.yaml, against the YAML oracle),
//! the solver's refusal of arms it does not fit, and the algebraic solution set containing
//! every distinct solution the 64-start multi-start finds.

use super::general::run;
use super::*;
use ta40_model::ik::general6r::{General6r, Unsupported};
use ta40_model::ik::{solve_all, IkFamily};
use ta40_tests::models::SkewTilted;
use ta40_tests::oracle::{yaml::YamlDh, Oracle};

fn random_arm_oracle() -> Oracle {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/ik_general_random.dh.yaml");
    Oracle::Yaml(Box::new(YamlDh::from_file(&file).expect("reads")))
}

/// Step 2's assumption: both sides' interpolants reproduce the functions at random off-grid
/// angles (a wrong span — a missing sin² term, say — gives errors of order 1).
fn structure<R: Robot<Joints = [f64; 6]>>(seed: u64) -> f64 {
    let g = General6r::new::<R>().expect("6R");
    let mut rng = Rng::new(seed);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = random_q::<R>(&mut rng);
        let th: [f64; 5] = std::array::from_fn(|_| rng.range(-7.0, 7.0));
        worst = worst.max(g.interpolation_error(&R::fk(&q), &th));
    }
    println!(
        "{}: worst relative interpolation error {worst:.1e}",
        R::NAME
    );
    worst
}

#[test]
fn general6r_structure_holds() {
    assert!(structure::<SkewTilted>(5) < 1e-13);
    assert!(structure::<GeneralRandom>(6) < 1e-13);
}

#[test]
fn general6r_synthetic_random_arm() {
    const { assert!(GeneralRandom::HAS_ANALYTIC_IK) };
    assert!(matches!(GeneralRandom::IK_FAMILY, IkFamily::General));
    let o = random_arm_oracle();
    let f = run::<GeneralRandom>("(synthetic, elimination)", &o, 50, 62, |x| {
        GeneralRandom::ik_analytic(x, None).expect("generated")
    });
    assert!(f.share >= 0.98 && f.mean > 2.0, "{} {}", f.share, f.mean);
}

#[test]
#[ignore = "10,000 configurations: run in release"]
fn general6r_synthetic_10k() {
    let o = random_arm_oracle();
    let f = run::<GeneralRandom>("(synthetic, elimination)", &o, 10_000, 62, |x| {
        GeneralRandom::ik_analytic(x, None).expect("generated")
    });
    assert!(f.share >= 0.999, "{}", f.share);
}

/// Bad input: an arm the method does not fit is refused with a reason, a non-finite or
/// unreachable target gives no solution, and the seed orders the solutions.
#[test]
fn general6r_bad_input_and_seed() {
    assert_eq!(
        General6r::new::<Stanford>().unwrap_err(),
        Unsupported::NotRevolute
    );
    let g = General6r::new::<SkewTilted>().expect("6R");
    let mut far = SkewTilted::fk(&[0.1; 6]);
    far.translation.vector *= 100.0;
    assert!(g.solve(&far, None).is_empty());
    let mut nan = far;
    nan.translation.vector.x = f64::NAN;
    assert!(g.solve(&nan, None).is_empty());
    let q = [0.3, -0.4, 0.5, 0.2, -0.7, 1.1];
    let s = g.solve(&SkewTilted::fk(&q), Some(&q));
    assert!(
        joint_dist::<SkewTilted>(&s[0], &q) < 1e-9,
        "{:?}",
        s.as_slice()
    );
}

/// Every distinct solution of the 64-start multi-start is among the algebraic ones.
fn superset(count: usize) {
    let g = General6r::new::<SkewTilted>().expect("6R");
    let opts = IkOptions::default();
    let mut rng = Rng::new(63);
    let (mut numeric, mut algebraic) = (0, 0);
    for k in 0..count {
        let q = random_q::<SkewTilted>(&mut rng);
        let x = SkewTilted::fk(&q);
        let a = g.solve(&x, None);
        let m = solve_all::<SkewTilted>(&x, &opts, 64, None);
        numeric += m.len();
        algebraic += a.len();
        for s in m.iter() {
            assert!(
                a.iter().any(|t| joint_dist::<SkewTilted>(s, t) < 1e-7),
                "#{k}: multi-start solution {s:?} not among the {} algebraic ones",
                a.len()
            );
        }
    }
    println!("superset over {count} poses: {numeric} multi-start solutions, {algebraic} algebraic");
}

#[test]
fn general6r_contains_the_multi_start_solutions() {
    // Debug build: the multi-start costs ~0.1 s per call; general6r_superset_300 in release.
    superset(30);
}

#[test]
#[ignore = "300 poses with the 64-start multi-start: run in release"]
fn general6r_superset_300() {
    superset(300);
}
