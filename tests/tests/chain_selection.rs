//! Which joints end up in the chain: the tree's other branches are left out, fixed joints are
//! merged, and every description file in `urdf/` has a model in this crate.

use std::collections::BTreeSet;
use ta40_model::Robot;
use ta40_tests::compare::{assert_pose_eq, matrix, pose_error};
use ta40_tests::models::Description;
use ta40_tests::oracle::urdf::UrdfOracle;
use ta40_tests::{for_each_model, FixedContinuous, GripperTree, Model, Ur5, TOL_M, TOL_RAD};

fn names<R: Robot>() -> Vec<&'static str> {
    R::joints().iter().map(|j| j.name).collect()
}

#[test]
fn gripper_tree_chain_to_tool0_excludes_the_fingers() {
    assert_eq!(GripperTree::DOF, 6);
    let n = names::<GripperTree>();
    assert!(!n.contains(&"left_finger_joint") && !n.contains(&"right_finger_joint"));
    assert_eq!(
        n,
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
}

#[test]
fn fixed_joints_between_moving_joints_are_merged() {
    assert_eq!(FixedContinuous::DOF, 6);
    assert_eq!(
        names::<FixedContinuous>(),
        ["joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"]
    );
}

#[test]
fn ur5_tip_selects_tool0_not_ee_link() {
    assert_eq!(Ur5::DOF, 6);
    let file = Ur5::SOURCE.file();
    let tool0 = UrdfOracle::from_file(&file, Some("base_link"), Some("tool0")).unwrap();
    let ee = UrdfOracle::from_file(&file, Some("base_link"), Some("ee_link")).unwrap();
    let q = [0.3, -1.0, 0.7, 0.2, -0.4, 1.1];
    let generated = matrix(&Ur5::fk(&q));
    assert_pose_eq(
        &generated,
        &tool0.fk(&q),
        TOL_M,
        TOL_RAD,
        "Ur5 vs chain to tool0",
    );
    // ee_link is the same point with another orientation: the selection is visible.
    let (dp, dr) = pose_error(&generated, &ee.fk(&q));
    assert!(
        dp < 1e-12 && dr > 1.0,
        "tool0 vs ee_link: {dp:e} m, {dr} rad"
    );
}

fn collect<M: Model>(files: &mut BTreeSet<String>) {
    let p = M::SOURCE.path();
    let name = p.rsplit('/').next().unwrap().to_owned();
    assert!(
        p.starts_with("../urdf/"),
        "{}: {p} is not in urdf/",
        M::RUST_NAME
    );
    if let Description::DhYaml { .. } = M::SOURCE {
        assert!(name.ends_with(".dh.yaml"), "{name}");
    }
    assert!(
        files.insert(name),
        "{}: description used twice",
        M::RUST_NAME
    );
}

#[test]
fn every_description_in_urdf_dir_has_a_model() {
    let mut modelled = BTreeSet::new();
    for_each_model!(collect, &mut modelled);
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf");
    let on_disk: BTreeSet<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".urdf") || n.ends_with(".dh.yaml"))
        .collect();
    assert_eq!(modelled, on_disk, "models vs files in {}", dir.display());
}
