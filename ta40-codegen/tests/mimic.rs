//! `<mimic>` joints on the chain (issue 9, item 7): the errors name the joint, the leader and the
//! line of the `<mimic>` tag, and say why — the leader missing from the file, fixed, off the
//! chain, or on it (coupled joints inside the calibrated chain are not supported yet). A mimic
//! joint off the chain does not matter.

mod common;
use common::*;

/// base → j1 → l1 → j2 (mimic of `leader` when given) → l2 → tool; plus a side branch
/// base → side (revolute) → s and base → fixed_side (fixed) → f.
fn arm(mimic: &str) -> String {
    format!(
        r#"<robot name="m">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="tool"/><link name="s"/><link name="f"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2"/>
    {mimic}
  </joint>
  <joint name="t" type="fixed"><parent link="l2"/><child link="tool"/><origin xyz="0.1 0 0"/></joint>
  <joint name="side" type="revolute"><parent link="base"/><child link="s"/>
    <axis xyz="1 0 0"/><limit lower="-1" upper="1"/></joint>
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

    let (m, line) = err(
        r#"<mimic joint="j1" multiplier="-0.5" offset="0.1"/>"#,
        "tool",
    );
    assert_eq!(line, Some(7), "{m}");
    assert!(
        m.contains("mimics joint `j1` (line 3) on the chain (q_j2 = -0.5·q_j1 + 0.1)"),
        "{m}"
    );
    assert!(m.contains("not supported yet"), "{m}");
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
