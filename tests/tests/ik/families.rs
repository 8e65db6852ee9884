//! IK families decided at compile time, and the generated closed-form solver of the UR type
//! (axes 2, 3, 4 parallel, axes 5 and 6 meeting): FK(IK(x)) = x for every returned solution,
//! the configuration a target came from among the solutions, the misses explained by the
//! distance from a singularity (smallest singular value of the geometric Jacobian).

use super::*;
use ta40_model::ik::{geometric_jacobian, IkFamily};
use ta40_model::nalgebra::Matrix6;

/// Smallest singular value of the 6×6 geometric Jacobian at `q` (m or rad per rad): the
/// singularity measure of the misses.
pub(super) fn sigma_min<R: Robot<Joints = [f64; 6]>>(q: &[f64; 6]) -> f64 {
    let (_, j) = geometric_jacobian::<R>(q);
    let m = Matrix6::from_fn(|r, c| j.cols[c][r]);
    m.singular_values().min()
}

pub(super) struct Stats {
    pub(super) poses: usize,
    pub(super) solutions: usize,
    pub(super) worst: f64,
    pub(super) misses: Vec<(usize, f64)>,
}

/// `count` random configurations inside the limits: every solution within the limits and
/// FK(IK(x)) within 1e-10 m / rad; q found among the solutions (and first: seeded by q).
fn round_trip<R: AnalyticIk<Joints = [f64; 6]>>(count: usize, seed: u64) -> Stats {
    let mut rng = Rng::new(seed);
    let mut s = Stats {
        poses: count,
        solutions: 0,
        worst: 0.0,
        misses: Vec::new(),
    };
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = R::fk(&q);
        let sols = R::ik_analytic(&x, Some(&q)).expect("analytic solver");
        s.solutions += sols.len();
        for sol in sols.iter() {
            assert!(
                within_limits::<R>(sol),
                "{} #{k}: {sol:?} outside the limits",
                R::NAME
            );
            let (p, o) = pose_err(&R::fk(sol), &x);
            s.worst = s.worst.max(p).max(o);
            assert!(
                p <= 1e-10 && o <= 1e-10,
                "{} #{k}: FK(IK(x)) off by {p:e} m, {o:e} rad (q = {q:?}, solution {sol:?})",
                R::NAME
            );
        }
        // Sorted by distance to the seed.
        let d2 = |a: &[f64; 6]| {
            a.iter()
                .zip(&q)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
        };
        assert!(sols.windows(2).all(|w| d2(&w[0]) <= d2(&w[1])));
        let found = sols.first().is_some_and(|f| joint_dist::<R>(f, &q) < 1e-8);
        if !found {
            s.misses.push((k, sigma_min::<R>(&q)));
        }
    }
    s
}

pub(super) fn report<R: AnalyticIk<Joints = [f64; 6]>>(s: &Stats) {
    report_within::<R>(s, 0.001, 1e-4);
}

/// Prints the figures; at most `max_missed` of the poses missed, each within `sigma` (σ_min)
/// of a singularity.
pub(super) fn report_within<R: AnalyticIk<Joints = [f64; 6]>>(
    s: &Stats,
    max_missed: f64,
    sigma: f64,
) {
    println!(
        "{}: {} poses, {:.3} solutions on average, worst FK(IK(x)) {:.2e}, q found in {:.3} %, misses (pose, σ_min): {:?}",
        R::NAME,
        s.poses,
        s.solutions as f64 / s.poses as f64,
        s.worst,
        100.0 * (s.poses - s.misses.len()) as f64 / s.poses as f64,
        s.misses
    );
    // ≥ 99.9 % found (closed forms), and a miss only within 1e-4 (σ_min) of a singularity.
    assert!(
        s.misses.len() as f64 <= max_missed * s.poses as f64,
        "{}: {} misses",
        R::NAME,
        s.misses.len()
    );
    for &(k, sm) in &s.misses {
        assert!(
            sm < sigma,
            "{} #{k}: missed away from a singularity (σ_min = {sm:e})",
            R::NAME
        );
    }
}

#[test]
fn families_are_decided_at_compile_time() {
    const {
        assert!(matches!(Ur5::IK_FAMILY, IkFamily::ThreeParallelUr) && Ur5::HAS_ANALYTIC_IK);
        assert!(matches!(Ur10BaseTool::IK_FAMILY, IkFamily::ThreeParallelUr));
        assert!(matches!(
            ThreeParallelSkew::IK_FAMILY,
            IkFamily::ThreeParallelUr
        ));
        assert!(matches!(Z1Type::IK_FAMILY, IkFamily::ThreeParallelUr) && Z1Type::HAS_ANALYTIC_IK);
        assert!(matches!(Ta40::IK_FAMILY, IkFamily::SphericalWristEnd));
        assert!(matches!(Puma::IK_FAMILY, IkFamily::SphericalWristEnd));
        assert!(matches!(Stanford::IK_FAMILY, IkFamily::NotSixR) && !Stanford::HAS_ANALYTIC_IK);
        assert!(matches!(
            <Ur5 as AnalyticIk>::IK_FAMILY,
            IkFamily::ThreeParallelUr
        ));
    };
    assert!(Ur5::IK_FAMILY_REASON.contains("axes 2, 3, 4 are parallel"));
    assert!(Stanford::IK_FAMILY_REASON.contains("prismatic"));
    // The UR5's IK constants: axes 2–4 exactly parallel, axes 5 and 6 meeting, B and T_tool.
    assert_eq!(Ur5::IK_PARAMS.sa[1], 0.0);
    assert_eq!(Ur5::IK_PARAMS.a[4], 0.0);
}

#[test]
fn ur_type_fk_of_ik_and_completeness() {
    // 10,000 poses per arm (the acceptance count): ~1.5 s in a debug build.
    let n = 10_000;
    let s = round_trip::<Ur5>(n, 21);
    report::<Ur5>(&s);
    let s = round_trip::<Ur10BaseTool>(n, 22);
    report::<Ur10BaseTool>(&s);
    let s = round_trip::<ThreeParallelSkew>(n / 2, 23);
    report::<ThreeParallelSkew>(&s);
    // A Z1-type arm (Unitree Z1's layout: axes z, y, y, y, z, x; joint limits one-sided).
    let s = round_trip::<Z1Type>(n, 27);
    report::<Z1Type>(&s);
}

#[test]
fn ur_type_has_eight_solutions_and_misses_none_of_numerical_ik() {
    // The UR5's limits are ±2π (the elbow ±π): a generic pose has 8 solutions.
    let mut rng = Rng::new(24);
    let mut max = 0;
    for _ in 0..500 {
        let q = random_q::<Ur5>(&mut rng);
        max = max.max(Ur5::ik_all(&Ur5::fk(&q), None).len());
    }
    assert_eq!(max, 8);
    for (name, (f, a)) in [
        ("UR5", super::analytic::none_missed::<Ur5>(60, 30, 25)),
        (
            "three-parallel skew",
            super::analytic::none_missed::<ThreeParallelSkew>(60, 30, 26),
        ),
    ] {
        println!("{name}: {f} distinct numerical solutions, all among {a} analytic");
        assert!(f > 0);
    }
}

#[test]
fn ur_type_singular_and_unreachable_targets() {
    // `tol`: how closely the seed is reproduced; near (not at) a singularity the angles it couples
    // are determined only to rounding over the distance from it (1e-16 / 1e-9 here).
    let check_tol = |q: [f64; 6], what: &str, tol: f64| {
        let x = Ur5::fk(&q);
        for seed in [Some(&q), None] {
            let sols = Ur5::ik_all(&x, seed);
            assert!(!sols.is_empty(), "{what}: no solution");
            check_all::<Ur5>(&sols, &x, 1e-10, what);
            if seed.is_some() {
                let d = joint_dist::<Ur5>(&sols[0], &q);
                assert!(
                    d < tol,
                    "{what}: seed not reproduced ({d:e}): {:?}",
                    sols.as_slice()
                );
            }
        }
    };
    let check = |q: [f64; 6], what: &str| check_tol(q, what, 1e-9);
    // Wrist: θ5 = 0 puts axis 6 parallel to axes 2–4 (a continuum in θ6 and θ2+θ3+θ4).
    check([0.3, -1.0, 1.2, 0.4, 0.0, 0.7], "wrist θ5 = 0");
    check(
        [0.3, -1.0, 1.2, 0.4, std::f64::consts::PI, 0.7],
        "wrist θ5 = π",
    );
    check_tol(
        [0.3, -1.0, 1.2, 0.4, 1e-9, 0.7],
        "near the wrist singularity",
        1e-6,
    );
    // Elbow stretched / folded: θ3 = 0, π (double root of the planar 2R).
    // (at the double root θ3 = ±acos(1 − rounding): √(rounding) ~ 1e-8…1e-7 rad off, FK still exact).
    check_tol([0.3, -1.0, 0.0, 0.4, 0.9, 0.7], "elbow stretched", 1e-6);
    check_tol(
        [0.3, -1.0, std::f64::consts::PI, 0.4, 0.9, 0.7],
        "elbow folded",
        1e-6,
    );
    // Shoulder: the axis-5/6 point at distance h from axis 1 (double root of θ1).
    check(
        [0.0, -1.2, 1.5, -0.3, 0.0, 0.0],
        "wrist and shoulder together",
    );
    // Unreachable: far away, and the reach boundary exceeded by 1 mm.
    let far = Isometry3::translation(3.0, 0.0, 0.5);
    assert!(Ur5::ik_all(&far, None).is_empty());
    let q = [0.2, -0.5, 0.0, 0.3, 0.8, 0.1];
    let x = Ur5::fk(&q);
    let out = Isometry3::from_parts(
        (x.translation.vector * (1.0 + 0.001 / x.translation.vector.norm())).into(),
        x.rotation,
    );
    for s in Ur5::ik_all(&out, None).iter() {
        let (p, o) = pose_err(&Ur5::fk(s), &out);
        assert!(
            p < 1e-10 && o < 1e-10,
            "an unreachable target answered inexactly"
        );
    }
    // Non-finite input: no panic, no solution.
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert!(Ur5::ik_all(&nan, None).is_empty());
    let inf = Isometry3::translation(f64::INFINITY, 0.0, 0.0);
    assert!(Ur5::ik_all(&inf, None).is_empty());
}

#[test]
fn calibrated_ik_of_the_ur5_starts_from_its_analytic_branches() {
    // 1 mm / 1 mrad errors: nominal commands miss by mm; the calibrated IK (Newton on the
    // errored chain from the UR-type analytic solutions) reaches the target.
    let mut rng = Rng::new(27);
    let mut eps = <<Ur5 as ErrorModel>::Errors as FixedVector>::zeros();
    for v in eps.as_mut() {
        *v = 1e-3 * rng.gauss();
    }
    let cal = CalibratedIk::<Ur5>::new(&eps).expect("6 joints");
    let (mut solved, mut same_branch) = (0, 0);
    for _ in 0..100 {
        let q = random_q::<Ur5>(&mut rng);
        let x = Ur5::fk_with_errors(&q, &eps);
        if let Ok(s) = cal.solve(&x, Some(&q)) {
            let (p, o) = pose_err(&Ur5::fk_with_errors(&s.q, &eps), &x);
            assert!(p < 1e-10 && o < 1e-10, "{p:e} m, {o:e} rad");
            // Mostly the seed's branch (the errored arm's joints differ from q by a few mrad).
            // Seed 27 gives 95 of 100; the other 5 (σ_min 2e-3…3e-2, not at a singularity)
            // end on another branch: the calibrated IK's choice of start, not the analytic IK
            // (which finds q itself for all 10,000 nominal poses) — an open limitation.
            let d = joint_dist::<Ur5>(&s.q, &q);
            if d < 0.05 {
                same_branch += 1;
            } else {
                println!(
                    "other branch: {d:.3} rad, σ_min = {:.2e}",
                    sigma_min::<Ur5>(&q)
                );
            }
            solved += 1;
        }
    }
    println!("UR5 calibrated IK: {solved} of 100 solved, {same_branch} on the seed's branch");
    assert!(solved >= 99, "{solved} of 100");
    assert!(
        same_branch >= 90,
        "{same_branch} of 100 on the seed's branch"
    );
}
