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
//!
//! `base` and `tip` may be any two links of one tree: the path runs up from the base to their
//! deepest common ancestor and down to the tip. A joint on the upward part enters the chain
//! inverted ([`crate::chain::Traversal::Up`]: q keeps the URDF joint's sign, the motion and the
//! origin are reversed).
//!
//! Files: `read.rs` (the XML's kinematic subset), `tree.rs` (the link graph and the path),
//! this file (the chain along the path, its couplings).

mod read;
mod tree;

use crate::chain::{Chain, ChainJoint, Traversal};
use crate::dh::{JointKind, Mimic};
use crate::error::{show, show_list, DescError};
use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};
use read::{JointType, RawJoint, RawMimic, RawRobot};
use std::collections::BTreeMap;
use tree::{Direction, PathStep, Tree};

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
    let robot = read::read(file, text)?;
    let tree = Tree::new(file, &robot)?;
    let base = tree.base(file, sel)?;
    let tip = tree.tip(file, sel, &base)?;
    let path = tree.path(file, &robot, &base, &tip)?;
    let ends = (base.as_str(), tip.as_str());
    let (mut joints, coupled, links, tip_pose) = chain_along(file, &robot, &path, ends)?;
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
    let up_joints = path
        .iter()
        .filter(|s| s.direction == Direction::Up)
        .map(|s| robot.joints[s.joint].name.clone())
        .collect();
    Ok(Chain {
        name: robot.name.clone(),
        joints,
        tip: tip_pose,
        links,
        up_joints,
    })
}

/// What [`chain_along`] builds: the moving joints, the (chain index, raw index) of those with
/// `<mimic>`, the link carrying each DH frame with its outgoing joint, and the tip pose.
type ChainParts = (
    Vec<ChainJoint>,
    Vec<(usize, usize)>,
    Vec<(String, Option<String>)>,
    Isometry3<f64>,
);

/// The moving joints along `path`, fixed joints merged into the next origin (or the tip). A joint
/// traversed up enters as `(origin·motion(axis, q))⁻¹ = motion(−axis, q)·origin⁻¹`: the axis is
/// negated and `origin⁻¹` is carried into what follows.
fn chain_along(
    file: &str,
    robot: &RawRobot,
    path: &[PathStep],
    (base, tip): (&str, &str),
) -> Result<ChainParts, DescError> {
    let raw_path: Vec<usize> = path.iter().map(|s| s.joint).collect();
    let name_at = |pos: usize| path.get(pos).map(|s| robot.joints[s.joint].name.clone());
    let mut pending = Isometry3::identity();
    let mut joints = Vec::new();
    let mut coupled = Vec::new();
    let mut links = vec![(base.to_owned(), name_at(0))];
    for (pos, step) in path.iter().enumerate() {
        let j = &robot.joints[step.joint];
        let bad = |msg: String| {
            DescError::new(file, format!("joint `{}`: {msg}", show(&j.name))).at_line(Some(j.line))
        };
        let origin = pose(&j.xyz, &j.rpy).ok_or_else(|| {
            bad("<origin> has a non-finite value (NaN or inf) in xyz or rpy".into())
        })?;
        let kind = match j.kind {
            JointType::Fixed => {
                pending *= match step.direction {
                    Direction::Down => origin,
                    Direction::Up => origin.inverse(),
                };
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
            if let Some(e) = mimic_error(file, robot, &raw_path, j, m, (base, tip)) {
                return Err(e);
            }
            coupled.push((joints.len(), step.joint));
        }
        let axis = unit_axis(j).map_err(bad)?;
        let limits = joint_limits(j, kind).map_err(bad)?;
        let (joint, carried) = match step.direction {
            Direction::Down => {
                let joint = ChainJoint {
                    name: j.name.clone(),
                    kind,
                    origin: pending * origin,
                    axis,
                    limits,
                    mimic: None,
                    traversal: Traversal::Down,
                };
                pending = Isometry3::identity();
                (joint, &j.child)
            }
            Direction::Up => {
                let joint = ChainJoint {
                    name: j.name.clone(),
                    kind,
                    origin: pending,
                    axis: -axis,
                    limits,
                    mimic: None,
                    traversal: Traversal::Up {
                        urdf_origin: origin,
                    },
                };
                pending = origin.inverse();
                (joint, &j.parent)
            }
        };
        joints.push(joint);
        links.push((carried.clone(), name_at(pos + 1)));
    }
    Ok((joints, coupled, links, pending))
}

/// The joint's `<axis>` as a unit vector.
fn unit_axis(j: &RawJoint) -> Result<Unit<Vector3<f64>>, String> {
    let axis = Vector3::from(j.axis);
    if !axis.iter().all(|v| v.is_finite()) {
        return Err("<axis xyz> has a non-finite value (NaN or inf)".into());
    }
    // Relative to the largest component, so that any finite non-zero vector is an axis.
    let amax = axis.amax();
    if amax == 0.0 {
        return Err("<axis xyz> is the zero vector".into());
    }
    Ok(Unit::new_normalize(axis / amax))
}

/// The joint's `<limit>` (`None` for a continuous joint, or an unbounded prismatic one).
fn joint_limits(j: &RawJoint, kind: JointKind) -> Result<Option<(f64, f64)>, String> {
    if j.kind == JointType::Continuous {
        return Ok(None);
    }
    let Some((lo, hi)) = j.limit else {
        return Err(format!(
            "a {} joint needs <limit lower=\"…\" upper=\"…\"/>; a revolute joint without limits is type `continuous`",
            format!("{:?}", j.kind).to_lowercase()
        ));
    };
    if lo.is_nan() || hi.is_nan() {
        return Err("<limit> lower/upper is NaN".into());
    }
    if lo.is_infinite() && hi.is_infinite() && lo < hi && !kind.requires_limits() {
        Ok(None)
    } else if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
        Err(format!(
            "<limit> needs finite lower < upper (got lower = {lo}, upper = {hi}); a revolute joint without limits is type `continuous`"
        ))
    } else {
        Ok(Some((lo, hi)))
    }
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
