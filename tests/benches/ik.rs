//! TA-40 inverse kinematics: the generated analytic all-solutions IK vs `rs-opw-kinematics`
//! (same arm through its OPW parameters, see tests/tests/ik_opw.rs) vs the numerical solver, and
//! calibrated IK (source Fig. 6); the UR5's generated UR-type (three-parallel) IK; the general
//! 6R's generated elimination vs the numerical multi-start.
//!
//! `cargo bench -p ta40-tests --bench ik -- --warm-up-time 1 --measurement-time 3`
//! (the general 6R alone: `cargo bench -p ta40-tests --bench ik -- general`; every solution of
//! the calibrated UR5, KR 16 and TA-40 beside their nominal solvers:
//! `cargo bench -p ta40-tests --bench ik -- calibrated_all`)
//!
//! Every variant runs over the same 64 seeded random reachable poses (FK of configurations
//! inside the limits) in turn; inputs and outputs go through `black_box`. Before timing, the
//! analytic solutions are checked (FK(IK(x)) = x) and compared with rs-opw-kinematics'.

#[path = "common/cpu_time.rs"]
mod cpu_time;
use cpu_time::{cpu_per_call, ROUNDS};

use criterion::{criterion_group, criterion_main, Criterion};
use rs_opw_kinematics::glam::{DQuat, DVec3};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use rs_opw_kinematics::pose::Pose;
use std::f64::consts::PI;
use std::hint::black_box;
use ta40_model::ik::{self, AnalyticIk, CalibratedIk, IkOptions, IkTarget};
use ta40_model::nalgebra::Isometry3;
use ta40_model::{ErrorModel, FixedVector, Robot, Ta40};

const N: usize = 64;

/// As tests/tests/ik_opw.rs (derivation there).
fn ta40_opw() -> OPWKinematics {
    OPWKinematics::new(Parameters {
        a1: 0.140,
        a2: -0.085,
        b: 0.0,
        c1: 0.290,
        c2: 0.700,
        c3: 0.650,
        c4: 0.200,
        offsets: [0.0, 0.0, -PI / 2.0, 0.0, 0.0, -PI],
        sign_corrections: [1; 6],
        dof: 6,
    })
}

fn to_opw(x: &Isometry3<f64>) -> Pose {
    let t = x.translation.vector;
    let q = x.rotation.quaternion();
    Pose::from_parts(
        DVec3::new(t.x, t.y, t.z),
        DQuat::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// The seeded generator of the cross-crate tests (ChaCha8, `ta40_tests::sample::rng`).
struct Rng(rand_chacha::ChaCha8Rng);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(ta40_tests::sample::rng(seed))
    }
    fn unit(&mut self) -> f64 {
        rand::RngExt::random_range(&mut self.0, 0.0..1.0)
    }
}

/// 64 configurations 0.05 rad inside the limits and away from singularities (smallest singular
/// value of the geometric Jacobian > 0.05): the calibrated arm, a few mm off, reaches their
/// poses too (near the stretched elbow it may not).
fn qs() -> Vec<[f64; 6]> {
    let mut r = Rng::new(0x1c_5eed);
    let mut out = Vec::with_capacity(N);
    while out.len() < N {
        let mut q = [0.0; 6];
        for (v, j) in q.iter_mut().zip(Ta40::joints()) {
            let (lo, hi) = j.limits.unwrap_or((-PI, PI));
            *v = lo + 0.05 + (hi - lo - 0.1) * r.unit();
        }
        let (_, jac) = ik::geometric_jacobian::<Ta40>(&q);
        if jac.to_dmatrix().singular_values().min() > 0.05 {
            out.push(q);
        }
    }
    out
}

fn check(qs: &[[f64; 6]], opw: &OPWKinematics) {
    for q in qs {
        let x = Ta40::fk(q);
        let sols = Ta40::ik_all(&x, Some(q));
        assert!(!sols.is_empty());
        for s in sols.iter() {
            let f = Ta40::fk(s);
            assert!((f.translation.vector - x.translation.vector).norm() < 1e-10);
            assert!(f.rotation.angle_to(&x.rotation) < 1e-10);
        }
        let other = opw.inverse(&to_opw(&x));
        assert!(
            other.len() >= sols.len(),
            "rs-opw-kinematics returns all 8 unfiltered"
        );
    }
}

fn bench_ik(c: &mut Criterion) {
    let qs = qs();
    let opw = ta40_opw();
    check(&qs, &opw);
    let poses: Vec<Isometry3<f64>> = qs.iter().map(Ta40::fk).collect();
    let opw_poses: Vec<Pose> = poses.iter().map(to_opw).collect();
    // Warm-start seeds 0.05 rad away from the solution, as in tracking.
    let near: Vec<[f64; 6]> = qs.iter().map(|q| q.map(|v| v + 0.05)).collect();

    let mut g = c.benchmark_group("ta40_ik");
    g.bench_function("analytic_all_solutions", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(Ta40::ik_all(black_box(&poses[i]), None))
        })
    });
    g.bench_function("analytic_all_solutions_sorted_by_seed", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(Ta40::ik_all(
                black_box(&poses[i]),
                Some(black_box(&near[i])),
            ))
        })
    });
    g.bench_function("rs_opw_kinematics_inverse", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(opw.inverse(black_box(&opw_poses[i])))
        })
    });
    let opts = IkOptions::default();
    g.bench_function("numerical_dls_warm_start", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(ik::solve::<Ta40>(
                &IkTarget::Pose(*black_box(&poses[i])),
                &opts,
                Some(black_box(&near[i])),
            ))
        })
    });
    g.bench_function("numerical_dls_cold_start", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(ik::solve::<Ta40>(
                &IkTarget::Pose(*black_box(&poses[i])),
                &opts,
                None,
            ))
        })
    });

    // Calibrated IK: errors of 1 mm / 1 mrad (fixed pattern), chain built once.
    let mut eps = <<Ta40 as ErrorModel>::Errors as FixedVector>::zeros();
    let mut r = Rng::new(7);
    // Uniform in ±1.7 mm / ±1.7 mrad (σ ≈ 1 mm / 1 mrad).
    for v in eps.iter_mut() {
        *v = 1e-3 * (2.0 * r.unit() - 1.0) * 1.7;
    }
    let cal = CalibratedIk::<Ta40>::new(&eps).expect("6 joints");
    for (q, x) in qs.iter().zip(&poses) {
        let s = cal.solve(x, Some(q)).expect("calibrated IK converges");
        let e = Ta40::fk_with_errors(&s.q, &eps);
        assert!((e.translation.vector - x.translation.vector).norm() < 1e-9);
    }
    g.bench_function("calibrated_ik", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(cal.solve(black_box(&poses[i]), Some(black_box(&qs[i]))))
        })
    });
    g.bench_function("calibrated_ik_with_chain_setup", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(ik::calibrated_ik::<Ta40>(
                black_box(&poses[i]),
                black_box(&eps),
                Some(&qs[i]),
            ))
        })
    });
    g.bench_function("first_order_command", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(ik::first_order_command::<Ta40>(
                black_box(&poses[i]),
                black_box(&eps),
                Some(&qs[i]),
            ))
        })
    });
    g.finish();
}

/// The UR5 of `urdf/ur5.urdf`: the generated UR-type (three-parallel) IK.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../urdf/ur5.urdf", base = "base_link", tip = "tool0")]
struct Ur5;

/// 64 seeded configurations inside the UR5's limits, their poses checked (FK(IK(x)) = x).
fn ur5_cases() -> (Vec<[f64; 6]>, Vec<Isometry3<f64>>) {
    let mut r = Rng::new(0x5eed_0005);
    let qs: Vec<[f64; 6]> = (0..N)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(Ur5::joints()) {
                let (lo, hi) = j.limits.unwrap_or((-PI, PI));
                *v = lo + (hi - lo) * r.unit();
            }
            q
        })
        .collect();
    let poses: Vec<Isometry3<f64>> = qs.iter().map(Ur5::fk).collect();
    for (q, x) in qs.iter().zip(&poses) {
        let sols = Ur5::ik_all(x, Some(q));
        assert!(!sols.is_empty());
        for s in sols.iter() {
            let f = Ur5::fk(s);
            assert!((f.translation.vector - x.translation.vector).norm() < 1e-10);
            assert!(f.rotation.angle_to(&x.rotation) < 1e-10);
        }
    }
    (qs, poses)
}

fn bench_ur5(c: &mut Criterion) {
    let (qs, poses) = ur5_cases();
    let mut g = c.benchmark_group("ur5_ik");
    g.bench_function("analytic_all_solutions", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(Ur5::ik_all(black_box(&poses[i]), None))
        })
    });
    g.bench_function("analytic_all_solutions_sorted_by_seed", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(Ur5::ik_all(black_box(&poses[i]), Some(black_box(&qs[i]))))
        })
    });
    g.finish();
}

/// A spherical wrist at the start (tests/ik_wrist_start.dh.yaml): the reversed arm's Pieper IK.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_wrist_start.dh.yaml")]
struct WristStart;

/// The offset wrist of `urdf/offset_wrist6.urdf`: the generated 1D-search IK.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../urdf/offset_wrist6.urdf")]
struct OffsetWrist6;

/// 64 seeded poses of `R` inside its limits, checked (FK(IK(x)) = x, at least one solution).
fn family_cases<R: AnalyticIk<Joints = [f64; 6]>>(seed: u64) -> Vec<Isometry3<f64>> {
    let mut r = Rng::new(seed);
    (0..N)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(R::joints()) {
                let (lo, hi) = j.limits.unwrap_or((-PI, PI));
                *v = lo + (hi - lo) * r.unit();
            }
            let x = R::fk(&q);
            let sols = R::ik_analytic(&x, Some(&q)).expect("analytic IK");
            assert!(!sols.is_empty());
            for s in sols.iter() {
                assert!((R::fk(s).translation.vector - x.translation.vector).norm() < 1e-10);
            }
            x
        })
        .collect()
}

fn bench_families(c: &mut Criterion) {
    let ws = family_cases::<WristStart>(0x5eed_0006);
    let ow = family_cases::<OffsetWrist6>(0x5eed_0007);
    let mut g = c.benchmark_group("family_ik");
    g.bench_function("wrist_start_all_solutions", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(WristStart::ik_all(black_box(&ws[i]), None))
        })
    });
    g.bench_function("offset_wrist_1d_search_all_solutions", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(OffsetWrist6::ik_all(black_box(&ow[i]), None))
        })
    });
    g.finish();
}

/// Prints the CPU-time figures next to criterion's.
fn cpu_time_report(_: &mut Criterion) {
    let qs = qs();
    let opw = ta40_opw();
    let poses: Vec<Isometry3<f64>> = qs.iter().map(Ta40::fk).collect();
    let opw_poses: Vec<Pose> = poses.iter().map(to_opw).collect();
    let mut eps = <<Ta40 as ErrorModel>::Errors as FixedVector>::zeros();
    let mut r = Rng::new(7);
    for v in eps.iter_mut() {
        *v = 1e-3 * (2.0 * r.unit() - 1.0) * 1.7;
    }
    let cal = CalibratedIk::<Ta40>::new(&eps).expect("6 joints");
    let (ur5_qs, ur5_poses) = ur5_cases();
    let ws = family_cases::<WristStart>(0x5eed_0006);
    let ow = family_cases::<OffsetWrist6>(0x5eed_0007);
    let gen = general_cases();
    let opts = IkOptions::default();
    let reps = 200_000;
    let rows: [(&str, Option<f64>); 10] = [
        (
            "analytic_all_solutions",
            cpu_per_call(reps, |i| {
                black_box(Ta40::ik_all(black_box(&poses[i % N]), None));
            }),
        ),
        (
            "ur5 analytic_all_solutions (UR type)",
            cpu_per_call(reps, |i| {
                black_box(Ur5::ik_all(black_box(&ur5_poses[i % N]), None));
            }),
        ),
        (
            "ur5 sorted by seed (UR type)",
            cpu_per_call(reps, |i| {
                black_box(Ur5::ik_all(
                    black_box(&ur5_poses[i % N]),
                    Some(black_box(&ur5_qs[i % N])),
                ));
            }),
        ),
        (
            "wrist-start analytic_all_solutions",
            cpu_per_call(reps, |i| {
                black_box(WristStart::ik_all(black_box(&ws[i % N]), None));
            }),
        ),
        (
            "offset-wrist 1D search, all",
            cpu_per_call(reps / 100, |i| {
                black_box(OffsetWrist6::ik_all(black_box(&ow[i % N]), None));
            }),
        ),
        (
            "general 6R elimination, all",
            cpu_per_call(reps / 200, |i| {
                black_box(ta40_tests::models::SkewTilted::ik_all(
                    black_box(&gen[i % N]),
                    None,
                ));
            }),
        ),
        (
            "general 6R multi-start, 64 starts",
            cpu_per_call(reps / 2000, |i| {
                black_box(ik::solve_all::<ta40_tests::models::SkewTilted>(
                    black_box(&gen[i % N]),
                    &opts,
                    64,
                    None,
                ));
            }),
        ),
        (
            "rs_opw_kinematics_inverse",
            cpu_per_call(reps, |i| {
                black_box(opw.inverse(black_box(&opw_poses[i % N])));
            }),
        ),
        (
            "calibrated_ik",
            cpu_per_call(reps / 4, |i| {
                black_box(cal.solve(black_box(&poses[i % N]), Some(&qs[i % N])).ok());
            }),
        ),
        (
            "numerical_dls_warm_start",
            cpu_per_call(reps / 4, |i| {
                let seed = qs[i % N].map(|v| v + 0.05);
                black_box(
                    ik::solve::<Ta40>(
                        &IkTarget::Pose(poses[i % N]),
                        &IkOptions::default(),
                        Some(&seed),
                    )
                    .ok(),
                );
            }),
        ),
    ];
    println!(
        "\nCPU time per call (CLOCK_THREAD_CPUTIME_ID, least of {ROUNDS} rounds; independent of other load):"
    );
    for (name, t) in rows {
        match t {
            Some(ns) => println!("  ta40_ik/{name:<32} {:>8.3} µs", ns / 1e3),
            None => println!("  ta40_ik/{name:<32} (no thread CPU clock)"),
        }
    }
}

/// 64 seeded poses of urdf/skew_tilted.urdf (general 6R) inside its limits, checked: every
/// solution of the generated elimination reproduces the pose, and the configuration is found.
fn general_cases() -> Vec<Isometry3<f64>> {
    use ta40_tests::models::SkewTilted;
    let mut r = Rng::new(0x5eed_0008);
    (0..N)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(SkewTilted::joints()) {
                let (lo, hi) = j.limits.unwrap_or((-PI, PI));
                *v = lo + (hi - lo) * r.unit();
            }
            let x = SkewTilted::fk(&q);
            let sols = SkewTilted::ik_all(&x, None);
            assert!(sols.iter().any(|s| s.iter().zip(&q).all(|(a, b)| {
                let d = (a - b).rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d) < 1e-8
            })));
            for s in sols.iter() {
                let f = SkewTilted::fk(s);
                assert!((f.translation.vector - x.translation.vector).norm() < 1e-10);
                assert!(f.rotation.angle_to(&x.rotation) < 1e-10);
            }
            x
        })
        .collect()
}

/// The general 6R: the generated complete elimination (`ik::general6r`) vs the numerical
/// 64-start multi-start (`ik::solve_all`, its answer before), the same poses in the same run.
fn bench_general(c: &mut Criterion) {
    use ta40_tests::models::SkewTilted;
    let poses = general_cases();
    let opts = IkOptions::default();
    let mut g = c.benchmark_group("general_6r_ik");
    g.bench_function("elimination_all_solutions", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(SkewTilted::ik_all(black_box(&poses[i]), None))
        })
    });
    g.bench_function("multistart_64_starts", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N;
            black_box(ik::solve_all::<SkewTilted>(
                black_box(&poses[i]),
                &opts,
                64,
                None,
            ))
        })
    });
    g.finish();
}

/// KUKA KR 16 from its published geometry (tests/ik_kr16.dh.yaml; spherical wrist).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_kr16.dh.yaml")]
struct Kr16;

/// Gaussian errors σ = 1 mm / 1 mrad on every error parameter (Box–Muller, seeded).
fn calibrated_eps<R: ErrorModel>(seed: u64) -> R::Errors {
    let mut r = Rng::new(seed);
    let mut eps = R::Errors::zeros();
    for v in eps.as_mut() {
        let (u, w) = (r.unit().max(1e-300), r.unit());
        *v = 1e-3 * (-2.0 * u.ln()).sqrt() * (2.0 * PI * w).cos();
    }
    eps
}

/// 64 seeded configurations of the calibrated `R` inside its limits and the poses the
/// calibrated chain reaches with them, checked: every solution of `solve_all` reproduces its
/// pose on `fk_with_errors` (1e-10 m / rad), and the configuration is among them.
fn calibrated_cases<R: ErrorModel + AnalyticIk<Joints = [f64; 6]>>(
    seed: u64,
) -> (CalibratedIk<R>, Vec<Isometry3<f64>>) {
    let eps = calibrated_eps::<R>(seed);
    let cal = CalibratedIk::<R>::new(&eps).expect("6 joints");
    let mut r = Rng::new(seed + 1);
    let poses = (0..N)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(R::joints()) {
                let (lo, hi) = j.limits.unwrap_or((-PI, PI));
                *v = lo + (hi - lo) * r.unit();
            }
            let x = R::fk_with_errors(&q, &eps);
            let sols = cal.solve_all(&x, None);
            for s in sols.iter() {
                let f = R::fk_with_errors(&s.q, &eps);
                assert!((f.translation.vector - x.translation.vector).norm() < 1e-10);
                assert!(f.rotation.angle_to(&x.rotation) < 1e-10);
            }
            assert!(sols.iter().any(|s| s.q.iter().zip(&q).all(|(a, b)| {
                let d = (a - b).rem_euclid(2.0 * PI);
                d.min(2.0 * PI - d) < 1e-7
            })));
            x
        })
        .collect();
    (cal, poses)
}

/// Every solution of the calibrated arm (`CalibratedIk::solve_all`, errors σ 1 mm / 1 mrad)
/// beside the nominal analytic solver on the same poses, same run: UR5, KR 16, TA-40.
fn bench_calibrated_all(c: &mut Criterion) {
    fn rows<R: ErrorModel + AnalyticIk<Joints = [f64; 6]>>(c: &mut Criterion, seed: u64) {
        let (cal, poses) = calibrated_cases::<R>(seed);
        let mut g = c.benchmark_group(format!("calibrated_all/{}", R::NAME));
        g.bench_function("nominal_analytic_all_solutions", |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % N;
                black_box(R::ik_analytic(black_box(&poses[i]), None))
            })
        });
        g.bench_function("calibrated_solve_all", |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % N;
                black_box(cal.solve_all(black_box(&poses[i]), None))
            })
        });
        g.finish();
    }
    rows::<Ur5>(c, 0x5eed_0011);
    rows::<Kr16>(c, 0x5eed_0012);
    rows::<Ta40>(c, 0x5eed_0013);
}

criterion_group!(
    benches,
    bench_ik,
    bench_ur5,
    bench_families,
    bench_general,
    bench_calibrated_all,
    cpu_time_report
);
criterion_main!(benches);
