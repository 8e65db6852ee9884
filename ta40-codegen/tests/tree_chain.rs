//! Chains that run up the URDF tree before they run down: TALOS (example-robot-data), its left
//! sole to its left gripper — the six leg joints traversed up (inverted), then the torso and the
//! left arm down. The DH model equals the independent oracle composed up and down the tree, and
//! the proven counts equal the oracle chain's own numerical rank.

mod common;
use common::*;
use std::path::PathBuf;

fn talos() -> String {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../urdf/talos_reduced.urdf");
    std::fs::read_to_string(path).unwrap()
}

/// Compiles `base → tip` of `text`; FK within 1e-12 m / rad of the oracle over 500 random
/// configurations and the counts equal to the oracle's rank. Returns the loaded model.
fn agrees(text: &str, base: &str, tip: &str) -> ta40_codegen::load::Loaded {
    let (l, proven) = compile("talos_reduced.urdf", text, Some(base), Some(tip))
        .unwrap_or_else(|e| panic!("{base} → {tip}: {e}"));
    let oracle = Oracle::new(text, base, tip);
    assert_eq!(oracle.dof, l.model.dof());
    let (dp, dr) = max_diff(&l.model, |q| oracle.fk(q), |q| l.model.fk(q));
    assert!(
        dp <= 1e-12 && dr <= 1e-12,
        "{base} → {tip}: FK differs by {dp:e} m / {dr:e} rad"
    );
    let chain = l.chain.as_ref().expect("a URDF chain");
    let (cp, cr) = max_diff(&l.model, |q| oracle.fk(q), |q| chain.fk(q));
    assert!(
        cp <= 1e-12 && cr <= 1e-12,
        "chain IR off by {cp:e} / {cr:e}"
    );
    let len = ta40_codegen::analysis::characteristic_length(&l.model);
    assert_eq!(proven.pose.count(), oracle.error_rank(6, len), "pose count");
    assert_eq!(
        proven.position.count(),
        oracle.error_rank(3, len),
        "position count"
    );
    l
}

#[test]
fn talos_left_sole_to_left_gripper_runs_up_the_leg_and_down_the_arm() {
    let text = talos();
    let l = agrees(&text, "left_sole_link", "gripper_left_base_link");
    let names: Vec<&str> = l.model.joints.iter().map(|j| j.name.as_str()).collect();
    let mut expected: Vec<String> = (1..=6)
        .rev()
        .map(|i| format!("leg_left_{i}_joint"))
        .collect();
    expected.extend((1..=2).map(|i| format!("torso_{i}_joint")));
    expected.extend((1..=7).map(|i| format!("arm_left_{i}_joint")));
    assert_eq!(names, expected);
    let chain = l.chain.as_ref().unwrap();
    // The sole's fixed joint and the six leg joints are traversed up, nothing else.
    let mut up = vec!["leg_left_sole_fix_joint".to_owned()];
    up.extend((1..=6).rev().map(|i| format!("leg_left_{i}_joint")));
    assert_eq!(chain.up_joints, up);
    // Frame k sits in the link joint k moves: the leg joints move their parents.
    let links: Vec<&str> = chain.links.iter().map(|(l, _)| l.as_str()).collect();
    assert_eq!(
        &links[..4],
        [
            "left_sole_link",
            "leg_left_5_link",
            "leg_left_4_link",
            "leg_left_3_link"
        ]
    );
    assert_eq!(links[6], "base_link");
    // q keeps the URDF joint's sign: the limits are the file's.
    let leg4 = &l.model.joints[2];
    assert_eq!(leg4.name, "leg_left_4_joint");
    assert_eq!(leg4.limits, Some((0.0, 2.618)));
}

#[test]
fn talos_chains_up_only_and_across_the_hip() {
    let text = talos();
    // Up only: the sole to the torso's root.
    agrees(&text, "left_sole_link", "base_link");
    // Across: one foot to the other (six joints up, six down).
    let l = agrees(&text, "left_sole_link", "right_sole_link");
    assert_eq!(l.model.dof(), 12);
}

#[test]
fn links_in_different_trees_are_not_a_chain() {
    let text = r#"<robot name="two">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint>
</robot>"#;
    let e = load_urdf("two.urdf", text, Some("b"), Some("c")).unwrap_err();
    assert_eq!(
        e.message,
        "tip link `c` is not connected to base link `b`: they are in different trees of this URDF (roots `c` and `a`)"
    );
}

#[test]
fn the_ik_family_of_a_leg_traversed_up_is_that_of_the_reversed_arm() {
    let text = talos();
    // Sole → pelvis: the ankle first, the hip's three intersecting axes last.
    let up = load_urdf(
        "talos_reduced.urdf",
        &text,
        Some("left_sole_link"),
        Some("base_link"),
    )
    .unwrap();
    let c = ta40_codegen::ik::classify(&up.model);
    println!("sole → pelvis: {} — {}", c.family.name(), c.reason);
    // Pelvis → sole: the same leg down the tree, the hip first.
    let down = load_urdf(
        "talos_reduced.urdf",
        &text,
        Some("base_link"),
        Some("left_sole_link"),
    )
    .unwrap();
    let d = ta40_codegen::ik::classify(&down.model);
    println!("pelvis → sole: {} — {}", d.family.name(), d.reason);
    assert_eq!(
        c.family,
        ta40_core::IkFamily::SphericalWristEnd,
        "{}",
        c.reason
    );
    assert_eq!(
        d.family,
        ta40_core::IkFamily::SphericalWristStart,
        "{}",
        d.reason
    );
}
