//! TA-40 error model: the generated `J_e` (6 × 42) and `G_e` (pose 6 × 30, position 3 × 25) vs
//! central finite differences of the generated `fk_with_errors` vs a runtime analytic `J_e` over
//! the DH table (ta40-codegen's analysis, the code the macro's identifiability proof runs), with
//! the generated FK as the yardstick.
//!
//! `cargo bench -p ta40-tests --bench error_model -- --warm-up-time 1 --measurement-time 3`
//!
//! After criterion's wall-clock figures, the same functions' thread CPU time per call (least of
//! many rounds, see `common/cpu_time.rs`) and their ratios to the generated FK of the same run:
//! the figures to compare when the machine is shared.
//!
//! Each result is left in place and only its address goes through `black_box` (passing a 2 KB
//! `J_e` by value to `black_box` copied it once more, a fifth of the time measured).

#[path = "common/cpu_time.rs"]
mod cpu_time;
use cpu_time::{cpu_per_call, ROUNDS};

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use ta40_codegen::analysis;
use ta40_model::nalgebra::SMatrix;
use ta40_model::Ta40;
use ta40_tests::sample;

const N_Q: usize = 64;

/// The TA-40's DH model as the codegen library holds it, read from the same URDF.
fn runtime_model() -> ta40_codegen::dh::DhModel {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let src = ta40_codegen::attr::Source::Urdf {
        path: "urdf/ta40.urdf".into(),
        base: Some("base_link".into()),
        tip: Some("tool0".into()),
    };
    ta40_codegen::load::load(&src, std::path::Path::new(root))
        .expect("ta40.urdf loads")
        .model
}

fn fd_jacobian(q: &[f64; 6]) -> SMatrix<f64, 6, 42> {
    let h = 1e-7;
    let zero = [0.0; 42];
    let mut j = SMatrix::<f64, 6, 42>::zeros();
    for c in 0..42 {
        let (mut p, mut m) = (zero, zero);
        p[c] = h;
        m[c] = -h;
        let (tp, tm) = (Ta40::fk_with_errors(q, &p), Ta40::fk_with_errors(q, &m));
        let dp = (tp.translation.vector - tm.translation.vector) / (2.0 * h);
        let dr = (tp.rotation * tm.rotation.inverse()).scaled_axis() / (2.0 * h);
        for r in 0..3 {
            j[(r, c)] = dp[r];
            j[(r + 3, c)] = dr[r];
        }
    }
    j
}

fn bench(c: &mut Criterion) {
    let qs = sample::random_qs::<Ta40>(0x3e, N_Q);
    let model = runtime_model();
    for q in &qs {
        let g = Ta40::error_jacobian(q);
        let r = analysis::error_jacobian(&model, q, None);
        let diff =
            (ta40_model::nalgebra::DMatrix::from_column_slice(6, 42, g.as_slice()) - &r).norm();
        assert!(diff < 1e-12, "runtime and generated J_e differ by {diff:e}");
        assert!((fd_jacobian(q) - g).norm() < 1e-6 * g.norm());
    }
    let mut grp = c.benchmark_group("ta40_error_model");
    macro_rules! case {
        ($name:literal, $f:expr) => {
            grp.bench_function($name, |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % N_Q;
                    let r = $f(black_box(&qs[i]));
                    black_box(&r);
                })
            });
        };
    }
    case!("fk (generated)", Ta40::fk);
    case!("J_e (generated)", Ta40::error_jacobian);
    case!("G_e pose (generated)", Ta40::independent_jacobian_pose);
    case!(
        "G_e position (generated)",
        Ta40::independent_jacobian_position
    );
    case!("J_e at estimate (generated)", |q| Ta40::error_jacobian_at(
        q,
        &[1e-3; 42]
    ));
    case!("J_e runtime analytic (DH table)", |q: &[f64; 6]| {
        analysis::error_jacobian(&model, q, None)
    });
    case!("J_e finite differences", fd_jacobian);
    grp.finish();
}

/// Thread CPU time per call and the ratio to the generated FK, measured back to back.
fn cpu_time_report(_: &mut Criterion) {
    let qs = sample::random_qs::<Ta40>(0x3e, N_Q);
    let eps = [1e-3; 42];
    let reps = 400_000;
    macro_rules! row {
        ($f:expr) => {
            cpu_per_call(reps, |i| {
                let r = $f(black_box(&qs[i % N_Q]));
                black_box(&r);
            })
        };
    }
    let fk = row!(Ta40::fk);
    let rows = [
        ("fk (generated)", fk),
        ("J_e (generated)", row!(Ta40::error_jacobian)),
        (
            "G_e pose (generated)",
            row!(Ta40::independent_jacobian_pose),
        ),
        (
            "G_e position (generated)",
            row!(Ta40::independent_jacobian_position),
        ),
        (
            "J_e at estimate (generated)",
            row!(|q| Ta40::error_jacobian_at(q, &eps)),
        ),
        (
            "fk_with_errors (generated)",
            row!(|q| Ta40::fk_with_errors(q, &eps)),
        ),
        ("frames (generated)", row!(Ta40::frames)),
    ];
    println!("\nCPU time per call (CLOCK_THREAD_CPUTIME_ID, least of {ROUNDS} rounds), same run:");
    for (name, t) in rows {
        match (t, fk) {
            (Some(ns), Some(f)) => println!(
                "  ta40_error_model/{name:<30} {ns:>8.1} ns  = {:.2} × fk",
                ns / f
            ),
            _ => println!("  ta40_error_model/{name:<30} (no thread CPU clock)"),
        }
    }
}

criterion_group!(benches, bench, cpu_time_report);
criterion_main!(benches);
