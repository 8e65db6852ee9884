//! The special geometries the issue asks to search for a disagreement between the analytic rules
//! and the numerical rank: coincident consecutive axes, the measured point on several axes,
//! parallel (and more than three) prismatic joints, planar arms. The rules hold on all of them
//! (and on every random special-value table the property tests draw); the only descriptions the
//! check rejects are ones whose joint ranges are too narrow to excite the errors.

use super::models::{joint, model, ta40};
use super::*;
use crate::dh::JointKind::{Prismatic as Pr, Revolute as Rv};
use nalgebra::Vector3;

/// `(name, model, expected (pose, position) counts)`.
fn geometries() -> Vec<(&'static str, DhModel, (usize, usize))> {
    let r = |d, a, alpha| joint(Rv, 0.0, d, a, alpha, None);
    let p = |theta, alpha| joint(Pr, theta, 0.0, 0.0, alpha, Some((-0.5, 0.5)));
    vec![
        (
            "RRR, joints 1 and 2 coaxial (a1 = 0, α1 = 0), point off axis 3",
            model(
                "coax12",
                vec![r(0.2, 0.0, 0.0), r(0.0, 0.4, 90.0), r(0.0, 0.3, 0.0)],
                Vector3::new(0.1, 0.0, 0.0),
            ),
            (18, 15),
        ),
        (
            "RRR all coaxial, point off the axis",
            model(
                "coax123_off",
                vec![r(0.2, 0.0, 0.0), r(0.1, 0.0, 0.0), r(0.3, 0.0, 0.0)],
                Vector3::new(0.2, 0.0, 0.1),
            ),
            (18, 15),
        ),
        (
            "RRR all coaxial, point on the common axis (walk back through all three)",
            model(
                "coax123_on",
                vec![r(0.2, 0.0, 0.0), r(0.1, 0.0, 0.0), r(0.3, 0.0, 0.0)],
                Vector3::new(0.0, 0.0, 0.1),
            ),
            (18, 9),
        ),
        (
            "RRRR, all four axes through one point, the measured point",
            model(
                "concurrent4",
                vec![
                    r(0.0, 0.0, 90.0),
                    r(0.0, 0.0, -90.0),
                    r(0.0, 0.0, 90.0),
                    r(0.0, 0.0, 0.0),
                ],
                Vector3::zeros(),
            ),
            (22, 11),
        ),
        (
            "6R spherical wrist with joint 4 coaxial with joint 6 at q5 = 0 only",
            model(
                "wrist_offset",
                vec![
                    r(0.3, 0.1, -90.0),
                    r(0.0, 0.5, 0.0),
                    r(0.0, 0.0, -90.0),
                    r(0.4, 0.0, 90.0),
                    r(0.0, 0.0, -90.0),
                    r(0.1, 0.0, 0.0),
                ],
                Vector3::zeros(),
            ),
            (30, 25),
        ),
        (
            "PPP, all parallel",
            model(
                "ppp_parallel",
                vec![p(0.0, 0.0), p(0.0, 0.0), p(0.0, 0.0)],
                Vector3::new(0.1, 0.2, 0.3),
            ),
            (12, 9),
        ),
        (
            "PPPP, four prismatic joints (more than three directions)",
            model(
                "pppp",
                vec![p(0.0, 90.0), p(90.0, 90.0), p(0.0, 90.0), p(30.0, 45.0)],
                Vector3::new(0.1, 0.0, 0.0),
            ),
            (14, 11),
        ),
        (
            "PRP, both prismatic axes parallel to the revolute one",
            model(
                "prp_parallel",
                vec![p(0.0, 0.0), r(0.0, 0.3, 0.0), p(0.0, 0.0)],
                Vector3::new(0.0, 0.0, 0.1),
            ),
            (14, 11),
        ),
        (
            "RPR, cylindrical pair (prismatic along the revolute axis), point on axis 3",
            model(
                "cylindrical",
                vec![r(0.0, 0.0, 0.0), p(0.0, 90.0), r(0.1, 0.0, 0.0)],
                Vector3::new(0.0, 0.0, 0.05),
            ),
            (16, 11),
        ),
        (
            "RRR planar (all axes parallel), point at frame 3's origin",
            model(
                "planar3",
                vec![r(0.0, 0.4, 0.0), r(0.0, 0.3, 0.0), r(0.0, 0.2, 0.0)],
                Vector3::zeros(),
            ),
            (18, 15),
        ),
    ]
}

#[test]
fn special_geometries_agree_with_the_numerical_rank() {
    for (what, m, (pose, position)) in geometries() {
        for rel in [false, true] {
            for (kind, count) in [(Measurement::Pose, pose), (Measurement::Position, position)] {
                let red = eliminate(&m, kind, rel);
                let chk = check_identifiability(&m, &red, rel, 30);
                assert!(chk.is_ok(), "{what}: {}", chk.message(&m.name));
                if !rel {
                    assert_eq!(red.count(), count, "{what} {kind:?}");
                }
                for k in 0..3 {
                    let q = m.sample_q(50 + k);
                    let eps = random_eps(m.dof(), rel, 1e-3, k);
                    assert!(identity_error(&m, &red, &q, &eps) < 1e-12, "{what}");
                }
            }
        }
    }
}

/// What the check does reject: a joint whose range is too narrow to tell its errors from the
/// next frame's (here the TA-40's wrist pitch limited to [0, 1e-12] rad — a description the DH
/// parser accepts, since lower < upper).
#[test]
fn narrow_joint_range_fails_the_proof() {
    let mut m = ta40();
    m.joints[4].limits = Some((0.0, 1e-12));
    for kind in [Measurement::Pose, Measurement::Position] {
        let red = eliminate(&m, kind, false);
        let chk = check_identifiability(&m, &red, false, 30);
        assert!(!chk.is_ok(), "{kind:?}: {chk:?}");
        assert!(chk.numerical_rank < chk.analytic);
        assert!(!chk.suspects.is_empty());
        println!("{}", chk.message("ta40 with joint 5 frozen"));
    }
    // A modest range is enough.
    m.joints[4].limits = Some((0.0, 0.2));
    for kind in [Measurement::Pose, Measurement::Position] {
        let red = eliminate(&m, kind, false);
        assert!(check_identifiability(&m, &red, false, 30).is_ok());
    }
}
