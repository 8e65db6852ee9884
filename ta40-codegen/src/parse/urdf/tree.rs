//! The URDF's link tree: checked as a whole (unique names, one parent per link, no cycle), the
//! base and tip chosen, and the path between them through their deepest common ancestor.

use super::read::RawRobot;
use super::ChainSelection;
use crate::error::{show, show_list, DescError};
use std::collections::{BTreeMap, BTreeSet};

/// The link graph of a checked URDF: a forest.
pub(super) struct Tree<'r> {
    /// Link names with the lines of their tags.
    links: BTreeMap<&'r str, usize>,
    /// Child link → index of the joint that has it as child.
    parent_joint: BTreeMap<&'r str, usize>,
    /// Parent link → its child links.
    children: BTreeMap<&'r str, Vec<&'r str>>,
}

/// How a joint on the path is traversed from the base towards the tip.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Direction {
    /// From the joint's parent link to its child link, as the URDF writes it.
    Down,
    /// From the joint's child link to its parent link (the base lies below the joint).
    Up,
}

/// One joint of the path from the base link to the tip link.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct PathStep {
    /// Index into [`RawRobot::joints`].
    pub(super) joint: usize,
    pub(super) direction: Direction,
}

impl<'r> Tree<'r> {
    /// Indexes and checks the graph: duplicates are reported at their repetition, a link with
    /// two parents or a cycle anywhere in the file is an immediate error naming the links, so no
    /// later walk can loop.
    pub(super) fn new(file: &str, robot: &'r RawRobot) -> Result<Tree<'r>, DescError> {
        let at = |line: usize, msg: String| DescError::new(file, msg).at_line(Some(line));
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
        check_acyclic(file, robot, &parent_joint)?;
        Ok(Tree {
            links,
            parent_joint,
            children,
        })
    }

    /// The selected base link, or the tree's unique root.
    pub(super) fn base(&self, file: &str, sel: &ChainSelection) -> Result<String, DescError> {
        if let Some(b) = &sel.base {
            return self.named(file, "base", b);
        }
        let roots: Vec<&str> = self
            .links
            .keys()
            .copied()
            .filter(|l| !self.parent_joint.contains_key(l))
            .collect();
        match roots.as_slice() {
            [r] => Ok(r.to_string()),
            [] => Err(DescError::new(file, "the URDF has no links")),
            many => Err(DescError::new(
                file,
                format!(
                    "the URDF has several root links ({}); choose one with `base = \"...\"`",
                    show_list(many.iter().copied())
                ),
            )),
        }
    }

    /// The selected tip link, or the unique leaf below `base`.
    pub(super) fn tip(
        &self,
        file: &str,
        sel: &ChainSelection,
        base: &str,
    ) -> Result<String, DescError> {
        if let Some(t) = &sel.tip {
            return self.named(file, "tip", t);
        }
        // The graph is a forest (checked in `new`): this walk visits each link once.
        let mut leaves = Vec::new();
        let mut stack = vec![base];
        while let Some(l) = stack.pop() {
            match self.children.get(l) {
                Some(c) => stack.extend(c.iter().copied()),
                None => leaves.push(l),
            }
        }
        leaves.sort_unstable();
        match leaves.as_slice() {
            [t] => Ok(t.to_string()),
            many => Err(DescError::new(
                file,
                format!(
                    "the tree below `{}` has several leaves ({}); choose the chain's end with `tip = \"...\"`",
                    show(base),
                    show_list(many.iter().copied())
                ),
            )),
        }
    }

    fn named(&self, file: &str, role: &str, name: &str) -> Result<String, DescError> {
        if self.links.contains_key(name) {
            return Ok(name.to_owned());
        }
        Err(DescError::new(
            file,
            format!(
                "{role} link `{}` is not a link of this URDF (links: {})",
                show(name),
                show_list(self.links.keys().copied())
            ),
        ))
    }

    /// The links from `link` up to its root, `link` first, with the joint above each (`None`
    /// at the root).
    fn ancestry(&self, robot: &'r RawRobot, mut link: &'r str) -> Vec<(&'r str, Option<usize>)> {
        let mut out = Vec::new();
        loop {
            let up = self.parent_joint.get(link).copied();
            out.push((link, up));
            match up {
                // At most one step per joint: the graph is acyclic.
                Some(k) => link = robot.joints[k].parent.as_str(),
                None => return out,
            }
        }
    }

    /// The joints from `base` to `tip`: up the tree from `base` to the deepest link that is an
    /// ancestor of both (each joint traversed child → parent), then down to `tip`.
    pub(super) fn path(
        &self,
        file: &str,
        robot: &'r RawRobot,
        base: &'r str,
        tip: &'r str,
    ) -> Result<Vec<PathStep>, DescError> {
        let from_base = self.ancestry(robot, base);
        let from_tip = self.ancestry(robot, tip);
        let above_base: BTreeMap<&str, usize> = from_base
            .iter()
            .enumerate()
            .map(|(i, &(l, _))| (l, i))
            .collect();
        let Some((down_len, up_len)) = from_tip
            .iter()
            .enumerate()
            .find_map(|(i, (l, _))| above_base.get(l).map(|&j| (i, j)))
        else {
            let root = |a: &[(&str, Option<usize>)]| a.last().map_or("", |&(l, _)| l).to_owned();
            return Err(DescError::new(
                file,
                format!(
                    "tip link `{}` is not connected to base link `{}`: they are in different trees of this URDF (roots `{}` and `{}`)",
                    show(tip),
                    show(base),
                    show(&root(&from_tip)),
                    show(&root(&from_base))
                ),
            ));
        };
        // Every link below the common ancestor has a parent joint: `filter_map` drops nothing.
        let up = from_base[..up_len]
            .iter()
            .filter_map(|&(_, k)| k)
            .map(|k| PathStep {
                joint: k,
                direction: Direction::Up,
            });
        let down = from_tip[..down_len]
            .iter()
            .rev()
            .filter_map(|&(_, k)| k)
            .map(|k| PathStep {
                joint: k,
                direction: Direction::Down,
            });
        Ok(up.chain(down).collect())
    }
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
