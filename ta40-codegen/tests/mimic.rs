//! `<mimic>` joints. On the chain, with the leader on it too, a mimic joint is
//! a coupled joint (`q_j = m·q_i + o`): FK and the error model take the independent joints, the
//! elimination and the proof cover the coupling, and both agree with independent oracles (the
//! URDF's own chain via urdf-rs applying the rule itself, 1e-12; the numerical rank of that
//! chain's own complete error parametrisation). The refusals name the joint, the leader and the
//! line of the `<mimic>` tag, and say why — the leader missing from the file, fixed, or off the
//! chain. A mimic joint off the chain does not matter.

mod common;
use common::*;

/// base → j1 → l1 → j2 (mimic of `leader` when given) → l2 → tool; plus a side branch
/// base → side (revolute) → s and base → fixed_side (fixed) → f.
fn arm(mimic: &str) -> String {
    format!(
        r#"<robot name="m">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="s"/><link name="f"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/>
    {mimic}
  </joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.1 0 0"/></joint>
  <joint name="side" type="revolute"><parent link="base"/><child link="s"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="fixed_side" type="fixed"><parent link="base"/><child link="f"/></joint>
</robot>"#
    )
}

fn err(mimic: &str, tip: &str) -> (String, Option<usize>) {
    let e = load_urdf("m.urdf", &arm(mimic), Some("base"), Some(tip)).unwrap_err();
    (e.to_string(), e.line)
}

#[test]
fn a_mimic_joint_on_the_chain_is_an_error_at_its_mimic_tag_naming_the_leader() {
    // Line 7 holds the <mimic> tag in every case.
    let (m, line) = err(r#"<mimic joint="nowhere" multiplier="2"/>"#, "tool");
    assert_eq!(line, Some(7), "{m}");
    assert!(
        m.contains("`j2` mimics joint `nowhere`, which is not in the file"),
        "{m}"
    );

    let (m, line) = err(r#"<mimic joint="fixed_side"/>"#, "tool");
    assert_eq!(line, Some(7), "{m}");
    assert!(m.contains("`fixed_side` (line 12), which is fixed"), "{m}");

    let (m, line) = err(r#"<mimic joint="side"/>"#, "tool");
    assert_eq!(line, Some(7), "{m}");
    assert!(
        m.contains(
            "mimics joint `side` (line 10), which is not on the chain from `base` to `tool`"
        ),
        "{m}"
    );
}

/// FK of `l` against the URDF oracle (urdf-rs, mimic applied by the oracle) and the proven
/// counts against the oracle chain's own numerical rank.
fn agrees_with_the_oracles(text: &str, base: &str, tip: &str) -> (usize, usize) {
    let (l, proven) = compile("m.urdf", text, Some(base), Some(tip)).unwrap();
    let oracle = Oracle::new(text, base, tip);
    assert_eq!(oracle.dof, l.model.dof());
    let (dp, dr) = max_diff(&l.model, |q| oracle.fk(q), |q| l.model.fk(q));
    assert!(
        dp <= 1e-12 && dr <= 1e-12,
        "FK differs by {dp:e} m / {dr:e} rad"
    );
    let len = ta40_codegen::analysis::characteristic_length(&l.model);
    assert_eq!(proven.pose.count(), oracle.error_rank(6, len), "pose count");
    assert_eq!(
        proven.position.count(),
        oracle.error_rank(3, len),
        "position count"
    );
    (proven.pose.count(), proven.position.count())
}

#[test]
fn a_mimic_joint_with_its_leader_on_the_chain_is_a_coupled_joint() {
    let text = arm(r#"<mimic joint="j1" multiplier="-0.5" offset="0.1"/>"#);
    let l = load_urdf("m.urdf", &text, Some("base"), Some("tool")).unwrap();
    assert_eq!((l.model.dof(), l.model.rows()), (1, 2));
    let c = l.model.joints[1].mimic.unwrap();
    assert_eq!((c.leader, c.multiplier, c.offset), (0, -0.5, 0.1));
    agrees_with_the_oracles(&text, "base", "tool");
}

/// A Robotiq-style parallel-link finger on a UR5 (`urdf/mimic_gripper.urdf`): the inner finger
/// follows the knuckle with −1 about a parallel axis, so the pad keeps its orientation and
/// frame 8's translations are combinations of frame 6's: redundancies no analytic rule knows,
/// found by the numerical fold and proven.
#[test]
fn the_parallel_link_gripper_compiles_exactly_with_the_oracles_counts() {
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../urdf/mimic_gripper.urdf"),
    )
    .unwrap();
    let (pose, position) = agrees_with_the_oracles(&text, "base_link", "left_inner_finger_pad");
    assert_eq!((pose, position), (36, 31));
    // The analytic rules alone (the same rows without the coupling) keep 4·8 + 6 = 38 / 35: the
    // numerical fold removed 2 / 4 more.
    let l = load_urdf("m.urdf", &text, None, Some("left_inner_finger_pad")).unwrap();
    let mut free = l.model.clone();
    for j in &mut free.joints {
        j.mimic = None;
    }
    let rules = |kind| ta40_codegen::analysis::eliminate(&free, kind, false).count();
    use ta40_codegen::analysis::Measurement;
    assert_eq!(
        (rules(Measurement::Pose), rules(Measurement::Position)),
        (38, 35)
    );
}

#[test]
fn a_mimic_of_a_mimic_composes_and_a_cycle_is_an_error() {
    // j2 follows j1 (×2 + 0.1), j3 follows j2 (×−1 + 0.2): q3 = −2·q1 + 0.1.
    let text = r#"<robot name="c">
  <link name="b"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="t"/>
  <joint name="j1" type="revolute"><parent link="b"/><child link="l1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j1" multiplier="2" offset="0.1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.2 0 0.1"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j2" multiplier="-1" offset="0.2"/></joint>
  <joint name="tt" type="fixed"><parent link="l3"/><child link="t"/><origin xyz="0 0.1 0"/></joint>
</robot>"#;
    let l = load_urdf("c.urdf", text, Some("b"), Some("t")).unwrap();
    let c = l.model.joints[2].mimic.unwrap();
    assert_eq!(c.leader, 0);
    assert!((c.multiplier + 2.0).abs() < 1e-15 && (c.offset - 0.1).abs() < 1e-15);
    agrees_with_the_oracles(text, "b", "t");

    let cyc = text.replace(
        r#"<mimic joint="j1" multiplier="2""#,
        r#"<mimic joint="j3" multiplier="2""#,
    );
    let e = load_urdf("c.urdf", &cyc, Some("b"), Some("t")).unwrap_err();
    assert!(e.to_string().contains("form a cycle"), "{e}");
    assert_eq!(e.line, Some(7), "{e}");
}

#[test]
fn malformed_mimic_tags_are_errors_with_their_line() {
    let (m, line) = err(r#"<mimic multiplier="2"/>"#, "tool");
    assert_eq!(line, Some(7), "{m}");
    assert!(m.contains("<mimic> without a `joint` attribute"), "{m}");
    let (m, line) = err(r#"<mimic joint="j1" multiplier="two"/>"#, "tool");
    assert_eq!(line, Some(7), "{m}");
    assert!(
        m.contains(r#"<mimic multiplier="two"> is not a finite number"#),
        "{m}"
    );
}

#[test]
fn a_mimic_joint_off_the_chain_does_not_matter() {
    // j2 mimics a missing joint, but the chain base → l1 ends before it.
    let l = load_urdf(
        "m.urdf",
        &arm(r#"<mimic joint="nowhere"/>"#),
        Some("base"),
        Some("l1"),
    )
    .unwrap();
    assert_eq!(l.model.dof(), 1);
    // The gripper tree: right_finger_joint mimics left_finger_joint; the chain to tool0 has
    // neither, the chain to right_finger has the mimic but not its leader.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../urdf/gripper_tree.urdf"
    ))
    .unwrap();
    assert!(load_urdf("g.urdf", &text, None, Some("tool0")).is_ok());
    let e = load_urdf("g.urdf", &text, None, Some("right_finger")).unwrap_err();
    assert_eq!(e.line, Some(98), "{e}");
    assert!(
        e.message
            .contains("mimics joint `left_finger_joint` (line 84), which is not on the chain"),
        "{e}"
    );
}
