//! `urdf/ta40.urdf` and `urdf/ta40.dh.yaml` describe the same arm (the assumed TA-40 geometry): the same DH
//! table (rows to 1e-12), the same base, tool and limits, the same FK (1e-12) — and the model
//! shipped in ta40-model is the URDF one.

use ta40_model::{Robot, Ta40};
use ta40_tests::compare::{assert_pose_eq, matrix};
use ta40_tests::{sample, Ta40Dh, Ta40Urdf, TOL_M, TOL_RAD};

#[test]
fn same_dh_table() {
    for (i, (u, d)) in Ta40Urdf::DH.iter().zip(&Ta40Dh::DH).enumerate() {
        assert_eq!(u.kind, d.kind, "row {}", i + 1);
        for (what, a, b) in [
            ("theta", u.theta, d.theta),
            ("d", u.d, d.d),
            ("a", u.a, d.a),
            ("alpha", u.alpha, d.alpha),
        ] {
            assert!(
                (a - b).abs() <= 1e-12,
                "row {} {what}: urdf {a} vs yaml {b}",
                i + 1
            );
        }
    }
    assert_eq!(Ta40Urdf::DH.len(), Ta40Dh::DH.len());
}

#[test]
fn same_base_tool_and_limits() {
    for (what, a, b) in [
        ("base", Ta40Urdf::BASE, Ta40Dh::BASE),
        ("tool", Ta40Urdf::TOOL, Ta40Dh::TOOL),
    ] {
        assert_pose_eq(&matrix(&a), &matrix(&b), TOL_M, TOL_RAD, what);
    }
    for (u, d) in Ta40Urdf::JOINTS.iter().zip(&Ta40Dh::JOINTS) {
        assert_eq!(u.kind, d.kind);
        match (u.limits, d.limits) {
            (None, None) => {}
            (Some(a), Some(b)) => assert!(
                (a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12,
                "{} {a:?} vs {} {b:?}",
                u.name,
                d.name
            ),
            (a, b) => panic!("{} {a:?} vs {} {b:?}", u.name, d.name),
        }
    }
}

#[test]
fn same_fk() {
    let mut rng = sample::rng(40);
    for k in 0..1000 {
        let q = sample::random_q::<Ta40Urdf>(&mut rng);
        assert_pose_eq(
            &matrix(&Ta40Urdf::fk(&q)),
            &matrix(&Ta40Dh::fk(&q)),
            TOL_M,
            TOL_RAD,
            &format!("sample {k} q = {q:?}"),
        );
        assert_eq!(
            Ta40::fk(&q),
            Ta40Urdf::fk(&q),
            "ta40_model::Ta40 is the URDF model"
        );
    }
}

#[test]
fn zero_pose_is_the_documented_one() {
    // urdf/ta40.urdf: flange centre at (0.990, 0, 1.075), z out of the flange (+x), x up (+z).
    let t = Ta40Dh::fk(&[0.0; 6]);
    let v = nalgebra::Vector3::new;
    assert!((t.translation.vector - v(0.99, 0.0, 1.075)).norm() < 1e-12);
    assert!((t.rotation * v(0.0, 0.0, 1.0) - v(1.0, 0.0, 0.0)).norm() < 1e-12);
    assert!((t.rotation * v(1.0, 0.0, 0.0) - v(0.0, 0.0, 1.0)).norm() < 1e-12);
    assert_eq!(<Ta40 as Robot>::DOF, 6);
}
