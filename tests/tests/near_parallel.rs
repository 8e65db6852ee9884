//! Nearly parallel and anti-parallel consecutive axes, from exactly parallel
//! through 1e-12 … 1e-3 rad (`tests/near_parallel/`: in the plane of the two axes, and both in
//! and out of it),
//! compiled by the derive and checked on the *generated* code against independent oracles:
//! - `fk` against the URDF's own chain (urdf-rs, `ta40_tests::oracle`): ≤ 1e-10 m / rad;
//! - `fk_with_errors` against central finite differences for `J_e`;
//! - `J_e ε = G_e ε*` (Eq. 2.5.6) for both kinds on random ε: the elimination through `K_i`;
//! - the kept counts against the numerical rank of the stacked `J_e` (SVD);
//! - the IK's precomputed calibrated chain (which reads the DH rows at run time) against the
//!   generated `fk_with_errors`.

use nalgebra::{DMatrix, Isometry3};
use rand::RngExt;
use ta40_model::{ErrorModel, FixedMatrix, FixedVector, Measurement};
use ta40_tests::compare::{matrix, pose_error};
use ta40_tests::oracle::urdf::UrdfOracle;
use ta40_tests::sample::{random_q, rng};

macro_rules! sweep {
    ($($ty:ident = $file:literal, $beta:expr, $snapped:expr;)*) => {
        $(
            #[derive(ta40_model::Robot)]
            #[robot(urdf = $file)]
            struct $ty;
        )*

        #[test]
        fn generated_code_is_exact_and_counted_for_every_misalignment() {
            let mut report = Vec::new();
            $( report.push(check::<$ty>($file, $beta, $snapped)); )*
            for r in &report {
                eprintln!("{r}");
            }
        }
    };
}

sweep! {
    Par0 = "near_parallel/parallel_0.urdf", 0.0, false;
    Par1e12 = "near_parallel/parallel_1e-12.urdf", 1e-12, true;
    Par1e10 = "near_parallel/parallel_1e-10.urdf", 1e-10, true;
    Par1e9 = "near_parallel/parallel_1e-9.urdf", 1e-9, true;
    Par1e8 = "near_parallel/parallel_1e-8.urdf", 1e-8, true;
    Par3e8 = "near_parallel/parallel_3e-8.urdf", 3e-8, true;
    Par1e6 = "near_parallel/parallel_1e-6.urdf", 1e-6, true;
    Par1e4 = "near_parallel/parallel_1e-4.urdf", 1e-4, false;
    Par1e3 = "near_parallel/parallel_1e-3.urdf", 1e-3, false;
    Anti0 = "near_parallel/antiparallel_0.urdf", 0.0, false;
    Anti1e12 = "near_parallel/antiparallel_1e-12.urdf", 1e-12, true;
    Anti1e10 = "near_parallel/antiparallel_1e-10.urdf", 1e-10, true;
    Anti1e9 = "near_parallel/antiparallel_1e-9.urdf", 1e-9, true;
    Anti1e8 = "near_parallel/antiparallel_1e-8.urdf", 1e-8, true;
    Anti3e8 = "near_parallel/antiparallel_3e-8.urdf", 3e-8, true;
    Anti1e6 = "near_parallel/antiparallel_1e-6.urdf", 1e-6, true;
    Anti1e4 = "near_parallel/antiparallel_1e-4.urdf", 1e-4, false;
    Anti1e3 = "near_parallel/antiparallel_1e-3.urdf", 1e-3, false;
}

/// `[Δp; δφ]` of `a` relative to `b` (the error model's convention).
fn delta(a: &Isometry3<f64>, b: &Isometry3<f64>) -> [f64; 6] {
    let dp = a.translation.vector - b.translation.vector;
    let w = (a.rotation * b.rotation.inverse()).scaled_axis();
    [dp.x, dp.y, dp.z, w.x, w.y, w.z]
}

/// Numerical rank of `J_e` stacked over `poses` random configurations (rows 6 or 3), columns
/// scaled to unit norm, singular values above 1e-9 of the largest.
fn stacked_rank<M: ErrorModel>(rows: usize, poses: usize) -> usize {
    let mut r = rng(5);
    let mut j = DMatrix::zeros(rows * poses, M::N_ERRORS);
    for k in 0..poses {
        let je = M::error_jacobian(&random_q::<M>(&mut r));
        for c in 0..M::N_ERRORS {
            for i in 0..rows {
                j[(rows * k + i, c)] = je.as_slice()[6 * c + i];
            }
        }
    }
    for mut c in j.column_iter_mut() {
        let n = c.norm();
        if n > 0.0 {
            c /= n;
        }
    }
    let sv = j.singular_values();
    let max = sv.max();
    sv.iter().filter(|&&s| s > 1e-9 * max).count()
}

fn check<M: ErrorModel>(file: &str, beta: f64, snapped: bool) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let oracle = UrdfOracle::from_file(&path, None, None).unwrap();
    // The pair is snapped (K_2 after row 2) below ~3e-5 rad here, else the table is exact.
    assert_eq!(
        M::dh()[1].post.is_some(),
        snapped,
        "{file}: {:?}",
        M::dh()[1]
    );
    let mut r = rng(0x9a11);
    let mut worst: (f64, f64) = (0.0, 0.0);
    let mut worst_jac: f64 = 0.0;
    let mut worst_red: f64 = 0.0;
    for _ in 0..500 {
        let q = random_q::<M>(&mut r);
        let (dp, dr) = pose_error(&matrix(&M::fk(&q)), &oracle.fk(q.as_ref()));
        worst = (worst.0.max(dp), worst.1.max(dr));
        let zero = M::Errors::zeros();
        let (dp, dr) = pose_error(&matrix(&M::fk_with_errors(&q, &zero)), &matrix(&M::fk(&q)));
        assert!(
            dp <= 1e-12 && dr <= 1e-12,
            "{file}: fk_with_errors(q, 0) ≠ fk(q)"
        );
    }
    for _ in 0..20 {
        let q = random_q::<M>(&mut r);
        let je = M::error_jacobian(&q);
        // J_e against central differences of the generated fk_with_errors, relative to the
        // largest entry (at 1e-4 rad the exact table's common normal is ~4 km away).
        let h = 1e-6;
        let big = je.as_slice().iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for c in 0..M::N_ERRORS {
            let (mut ep, mut em) = (M::Errors::zeros(), M::Errors::zeros());
            ep.as_mut()[c] = h;
            em.as_mut()[c] = -h;
            let d = delta(&M::fk_with_errors(&q, &ep), &M::fk_with_errors(&q, &em));
            for (i, v) in d.iter().enumerate() {
                worst_jac = worst_jac.max((v / (2.0 * h) - je.as_slice()[6 * c + i]).abs() / big);
            }
        }
        // J_e ε = G_e ε* on random ε, both kinds.
        let mut eps = M::Errors::zeros();
        for v in eps.as_mut() {
            *v = 1e-3 * (r.random_range(-1.0..1.0));
        }
        let full: Vec<f64> = (0..6)
            .map(|i| {
                (0..M::N_ERRORS)
                    .map(|c| je.as_slice()[6 * c + i] * eps.as_ref()[c])
                    .sum()
            })
            .collect();
        let gp = M::independent_jacobian_pose(&q);
        let sp = M::reduce_pose(&eps);
        let gq = M::independent_jacobian_position(&q);
        let sq = M::reduce_position(&eps);
        for (i, &f) in full.iter().enumerate() {
            let vp: f64 = (0..sp.as_ref().len())
                .map(|c| gp.as_slice()[6 * c + i] * sp.as_ref()[c])
                .sum();
            worst_red = worst_red.max((vp - f).abs() / big);
            if i < 3 {
                let vq: f64 = (0..sq.as_ref().len())
                    .map(|c| gq.as_slice()[3 * c + i] * sq.as_ref()[c])
                    .sum();
                worst_red = worst_red.max((vq - f).abs() / big);
            }
        }
    }
    // The runtime DH loop of the calibrated IK chain, with random errors.
    let mut eps = M::Errors::zeros();
    for v in eps.as_mut() {
        *v = 1e-3 * r.random_range(-1.0..1.0);
    }
    let chain = ta40_model::ik::CalibratedChain::<M>::new(&eps).unwrap();
    for _ in 0..100 {
        let q = random_q::<M>(&mut r);
        let (dp, dr) = pose_error(
            &matrix(&chain.fk(&q)),
            &matrix(&M::fk_with_errors(&q, &eps)),
        );
        // (1e-10: at 1e-4 rad the exact table has d ≈ 4 km and rounds to ~1e-12 m.)
        assert!(
            dp <= 1e-10 && dr <= 1e-12,
            "{file}: calibrated chain off by {dp:e} m, {dr:e} rad"
        );
    }
    assert!(
        worst.0 <= 1e-10 && worst.1 <= 1e-10,
        "{file}: generated fk off the URDF by {worst:?}"
    );
    assert!(
        worst_jac < 1e-8,
        "{file}: J_e vs finite differences {worst_jac:e} (relative)"
    );
    assert!(
        worst_red < 1e-12,
        "{file}: J_e ε − G_e ε* = {worst_red:e} (relative)"
    );
    let (kp, kq) = (
        M::kept(Measurement::Pose).len(),
        M::kept(Measurement::Position).len(),
    );
    assert_eq!(kp, 22, "{file}");
    assert_eq!(
        kp,
        stacked_rank::<M>(6, 40),
        "{file}: pose count vs numerical rank"
    );
    assert_eq!(
        kq,
        stacked_rank::<M>(3, 60),
        "{file}: position count vs numerical rank"
    );
    format!(
        "{file}: β = {beta:e}, K_2 {}: fk vs URDF {:.1e} m / {:.1e} rad, J_e vs FD {worst_jac:.1e}, J_e ε − G_e ε* {worst_red:.1e}, counts {kp} / {kq}",
        if snapped { "kept" } else { "none" },
        worst.0,
        worst.1
    )
}
