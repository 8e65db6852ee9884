//! Cross-checks of the complete general-6R solver (`ik::general6r`): the interpolated
//! structure of the 14 Raghavan–Roth equations (step 2 of the method), a second general arm
//! (the synthetic random DH table tests/ik_general_random.dh.yaml, against the YAML oracle),
//! the solver's refusal of arms it does not fit, and the algebraic solution set containing
//! every distinct solution the 64-start multi-start finds.

use super::general::run;
use super::*;
use ta40_model::ik::general6r::{General6r, Unsupported};
use ta40_model::ik::{solve_all, AnalyticIk, IkFamily};
use ta40_tests::models::SkewTilted;
use ta40_tests::oracle::{yaml::YamlDh, Oracle};

/// The DH-YAML oracle of `tests/FILE` (the synthetic arms).
pub(super) fn yaml_oracle(file: &str) -> Oracle {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests")
        .join(file);
    Oracle::Yaml(Box::new(YamlDh::from_file(&path).expect("reads")))
}

fn random_arm_oracle() -> Oracle {
    yaml_oracle("ik_general_random.dh.yaml")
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

/// Every distinct solution of the 64-start multi-start is among the generated ones (the share
/// of the original configuration alone would not see a lost branch).
pub(super) fn superset<R: Robot<Joints = [f64; 6]> + AnalyticIk>(
    count: usize,
    seed: u64,
) -> (usize, usize) {
    let opts = IkOptions::default();
    let mut rng = Rng::new(seed);
    let (mut numeric, mut algebraic) = (0, 0);
    for k in 0..count {
        let x = R::fk(&random_q::<R>(&mut rng));
        let a = R::ik_analytic(&x, None).expect("generated");
        let m = solve_all::<R>(&x, &opts, 64, None);
        numeric += m.len();
        algebraic += a.len();
        for s in m.iter() {
            assert!(
                a.iter().any(|t| joint_dist::<R>(s, t) < 1e-7),
                "{} #{k}: multi-start solution {s:?} not among the {} generated ones",
                R::NAME,
                a.len()
            );
        }
    }
    println!(
        "{}: superset over {count} poses: {numeric} multi-start solutions, {algebraic} generated",
        R::NAME
    );
    (numeric, algebraic)
}

/// The generated solver of `SkewTilted` is the elimination ([`General6r::new`]).
fn superset_skew(count: usize) {
    let (n, a) = superset::<SkewTilted>(count, 63);
    assert!(n > 0 && a >= n);
}

#[test]
fn general6r_contains_the_multi_start_solutions() {
    // Debug build: the multi-start costs ~0.1 s per call; general6r_superset_300 in release.
    superset_skew(30);
}

#[test]
#[ignore = "300 poses with the 64-start multi-start: run in release"]
fn general6r_superset_300() {
    superset_skew(300);
}
