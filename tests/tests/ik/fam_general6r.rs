//! The special IK families without a dedicated solver — `ThreeParallel` not of the UR type,
//! `TwoParallel` and `TwoIntersecting` with no intersecting pair 4, 5 or 2, 3 (so the 1D search
//! does not apply) — solved by the general-6R elimination (`ik::general6r`), on the arm's chain
//! or on the chain read backwards (`General6r::reversed`, `q′_k = −q_{7−k}`), as the model
//! compiler decides (`ta40-codegen`'s `ik::general6r::special`). Synthetic arms, one special
//! arrangement each (tests/ik_fam_*.dh.yaml), checked against the DH-YAML oracle: every
//! solution within 1e-10 of the target and within the limits, the original configuration among
//! the solutions. Axes 1, 2, 3 parallel degenerate the elimination both ways and stay on
//! numerical IK.

use super::general::{run, Figures};
use super::general6r::{superset, yaml_oracle};
use super::*;
use ta40_model::ik::general6r::General6r;
use ta40_model::ik::{AnalyticIk, IkFamily};

#[test]
fn special_families_are_classified_and_generated() {
    const {
        assert!(matches!(FamPar12::IK_FAMILY, IkFamily::TwoParallel) && FamPar12::HAS_ANALYTIC_IK);
        assert!(matches!(FamPar23::IK_FAMILY, IkFamily::TwoParallel) && FamPar23::HAS_ANALYTIC_IK);
        assert!(matches!(FamPar34::IK_FAMILY, IkFamily::TwoParallel) && FamPar34::HAS_ANALYTIC_IK);
        assert!(matches!(FamPar45::IK_FAMILY, IkFamily::TwoParallel) && FamPar45::HAS_ANALYTIC_IK);
        assert!(
            matches!(FamMeet12::IK_FAMILY, IkFamily::TwoIntersecting) && FamMeet12::HAS_ANALYTIC_IK
        );
        assert!(
            matches!(FamMeet34::IK_FAMILY, IkFamily::TwoIntersecting) && FamMeet34::HAS_ANALYTIC_IK
        );
        assert!(
            matches!(FamMeet56::IK_FAMILY, IkFamily::TwoIntersecting) && FamMeet56::HAS_ANALYTIC_IK
        );
        assert!(
            matches!(FamPar234::IK_FAMILY, IkFamily::ThreeParallel) && FamPar234::HAS_ANALYTIC_IK
        );
        assert!(
            matches!(FamPar345::IK_FAMILY, IkFamily::ThreeParallel) && FamPar345::HAS_ANALYTIC_IK
        );
        // Axes 1, 2, 3 parallel: the elimination degenerates both ways (below).
        assert!(
            matches!(FamPar123::IK_FAMILY, IkFamily::ThreeParallel) && !FamPar123::HAS_ANALYTIC_IK
        );
    };
    assert!(FamPar12::IK_FAMILY_REASON.contains("axes 1 and 2 are parallel"));
    assert!(FamMeet56::IK_FAMILY_REASON.contains("axes 5 and 6 intersect"));
    assert!(FamPar123::IK_FAMILY_REASON.contains("axes 1, 2, 3 are parallel"));
    assert!(FamPar123::ik_analytic(&FamPar123::fk(&[0.1; 6]), None).is_none());
}

/// The generated solver of `R` over `count` random configurations (seed 71).
fn generated<R: Robot<Joints = [f64; 6]> + AnalyticIk>(file: &str, count: usize) -> Figures {
    let o = yaml_oracle(file);
    run::<R>("(special family, elimination)", &o, count, 71, |x| {
        R::ik_analytic(x, None).expect("generated")
    })
}

/// All nine generated arms: (figures, name).
fn all(count: usize) -> Vec<(Figures, &'static str)> {
    vec![
        (generated::<FamPar12>("ik_fam_par12.dh.yaml", count), "1∥2"),
        (generated::<FamPar23>("ik_fam_par23.dh.yaml", count), "2∥3"),
        (generated::<FamPar34>("ik_fam_par34.dh.yaml", count), "3∥4"),
        (generated::<FamPar45>("ik_fam_par45.dh.yaml", count), "4∥5"),
        (
            generated::<FamMeet12>("ik_fam_meet12.dh.yaml", count),
            "1,2 meet",
        ),
        (
            generated::<FamMeet34>("ik_fam_meet34.dh.yaml", count),
            "3,4 meet",
        ),
        (
            generated::<FamMeet56>("ik_fam_meet56.dh.yaml", count),
            "5,6 meet",
        ),
        (
            generated::<FamPar234>("ik_fam_par234.dh.yaml", count),
            "2∥3∥4",
        ),
        (
            generated::<FamPar345>("ik_fam_par345.dh.yaml", count),
            "3∥4∥5",
        ),
    ]
}

#[test]
fn special_families_are_solved_completely() {
    // 25 poses per arm in the debug build (~20 ms per call unoptimised); 10,000 in
    // special_families_10k (release). A solver that loses the original configuration more
    // than once, or loses branches, fails.
    for (f, name) in all(25) {
        assert!(
            f.share >= 0.96 && f.mean >= 2.0,
            "{name}: {} {}",
            f.share,
            f.mean
        );
    }
}

#[test]
#[ignore = "10,000 configurations per arm: run in release"]
fn special_families_10k() {
    for (f, name) in all(10_000) {
        assert!(
            f.share >= 0.999 && f.worst <= 1e-10,
            "{name}: {} {}",
            f.share,
            f.worst
        );
    }
}

/// The measurement behind the direction the compiler picks and behind the refusal of axes
/// 1, 2, 3 parallel: the elimination on the arm's own chain finds nothing when axes 1, 2 are
/// special (`Q` rank deficient), on the chain read backwards nothing when axes 5, 6 are; with
/// axes 1, 2, 3 parallel both directions find nothing (backwards they are axes 4′, 5′, 6′, and
/// `det Σ` vanishes identically). A change of the solver that mends one of these fails here —
/// then the compiler's choice (ta40-codegen ik/general6r.rs `special`) should follow.
#[test]
fn special_families_degenerate_directions() {
    fn found<R: Robot<Joints = [f64; 6]>>(reversed: bool) -> usize {
        let g = if reversed {
            General6r::reversed::<R>()
        } else {
            General6r::new::<R>()
        }
        .expect("6R");
        let mut rng = Rng::new(72);
        (0..10)
            .map(|_| g.solve(&R::fk(&random_q::<R>(&mut rng)), None).len())
            .sum()
    }
    assert_eq!(found::<FamPar12>(false), 0);
    assert_eq!(found::<FamMeet12>(false), 0);
    assert_eq!(found::<FamMeet56>(true), 0);
    assert_eq!(found::<FamPar123>(false), 0);
    assert_eq!(found::<FamPar123>(true), 0);
    // And the directions used do find them.
    assert!(found::<FamPar12>(true) >= 20);
    assert!(found::<FamMeet56>(false) >= 20);
}

fn superset_all(count: usize) {
    let r = [
        superset::<FamPar12>(count, 73),
        superset::<FamPar23>(count, 73),
        superset::<FamPar34>(count, 73),
        superset::<FamPar45>(count, 73),
        superset::<FamMeet12>(count, 73),
        superset::<FamMeet34>(count, 73),
        superset::<FamMeet56>(count, 73),
        superset::<FamPar234>(count, 73),
        superset::<FamPar345>(count, 73),
    ];
    assert!(r.iter().all(|&(n, a)| n > 0 && a >= n));
}

#[test]
fn special_families_contain_the_multi_start_solutions() {
    // Debug build: the multi-start costs ~0.1 s per call; 200 poses per arm in release below.
    superset_all(3);
}

#[test]
#[ignore = "200 poses per arm with the 64-start multi-start: run in release"]
fn special_families_superset_200() {
    superset_all(200);
}

fn both<R: Robot<Joints = [f64; 6]> + AnalyticIk>(file: &str, count: usize) {
    println!(
        "{}: {:?}, analytic {}",
        R::NAME,
        R::IK_FAMILY,
        R::HAS_ANALYTIC_IK
    );
    let o = yaml_oracle(file);
    let g = General6r::new::<R>().expect("6R");
    run::<R>("(elimination, forward)", &o, count, 71, |x| {
        g.solve(x, None)
    });
    let g = General6r::reversed::<R>().expect("6R");
    run::<R>("(elimination, reversed)", &o, count, 71, |x| {
        g.solve(x, None)
    });
}

#[test]
#[ignore = "both directions on every arm, FAM_COUNT configurations (default 300): release"]
fn special_families_both_directions() {
    let n: usize = std::env::var("FAM_COUNT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300);
    both::<FamPar12>("ik_fam_par12.dh.yaml", n);
    both::<FamPar23>("ik_fam_par23.dh.yaml", n);
    both::<FamPar34>("ik_fam_par34.dh.yaml", n);
    both::<FamPar45>("ik_fam_par45.dh.yaml", n);
    both::<FamMeet12>("ik_fam_meet12.dh.yaml", n);
    both::<FamMeet34>("ik_fam_meet34.dh.yaml", n);
    both::<FamMeet56>("ik_fam_meet56.dh.yaml", n);
    both::<FamPar123>("ik_fam_par123.dh.yaml", n);
    both::<FamPar234>("ik_fam_par234.dh.yaml", n);
    both::<FamPar345>("ik_fam_par345.dh.yaml", n);
}
