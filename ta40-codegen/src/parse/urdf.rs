//! URDF → serial [`Chain`]: pick the path from `base` to `tip`, merge fixed joints, validate.

use crate::chain::{Chain, ChainJoint};
use crate::dh::JointKind;
use crate::error::{element_line, DescError};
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

/// Parses URDF text (`file` names it in messages) and extracts the selected serial chain.
pub fn parse_urdf(file: &str, text: &str, sel: &ChainSelection) -> Result<Chain, DescError> {
    let robot = urdf_rs::read_from_string(text)
        .map_err(|e| DescError::new(file, format!("cannot parse the URDF: {e}")))?;
    // Errors about an element carry the line of its tag (the `nth` one with that name).
    let err_at = |element: &str, name: &str, nth: usize, msg: String| {
        DescError::new(file, msg).at_line(element_line(text, element, name, nth))
    };

    let mut links = BTreeSet::new();
    for l in &robot.links {
        if !links.insert(l.name.as_str()) {
            return Err(err_at(
                "link",
                &l.name,
                1,
                format!("duplicate link name `{}`", l.name),
            ));
        }
    }
    let mut joint_names = BTreeSet::new();
    let mut parent_joint: BTreeMap<&str, usize> = BTreeMap::new();
    let mut children: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for (k, j) in robot.joints.iter().enumerate() {
        if !joint_names.insert(j.name.as_str()) {
            return Err(err_at(
                "joint",
                &j.name,
                1,
                format!("duplicate joint name `{}`", j.name),
            ));
        }
        for (role, l) in [("parent", &j.parent.link), ("child", &j.child.link)] {
            if !links.contains(l.as_str()) {
                return Err(err_at(
                    "joint",
                    &j.name,
                    0,
                    format!("joint `{}`: {role} link `{l}` is not defined", j.name),
                ));
            }
        }
        if parent_joint.insert(j.child.link.as_str(), k).is_some() {
            return Err(err_at(
                "joint",
                &j.name,
                0,
                format!(
                    "link `{}` is the child of more than one joint (not a tree)",
                    j.child.link
                ),
            ));
        }
        children
            .entry(j.parent.link.as_str())
            .or_default()
            .push(j.child.link.as_str());
    }

    let roots: Vec<&str> = links
        .iter()
        .copied()
        .filter(|l| !parent_joint.contains_key(l))
        .collect();
    let base = match &sel.base {
        Some(b) => {
            if !links.contains(b.as_str()) {
                return Err(DescError::new(
                    file,
                    format!(
                        "base link `{b}` is not a link of this URDF (links: {})",
                        list(&links)
                    ),
                ));
            }
            b.clone()
        }
        None => match roots.as_slice() {
            [r] => r.to_string(),
            [] => {
                return Err(DescError::new(
                    file,
                    "the URDF has no root link (a joint cycle?)",
                ))
            }
            many => {
                return Err(DescError::new(
                    file,
                    format!(
                        "the URDF has several root links ({}); choose one with `base = \"...\"`",
                        many.join(", ")
                    ),
                ))
            }
        },
    };
    let tip = match &sel.tip {
        Some(t) => {
            if !links.contains(t.as_str()) {
                return Err(DescError::new(
                    file,
                    format!(
                        "tip link `{t}` is not a link of this URDF (links: {})",
                        list(&links)
                    ),
                ));
            }
            t.clone()
        }
        None => {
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
                            "the tree below `{base}` has several leaves ({}); choose the chain's end with `tip = \"...\"`",
                            many.join(", ")
                        ),
                    ))
                }
            }
        }
    };

    // Walk up from the tip to the base.
    let mut path = Vec::new();
    let mut link = tip.as_str();
    while link != base {
        match parent_joint.get(link) {
            Some(&k) => {
                path.push(k);
                link = robot.joints[k].parent.link.as_str();
            }
            None => {
                return Err(DescError::new(
                    file,
                    format!("tip link `{tip}` is not reachable from base link `{base}`"),
                ))
            }
        }
    }
    path.reverse();

    let mut pending = Isometry3::identity();
    let mut joints = Vec::new();
    let mut links = vec![(
        base.clone(),
        path.first().map(|&k| robot.joints[k].name.clone()),
    )];
    for (pos, &k) in path.iter().enumerate() {
        let j = &robot.joints[k];
        let bad = |msg: String| err_at("joint", &j.name, 0, format!("joint `{}`: {msg}", j.name));
        let origin = pose(&j.origin.xyz.0, &j.origin.rpy.0).ok_or_else(|| {
            bad("<origin> has a non-finite value (NaN or inf) in xyz or rpy".into())
        })?;
        let kind = match j.joint_type {
            urdf_rs::JointType::Fixed => {
                pending *= origin;
                continue;
            }
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => JointKind::Revolute,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(bad(format!(
                    "joint type `{}` is not supported (a serial chain takes revolute, continuous, prismatic and fixed joints)",
                    format!("{other:?}").to_lowercase()
                )))
            }
        };
        if let Some(m) = &j.mimic {
            return Err(bad(format!(
                "mimics joint `{}`; mimic joints are not supported inside the calibrated chain",
                m.joint
            )));
        }
        let axis = Vector3::from(j.axis.xyz.0);
        if !axis.iter().all(|v| v.is_finite()) {
            return Err(bad("<axis xyz> has a non-finite value (NaN or inf)".into()));
        }
        if axis.norm() < 1e-9 {
            return Err(bad("<axis xyz> is the zero vector".into()));
        }
        let limits = if j.joint_type == urdf_rs::JointType::Continuous {
            None
        } else {
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            if lo.is_nan() || hi.is_nan() {
                return Err(bad("<limit> lower/upper is NaN".into()));
            }
            if lo.is_infinite() && hi.is_infinite() && !kind.requires_limits() {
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
            axis: Unit::new_normalize(axis),
            limits,
        });
        links.push((
            j.child.link.clone(),
            path.get(pos + 1).map(|&k| robot.joints[k].name.clone()),
        ));
        pending = Isometry3::identity();
    }
    if joints.is_empty() {
        return Err(DescError::new(
            file,
            format!("the chain from `{base}` to `{tip}` has no moving joints"),
        ));
    }
    Ok(Chain {
        name: robot.name.clone(),
        joints,
        tip: pending,
        links,
    })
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

fn list(links: &BTreeSet<&str>) -> String {
    links.iter().copied().collect::<Vec<_>>().join(", ")
}
