//! Completeness of a generated analytic IK against the description's own oracle (the DH-YAML or
//! URDF file read independently of the compiler, `ta40_tests::oracle`): targets are the oracle's
//! FK at random configurations inside the limits, every returned solution must reproduce the
//! target through the oracle to 1e-10 m / rad, and the configuration must be among the
//! solutions; misses are reported with the distance from a singularity (σ_min of the geometric
//! Jacobian).

use super::families::{sigma_min, Stats};
use super::*;
use ta40_model::nalgebra::{Matrix3, Matrix4, Rotation3, Translation3, UnitQuaternion};

/// The oracle's homogeneous matrix as an isometry.
pub(super) fn pose(m: &Matrix4<f64>) -> Isometry3<f64> {
    let r = Rotation3::from_matrix(&Matrix3::from_fn(|i, j| m[(i, j)]));
    Isometry3::from_parts(
        Translation3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

/// `count` random configurations of `R`, targets and checks through `oracle` (see the module).
pub(super) fn round_trip_oracle<R: AnalyticIk<Joints = [f64; 6]>>(
    oracle: &dyn Fn(&[f64]) -> Matrix4<f64>,
    count: usize,
    seed: u64,
) -> Stats {
    let mut rng = Rng::new(seed);
    let mut s = Stats {
        poses: count,
        solutions: 0,
        worst: 0.0,
        misses: Vec::new(),
    };
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = pose(&oracle(&q));
        let sols = R::ik_analytic(&x, Some(&q)).expect("analytic solver");
        s.solutions += sols.len();
        for sol in sols.iter() {
            assert!(within_limits::<R>(sol), "{} #{k}: {sol:?} outside", R::NAME);
            let (p, o) = pose_err(&pose(&oracle(sol)), &x);
            s.worst = s.worst.max(p).max(o);
            assert!(
                p <= 1e-10 && o <= 1e-10,
                "{} #{k}: oracle FK(IK(x)) off by {p:e} m, {o:e} rad (q = {q:?}, {sol:?})",
                R::NAME
            );
        }
        if !sols.iter().any(|f| joint_dist::<R>(f, &q) < 1e-8) {
            s.misses.push((k, sigma_min::<R>(&q)));
        }
    }
    s
}
