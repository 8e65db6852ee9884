//! The generated analytic IK: FK(IK(x)) = x, completeness against numerical IK, singularities.

use super::*;

fn round_trip<R: AnalyticIk>(count: usize, seed: u64) -> (usize, f64) {
    let mut rng = Rng::new(seed);
    let mut total = 0;
    let mut worst = 0.0f64;
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = R::fk(&q);
        let sols = R::ik_analytic(&x, Some(&q)).expect("analytic solver");
        total += sols.len();
        for s in sols.iter() {
            assert!(
                within_limits::<R>(s),
                "{} #{k}: {s:?} outside the limits",
                R::NAME
            );
            let (p, o) = pose_err(&R::fk(s), &x);
            worst = worst.max(p).max(o);
            assert!(
                p < 1e-10 && o < 1e-10,
                "{} #{k}: FK(IK(x)) off by {p:e} m, {o:e} rad (q = {q:?}, solution {s:?})",
                R::NAME
            );
        }
        // The seed's own configuration is among the solutions (first: sorted by distance).
        let d = sols.first().map(|s| joint_dist::<R>(s, &q));
        assert!(
            d.is_some_and(|d| d < 1e-8),
            "{} #{k}: q = {q:?} not first among {:?}",
            R::NAME,
            sols.as_slice()
        );
    }
    (total, worst)
}

#[test]
fn pieper_arms_have_analytic_ik_and_others_say_why_not() {
    // Decided at compile time.
    const {
        assert!(Ta40::HAS_ANALYTIC_IK && Ta40Dh::HAS_ANALYTIC_IK && Puma::HAS_ANALYTIC_IK);
        assert!(SkewGeneral::HAS_ANALYTIC_IK && ParallelShoulder::HAS_ANALYTIC_IK);
        assert!(!Stanford::HAS_ANALYTIC_IK && Ur5::HAS_ANALYTIC_IK); // UR5: families.rs
        assert!(!SkewGeneral::IK_PARAMS.orthogonal_wrist);
    };
    assert!(<Stanford as AnalyticIk>::ik_analytic(
        &Stanford::fk(&[0.0, 0.0, 0.5, 0.0, 0.0, 0.0]),
        None
    )
    .is_none());
    use ta40_model::ik::PieperCase;
    assert_eq!(Ta40::IK_PARAMS.case, PieperCase::General);
    assert_eq!(Puma::IK_PARAMS.case, PieperCase::A1Zero);
    assert_eq!(ParallelShoulder::IK_PARAMS.case, PieperCase::SinAlpha1Zero);
}

#[test]
fn fk_of_ik_is_the_target_ta40_and_puma_10000_poses() {
    for (name, (n, worst)) in [
        ("TA-40 (URDF)", round_trip::<Ta40>(10_000, 1)),
        ("TA-40 (DH)", round_trip::<Ta40Dh>(2_000, 2)),
        ("PUMA 560", round_trip::<Puma>(10_000, 3)),
    ] {
        println!("{name}: {n} solutions, worst FK(IK(x)) error {worst:.2e}");
    }
}

#[test]
fn fk_of_ik_with_base_tool_and_general_geometry() {
    for (name, (n, worst)) in [
        (
            "PUMA with B and T_tool",
            round_trip::<PumaBaseTool>(2_000, 4),
        ),
        (
            "general quartic, skew wrist",
            round_trip::<SkewGeneral>(2_000, 5),
        ),
        (
            "parallel shoulder (sin α1 = 0)",
            round_trip::<ParallelShoulder>(2_000, 6),
        ),
    ] {
        println!("{name}: {n} solutions, worst {worst:.2e}");
    }
}

#[test]
fn ta40_has_eight_solutions_away_from_the_limits() {
    // Without limits in the way (seeded mid-range, small angles) the TA-40 has 8 solutions for
    // a generic pose: 4 arm configurations × 2 wrist flips; check on the solver's raw count by
    // looking at a pose where all eight fit the limits.
    let mut rng = Rng::new(7);
    let mut max = 0;
    for _ in 0..2000 {
        let q = random_q::<SkewGeneral>(&mut rng);
        let n = SkewGeneral::ik_all(&SkewGeneral::fk(&q), None).len();
        max = max.max(n);
    }
    assert_eq!(
        max, 8,
        "a general 6R Pieper arm without limits reaches 8 solutions"
    );
}

/// Distinct numerical solutions from many seeds all appear among the analytic ones.
pub(super) fn none_missed<R: AnalyticIk>(poses: usize, seeds: usize, seed: u64) -> (usize, usize) {
    let mut rng = Rng::new(seed);
    let opts = IkOptions {
        restarts: 0,
        max_iterations: 60,
        position_tolerance: 1e-11,
        orientation_tolerance: 1e-11,
        ..IkOptions::default()
    };
    let (mut found, mut analytic) = (0, 0);
    for k in 0..poses {
        let q = random_q::<R>(&mut rng);
        let x = R::fk(&q);
        let sols = R::ik_analytic(&x, None).expect("analytic");
        analytic += sols.len();
        let mut distinct: Vec<R::Joints> = Vec::new();
        for _ in 0..seeds {
            let s = random_q::<R>(&mut rng);
            if let Ok(n) = ik::solve::<R>(&IkTarget::Pose(x), &opts, Some(&s)) {
                if distinct.iter().all(|d| joint_dist::<R>(d, &n.q) > 1e-6) {
                    distinct.push(n.q);
                }
            }
        }
        found += distinct.len();
        for n in &distinct {
            let d = sols
                .iter()
                .map(|a| joint_dist::<R>(a, n))
                .fold(f64::INFINITY, f64::min);
            assert!(
                d < 1e-6,
                "{} pose #{k}: numerical solution {n:?} missing from the analytic {:?} (nearest {d:e})",
                R::NAME,
                sols.as_slice()
            );
        }
    }
    (found, analytic)
}

#[test]
fn no_solution_missed_compared_with_numerical_ik() {
    for (name, (f, a)) in [
        ("TA-40", none_missed::<Ta40>(200, 50, 11)),
        ("PUMA 560", none_missed::<Puma>(200, 50, 12)),
        ("general quartic", none_missed::<SkewGeneral>(60, 50, 13)),
    ] {
        println!("{name}: {f} distinct numerical solutions, all among {a} analytic");
        assert!(f > 0);
    }
}

/// A pose from `q`, its analytic solutions finite and valid, q among them.
/// `tol` bounds the distance of the seed's reproduction: near (not at) a singularity the free
/// angles are determined only to rounding / distance from the singularity.
fn singular_case<R: AnalyticIk>(q: &R::Joints, what: &str, tol: f64) -> usize {
    let x = R::fk(q);
    for seed in [Some(q), None] {
        let sols = R::ik_analytic(&x, seed).expect("analytic");
        assert!(!sols.is_empty(), "{} {what}: no solution at {q:?}", R::NAME);
        check_all::<R>(&sols, &x, 1e-9, what);
        if seed.is_some() {
            let d = joint_dist::<R>(&sols[0], q);
            // At a singularity the free angle comes from the seed: q itself is returned.
            let diff: Vec<f64> = sols[0]
                .as_ref()
                .iter()
                .zip(q.as_ref())
                .map(|(a, b)| a - b)
                .collect();
            assert!(
                d < tol,
                "{} {what}: seed {q:?} not reproduced, nearest {d:e} (diff {diff:?}): {:?}",
                R::NAME,
                sols.as_slice()
            );
        }
    }
    R::ik_analytic(&x, None).unwrap().len()
}

#[test]
fn wrist_singularity_gives_finite_valid_solutions() {
    let mut rng = Rng::new(21);
    for _ in 0..50 {
        for q5 in [0.0, 1e-14, 1e-10, 1e-7, 1e-4, -1e-9] {
            let mut q = random_q::<Ta40>(&mut rng);
            q[4] = q5;
            singular_case::<Ta40>(&q, "wrist θ5 ≈ 0", 1e-6 + 1e-13 / q5.abs().max(1e-300));
            let mut q = random_q::<Puma>(&mut rng);
            q[4] = q5;
            singular_case::<Puma>(&q, "wrist θ5 ≈ 0", 1e-6 + 1e-13 / q5.abs().max(1e-300));
        }
    }
}

/// Joint 3 angle at which the wrist centre lies on the line of link 2 (arm stretched).
fn stretched_q3<R: Robot>() -> f64 {
    let r = R::dh()[2];
    let (sa, _) = r.alpha.sin_cos();
    let d4 = R::dh()[3].d;
    (sa * d4).atan2(r.a) - r.theta
}

#[test]
fn elbow_singularity_gives_finite_valid_solutions() {
    let mut rng = Rng::new(22);
    for _ in 0..50 {
        for dq in [0.0, 1e-12, -1e-9, 1e-6, -1e-4] {
            let mut q = random_q::<Ta40>(&mut rng);
            q[2] = stretched_q3::<Ta40>() + dq;
            // At the tangency θ3 is fixed only to ~√ε by the pose's rounding, and θ4, θ6 then
            // to that over |sin θ5|.
            singular_case::<Ta40>(&q, "elbow stretched", 1e-6 + 1e-7 / q[4].sin().abs());
            let mut q = random_q::<Puma>(&mut rng);
            q[2] = stretched_q3::<Puma>() + dq;
            singular_case::<Puma>(&q, "elbow stretched", 1e-6 + 1e-7 / q[4].sin().abs());
        }
    }
}

#[test]
fn shoulder_singularity_gives_finite_valid_solutions() {
    // TA-40: the wrist centre (origin of DH frame 4) put on axis 1 by bisection on q2 for a
    // range of elbow angles. (The PUMA 560's shoulder offset d3 keeps its wrist centre at least
    // 0.15 m from axis 1.)
    let radial = |q2: f64, q3: f64| {
        Ta40::frames(&[0.0, q2, q3, 0.0, 0.0, 0.0])[4]
            .translation
            .vector
            .x
    };
    let (lo0, hi0) = Ta40::joints()[1].limits.unwrap();
    let mut rng = Rng::new(23);
    let mut cases = 0;
    for k in 0..40 {
        let q3 = -2.3 + 0.025 * k as f64;
        let (mut lo, mut hi) = (lo0, hi0);
        if radial(lo, q3).signum() == radial(hi, q3).signum() {
            continue;
        }
        for _ in 0..100 {
            let m = 0.5 * (lo + hi);
            if radial(m, q3).signum() == radial(lo, q3).signum() {
                lo = m;
            } else {
                hi = m;
            }
        }
        for off in [0.0, 1e-10, 1e-7, -1e-4] {
            let q = [
                rng.range(-2.0, 2.0),
                lo + off,
                q3,
                rng.range(-3.0, 3.0),
                rng.range(-1.5, 1.5),
                rng.range(-3.0, 3.0),
            ];
            let r = Ta40::frames(&q)[4].translation.vector.xy().norm();
            assert!(r < 1e-3);
            singular_case::<Ta40>(
                &q,
                "shoulder (wrist centre on axis 1)",
                1e-6 + 1e-13 / r.max(1e-300),
            );
            cases += 1;
        }
    }
    println!("shoulder singularity: {cases} poses");
    assert!(
        cases >= 100,
        "only {cases} shoulder-singular poses constructed"
    );
}

#[test]
fn unreachable_pose_gives_no_solution() {
    let far = Isometry3::translation(5.0, 0.0, 0.0);
    assert!(Ta40::ik_all(&far, None).is_empty());
    assert!(Puma::ik_all(&far, None).is_empty());
}
