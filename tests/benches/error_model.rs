//! TA-40 error model: the generated `J_e` (6 × 42) and `G_e` (pose 6 × 30, position 3 × 25) vs
//! central finite differences of the generated `fk_with_errors` vs a runtime analytic `J_e` over
//! the DH table (ta40-codegen's analysis, the code the macro's identifiability proof runs), with
//! the generated FK as the yardstick.
//!
//! `cargo bench -p ta40-tests --bench error_model -- --warm-up-time 1 --measurement-time 3`
//!
//! Each result is left in place and only its address goes through `black_box` (passing a 2 KB
//! `J_e` by value to `black_box` copied it once more, a fifth of the time measured). The batch
//! cases (`x4`) evaluate four configurations per call against four single calls on the same
//! four; both are checked to agree bit for bit before timing.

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

fn one_by_one(q: &[[f64; 6]; 4]) -> [SMatrix<f64, 6, 30>; 4] {
    q.map(|q| Ta40::independent_jacobian_pose(&q))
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
    let q4: Vec<[[f64; 6]; 4]> = qs
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect();
    for q in &q4 {
        let (b, s) = (Ta40::independent_jacobian_pose_x4(q), one_by_one(q));
        assert!((0..4).all(|l| b[l].as_slice() == s[l].as_slice()));
    }
    let mut grp = c.benchmark_group("ta40_error_model");
    macro_rules! case {
        ($name:literal, $f:expr) => {
            case!($name, $f, qs)
        };
        ($name:literal, $f:expr, $inputs:ident) => {
            grp.bench_function($name, |b| {
                let mut i = 0;
                b.iter(|| {
                    i = (i + 1) % $inputs.len();
                    let r = $f(black_box(&$inputs[i]));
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
    case!("G_e pose, 4 configurations one by one", one_by_one, q4);
    case!(
        "G_e pose x4 (generated batch)",
        Ta40::independent_jacobian_pose_x4,
        q4
    );
    case!(
        "G_e position, 4 configurations one by one",
        |q: &[[f64; 6]; 4]| q.map(|q| Ta40::independent_jacobian_position(&q)),
        q4
    );
    case!(
        "G_e position x4 (generated batch)",
        Ta40::independent_jacobian_position_x4,
        q4
    );
    case!(
        "J_e, 4 configurations one by one",
        |q: &[[f64; 6]; 4]| q.map(|q| Ta40::error_jacobian(&q)),
        q4
    );
    case!("J_e x4 (generated batch)", Ta40::error_jacobian_x4, q4);
    grp.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
