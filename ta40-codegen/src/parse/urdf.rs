//! URDF → serial [`Chain`]: read the kinematic subset, pick the path from `base` to `tip`, merge
//! fixed joints, validate.
//!
//! The file is parsed as XML (roxmltree) and only the kinematic subset is read:
//! `<robot name>`, its `<link name>` children, and its `<joint name type>` children with their
//! `<origin xyz rpy>`, `<parent link>`, `<child link>`, `<axis xyz>`, `<limit lower upper>` and
//! `<mimic joint>`. Everything else — `<visual>`, `<collision>`, `<inertial>`, `<material>`
//! (with or without `<texture filename>`), `<gazebo>`, `<transmission>`, `<dynamics>`,
//! `<calibration>`, `<safety_controller>`, unknown elements and attributes — plays no part in
//! kinematics and is ignored, so it can never block a model. A `<limit>` without `effort` or
//! `velocity` is accepted for the same reason (the URDF spec requires both; they are dynamics).
//!
//! Every error about an element carries the line of its tag as the XML parser saw it (so a
//! comment quoting a tag, or a name written with entities, cannot mislead it); XML syntax errors
//! carry the parser's line. Names echoed in messages are capped and escaped ([`show`]).
//!
//! A `<mimic>` joint on the chain whose leader is a moving joint of the chain is a coupled joint
//! ([`ChainJoint::mimic`], leaders resolved and composed by `resolve_mimics`); a leader missing,
//! fixed or off the chain, or a cycle of mimics, is an error at the `<mimic>` tag's line. A mimic
//! joint off the chain plays no part.
//!
//! The link graph is checked as a whole before a chain is chosen: a link with two parents or a
//! cycle anywhere in the file is an immediate error naming the links, so no later walk can loop.

use crate::chain::{Chain, ChainJoint};
use crate::dh::{JointKind, Mimic};
use crate::error::{show, show_list, DescError};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{BTreeMap, BTreeSet};

/// Which part of the URDF tree to use.
#[derive(Debug, Clone, Default)]
pub struct ChainSelection {
    /// Base link (world frame of the model); default: the tree's root.
    pub base: Option<String>,
    /// Tip link (tool frame); default: the unique leaf below `base`.
    pub tip: Option<String>,
}

/// URDF joint types.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
}

/// A `<joint>` as read: only what kinematics needs, plus its line.
#[derive(Debug, Clone)]
struct RawJoint {
    name: String,
    line: usize,
    kind: JointType,
    xyz: [f64; 3],
    rpy: [f64; 3],
    parent: String,
    child: String,
    axis: [f64; 3],
    /// `(lower, upper)` of `<limit>`, each defaulting to 0 as the URDF spec says.
    limit: Option<(f64, f64)>,
    mimic: Option<RawMimic>,
}

/// A `<mimic joint multiplier offset>`: this joint's value is `multiplier·q_leader + offset`.
#[derive(Debug, Clone)]
struct RawMimic {
    leader: String,
    multiplier: f64,
    offset: f64,
    line: usize,
}

#[derive(Debug, Clone)]
struct RawRobot {
    name: String,
    /// Link names with the lines of their tags.
    links: Vec<(String, usize)>,
    joints: Vec<RawJoint>,
}

/// Upper bound on XML nodes (elements, text, comments) in one description: far above any real
/// robot (a 300-link humanoid with meshes has ~20k) and a bound on the memory a file can claim.
const NODES_LIMIT: u32 = 20_000_000;

fn read(file: &str, text: &str) -> Result<RawRobot, DescError> {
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
    // Byte offsets of the line starts, once: `text_pos_at` rescans the text on every call,
    // which is quadratic over a file with 100k elements.
    let newlines: Vec<usize> = text
        .bytes()
        .enumerate()
        .filter_map(|(i, b)| (b == b'\n').then_some(i))
        .collect();
    let line = |n: roxmltree::Node| newlines.partition_point(|&nl| nl < n.range().start) + 1;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(DescError::new(
            file,
            format!(
                "the root element is <{}>; a URDF's root element is <robot>",
                show(root.tag_name().name())
            ),
        )
        .at_line(Some(line(root))));
    }
    let err = |n: roxmltree::Node, msg: String| DescError::new(file, msg).at_line(Some(line(n)));
    let name_of = |n: roxmltree::Node, what: &str| -> Result<String, DescError> {
        n.attribute("name")
            .map(str::to_owned)
            .ok_or_else(|| err(n, format!("<{what}> without a `name` attribute")))
    };

    let mut links = Vec::new();
    let mut joints = Vec::new();
    for n in root.children().filter(|n| n.is_element()) {
        match n.tag_name().name() {
            "link" => links.push((name_of(n, "link")?, line(n))),
            "joint" => {
                let name = name_of(n, "joint")?;
                let jerr = |at: roxmltree::Node, msg: String| {
                    err(at, format!("joint `{}`: {msg}", show(&name)))
                };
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
                    let c = child(tag)
                        .ok_or_else(|| jerr(n, format!("<{tag} link=\"...\"> is missing")))?;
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
                    Some(c) => {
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
                                    format!(
                                        "<mimic {attr}=\"{}\"> is not a finite number",
                                        show(v)
                                    ),
                                )
                            }),
                        };
                        Some(RawMimic {
                            leader: leader.to_owned(),
                            multiplier: num("multiplier", 1.0)?,
                            offset: num("offset", 0.0)?,
                            line: line(c),
                        })
                    }
                };
                joints.push(RawJoint {
                    line: line(n),
                    kind,
                    xyz: triple("origin", "xyz", [0.0; 3])?,
                    rpy: triple("origin", "rpy", [0.0; 3])?,
                    parent: link_of("parent")?,
                    child: link_of("child")?,
                    axis: triple("axis", "xyz", [1.0, 0.0, 0.0])?,
                    limit,
                    mimic,
                    name,
                });
            }
            _ => {} // material, gazebo, transmission, …: not kinematics
        }
    }
    Ok(RawRobot {
        name: root.attribute("name").unwrap_or("").to_owned(),
        links,
        joints,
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

/// Parses URDF text (`file` names it in messages) and extracts the selected serial chain.
pub fn parse_urdf(file: &str, text: &str, sel: &ChainSelection) -> Result<Chain, DescError> {
    let robot = read(file, text)?;
    let at = |line: usize, msg: String| DescError::new(file, msg).at_line(Some(line));

    // Duplicates are reported at their repetition.
    let mut links: BTreeMap<&str, usize> = BTreeMap::new();
    for (name, line) in &robot.links {
        if links.insert(name.as_str(), *line).is_some() {
            return Err(at(*line, format!("duplicate link name `{}`", show(name))));
        }
    }
    let mut joint_names = BTreeSet::new();
    let mut parent_joint: BTreeMap<&str, usize> = BTreeMap::new();
    let mut children: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (k, j) in robot.joints.iter().enumerate() {
        if !joint_names.insert(j.name.as_str()) {
            return Err(at(
                j.line,
                format!("duplicate joint name `{}`", show(&j.name)),
            ));
        }
        for (role, l) in [("parent", &j.parent), ("child", &j.child)] {
            if !links.contains_key(l.as_str()) {
                return Err(at(
                    j.line,
                    format!(
                        "joint `{}`: {role} link `{}` is not defined",
                        show(&j.name),
                        show(l)
                    ),
                ));
            }
        }
        if j.parent == j.child {
            return Err(at(
                j.line,
                format!(
                    "joint `{}`: link `{}` is its own parent (a cycle)",
                    show(&j.name),
                    show(&j.child)
                ),
            ));
        }
        if let Some(&other) = parent_joint.get(j.child.as_str()) {
            let o = &robot.joints[other];
            return Err(at(
                j.line,
                format!(
                    "link `{}` is the child of joint `{}` (line {}) and of joint `{}`: a URDF is a tree, each link has at most one parent",
                    show(&j.child),
                    show(&o.name),
                    o.line,
                    show(&j.name)
                ),
            ));
        }
        parent_joint.insert(j.child.as_str(), k);
        children
            .entry(j.parent.as_str())
            .or_default()
            .push(j.child.as_str());
    }
    check_acyclic(file, &robot, &parent_joint)?;

    let roots: Vec<&str> = links
        .keys()
        .copied()
        .filter(|l| !parent_joint.contains_key(l))
        .collect();
    let base = match &sel.base {
        Some(b) => {
            if !links.contains_key(b.as_str()) {
                return Err(DescError::new(
                    file,
                    format!(
                        "base link `{}` is not a link of this URDF (links: {})",
                        show(b),
                        show_list(links.keys().copied())
                    ),
                ));
            }
            b.clone()
        }
        None => match roots.as_slice() {
            [r] => r.to_string(),
            [] => return Err(DescError::new(file, "the URDF has no links")),
            many => {
                return Err(DescError::new(
                    file,
                    format!(
                        "the URDF has several root links ({}); choose one with `base = \"...\"`",
                        show_list(many.iter().copied())
                    ),
                ))
            }
        },
    };
    let tip = match &sel.tip {
        Some(t) => {
            if !links.contains_key(t.as_str()) {
                return Err(DescError::new(
                    file,
                    format!(
                        "tip link `{}` is not a link of this URDF (links: {})",
                        show(t),
                        show_list(links.keys().copied())
                    ),
                ));
            }
            t.clone()
        }
        None => {
            // The graph is a forest (checked above): this walk visits each link once.
            let mut leaves = Vec::new();
            let mut stack = vec![base.as_str()];
            while let Some(l) = stack.pop() {
                match children.get(l) {
                    Some(c) => stack.extend(c.iter().copied()),
                    None => leaves.push(l),
                }
            }
            leaves.sort_unstable();
            match leaves.as_slice() {
                [t] => t.to_string(),
                many => {
                    return Err(DescError::new(
                        file,
                        format!(
                            "the tree below `{}` has several leaves ({}); choose the chain's end with `tip = \"...\"`",
                            show(&base),
                            show_list(many.iter().copied())
                        ),
                    ))
                }
            }
        }
    };

    // Walk up from the tip to the base (at most one step per joint: the graph is acyclic).
    let mut path = Vec::new();
    let mut link = tip.as_str();
    while link != base {
        match parent_joint.get(link) {
            Some(&k) => {
                path.push(k);
                link = robot.joints[k].parent.as_str();
            }
            None => {
                return Err(DescError::new(
                    file,
                    format!(
                        "tip link `{}` is not reachable from base link `{}`",
                        show(&tip),
                        show(&base)
                    ),
                ))
            }
        }
    }
    path.reverse();

    let mut pending = Isometry3::identity();
    let mut joints = Vec::new();
    // (chain joint index, raw joint index) of the joints with `<mimic>`: resolved below.
    let mut coupled = Vec::new();
    let mut chain_links = vec![(
        base.clone(),
        path.first().map(|&k| robot.joints[k].name.clone()),
    )];
    for (pos, &k) in path.iter().enumerate() {
        let j = &robot.joints[k];
        let bad = |msg: String| at(j.line, format!("joint `{}`: {msg}", show(&j.name)));
        let origin = pose(&j.xyz, &j.rpy).ok_or_else(|| {
            bad("<origin> has a non-finite value (NaN or inf) in xyz or rpy".into())
        })?;
        let kind = match j.kind {
            JointType::Fixed => {
                pending *= origin;
                continue;
            }
            JointType::Revolute | JointType::Continuous => JointKind::Revolute,
            JointType::Prismatic => JointKind::Prismatic,
            other => {
                return Err(bad(format!(
                    "joint type `{}` is not supported (a serial chain takes revolute, continuous, prismatic and fixed joints)",
                    format!("{other:?}").to_lowercase()
                )))
            }
        };
        if let Some(m) = &j.mimic {
            if let Some(e) = mimic_error(file, &robot, &path, j, m, (base.as_str(), tip.as_str())) {
                return Err(e);
            }
            coupled.push((joints.len(), k));
        }
        let axis = Vector3::from(j.axis);
        if !axis.iter().all(|v| v.is_finite()) {
            return Err(bad("<axis xyz> has a non-finite value (NaN or inf)".into()));
        }
        // Relative to the largest component, so that any finite non-zero vector is an axis.
        let amax = axis.amax();
        if amax == 0.0 {
            return Err(bad("<axis xyz> is the zero vector".into()));
        }
        let axis = Unit::new_normalize(axis / amax);
        let limits = if j.kind == JointType::Continuous {
            None
        } else {
            let (lo, hi) = j.limit.unwrap_or((0.0, 0.0));
            if j.limit.is_none() {
                return Err(bad(format!(
                    "a {} joint needs <limit lower=\"…\" upper=\"…\"/>; a revolute joint without limits is type `continuous`",
                    format!("{:?}", j.kind).to_lowercase()
                )));
            }
            if lo.is_nan() || hi.is_nan() {
                return Err(bad("<limit> lower/upper is NaN".into()));
            }
            if lo.is_infinite() && hi.is_infinite() && lo < hi && !kind.requires_limits() {
                None
            } else if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
                return Err(bad(format!(
                    "<limit> needs finite lower < upper (got lower = {lo}, upper = {hi}); a revolute joint without limits is type `continuous`"
                )));
            } else {
                Some((lo, hi))
            }
        };
        joints.push(ChainJoint {
            name: j.name.clone(),
            kind,
            origin: pending * origin,
            axis,
            limits,
            mimic: None,
        });
        chain_links.push((
            j.child.clone(),
            path.get(pos + 1).map(|&k| robot.joints[k].name.clone()),
        ));
        pending = Isometry3::identity();
    }
    if joints.is_empty() {
        return Err(DescError::new(
            file,
            format!(
                "the chain from `{}` to `{}` has no moving joints",
                show(&base),
                show(&tip)
            ),
        ));
    }
    resolve_mimics(file, &robot, &mut joints, &coupled)?;
    Ok(Chain {
        name: robot.name.clone(),
        joints,
        tip: pending,
        links: chain_links,
    })
}

/// Sets [`ChainJoint::mimic`] for the `coupled` chain joints (chain index, raw index), their
/// leaders resolved to independent chain joints: a mimic of a mimic composes the rules
/// (`q_c = m₁·(m₂·q_a + o₂) + o₁`); a cycle of mimics is an error at a `<mimic>` tag of it.
fn resolve_mimics(
    file: &str,
    robot: &RawRobot,
    joints: &mut [ChainJoint],
    coupled: &[(usize, usize)],
) -> Result<(), DescError> {
    let index: BTreeMap<String, usize> = joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.clone(), i))
        .collect();
    let raw_of: BTreeMap<usize, usize> = coupled.iter().copied().collect();
    for &(ci, rk) in coupled {
        let Some(first) = robot.joints[rk].mimic.as_ref() else {
            continue;
        };
        let (mut mult, mut off) = (first.multiplier, first.offset);
        let mut leader = first.leader.as_str();
        let mut seen = vec![ci];
        // mimic_error has checked that every leader is a moving joint of the chain.
        while let Some(&li) = index.get(leader) {
            if seen.contains(&li) {
                let names: Vec<&str> = seen.iter().map(|&i| joints[i].name.as_str()).collect();
                let names = show_list(names);
                return Err(DescError::new(
                    file,
                    format!(
                        "the <mimic> tags of joints {names} form a cycle: each follows the next, so no joint moves on its own"
                    ),
                )
                .at_line(Some(first.line)));
            }
            seen.push(li);
            match raw_of
                .get(&li)
                .and_then(|&r| robot.joints[r].mimic.as_ref())
            {
                Some(m) => {
                    off += mult * m.offset;
                    mult *= m.multiplier;
                    leader = m.leader.as_str();
                }
                None => {
                    joints[ci].mimic = Some(Mimic {
                        leader: li,
                        multiplier: mult,
                        offset: off,
                    });
                    break;
                }
            }
        }
    }
    Ok(())
}

/// The error for a moving chain joint with `<mimic>` (at the `<mimic>` tag's line) whose leader
/// is missing from the file, fixed, or off the chain; `None` when the leader is a moving joint on
/// the chain (a coupled joint, [`resolve_mimics`]).
fn mimic_error(
    file: &str,
    robot: &RawRobot,
    path: &[usize],
    j: &RawJoint,
    m: &RawMimic,
    (base, tip): (&str, &str),
) -> Option<DescError> {
    let me = show(&j.name);
    let leader = show(&m.leader);
    let found = robot.joints.iter().position(|o| o.name == m.leader);
    let msg = match found {
        None => format!(
            "joint `{me}` mimics joint `{leader}`, which is not in the file (<mimic joint=\"…\"> names the leading joint)"
        ),
        Some(k) if robot.joints[k].kind == JointType::Fixed => format!(
            "joint `{me}` mimics joint `{leader}` (line {}), which is fixed: a mimic joint follows a moving joint",
            robot.joints[k].line
        ),
        Some(k) if !path.contains(&k) => format!(
            "joint `{me}` mimics joint `{leader}` (line {}), which is not on the chain from `{}` to `{}`: the chain's motion would depend on a joint outside it (choose `base`/`tip` so that the leader is on the chain, or end the chain before `{me}`)",
            robot.joints[k].line,
            show(base),
            show(tip)
        ),
        // A floating or planar leader on the chain is refused where the walk reaches it.
        Some(_) => return None,
    };
    Some(DescError::new(file, msg).at_line(Some(m.line)))
}

/// With at most one parent per link (checked before), the graph is a forest unless following
/// parents from some link comes back to it. Each link is visited once (colouring), so this is
/// linear in the file's size; a cycle is reported with its links and the line of one joint on it.
fn check_acyclic(
    file: &str,
    robot: &RawRobot,
    parent_joint: &BTreeMap<&str, usize>,
) -> Result<(), DescError> {
    // 0 = unvisited, 1 = on the current walk, 2 = done (leads to a root).
    let mut state: BTreeMap<&str, u8> = BTreeMap::new();
    for (start, _) in &robot.links {
        let mut walk = Vec::new();
        let mut link = start.as_str();
        loop {
            match state.get(link).copied().unwrap_or(0) {
                2 => break,
                1 => {
                    // `link` is on the current walk: the cycle is the walk from its first visit.
                    let from = walk.iter().position(|&l| l == link).unwrap_or(0);
                    let cycle: Vec<&str> = walk[from..]
                        .iter()
                        .copied()
                        .chain(std::iter::once(link))
                        .collect();
                    let line = parent_joint.get(link).map(|&k| robot.joints[k].line);
                    let mut names = cycle
                        .iter()
                        .take(crate::error::LIST_MAX)
                        .map(|l| show(l))
                        .collect::<Vec<_>>()
                        .join(" → ");
                    if cycle.len() > crate::error::LIST_MAX {
                        names += &format!(" → … ({} links)", cycle.len() - 1);
                    }
                    return Err(DescError::new(
                        file,
                        format!(
                            "the links form a cycle ({names}): each link's parent is the link of the joint that names it as child, and a URDF must be a tree"
                        ),
                    )
                    .at_line(line));
                }
                _ => {}
            }
            state.insert(link, 1);
            walk.push(link);
            match parent_joint.get(link) {
                Some(&k) => link = robot.joints[k].parent.as_str(),
                None => break,
            }
        }
        for l in walk {
            state.insert(l, 2);
        }
    }
    Ok(())
}

/// URDF `<origin xyz rpy>`: `R = Rz(yaw)·Ry(pitch)·Rx(roll)`; `None` if any value is not finite.
pub fn pose(xyz: &[f64; 3], rpy: &[f64; 3]) -> Option<Isometry3<f64>> {
    if !xyz.iter().chain(rpy).all(|v| v.is_finite()) {
        return None;
    }
    Some(Isometry3::from_parts(
        Translation3::new(xyz[0], xyz[1], xyz[2]),
        UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2]),
    ))
}
