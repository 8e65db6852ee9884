//! The URDF's own chain, evaluated directly: over the joints on the path from the base link to
//! the tip link, fixed joints included as they are, `origin_j · motion_j(q_j)` for a joint
//! traversed down the tree (parent → child) and its inverse `(origin_j · motion_j(q_j))⁻¹` for
//! a joint traversed up (child → parent: the base lies below it), with q_j the URDF joint's own
//! value.
//!
//! Reads the file with urdf-rs and walks the tree by itself.

use crate::mat;
use crate::rank::scaled_rank;
use crate::{OracleJoint, OracleKind};
use nalgebra::{DMatrix, Matrix4, Rotation3, UnitQuaternion, Vector3};
use std::collections::BTreeMap;
use std::path::Path;
use ta40_core::SplitMix64;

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
    /// Traversed from its child link to its parent link.
    pub up: bool,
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
    /// unique leaf below `base`; any two links of one tree are a chain.
    pub fn from_file(
        path: &Path,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<UrdfOracle, String> {
        let robot = urdf_rs::read_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::from_robot(&robot, base, tip)
    }

    /// [`UrdfOracle::from_file`] on URDF text.
    pub fn from_text(
        text: &str,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<UrdfOracle, String> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| e.to_string())?;
        Self::from_robot(&robot, base, tip)
    }

    fn from_robot(
        robot: &urdf_rs::Robot,
        base: Option<&str>,
        tip: Option<&str>,
    ) -> Result<UrdfOracle, String> {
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
        // The joints above each end, nearest first; the path turns at the first link both
        // walks share.
        let above = |start: &str| {
            let mut link = start.to_owned();
            let mut walk = vec![(link.clone(), None)];
            while let Some(&k) = parent_of.get(link.as_str()) {
                link = robot.joints[k].parent.link.clone();
                walk.last_mut().expect("not empty").1 = Some(k);
                walk.push((link.clone(), None));
            }
            walk
        };
        let (from_base, from_tip) = (above(&base), above(&tip));
        let turn = from_tip
            .iter()
            .enumerate()
            .find_map(|(i, (l, _))| from_base.iter().position(|(b, _)| b == l).map(|b| (b, i)))
            .ok_or_else(|| format!("{tip} and {base} are not in one tree"))?;
        let mut path: Vec<(usize, bool)> = from_base[..turn.0]
            .iter()
            .map(|(_, k)| (k.expect("below the turn"), true))
            .collect();
        path.extend(
            from_tip[..turn.1]
                .iter()
                .rev()
                .map(|(_, k)| (k.expect("below the turn"), false)),
        );
        let steps = path
            .into_iter()
            .map(|(k, up)| step(&robot.joints[k], up))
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

    /// Number of independent moving joints.
    pub fn dof(&self) -> usize {
        self.joints().len()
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
        self.fk_err(q, None)
    }

    /// The chain with a small rigid displacement `(t, ω)` after the base, inside each step
    /// (between its origin and its motion) and at the tip (6 per slot, `6·(steps + 2)`
    /// entries): a complete error parametrisation of the URDF chain, independent of any DH
    /// table. `None`: no displacement.
    pub fn fk_err(&self, q: &[f64], eps: Option<&[f64]>) -> Matrix4<f64> {
        let e = |k: usize| -> Matrix4<f64> {
            match eps {
                None => Matrix4::identity(),
                Some(e) => {
                    let w = Vector3::new(e[6 * k + 3], e[6 * k + 4], e[6 * k + 5]);
                    let angle = w.norm();
                    let rot = if angle == 0.0 {
                        Matrix4::identity()
                    } else {
                        mat::rodrigues(&(w / angle), angle)
                    };
                    mat::translation(e[6 * k], e[6 * k + 1], e[6 * k + 2]) * rot
                }
            }
        };
        let vals = self.values(q);
        let mut t = e(0);
        for (i, (s, &v)) in self.steps.iter().zip(&vals).enumerate() {
            let motion = match s.kind {
                None => Matrix4::identity(),
                Some(OracleKind::Revolute) => mat::rodrigues(&s.axis, v),
                Some(OracleKind::Prismatic) => {
                    let d = s.axis * v;
                    mat::translation(d.x, d.y, d.z)
                }
            };
            t *= if s.up {
                mat::rigid_inverse(&motion) * e(i + 1) * mat::rigid_inverse(&s.origin)
            } else {
                s.origin * e(i + 1) * motion
            };
        }
        t * e(self.steps.len() + 1)
    }

    /// Random independent configurations inside the URDF's limits (±π for a continuous joint).
    pub fn configs(&self, count: usize, seed: u64) -> Vec<Vec<f64>> {
        let mut r = SplitMix64::new(seed);
        let ranges: Vec<(f64, f64)> = self
            .joints()
            .iter()
            .map(|j| {
                j.limits
                    .unwrap_or((-std::f64::consts::PI, std::f64::consts::PI))
            })
            .collect();
        (0..count)
            .map(|_| {
                ranges
                    .iter()
                    .map(|&(lo, hi)| lo + (hi - lo) * r.next_unit())
                    .collect()
            })
            .collect()
    }

    /// Identifiable errors of the URDF chain itself (its own coupling, its own complete error
    /// parametrisation [`Self::fk_err`]): numerical rank of the stacked central-difference
    /// Jacobian, `rows` = 6 (pose, orientation in metres via `len`) or 3 (position).
    pub fn error_rank(&self, rows: usize, len: f64) -> usize {
        let cols = 6 * (self.steps.len() + 2);
        let count = (2 * cols).div_ceil(rows) + 10;
        let mut j = DMatrix::zeros(rows * count, cols);
        for (k, q) in self.configs(count, 11).iter().enumerate() {
            for c in 0..cols {
                let h = 1e-6 * if c % 6 < 3 { len } else { 1.0 };
                let mut ep = vec![0.0; cols];
                let mut em = vec![0.0; cols];
                ep[c] += h;
                em[c] -= h;
                let (tp, tm) = (self.fk_err(q, Some(&ep)), self.fk_err(q, Some(&em)));
                let dp = (tp.fixed_view::<3, 1>(0, 3) - tm.fixed_view::<3, 1>(0, 3)) / (2.0 * h);
                // Through a quaternion: `Rotation3::scaled_axis` takes acos of the trace,
                // which loses half the digits of a 1e-6 rad rotation.
                let dr = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                    tp.fixed_view::<3, 3>(0, 0) * tm.fixed_view::<3, 3>(0, 0).transpose(),
                ))
                .scaled_axis()
                    / (2.0 * h)
                    * len;
                for r in 0..rows {
                    j[(rows * k + r, c)] = if r < 3 { dp[r] } else { dr[r - 3] };
                }
            }
        }
        scaled_rank(j)
    }
}

/// A joint of the path as read.
fn step(j: &urdf_rs::Joint, up: bool) -> Result<UrdfStep, String> {
    let kind = match j.joint_type {
        urdf_rs::JointType::Fixed => None,
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => Some(OracleKind::Revolute),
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
        up,
    })
}
