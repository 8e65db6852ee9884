//! For every description: generated `fk` = the independent oracle (the URDF's own chain, or the
//! YAML's DH product) = a plain runtime DH product over the emitted table, at 1,000 seeded random
//! configurations inside the limits, to 1e-12 m and 1e-12 rad; `fk_matrix` (the same pose as a
//! homogeneous matrix) = the oracle too.

use ta40_tests::compare::{assert_pose_eq, matrix};
use ta40_tests::oracle::{dh::dh_product, Oracle};
use ta40_tests::{for_each_model, sample, Model, TOL_M, TOL_RAD};

const SAMPLES: usize = 1000;

fn check<M: Model>(checked: &mut Vec<&'static str>) {
    let oracle = Oracle::for_model::<M>();
    let base = matrix(&M::base());
    let tool = matrix(&M::tool());
    let mut rng = sample::rng(0x7a40_f00d ^ M::DOF as u64);
    for k in 0..SAMPLES {
        let q = sample::random_q::<M>(&mut rng);
        let q_s: &[f64] = q.as_ref();
        let generated = matrix(&M::fk(&q));
        let generated_matrix = M::fk_matrix(&q);
        let from_file = oracle.fk(q_s);
        // The table walks one value per DH row (a `<mimic>` row follows its leader).
        let rows = ta40_model::row_values(M::row_joints(), q_s);
        let from_table = dh_product(M::dh(), &base, &tool, &rows);
        let at = |what: &str| format!("{} sample {k} q = {q_s:?}: {what}", M::RUST_NAME);
        assert_pose_eq(
            &generated,
            &from_file,
            TOL_M,
            TOL_RAD,
            &at("generated fk vs oracle"),
        );
        assert_pose_eq(
            &generated_matrix,
            &from_file,
            TOL_M,
            TOL_RAD,
            &at("generated fk_matrix vs oracle"),
        );
        assert_eq!(
            generated_matrix.fixed_view::<1, 4>(3, 0),
            nalgebra::Matrix1x4::new(0.0, 0.0, 0.0, 1.0),
            "{}",
            at("fk_matrix's last row")
        );
        assert_pose_eq(
            &from_table,
            &from_file,
            TOL_M,
            TOL_RAD,
            &at("emitted DH table vs oracle"),
        );
        assert_pose_eq(
            &generated,
            &from_table,
            TOL_M,
            TOL_RAD,
            &at("generated fk vs emitted DH table"),
        );
    }
    checked.push(M::RUST_NAME);
}

#[test]
fn generated_fk_equals_oracle_and_emitted_table_for_every_description() {
    let mut checked = Vec::new();
    for_each_model!(check, &mut checked);
    assert_eq!(checked, ta40_tests::NAMES);
}

/// The generated pose is a proper rigid transform (its rotation is orthonormal to rounding).
fn orthonormal<M: Model>() {
    let mut rng = sample::rng(17);
    for _ in 0..100 {
        let q = sample::random_q::<M>(&mut rng);
        let r = M::fk(&q).rotation.to_rotation_matrix().into_inner();
        let e = (r.transpose() * r - nalgebra::Matrix3::identity()).norm();
        assert!(e < 1e-14, "{}: RᵀR − I = {e:e}", M::RUST_NAME);
        assert!((r.determinant() - 1.0).abs() < 1e-14, "{}", M::RUST_NAME);
    }
}

#[test]
fn generated_rotation_is_orthonormal() {
    for_each_model!(orthonormal);
}
