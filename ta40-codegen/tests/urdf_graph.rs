//! What a URDF may contain besides kinematics, link graphs that are not
//! trees, exact lines, capped messages; and a property test over random link/joint graphs.

mod common;
use common::*;
use proptest::prelude::*;

const J2: &str = r#"<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><limit lower="-2" upper="2"/></joint>"#;

fn two_joint(extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="r">
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  {J2}
{extra}</robot>
"#
    )
}

#[test]
fn non_kinematic_content_never_matters() {
    let junk = r#"  <material name="m"><texture/><color rgba="1 0 0 1"/></material>
  <gazebo reference="l1"><material>Gazebo/Red</material><mu1>0.2</mu1></gazebo>
  <transmission name="t"><type>transmission_interface/SimpleTransmission</type><joint name="j1"/><actuator name="a"/></transmission>
  <link name="deco"><visual><geometry><mesh/></geometry><material name="x"><texture/></material></visual><collision><geometry><cylinder/></geometry></collision><inertial><mass/></inertial></link>
  <joint name="deco_j" type="fixed"><parent link="l2"/><child link="deco"/><dynamics damping="x"/><calibration/><safety_controller/></joint>
  <unknown_vendor_tag a="b"><nested/></unknown_vendor_tag>
"#;
    let plain = load_urdf("a.urdf", &two_joint(""), None, Some("l2")).unwrap();
    let noisy = load_urdf("b.urdf", &two_joint(junk), None, Some("l2")).unwrap();
    assert_eq!(plain.model, noisy.model);
}

#[test]
fn revolute_without_limit_names_the_joint_and_line() {
    let text = two_joint("").replace(r#"<limit lower="-2" upper="2"/>"#, "");
    let e = load_urdf("r.urdf", &text, None, None).unwrap_err();
    assert_eq!(e.line, Some(7), "{e}");
    assert!(
        e.message.contains("joint `j2`") && e.message.contains("<limit"),
        "{e}"
    );
}

#[test]
fn xml_and_number_errors_carry_lines() {
    let e = load_urdf("r.urdf", &two_joint("<link name=\"x\">\n"), None, None).unwrap_err();
    assert!(e.line.is_some(), "{e}");
    let bad = two_joint("").replace(r#"xyz="0 0 0.2""#, r#"xyz="0 zero 0.2""#);
    let e = load_urdf("r.urdf", &bad, None, None).unwrap_err();
    assert_eq!(e.line, Some(6), "{e}");
    assert!(
        e.message.contains("joint `j1`") && e.message.contains("three numbers"),
        "{e}"
    );
}

#[test]
fn duplicate_joint_is_reported_at_its_tag_not_at_a_comment_quoting_it() {
    let text = two_joint(&format!(
        "  <!-- the old one was {J2} -->\n  {}\n",
        J2.replace("l2", "l3")
            .replace("parent link=\"l1\"", "parent link=\"l2\"")
    ))
    .replace(
        "<link name=\"l2\"/>",
        "<link name=\"l2\"/><link name=\"l3\"/>",
    );
    let e = load_urdf("d.urdf", &text, None, None).unwrap_err();
    assert_eq!(e.line, Some(9), "{e}");
    assert!(e.message.contains("duplicate joint name `j2`"), "{e}");
}

#[test]
fn names_written_with_entities_get_their_line() {
    let text = two_joint("").replace(
        r#"<joint name="j2""#,
        "<joint\n    name=\"j&#50;&amp;&lt;\"",
    );
    let text = text.replace("lower=\"-2\" upper=\"2\"", "lower=\"2\" upper=\"-2\"");
    let e = load_urdf("e.urdf", &text, None, None).unwrap_err();
    assert_eq!(e.line, Some(7), "{e}");
    assert!(e.message.contains("joint `j2&<`"), "{e}");
}

#[test]
fn huge_names_and_many_roots_give_short_messages() {
    let big = "n".repeat(10_000_000);
    let text = two_joint("").replace("\"l2\"", &format!("\"{big}\t\""));
    let e = load_urdf("h.urdf", &text, Some("nope\u{1b}[2J"), None).unwrap_err();
    let msg = e.to_string();
    assert!(msg.len() < 2000, "{} bytes", msg.len());
    assert!(msg.contains("nope\\u{1b}[2J"), "{msg}");
    let mut many = String::from("<robot name=\"m\">");
    for i in 0..100_000 {
        many += &format!("<link name=\"root{i}\"/>");
    }
    many += "</robot>";
    let e = load_urdf("m.urdf", &many, None, None).unwrap_err();
    let msg = e.to_string();
    assert!(msg.len() < 1000, "{} bytes", msg.len());
    assert!(msg.contains("and 99990 more"), "{msg}");
}

#[test]
fn cycles_and_multiple_parents_anywhere_are_immediate_errors() {
    // A long cycle far from the root, and a link with two parents.
    let mut cyc = String::from("<robot name=\"c\"><link name=\"base\"/>");
    let n = 50_000;
    for i in 0..n {
        cyc += &format!("<link name=\"c{i}\"/>");
    }
    for i in 0..n {
        cyc += &format!(
            "<joint name=\"k{i}\" type=\"fixed\"><parent link=\"c{i}\"/><child link=\"c{}\"/></joint>",
            (i + 1) % n
        );
    }
    cyc += "</robot>";
    let t = std::time::Instant::now();
    let e = load_urdf("c.urdf", &cyc, None, Some("c7")).unwrap_err();
    assert!(t.elapsed().as_secs_f64() < 2.0);
    assert!(
        e.message.contains("cycle") && e.message.contains("c0"),
        "{e}"
    );
    assert!(e.to_string().len() < 2000);

    let two = two_joint(
        r#"  <joint name="j3" type="fixed"><parent link="base"/><child link="l2"/></joint>
"#,
    );
    let e = load_urdf("p.urdf", &two, None, None).unwrap_err();
    assert_eq!(e.line, Some(8), "{e}");
    assert!(
        e.message.contains("link `l2`")
            && e.message.contains("`j2` (line 7)")
            && e.message.contains("`j3`"),
        "{e}"
    );
}

/// Links, joints (parent, child, name, type index), base, tip.
type Graph = (
    Vec<String>,
    Vec<(String, String, String, u8)>,
    Option<String>,
    Option<String>,
);

fn graph() -> impl Strategy<Value = Graph> {
    let name = prop::sample::select(vec!["a", "b", "c", "d", "e", "f", "g", "missing"]);
    let links = prop::collection::vec(name.clone(), 0..8);
    let joints = prop::collection::vec(
        (
            name.clone(),
            name.clone(),
            prop::sample::select(vec!["j1", "j2", "j3", "j4", "j5", "j1"]),
            0u8..6,
        ),
        0..10,
    );
    (
        links.prop_map(|v| v.into_iter().map(str::to_owned).collect()),
        joints.prop_map(|v| {
            v.into_iter()
                .map(|(p, c, j, t)| (p.to_owned(), c.to_owned(), j.to_owned(), t))
                .collect()
        }),
        prop::option::of(name.clone().prop_map(str::to_owned)),
        prop::option::of(name.prop_map(str::to_owned)),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]
    /// Random link/joint graphs — cycles, self-loops, two parents, duplicate and missing names,
    /// every joint type — never panic, never loop, and answer fast; an answer is either a chain
    /// whose model passed the converter's own FK check, or an error with a short message.
    #[test]
    fn random_graphs_never_panic_or_loop((links, joints, base, tip) in graph()) {
        let mut s = String::from("<robot name=\"p\">");
        for l in &links {
            s += &format!("<link name=\"{l}\"/>");
        }
        let types = ["revolute", "continuous", "prismatic", "fixed", "floating", "planar"];
        for (k, (p, c, j, t)) in joints.iter().enumerate() {
            s += &format!(
                "<joint name=\"{j}\" type=\"{}\"><parent link=\"{p}\"/><child link=\"{c}\"/><origin xyz=\"0.1 {} 0\" rpy=\"0 {} 0\"/><axis xyz=\"0 {} 1\"/><limit lower=\"-1\" upper=\"1\"/></joint>",
                types[*t as usize], k as f64 * 0.01, k as f64 * 0.3, k % 2
            );
        }
        s += "</robot>";
        let t = std::time::Instant::now();
        match load_urdf("p.urdf", &s, base.as_deref(), tip.as_deref()) {
            Ok(l) => prop_assert!(l.model.dof() >= 1),
            Err(e) => prop_assert!(e.to_string().len() < 2000),
        }
        prop_assert!(t.elapsed().as_secs_f64() < 1.0);
    }
}
