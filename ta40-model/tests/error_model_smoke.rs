//! The TA-40's generated error model against finite differences of its own `fk_with_errors`
//! (the cross-description suite lives in `tests/`).

use ta40_model::nalgebra::{SMatrix, UnitQuaternion, Vector3};
use ta40_model::{ErrorModel, Measurement, Ta40};

fn q_of(k: usize) -> [f64; 6] {
    let mut q = [0.0; 6];
    for (i, v) in q.iter_mut().enumerate() {
        *v = ((k * 7 + i * 13) as f64 * 0.37).sin() * 1.2;
    }
    q
}

fn eps_of(k: usize, scale: f64) -> [f64; 42] {
    let mut e = [0.0; 42];
    for (i, v) in e.iter_mut().enumerate() {
        *v = ((k * 31 + i * 17) as f64 * 0.91).sin() * scale;
    }
    e
}

/// ΔX = [Δp; δφ] between two poses, δφ in the world frame.
fn delta(
    a: &ta40_model::nalgebra::Isometry3<f64>,
    b: &ta40_model::nalgebra::Isometry3<f64>,
) -> [f64; 6] {
    let dp: Vector3<f64> = a.translation.vector - b.translation.vector;
    let dr: UnitQuaternion<f64> = a.rotation * b.rotation.inverse();
    let w = dr.scaled_axis();
    [dp.x, dp.y, dp.z, w.x, w.y, w.z]
}

fn fd_jacobian(q: &[f64; 6], at: &[f64; 42]) -> SMatrix<f64, 6, 42> {
    let h = 1e-6;
    let mut j = SMatrix::<f64, 6, 42>::zeros();
    let base = Ta40::fk_with_errors(q, at);
    for c in 0..42 {
        let (mut p, mut m) = (*at, *at);
        p[c] += h;
        m[c] -= h;
        let dp = delta(&Ta40::fk_with_errors(q, &p), &base);
        let dm = delta(&Ta40::fk_with_errors(q, &m), &base);
        for r in 0..6 {
            j[(r, c)] = (dp[r] - dm[r]) / (2.0 * h);
        }
    }
    j
}

#[test]
fn jacobian_matches_finite_differences_nominal_and_errored() {
    for k in 0..5 {
        let q = q_of(k);
        let j = Ta40::error_jacobian(&q);
        let fd = fd_jacobian(&q, &[0.0; 42]);
        assert!(
            (j - fd).norm() <= 1e-6 * j.norm(),
            "nominal k={k}: {}",
            (j - fd).norm()
        );
        let e = eps_of(k, 2e-2);
        let ja = Ta40::error_jacobian_at(&q, &e);
        let fda = fd_jacobian(&q, &e);
        assert!(
            (ja - fda).norm() <= 1e-6 * ja.norm(),
            "errored k={k}: {}",
            (ja - fda).norm()
        );
        assert!((ja - j).norm() > 1e-4, "errors must change the Jacobian");
    }
}

#[test]
fn independent_jacobian_reproduces_full() {
    for k in 0..10 {
        let q = q_of(k);
        let e = eps_of(k + 3, 1.0);
        let je = SMatrix::<f64, 6, 42>::from(Ta40::error_jacobian(&q));
        let full = je * ta40_model::nalgebra::SVector::<f64, 42>::from(e);
        let gp = Ta40::independent_jacobian_pose(&q)
            * ta40_model::nalgebra::SVector::<f64, 30>::from(Ta40::reduce_pose(&e));
        assert!(
            (full - gp).norm() <= 1e-12 * full.norm(),
            "pose {}",
            (full - gp).norm()
        );
        let gq = Ta40::independent_jacobian_position(&q)
            * ta40_model::nalgebra::SVector::<f64, 25>::from(Ta40::reduce_position(&e));
        let top = full.fixed_rows::<3>(0).into_owned();
        assert!(
            (top - gq).norm() <= 1e-12 * top.norm(),
            "position {}",
            (top - gq).norm()
        );
    }
    assert_eq!(Ta40::independent_count(Measurement::Pose), 30);
    assert_eq!(Ta40::independent_count(Measurement::Position), 25);
}
