//! The URDF's own chain, evaluated directly: `Π_j origin_j · motion_j(q_j)` over the joints on the
//! path from the base link to the tip link, fixed joints included as they are.
//!
//! Reads the file at run time with urdf-rs and walks the tree by itself; shares nothing with
//! ta40-codegen (no chain IR, no fixed-joint merging, no DH conversion).

use super::mat;
use super::{OracleJoint, OracleKind};
use nalgebra::{Matrix4, Vector3};
use std::collections::BTreeMap;
use std::path::Path;

/// One joint on the path, fixed or moving.
#[derive(Debug, Clone)]
pub struct UrdfStep {
    pub name: String,
    /// `None` for a fixed joint.
    pub kind: Option<OracleKind>,
    /// `<origin>` as a matrix.
    pub origin: Matrix4<f64>,
    /// Normalised `<axis>` (unused for fixed joints).
    pub axis: Vector3<f64>,
    /// `<limit lower upper>` as read (`None` for continuous and fixed joints).
    pub limits: Option<(f64, f64)>,
    /// `<mimic joint multiplier offset>` as read: this joint's value is `m·q_leader + o`.
    pub mimic: Option<(String, f64, f64)>,
}

/// The chain from `base` to `tip` of a URDF file.
#[derive(Debug, Clone)]
pub struct UrdfOracle {
    pub robot: String,
    pub base: String,
    pub tip: String,
    /// All joints on the path, base to tip.
    pub steps: Vec<UrdfStep>,
}

impl UrdfOracle {
    /// Reads `path` and selects the chain: `base` defaults to the unique root link, `tip` to the
    /// unique leaf below `base`.
    pub fn from_file(
        path: &Path,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<UrdfOracle, String> {
        let robot = urdf_rs::read_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
        // child link -> index of the joint that has it as child
        let mut parent_of: BTreeMap<&str, usize> = BTreeMap::new();
        let mut children: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
        for (k, j) in robot.joints.iter().enumerate() {
            parent_of.insert(&j.child.link, k);
            children
                .entry(&j.parent.link)
                .or_default()
                .push(&j.child.link);
        }
        let base = match base {
            Some(b) => b.to_owned(),
            None => {
                let roots: Vec<&str> = robot
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .filter(|l| !parent_of.contains_key(l))
                    .collect();
                match roots.as_slice() {
                    [r] => r.to_string(),
                    _ => return Err(format!("no unique root link: {roots:?}")),
                }
            }
        };
        let tip = match tip {
            Some(t) => t.to_owned(),
            None => {
                let mut leaves = Vec::new();
                let mut todo = vec![base.as_str()];
                while let Some(l) = todo.pop() {
                    match children.get(l) {
                        Some(c) => todo.extend(c),
                        None => leaves.push(l),
                    }
                }
                match leaves.as_slice() {
                    [t] => t.to_string(),
                    _ => return Err(format!("no unique leaf below {base}: {leaves:?}")),
                }
            }
        };

        let mut path_joints = Vec::new();
        let mut link = tip.as_str();
        while link != base {
            let &k = parent_of
                .get(link)
                .ok_or_else(|| format!("{tip} is not below {base}"))?;
            path_joints.push(&robot.joints[k]);
            link = &robot.joints[k].parent.link;
        }
        path_joints.reverse();

        let steps = path_joints
            .into_iter()
            .map(|j| {
                let kind = match j.joint_type {
                    urdf_rs::JointType::Fixed => None,
                    urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                        Some(OracleKind::Revolute)
                    }
                    urdf_rs::JointType::Prismatic => Some(OracleKind::Prismatic),
                    ref t => return Err(format!("joint {}: unsupported type {t:?}", j.name)),
                };
                let limits = match j.joint_type {
                    urdf_rs::JointType::Revolute | urdf_rs::JointType::Prismatic => {
                        Some((j.limit.lower, j.limit.upper))
                    }
                    _ => None,
                };
                let a = j.axis.xyz.0;
                let norm = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
                Ok(UrdfStep {
                    name: j.name.clone(),
                    kind,
                    origin: mat::origin(j.origin.xyz.0, j.origin.rpy.0),
                    axis: Vector3::new(a[0] / norm, a[1] / norm, a[2] / norm),
                    limits,
                    mimic: j.mimic.as_ref().map(|m| {
                        (
                            m.joint.clone(),
                            m.multiplier.unwrap_or(1.0),
                            m.offset.unwrap_or(0.0),
                        )
                    }),
                })
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(UrdfOracle {
            robot: robot.name.clone(),
            base,
            tip,
            steps,
        })
    }

    /// The independent moving joints (no `<mimic>`), base to tip.
    pub fn joints(&self) -> Vec<OracleJoint> {
        self.steps
            .iter()
            .filter(|s| s.mimic.is_none())
            .filter_map(|s| {
                s.kind.map(|kind| OracleJoint {
                    name: s.name.clone(),
                    kind,
                    limits: s.limits,
                })
            })
            .collect()
    }

    /// Each step's value (0 for fixed ones): independent joints from `q` in order, `<mimic>`
    /// joints `m·q_leader + o` with the leader found by name on the path (a mimic of a mimic
    /// resolved in turn).
    fn values(&self, q: &[f64]) -> Vec<f64> {
        let mut q = q.iter();
        let mut v: Vec<Option<f64>> = self
            .steps
            .iter()
            .map(|s| match (s.kind, &s.mimic) {
                (None, _) => Some(0.0),
                (Some(_), None) => Some(*q.next().expect("too few joint values")),
                (Some(_), Some(_)) => None,
            })
            .collect();
        assert!(q.next().is_none(), "too many joint values");
        for _ in 0..self.steps.len() {
            for (i, s) in self.steps.iter().enumerate() {
                if let (None, Some((leader, m, o))) = (v[i], &s.mimic) {
                    let l = self.steps.iter().position(|t| &t.name == leader);
                    if let Some(x) = l.and_then(|l| v[l]) {
                        v[i] = Some(m * x + o);
                    }
                }
            }
        }
        v.into_iter()
            .map(|x| x.expect("a mimic joint's leader is on the path"))
            .collect()
    }

    /// Tip pose in the base link's frame; `q` has one value per independent moving joint.
    pub fn fk(&self, q: &[f64]) -> Matrix4<f64> {
        let vals = self.values(q);
        let mut t = Matrix4::identity();
        for (s, &v) in self.steps.iter().zip(&vals) {
            t *= s.origin;
            match s.kind {
                None => {}
                Some(OracleKind::Revolute) => t *= mat::rodrigues(&s.axis, v),
                Some(OracleKind::Prismatic) => {
                    let d = s.axis * v;
                    t *= mat::translation(d.x, d.y, d.z)
                }
            }
        }
        t
    }
}
