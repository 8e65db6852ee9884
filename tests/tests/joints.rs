//! Joint names, kinds and limits of every model match its description file: against the
//! oracle's own reading of the file, and against values copied by hand from the files.

use ta40_model::{JointKind, JointSpec};
use ta40_tests::oracle::{Oracle, OracleKind};
use ta40_tests::{for_each_model, Model};

fn matches_file<M: Model>() {
    let oracle = Oracle::for_model::<M>();
    let from_file = oracle.joints();
    let names: Vec<&str> = M::joints().iter().map(|j| j.name).collect();
    let file_names: Vec<&str> = from_file.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, file_names, "{}: joint names", M::RUST_NAME);
    assert_eq!(M::NAME, oracle.robot_name(), "{}: robot name", M::RUST_NAME);
    for (j, f) in M::joints().iter().zip(&from_file) {
        assert!(f.kind.matches(j.kind), "{}: {} kind", M::RUST_NAME, j.name);
        match (j.limits, f.limits) {
            (None, None) => {}
            (Some((lo, hi)), Some((flo, fhi))) => assert!(
                (lo - flo).abs() <= 1e-15 && (hi - fhi).abs() <= 1e-15,
                "{}: {} limits {:?} vs file {:?}",
                M::RUST_NAME,
                j.name,
                j.limits,
                f.limits
            ),
            (a, b) => panic!("{}: {} limits {a:?} vs file {b:?}", M::RUST_NAME, j.name),
        }
        if f.kind == OracleKind::Prismatic {
            assert!(
                j.limits.is_some(),
                "{}: prismatic {} limits",
                M::RUST_NAME,
                j.name
            );
        }
    }
}

#[test]
fn joints_match_the_description_files() {
    for_each_model!(matches_file);
}

fn spec(name: &'static str, kind: JointKind, limits: Option<(f64, f64)>) -> JointSpec {
    JointSpec { name, kind, limits }
}

const R: JointKind = JointKind::Revolute;
const P: JointKind = JointKind::Prismatic;

// The vendor file's 2π and π, as xacro evaluated them with pi = 3.14159265.
#[allow(clippy::approx_constant)]
#[test]
fn ur5_joints_are_the_vendor_file_s() {
    let full = Some((-6.2831853, 6.2831853));
    assert_eq!(
        ta40_tests::Ur5::JOINTS,
        [
            spec("shoulder_pan_joint", R, full),
            spec("shoulder_lift_joint", R, full),
            spec("elbow_joint", R, Some((-3.14159265, 3.14159265))),
            spec("wrist_1_joint", R, full),
            spec("wrist_2_joint", R, full),
            spec("wrist_3_joint", R, full),
        ]
    );
}

#[test]
fn continuous_joints_have_no_limits() {
    use ta40_tests::{FixedContinuous, Scara, Ta40Dh, Ta40Urdf};
    assert_eq!(Ta40Urdf::JOINTS[5], spec("joint_6", R, None));
    assert_eq!(Ta40Dh::JOINTS[5], spec("wrist_rotate", R, None));
    assert_eq!(Scara::JOINTS[3], spec("wrist_rotate", R, None));
    assert_eq!(FixedContinuous::JOINTS[3], spec("joint_4", R, None));
    assert_eq!(FixedContinuous::JOINTS[5], spec("joint_6", R, None));
    // A continuous joint accepts any angle; a limited one does not.
    assert!(Ta40Urdf::JOINTS[5].within_limits(1e6));
    assert!(!Ta40Urdf::JOINTS[0].within_limits(2.1));
}

#[test]
fn yaml_limits_are_converted_to_radians_but_prismatic_stay_in_metres() {
    use ta40_tests::{Scara, Stanford, Ta40Dh};
    let deg = std::f64::consts::PI / 180.0;
    assert_eq!(
        Ta40Dh::JOINTS[0],
        spec("shoulder_azimuth", R, Some((-120.0 * deg, 120.0 * deg)))
    );
    assert_eq!(Scara::JOINTS[2], spec("quill", P, Some((0.0, 0.210))));
    assert_eq!(Stanford::JOINTS[2], spec("boom", P, Some((0.3048, 1.27))));
    let kinds: Vec<JointKind> = Stanford::JOINTS.iter().map(|j| j.kind).collect();
    assert_eq!(kinds, [R, R, P, R, R, R]);
}

#[test]
fn ta40_urdf_limits_equal_the_design_table() {
    // The TA-40's assumed table, degrees; joint 6 continuous.
    let table = [
        (-120.0, 120.0),
        (-30.0, 120.0),
        (-135.0, 60.0),
        (-180.0, 180.0),
        (-110.0, 110.0),
    ];
    for (j, (lo, hi)) in ta40_tests::Ta40Urdf::JOINTS.iter().zip(table) {
        let (l, h) = j.limits.unwrap();
        assert!(
            (l.to_degrees() - lo).abs() < 1e-12 && (h.to_degrees() - hi).abs() < 1e-12,
            "{}",
            j.name
        );
    }
}
