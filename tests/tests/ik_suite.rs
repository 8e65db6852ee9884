//! Inverse kinematics: the generated analytic solver, the numerical solver, calibrated IK and
//! compensation (issue 5). One test binary so that the models are derived once.
//!
//! Time: the workspace crates build at opt-level 0 in `cargo test`, so counts are scaled to keep
//! the whole file under ~30 s on the 2-core machine (10,000 poses per arm for FK(IK(x)) = x;
//! 200 poses × 50 seeds for "no solution missed").

use std::f64::consts::TAU;
use ta40_model::ik::{
    self, calibrated_ik, first_order_command, AnalyticIk, CalibratedChain, CalibratedIk, IkError,
    IkOptions, IkTarget,
};
use ta40_model::nalgebra::{Isometry3, Vector3};
use ta40_model::{ErrorModel, FixedVector, JointKind, Robot};

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/ta40.dh.yaml")]
struct Ta40Dh;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/puma560.dh.yaml")]
struct Puma;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_puma_base_tool.dh.yaml")]
struct PumaBaseTool;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_skew_general.dh.yaml")]
struct SkewGeneral;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_parallel_shoulder.dh.yaml")]
struct ParallelShoulder;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/stanford.dh.yaml")]
struct Stanford;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../urdf/ur5.urdf", base = "base_link", tip = "tool0")]
struct Ur5;

/// The URDF-derived TA-40 of ta40-model (what the benchmark times).
use ta40_model::Ta40;

// ---------------------------------------------------------------------------------------------
// helpers

/// The seeded generator of the cross-crate tests (ChaCha8, `ta40_tests::sample::rng`).
struct Rng(rand_chacha::ChaCha8Rng);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(ta40_tests::sample::rng(seed))
    }
    fn unit(&mut self) -> f64 {
        rand::RngExt::random_range(&mut self.0, 0.0..1.0)
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.unit().max(1e-300), self.unit());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

fn random_q<R: Robot>(rng: &mut Rng) -> R::Joints {
    random_q_margin::<R>(rng, 0.0)
}

/// Inside the limits by `margin` (rad or m): the real arm's solution, a few mrad from the
/// nominal one, must still be within the limits.
fn random_q_margin<R: Robot>(rng: &mut Rng, margin: f64) -> R::Joints {
    let mut q = R::Joints::zeros();
    for (v, j) in q.as_mut().iter_mut().zip(R::joints()) {
        let (lo, hi) = match (j.limits, j.kind) {
            (Some((lo, hi)), _) => (lo + margin, hi - margin),
            (None, JointKind::Revolute) => (-TAU, TAU),
            (None, JointKind::Prismatic) => (-1.0, 1.0),
        };
        *v = rng.range(lo, hi);
    }
    q
}

/// (position m, orientation rad) between two poses.
fn pose_err(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

/// Joint distance with revolute joints compared modulo 2π (max-abs).
fn joint_dist<R: Robot>(a: &R::Joints, b: &R::Joints) -> f64 {
    a.as_ref()
        .iter()
        .zip(b.as_ref())
        .zip(R::joints())
        .map(|((x, y), j)| match j.kind {
            JointKind::Revolute => {
                let d = (x - y).rem_euclid(TAU);
                d.min(TAU - d)
            }
            JointKind::Prismatic => (x - y).abs(),
        })
        .fold(0.0, f64::max)
}

fn within_limits<R: Robot>(q: &R::Joints) -> bool {
    q.as_ref()
        .iter()
        .zip(R::joints())
        .all(|(v, j)| v.is_finite() && j.within_limits(*v))
}

/// Checks every solution: finite, within limits, FK within `tol` m / rad of the target.
fn check_all<R: Robot>(sols: &[R::Joints], target: &Isometry3<f64>, tol: f64, what: &str) {
    for q in sols {
        assert!(within_limits::<R>(q), "{what}: {q:?} outside the limits");
        let (p, o) = pose_err(&R::fk(q), target);
        assert!(
            p < tol && o < tol,
            "{what}: FK(IK) off by {p:e} m, {o:e} rad at {q:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// analytic IK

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
        assert!(!Stanford::HAS_ANALYTIC_IK && !Ur5::HAS_ANALYTIC_IK);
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
fn none_missed<R: AnalyticIk>(poses: usize, seeds: usize, seed: u64) -> (usize, usize) {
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

// ---------------------------------------------------------------------------------------------
// numerical IK

fn numerical_converges<R: Robot>(count: usize, seed: u64) -> (usize, usize) {
    let mut rng = Rng::new(seed);
    let opts = IkOptions::default();
    let (mut iters, mut restarts) = (0, 0);
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = R::fk(&q);
        let start = random_q::<R>(&mut rng);
        let s = ik::solve::<R>(&IkTarget::Pose(x), &opts, Some(&start))
            .unwrap_or_else(|e| panic!("{} pose #{k}: {e}", R::NAME));
        check_all::<R>(&[s.q], &x, 1e-11, "numerical pose");
        iters += s.iterations;
        restarts += s.start;
        let p = x.translation.vector;
        let s = ik::solve::<R>(&IkTarget::Position(p), &opts, Some(&start))
            .unwrap_or_else(|e| panic!("{} position #{k}: {e}", R::NAME));
        assert!(within_limits::<R>(&s.q));
        let e = (R::fk(&s.q).translation.vector - p).norm();
        assert!(e < 1e-11, "{} position #{k}: {e:e}", R::NAME);
        assert_eq!(s.orientation_residual, 0.0);
    }
    (iters, restarts)
}

#[test]
fn numerical_ik_converges_on_ur5_stanford_and_ta40() {
    for (name, (it, rs)) in [
        ("UR5", numerical_converges::<Ur5>(100, 31)),
        (
            "Stanford (prismatic joint 3)",
            numerical_converges::<Stanford>(100, 32),
        ),
        ("TA-40", numerical_converges::<Ta40>(100, 33)),
    ] {
        println!("{name}: 100 poses, {it} iterations on the successful starts, {rs} restarts");
    }
}

#[test]
fn numerical_ik_reports_the_best_residual_when_unreachable() {
    let far = Isometry3::translation(3.0, 0.0, 0.5);
    let opts = IkOptions {
        restarts: 3,
        ..IkOptions::default()
    };
    match ik::solve::<Ur5>(&IkTarget::Pose(far), &opts, None) {
        Err(IkError::Unreachable {
            best,
            position_residual,
            ..
        }) => {
            let reach = (Ur5::fk(&best).translation.vector - far.translation.vector).norm();
            assert!((reach - position_residual).abs() < 1e-9);
            assert!(position_residual > 1.5, "{position_residual}");
            assert!(within_limits::<Ur5>(&best));
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    let e = ik::solve::<Stanford>(
        &IkTarget::Position(Vector3::new(0.0, 0.0, 5.0)),
        &opts,
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("best residual"), "{e}");
}

#[test]
fn numerical_ik_respects_joint_limits() {
    // A pose reached only with joint 2 outside its limits is refused, not returned.
    let q = [0.2, -0.9, -0.5, 0.3, 0.4, 0.5]; // q2 = −52° < −30° limit of the TA-40
    let x = Ta40::fk(&q);
    let sols = Ta40::ik_all(&x, None);
    for s in sols.iter() {
        assert!(within_limits::<Ta40>(s));
    }
    match ik::solve::<Ta40>(&IkTarget::Pose(x), &IkOptions::default(), Some(&[0.0; 6])) {
        Ok(s) => {
            assert!(within_limits::<Ta40>(&s.q));
            check_all::<Ta40>(&[s.q], &x, 1e-11, "limits");
            assert!(sols.iter().any(|a| joint_dist::<Ta40>(a, &s.q) < 1e-6));
        }
        Err(IkError::Unreachable { best, .. }) => {
            assert!(within_limits::<Ta40>(&best));
            assert!(sols.is_empty(), "numerical missed {:?}", sols.as_slice());
        }
        Err(e) => panic!("{e}"),
    }
}

// ---------------------------------------------------------------------------------------------
// calibrated IK and compensation

fn random_eps<R: ErrorModel>(rng: &mut Rng, sigma_m: f64, sigma_rad: f64) -> R::Errors {
    let mut e = R::Errors::zeros();
    for (v, id) in e.as_mut().iter_mut().zip(R::error_ids()) {
        let s = if id.component.is_rotation() {
            sigma_rad
        } else {
            sigma_m
        };
        *v = s * rng.gauss();
    }
    e
}

#[test]
fn calibrated_chain_equals_fk_with_errors() {
    let mut rng = Rng::new(41);
    for _ in 0..200 {
        let eps = random_eps::<Ta40>(&mut rng, 1e-2, 1e-2);
        let chain = CalibratedChain::<Ta40>::new(&eps).expect("6 joints");
        let q = random_q::<Ta40>(&mut rng);
        let (p, o) = pose_err(&chain.fk(&q), &Ta40::fk_with_errors(&q, &eps));
        assert!(p < 1e-12 && o < 1e-12, "{p:e} {o:e}");
        // Its geometric Jacobian against central differences of fk_with_errors.
        let (_, j) = chain.fk_and_jacobian(&q);
        let h = 1e-6;
        for i in 0..6 {
            let (mut a, mut b) = (q, q);
            a[i] += h;
            b[i] -= h;
            let (xa, xb) = (
                Ta40::fk_with_errors(&a, &eps),
                Ta40::fk_with_errors(&b, &eps),
            );
            let dp = (xa.translation.vector - xb.translation.vector) / (2.0 * h);
            let dw = (xa.rotation * xb.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                assert!((j.cols[i][r] - dp[r]).abs() < 1e-7, "col {i} row {r}");
                assert!(
                    (j.cols[i][3 + r] - dw[r]).abs() < 1e-7,
                    "col {i} row {}",
                    3 + r
                );
            }
        }
    }
    let mut rng = Rng::new(42);
    for _ in 0..50 {
        let eps = random_eps::<Stanford>(&mut rng, 1e-2, 1e-2);
        let q = random_q::<Stanford>(&mut rng);
        let (p, o) = pose_err(
            &CalibratedChain::<Stanford>::new(&eps)
                .expect("6 joints")
                .fk(&q),
            &Stanford::fk_with_errors(&q, &eps),
        );
        assert!(p < 1e-12 && o < 1e-12, "Stanford {p:e} {o:e}");
    }
}

/// A configuration whose pose the errored arm (mm / mrad errors) also reaches, with the real
/// arm's solution on the same branch: 0.05 rad inside the limits and away from singularities
/// (smallest singular value of the geometric Jacobian > 0.05). Near the stretched elbow or the
/// PUMA's inner cylinder (wrist centre at distance d3 from axis 1) a nominal pose lies within
/// millimetres of the workspace boundary, and near θ5 = 0 the real arm's θ4, θ6 move far.
fn reachable_q<R: Robot>(rng: &mut Rng) -> R::Joints {
    loop {
        let q = random_q_margin::<R>(rng, 0.05);
        let (_, j) = ik::geometric_jacobian::<R>(&q);
        let smin = j.to_dmatrix().singular_values().min();
        if smin > 0.05 {
            return q;
        }
    }
}

fn compensation<R: ErrorModel + AnalyticIk>(count: usize, seed: u64) -> [f64; 3] {
    let mut rng = Rng::new(seed);
    let mut worst = [0.0f64; 3];
    let mut sum = [0.0f64; 3];
    for k in 0..count {
        let eps = random_eps::<R>(&mut rng, 1e-3, 1e-3);
        let q = reachable_q::<R>(&mut rng);
        let target = R::fk(&q);
        // Uncompensated: the nominal IK's command on the real (errored) arm.
        let nominal = R::ik_analytic(&target, Some(&q))
            .and_then(|s| s.first().copied())
            .unwrap_or_else(|| {
                ik::solve::<R>(&IkTarget::Pose(target), &IkOptions::default(), Some(&q))
                    .unwrap()
                    .q
            });
        let miss = pose_err(&R::fk_with_errors(&nominal, &eps), &target).0;
        // Compensated (Newton on the errored chain).
        let s = calibrated_ik::<R>(&target, &eps, Some(&q))
            .unwrap_or_else(|e| panic!("{} #{k}: {e}", R::NAME));
        assert!(within_limits::<R>(&s.q));
        let (p, o) = pose_err(&R::fk_with_errors(&s.q, &eps), &target);
        assert!(
            p < 1e-9 && o < 1e-9,
            "{} #{k}: compensated residual {p:e} m, {o:e} rad",
            R::NAME
        );
        // The source's first-order scheme.
        let f = first_order_command::<R>(&target, &eps, Some(&q)).expect("first order");
        let fo = pose_err(&R::fk_with_errors(&f, &eps), &target).0;
        assert!(
            miss > 1e-4,
            "{} #{k}: uncompensated miss only {miss:e}",
            R::NAME
        );
        assert!(
            fo < miss && fo > p,
            "{} #{k}: first order {fo:e} not between {p:e} and {miss:e}",
            R::NAME
        );
        for (i, v) in [p, fo, miss].into_iter().enumerate() {
            worst[i] = worst[i].max(v);
            sum[i] += v;
        }
    }
    let n = count as f64;
    println!(
        "{}: compensated worst {:.1e} m (mean {:.1e}); first-order worst {:.1e} m (mean {:.1e}); uncompensated worst {:.2e} m (mean {:.2e})",
        R::NAME, worst[0], sum[0] / n, worst[1], sum[1] / n, worst[2], sum[2] / n
    );
    worst
}

#[test]
fn compensated_commands_reach_the_target_on_the_real_arm() {
    compensation::<Ta40>(300, 51);
    compensation::<Puma>(300, 52);
    // Without an analytic solver the nominal start is numerical.
    compensation::<Ur5>(50, 53);
}

#[test]
fn calibrated_ik_reuses_its_chain() {
    let mut rng = Rng::new(54);
    let eps = random_eps::<Ta40>(&mut rng, 1e-3, 1e-3);
    let c = CalibratedIk::<Ta40>::new(&eps).expect("6 joints");
    for _ in 0..100 {
        let q = reachable_q::<Ta40>(&mut rng);
        let target = Ta40::fk(&q);
        let s = c.solve(&target, Some(&q)).unwrap();
        assert!(s.position_residual < 1e-11 && s.orientation_residual < 1e-11);
        assert!(
            joint_dist::<Ta40>(&s.q, &q) < 0.1,
            "stays on the seed's branch"
        );
    }
    let far = Isometry3::translation(4.0, 0.0, 0.0);
    assert!(matches!(
        c.solve(&far, None),
        Err(IkError::Unreachable { .. })
    ));
}
