//! Same-run IK speed: ta40's generated analytic IK vs the `ik-geo` crate (IK-Geo, Elias & Wen)
//! vs rs-opw-kinematics, on the same arms and the same poses.
//!
//! `./run.sh` (provisions cmake into a venv for nlopt, then `cargo bench` here).
//!
//! | arm | ta40 | ik-geo |
//! |---|---|---|
//! | UR5 (`urdf/ur5.urdf`) | UR-type closed form | `three_parallel_two_intersecting` |
//! | TA-40 (`urdf/ta40.dh.yaml`) | Pieper closed form (+ rs-opw-kinematics) | `spherical_two_parallel` |
//! | offset wrist (`urdf/offset_wrist6.urdf`) | 1D search over θ6 | `two_parallel` (1D search over q1) |
//!
//! ik-geo gets the arm converted from the generated model (`Poe::of`; its FK is checked
//! against ours in `cargo test`). Each variant runs over the same 64 seeded poses in turn (FK
//! of configurations inside the limits); inputs and outputs go through `black_box`. Before
//! timing, every solver's solutions are checked by the generated FK and the share of poses
//! whose original configuration is among them is printed. The machine may be shared: the
//! thread-CPU-time rows at the end do not count time waiting for a core.

use criterion::{criterion_group, criterion_main, Criterion};
use ik_geo::robot::IKSolver;
use rs_opw_kinematics::glam::{DQuat, DVec3};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use rs_opw_kinematics::pose::Pose;
use std::f64::consts::PI;
use std::hint::black_box;
use ta40_bench_ik_geo::{among, configs, fk_error, OffsetWrist6, Poe, Ta40, Ur5};
use ta40_model::ik::{wrap_into_limits, AnalyticIk};
use ta40_model::nalgebra::Isometry3;

const N: usize = 64;

/// The TA-40 through its OPW parameters (derivation in tests/tests/ik_opw.rs).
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

type GeoTarget = (nalgebra32::Matrix3<f64>, nalgebra32::Vector3<f64>);

/// One arm's poses in both forms and ik-geo's solver for it.
struct Case {
    name: &'static str,
    qs: Vec<[f64; 6]>,
    poses: Vec<Isometry3<f64>>,
    geo_targets: Vec<GeoTarget>,
    geo: ik_geo::robot::Robot,
}

fn case<R: AnalyticIk<Joints = [f64; 6]>>(
    name: &'static str,
    seed: u64,
    make: fn(nalgebra32::Matrix3x6<f64>, nalgebra32::SMatrix<f64, 3, 7>) -> ik_geo::robot::Robot,
) -> Case {
    let poe = Poe::of::<R>();
    let qs = configs::<R>(seed, N);
    let poses: Vec<Isometry3<f64>> = qs.iter().map(R::fk).collect();
    let geo_targets = poses.iter().map(|x| poe.target(x)).collect();
    Case {
        name,
        qs,
        poses,
        geo_targets,
        geo: make(poe.h, poe.p),
    }
}

/// Checks both solvers on the case's poses and prints what they found. ta40 returns the
/// solutions inside the joint limits; ik-geo ignores limits, so its exact solutions are
/// counted both ways (inside: after ta40's own 2π wrapping into the limits).
fn check<R: AnalyticIk<Joints = [f64; 6]>>(c: &Case) {
    let (mut ours_found, mut geo_found, mut ours_n) = (0, 0, 0);
    let (mut geo_ret, mut geo_ls, mut geo_exact, mut geo_inside) = (0, 0, 0, 0);
    let mut geo_best = Vec::new();
    for ((q, x), (r, t)) in c.qs.iter().zip(&c.poses).zip(&c.geo_targets) {
        let sols = R::ik_analytic(x, None).expect("analytic IK");
        for s in sols.iter() {
            let (dp, dr) = fk_error::<R>(s, x);
            assert!(dp <= 1e-10 && dr <= 1e-10, "{}: ta40 solution off", c.name);
        }
        ours_n += sols.len();
        ours_found += among(q, sols.iter().copied(), 1e-6) as usize;
        let mut exact = Vec::new();
        let mut best = f64::INFINITY;
        for (s, ls) in c.geo.ik(*r, *t) {
            let s = [s[0], s[1], s[2], s[3], s[4], s[5]];
            let (dp, dr) = fk_error::<R>(&s, x);
            best = best.min(dp.max(dr));
            geo_ret += 1;
            geo_ls += ls as usize;
            if !ls && dp <= 1e-10 && dr <= 1e-10 {
                exact.push(s);
                let inside =
                    (0..6).all(|i| wrap_into_limits(&R::joints()[i], s[i], None).is_some());
                geo_inside += inside as usize;
            }
        }
        geo_best.push(best);
        geo_exact += exact.len();
        geo_found += among(q, exact.iter().copied(), 1e-6) as usize;
    }
    geo_best.sort_by(f64::total_cmp);
    let m = N as f64;
    println!(
        "{}: {N} poses. ta40: {:.2} solutions per pose (inside the limits, all FK ≤ 1e-10), \
         original found {ours_found}/{N}. ik-geo: {:.2} returned per pose ({geo_ls} flagged \
         least-squares in all), {:.2} exact (FK ≤ 1e-10; {:.2} inside the limits), original \
         found {geo_found}/{N}; its best solution's FK error per pose: median {:.1e}, worst {:.1e}",
        c.name,
        ours_n as f64 / m,
        geo_ret as f64 / m,
        geo_exact as f64 / m,
        geo_inside as f64 / m,
        geo_best[N / 2],
        geo_best[N - 1],
    );
}

fn cases() -> [Case; 3] {
    [
        case::<Ur5>(
            "ur5",
            0x5eed_0005,
            ik_geo::robot::three_parallel_two_intersecting,
        ),
        case::<Ta40>("ta40", 0x1c_5eed, ik_geo::robot::spherical_two_parallel),
        case::<OffsetWrist6>("offset_wrist", 0x5eed_0007, ik_geo::robot::two_parallel),
    ]
}

fn bench_all(c: &mut Criterion) {
    let [ur5, ta40, ow] = cases();
    check::<Ur5>(&ur5);
    check::<Ta40>(&ta40);
    check::<OffsetWrist6>(&ow);
    let opw = ta40_opw();
    let opw_poses: Vec<Pose> = ta40.poses.iter().map(to_opw).collect();
    for (case, ours) in [
        (
            &ur5,
            Ur5::ik_all as fn(&Isometry3<f64>, Option<&[f64; 6]>) -> _,
        ),
        (&ta40, Ta40::ik_all),
        (&ow, OffsetWrist6::ik_all),
    ] {
        let mut g = c.benchmark_group(format!("ik_geo_cmp/{}", case.name));
        g.bench_function("ta40", |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % N;
                black_box(ours(black_box(&case.poses[i]), None))
            })
        });
        g.bench_function("ik_geo", |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % N;
                let (r, t) = black_box(case.geo_targets[i]);
                black_box(case.geo.ik(r, t))
            })
        });
        if case.name == "ta40" {
            g.bench_function("rs_opw_kinematics", |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % N;
                    black_box(opw.inverse(black_box(&opw_poses[i])))
                })
            });
        }
        g.finish();
    }
}

/// CPU time of the calling thread (ns): `clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, kept to the
/// nanosecond (`/proc/thread-self/schedstat` advances only at scheduler ticks, 0.8–4 ms here).
fn thread_cpu_ns() -> Option<u64> {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid, writable timespec for the call.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    (rc == 0).then(|| t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64)
}

/// Rounds [`cpu_per_call`] takes the least of (as tests/benches/ik.rs).
const ROUNDS: usize = 10;

/// Per-call CPU time (ns): the least over [`ROUNDS`] rounds of `reps / ROUNDS` calls.
fn cpu_per_call(reps: usize, mut f: impl FnMut(usize)) -> Option<f64> {
    for i in 0..reps / 10 {
        f(i);
    }
    let round = reps / ROUNDS;
    let mut best = f64::INFINITY;
    for _ in 0..ROUNDS {
        let t0 = thread_cpu_ns()?;
        for i in 0..round {
            f(i);
        }
        best = best.min((thread_cpu_ns()? - t0) as f64 / round as f64);
    }
    Some(best)
}

/// Thread-CPU-time rows and the same-run ratios.
fn cpu_time_report(_: &mut Criterion) {
    let [ur5, ta40, ow] = cases();
    let opw = ta40_opw();
    let opw_poses: Vec<Pose> = ta40.poses.iter().map(to_opw).collect();
    println!(
        "\nCPU time per call (CLOCK_THREAD_CPUTIME_ID, least of {ROUNDS} rounds), same poses:"
    );
    let row = |name: &str, ours: Option<f64>, geo: Option<f64>| match (ours, geo) {
        (Some(a), Some(b)) => println!(
            "  {name:<14} ta40 {:>9.3} µs   ik-geo {:>9.3} µs   ik-geo / ta40 = {:.2}",
            a / 1e3,
            b / 1e3,
            b / a
        ),
        _ => println!("  {name:<14} (no thread CPU clock)"),
    };
    let geo = |c: &Case, reps: usize| {
        cpu_per_call(reps, |i| {
            let (r, t) = c.geo_targets[i % N];
            black_box(c.geo.ik(black_box(r), black_box(t)));
        })
    };
    let reps = 200_000;
    row(
        "ur5",
        cpu_per_call(reps, |i| {
            black_box(Ur5::ik_all(black_box(&ur5.poses[i % N]), None));
        }),
        geo(&ur5, reps),
    );
    let t_ta40 = cpu_per_call(reps, |i| {
        black_box(Ta40::ik_all(black_box(&ta40.poses[i % N]), None));
    });
    row("ta40", t_ta40, geo(&ta40, reps));
    if let (Some(a), Some(o)) = (
        t_ta40,
        cpu_per_call(reps, |i| {
            black_box(opw.inverse(black_box(&opw_poses[i % N])));
        }),
    ) {
        println!(
            "  {:<14} rs-opw-kinematics {:>9.3} µs   rs-opw / ta40 = {:.2}",
            "ta40",
            o / 1e3,
            o / a
        );
    }
    row(
        "offset_wrist",
        cpu_per_call(reps / 200, |i| {
            black_box(OffsetWrist6::ik_all(black_box(&ow.poses[i % N]), None));
        }),
        geo(&ow, reps / 200),
    );
}

criterion_group!(benches, bench_all, cpu_time_report);
criterion_main!(benches);
