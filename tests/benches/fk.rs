//! TA-40 forward kinematics: the generated straight-line `Ta40::fk` (and `Ta40::fk_matrix`, the
//! same pose as a homogeneous matrix, no quaternion) vs a plain runtime DH loop over the same
//! table (nalgebra isometries) vs the `k` crate on the same URDF.
//!
//! `cargo bench -p ta40-tests --bench fk -- --warm-up-time 1 --measurement-time 3`
//!
//! Every variant evaluates the same 64 seeded random configurations in turn; the inputs and the
//! outputs go through `black_box`. Before timing, the three are checked to agree (1e-12).
//!
//! `generated_pinocchio_inputs` feeds the generated FK the configurations of the Pinocchio
//! timer that `bench/fk_vs_pinocchio.sh` runs (its loop writes `q[0] = 1e-3·(i mod 100)` just
//! before each call, the other q_i = 0.1·i stay: every branch in `sincos` and the quaternion
//! conversion is predicted, and the call reads q right after a store to it).
//! `bench/fk_vs_pinocchio.sh` compares both patterns with Pinocchio in the same run, on the
//! TA-40 and on the UR5 (group `ur5_fk`).

#[path = "common/cpu_time.rs"]
mod cpu_time;
use cpu_time::{cpu_per_call, ROUNDS};

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use ta40_model::{Robot, Ta40};
use ta40_tests::oracle::dh::dh_loop_isometry;
use ta40_tests::sample;

const N_Q: usize = 64;
const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../urdf/ta40.urdf");

fn qs() -> Vec<[f64; 6]> {
    sample::random_qs::<Ta40>(0xbe4c, N_Q)
}

/// The `k` chain on ta40.urdf, evaluated as its documentation shows: set the joint positions,
/// update the transforms, read the tool0 link's world pose.
struct KChain {
    chain: k::Chain<f64>,
    tool0: k::Node<f64>,
}

impl KChain {
    fn new() -> KChain {
        let chain = k::Chain::<f64>::from_urdf_file(URDF).expect("k reads ta40.urdf");
        let tool0 = chain.find_link("tool0").expect("tool0 link").clone();
        KChain { chain, tool0 }
    }

    fn fk(&self, q: &[f64; 6]) -> k::nalgebra::Isometry3<f64> {
        self.chain
            .set_joint_positions(q)
            .expect("6 joints within limits");
        self.chain.update_transforms();
        self.tool0.world_transform().expect("updated")
    }
}

/// The three implementations agree before any of them is timed.
fn check(kc: &KChain, qs: &[[f64; 6]]) {
    for q in qs {
        let g = Ta40::fk(q);
        let r = dh_loop_isometry(Ta40::dh(), &Ta40::BASE, &Ta40::TOOL, q);
        let kt = kc.fk(q);
        let kp = kt.translation.vector;
        let kq = kt.rotation.quaternion();
        let k_as_ours = ta40_model::nalgebra::Isometry3::from_parts(
            ta40_model::nalgebra::Translation3::new(kp.x, kp.y, kp.z),
            ta40_model::nalgebra::UnitQuaternion::new_unchecked(
                ta40_model::nalgebra::Quaternion::new(kq.w, kq.i, kq.j, kq.k),
            ),
        );
        let m = Ta40::fk_matrix(q);
        let dm = (m - g.to_homogeneous()).abs().max();
        assert!(dm < 1e-14, "fk_matrix differs from fk at {q:?}: {dm:e}");
        for (what, other) in [("runtime DH loop", r), ("k", k_as_ours)] {
            let dp = (g.translation.vector - other.translation.vector).norm();
            let dr = g.rotation.angle_to(&other.rotation);
            assert!(
                dp < 1e-12 && dr < 1e-12,
                "{what} differs at {q:?}: {dp:e} m, {dr:e} rad"
            );
        }
    }
}

fn bench_fk(c: &mut Criterion) {
    let qs = qs();
    let kc = KChain::new();
    check(&kc, &qs);
    let rows = Ta40::dh();
    let (base, tool) = (Ta40::base(), Ta40::tool());

    let mut g = c.benchmark_group("ta40_fk");
    g.bench_function("generated", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N_Q;
            black_box(Ta40::fk(black_box(&qs[i])))
        })
    });
    g.bench_function("generated_matrix", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N_Q;
            black_box(Ta40::fk_matrix(black_box(&qs[i])))
        })
    });
    g.bench_function("generated_pinocchio_inputs", |b| {
        // Joint 6 is continuous: Pinocchio's q holds (cos, sin) = (0.6, 0.7) for it.
        let mut q = [0.0, 0.2, 0.3, 0.4, 0.5, 0.7f64.atan2(0.6)];
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % 100;
            q[0] = 1e-3 * i as f64;
            black_box(Ta40::fk(black_box(&q)))
        })
    });
    g.bench_function("runtime_dh_loop", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N_Q;
            black_box(dh_loop_isometry(
                black_box(rows),
                &base,
                &tool,
                black_box(&qs[i]),
            ))
        })
    });
    g.bench_function("k_crate", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N_Q;
            black_box(kc.fk(black_box(&qs[i])))
        })
    });
    g.finish();
}

/// The UR5 of urdf/ur5.urdf: random q, and the Pinocchio timer's pattern (all six joints
/// revolute there: q_i = 0.1·i, q_1 cycling).
fn bench_ur5(c: &mut Criterion) {
    use ta40_tests::models::Ur5;
    let qs = sample::random_qs::<Ur5>(0xbe4d, N_Q);
    for q in &qs {
        let d = (Ur5::fk(q).to_homogeneous()
            - dh_loop_isometry(Ur5::dh(), &Ur5::BASE, &Ur5::TOOL, q).to_homogeneous())
        .abs()
        .max();
        assert!(d < 1e-12, "UR5 fk differs from the DH loop at {q:?}: {d:e}");
    }
    let mut g = c.benchmark_group("ur5_fk");
    g.bench_function("generated", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % N_Q;
            black_box(Ur5::fk(black_box(&qs[i])))
        })
    });
    g.bench_function("generated_pinocchio_inputs", |b| {
        let mut q = [0.0, 0.2, 0.3, 0.4, 0.5, 0.6f64];
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % 100;
            q[0] = 1e-3 * i as f64;
            black_box(Ur5::fk(black_box(&q)))
        })
    });
    g.finish();
}

/// Thread CPU time per call of the generated FKs on both input patterns, back to back.
fn cpu_time_report(_: &mut Criterion) {
    use ta40_tests::models::Ur5;
    let qs = qs();
    let ur5 = sample::random_qs::<Ur5>(0xbe4d, N_Q);
    let reps = 1_000_000;
    let random = |f: fn(&[f64; 6]) -> ta40_model::nalgebra::Isometry3<f64>, qs: &[[f64; 6]]| {
        cpu_per_call(reps, |i| {
            black_box(f(black_box(&qs[i % N_Q])));
        })
    };
    let pinocchio = |f: fn(&[f64; 6]) -> ta40_model::nalgebra::Isometry3<f64>, q0: [f64; 6]| {
        let mut q = q0;
        cpu_per_call(reps, |i| {
            q[0] = 1e-3 * (i % 100) as f64;
            black_box(f(black_box(&q)));
        })
    };
    let rows = [
        ("ta40_fk/generated", random(Ta40::fk, &qs)),
        (
            "ta40_fk/generated_pinocchio_inputs",
            pinocchio(Ta40::fk, [0.0, 0.2, 0.3, 0.4, 0.5, 0.7f64.atan2(0.6)]),
        ),
        ("ur5_fk/generated", random(Ur5::fk, &ur5)),
        (
            "ur5_fk/generated_pinocchio_inputs",
            pinocchio(Ur5::fk, [0.0, 0.2, 0.3, 0.4, 0.5, 0.6]),
        ),
    ];
    println!("\nCPU time per call (CLOCK_THREAD_CPUTIME_ID, least of {ROUNDS} rounds), same run:");
    for (name, t) in rows {
        match t {
            Some(ns) => println!("  {name:<36} {ns:>7.1} ns"),
            None => println!("  {name:<36} (no thread CPU clock)"),
        }
    }
}

criterion_group!(benches, bench_fk, bench_ur5, cpu_time_report);
criterion_main!(benches);
