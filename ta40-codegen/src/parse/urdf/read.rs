//! The kinematic subset of a URDF as read from its XML, each element with the line of its tag.

use crate::error::{show, DescError};

/// URDF joint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

/// A `<joint>` as read: only what kinematics needs, plus its line.
#[derive(Debug, Clone)]
pub(super) struct RawJoint {
    pub(super) name: String,
    pub(super) line: usize,
    pub(super) kind: JointType,
    pub(super) xyz: [f64; 3],
    pub(super) rpy: [f64; 3],
    pub(super) parent: String,
    pub(super) child: String,
    pub(super) axis: [f64; 3],
    /// `(lower, upper)` of `<limit>`, each defaulting to 0 as the URDF spec says.
    pub(super) limit: Option<(f64, f64)>,
    pub(super) mimic: Option<RawMimic>,
}

/// A `<mimic joint multiplier offset>`: this joint's value is `multiplier·q_leader + offset`.
#[derive(Debug, Clone)]
pub(super) struct RawMimic {
    pub(super) leader: String,
    pub(super) multiplier: f64,
    pub(super) offset: f64,
    pub(super) line: usize,
}

/// The `<robot>` element's kinematic content.
#[derive(Debug, Clone)]
pub(super) struct RawRobot {
    pub(super) name: String,
    /// Link names with the lines of their tags.
    pub(super) links: Vec<(String, usize)>,
    pub(super) joints: Vec<RawJoint>,
}

/// Upper bound on XML nodes (elements, text, comments) in one description: far above any real
/// robot (a 300-link humanoid with meshes has ~20k) and a bound on the memory a file can claim.
const NODES_LIMIT: u32 = 20_000_000;

/// Line numbers of XML nodes and errors at them.
struct Lines<'f> {
    file: &'f str,
    /// Byte offsets of the line starts, once: `text_pos_at` rescans the text on every call,
    /// which is quadratic over a file with 100k elements.
    newlines: Vec<usize>,
}

impl Lines<'_> {
    fn line(&self, n: roxmltree::Node) -> usize {
        self.newlines.partition_point(|&nl| nl < n.range().start) + 1
    }

    fn err(&self, n: roxmltree::Node, msg: String) -> DescError {
        DescError::new(self.file, msg).at_line(Some(self.line(n)))
    }
}

/// Reads the kinematic subset of URDF text (`file` names it in messages).
pub(super) fn read(file: &str, text: &str) -> Result<RawRobot, DescError> {
    let opt = roxmltree::ParsingOptions {
        allow_dtd: true,
        nodes_limit: NODES_LIMIT,
        ..Default::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, opt).map_err(|e| {
        let pos = e.pos();
        DescError::new(
            file,
            format!("cannot parse the URDF: {}", show(&e.to_string())),
        )
        .at_line(Some(pos.row as usize))
    })?;
    let lines = Lines {
        file,
        newlines: text
            .bytes()
            .enumerate()
            .filter_map(|(i, b)| (b == b'\n').then_some(i))
            .collect(),
    };
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(lines.err(
            root,
            format!(
                "the root element is <{}>; a URDF's root element is <robot>",
                show(root.tag_name().name())
            ),
        ));
    }
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for n in root.children().filter(|n| n.is_element()) {
        match n.tag_name().name() {
            "link" => links.push((name_of(&lines, n, "link")?, lines.line(n))),
            "joint" => joints.push(read_joint(&lines, n)?),
            _ => {} // material, gazebo, transmission, …: not kinematics
        }
    }
    Ok(RawRobot {
        name: root.attribute("name").unwrap_or("").to_owned(),
        links,
        joints,
    })
}

fn name_of(lines: &Lines, n: roxmltree::Node, what: &str) -> Result<String, DescError> {
    n.attribute("name")
        .map(str::to_owned)
        .ok_or_else(|| lines.err(n, format!("<{what}> without a `name` attribute")))
}

/// One `<joint>` element.
fn read_joint(lines: &Lines, n: roxmltree::Node) -> Result<RawJoint, DescError> {
    let name = name_of(lines, n, "joint")?;
    let jerr =
        |at: roxmltree::Node, msg: String| lines.err(at, format!("joint `{}`: {msg}", show(&name)));
    let ty = n
        .attribute("type")
        .ok_or_else(|| jerr(n, "<joint> without a `type` attribute".into()))?;
    let kind = match ty {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        "floating" => JointType::Floating,
        "planar" => JointType::Planar,
        other => {
            return Err(jerr(
                n,
                format!(
                    "unknown joint type `{}` (URDF: revolute, continuous, prismatic, fixed, floating, planar)",
                    show(other)
                ),
            ))
        }
    };
    let child = |tag: &str| n.children().find(|c| c.has_tag_name(tag));
    let triple = |tag: &str, attr: &str, default: [f64; 3]| match child(tag)
        .and_then(|c| c.attribute(attr).map(|v| (c, v)))
    {
        None => Ok(default),
        Some((c, v)) => parse_triple(v).ok_or_else(|| {
            jerr(
                c,
                format!("<{tag} {attr}=\"{}\"> is not three numbers", show(v)),
            )
        }),
    };
    let link_of = |tag: &str| -> Result<String, DescError> {
        let c = child(tag).ok_or_else(|| jerr(n, format!("<{tag} link=\"...\"> is missing")))?;
        c.attribute("link")
            .map(str::to_owned)
            .ok_or_else(|| jerr(c, format!("<{tag}> without a `link` attribute")))
    };
    let limit = match child("limit") {
        None => None,
        Some(c) => {
            let num = |attr: &str| match c.attribute(attr) {
                None => Ok(0.0),
                Some(v) => parse_f64(v).ok_or_else(|| {
                    jerr(c, format!("<limit {attr}=\"{}\"> is not a number", show(v)))
                }),
            };
            Some((num("lower")?, num("upper")?))
        }
    };
    let mimic = match child("mimic") {
        None => None,
        Some(c) => Some(read_mimic(lines, c, &jerr)?),
    };
    Ok(RawJoint {
        line: lines.line(n),
        kind,
        xyz: triple("origin", "xyz", [0.0; 3])?,
        rpy: triple("origin", "rpy", [0.0; 3])?,
        parent: link_of("parent")?,
        child: link_of("child")?,
        axis: triple("axis", "xyz", [1.0, 0.0, 0.0])?,
        limit,
        mimic,
        name,
    })
}

/// A `<mimic>` element (`jerr` prefixes the joint's name to a message at a node).
fn read_mimic(
    lines: &Lines,
    c: roxmltree::Node,
    jerr: &dyn Fn(roxmltree::Node, String) -> DescError,
) -> Result<RawMimic, DescError> {
    let leader = c.attribute("joint").ok_or_else(|| {
        jerr(
            c,
            "<mimic> without a `joint` attribute (the leader's name)".into(),
        )
    })?;
    let num = |attr: &str, default: f64| match c.attribute(attr) {
        None => Ok(default),
        Some(v) => parse_f64(v).filter(|x| x.is_finite()).ok_or_else(|| {
            jerr(
                c,
                format!("<mimic {attr}=\"{}\"> is not a finite number", show(v)),
            )
        }),
    };
    Ok(RawMimic {
        leader: leader.to_owned(),
        multiplier: num("multiplier", 1.0)?,
        offset: num("offset", 0.0)?,
        line: lines.line(c),
    })
}

fn parse_f64(v: &str) -> Option<f64> {
    v.trim().parse().ok()
}

fn parse_triple(v: &str) -> Option<[f64; 3]> {
    let mut it = v.split_whitespace().map(|t| t.parse::<f64>());
    let out = [it.next()?.ok()?, it.next()?.ok()?, it.next()?.ok()?];
    it.next().is_none().then_some(out)
}
