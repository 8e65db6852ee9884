//! What a real cell allows: joint margins from the limits, a workspace box for the tool, the
//! tracker's line of sight (maximum range, maximum incidence angle on the SMR) and a minimum
//! joint-space distance between the chosen poses.
//!
//! The first four filter the candidates before any rows are evaluated, in that order, counting
//! what each removed; a constraint that leaves no candidate (or fewer than the poses asked for)
//! is an error that names it. The minimum distance constrains the design itself (see
//! [`Separation`]).
//!
//! The incidence angle is the angle between the SMR's normal — the stated tool axis
//! ([`Sight::smr_axis`], in the tool frame, rotated into the world by the nominal FK) — and the
//! direction from the tool point to the tracker. A reflector (a red-ring SMR accepts about
//! ±30°) is visible when the angle is at most [`Sight::max_incidence`].

use crate::error::Setting;
use crate::model::sampling::joint_range;
use crate::Error;
use nalgebra::Vector3;
use ta40_model::{JointKind, Robot};

/// The tracker's line of sight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sight {
    /// The tracker's position (world, m).
    pub tracker: Vector3<f64>,
    /// Largest distance from the tracker to the tool point (m).
    pub max_range: Option<f64>,
    /// Largest angle between the SMR normal and the direction to the tracker (rad).
    pub max_incidence: Option<f64>,
    /// The SMR normal in the tool frame (unit vector).
    pub smr_axis: Vector3<f64>,
}

/// All the cell's constraints.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Constraints {
    /// Distance kept from each joint limit (rad for revolute, m for prismatic joints; joints
    /// without limits are not affected).
    pub margin: f64,
    /// Tool position box `[xmin, xmax, ymin, ymax, zmin, zmax]` (world, m).
    pub workspace: Option<[f64; 6]>,
    /// Range and incidence limits of the tracker.
    pub sight: Option<Sight>,
    /// Smallest joint-space (Euclidean) distance between two chosen poses.
    pub min_distance: f64,
}

/// The constraints, in the order they are applied (their names are used in messages).
pub const SETTINGS: [Setting; 4] = [
    Setting::JointMargin,
    Setting::WorkspaceBox,
    Setting::TrackerRange,
    Setting::Incidence,
];

/// The range a joint's candidates are drawn from: its limits narrowed by the margin (joints
/// without limits: the simulator's range, unchanged). Errors when the margin leaves nothing.
pub fn joint_ranges<R: Robot>(margin: f64) -> Result<Vec<(f64, f64)>, Error> {
    R::joints()
        .iter()
        .map(|j| {
            let (lo, hi) = joint_range(j);
            if j.limits.is_none() {
                return Ok((lo, hi));
            }
            let (a, b) = (lo + margin, hi - margin);
            if a > b {
                Err(Error::setting(
                    Setting::JointMargin,
                    format!(
                        "joint margins of {margin} remove all of joint {}'s range [{lo}, {hi}]",
                        j.name
                    ),
                ))
            } else {
                Ok((a, b))
            }
        })
        .collect()
}

impl Constraints {
    /// Checks the values themselves (finite, ordered box, positive range, …).
    pub fn check(&self) -> Result<(), Error> {
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return Err(Error::invalid(
                "margin",
                format!("{} must be finite and ≥ 0", self.margin),
            ));
        }
        if !(self.min_distance.is_finite() && self.min_distance >= 0.0) {
            return Err(Error::invalid(
                "min-distance",
                format!("{} must be finite and ≥ 0", self.min_distance),
            ));
        }
        if let Some(b) = &self.workspace {
            if !b.iter().all(|v| v.is_finite()) || b[0] > b[1] || b[2] > b[3] || b[4] > b[5] {
                return Err(Error::invalid(
                    "box",
                    "expected finite xmin,xmax,ymin,ymax,zmin,zmax with min ≤ max",
                ));
            }
        }
        if let Some(s) = &self.sight {
            if !s.tracker.iter().all(|v| v.is_finite()) {
                return Err(Error::invalid("tracker", "the position must be finite"));
            }
            if s.max_range.is_some_and(|r| !(r.is_finite() && r > 0.0)) {
                return Err(Error::invalid(
                    "max-range",
                    "must be a positive distance (m)",
                ));
            }
            if s.max_incidence.is_some_and(|a| !(a.is_finite() && a > 0.0)) {
                return Err(Error::invalid(
                    "max-incidence",
                    "must be a positive angle (rad)",
                ));
            }
            if !(s.smr_axis.iter().all(|v| v.is_finite()) && (s.smr_axis.norm() - 1.0).abs() < 1e-9)
            {
                return Err(Error::invalid("smr-axis", "must be a unit vector"));
            }
        }
        Ok(())
    }

    /// The first constraint (index into [`SETTINGS`]) configuration `q` violates, if any.
    pub fn violation<R: Robot>(&self, q: &R::Joints) -> Option<usize> {
        let inside = R::joints()
            .iter()
            .zip(q.as_ref())
            .all(|(j, &v)| match j.limits {
                Some((lo, hi)) => v >= lo + self.margin && v <= hi - self.margin,
                None => j.kind == JointKind::Revolute || v.is_finite(),
            });
        if !inside {
            return Some(0);
        }
        let t = R::fk(q);
        let p = t.translation.vector;
        if let Some(b) = &self.workspace {
            if p.x < b[0] || p.x > b[1] || p.y < b[2] || p.y > b[3] || p.z < b[4] || p.z > b[5] {
                return Some(1);
            }
        }
        if let Some(s) = &self.sight {
            let d = s.tracker - p;
            if s.max_range.is_some_and(|r| d.norm() > r) {
                return Some(2);
            }
            if let Some(a) = s.max_incidence {
                if incidence(&(t.rotation * s.smr_axis), &d) > a {
                    return Some(3);
                }
            }
        }
        None
    }

    /// The candidates that satisfy every constraint; errors name the constraint that removed
    /// all of them, or list what each removed when fewer than `poses` remain.
    pub fn filter<R: Robot>(
        &self,
        qs: Vec<R::Joints>,
        poses: usize,
    ) -> Result<Vec<R::Joints>, Error> {
        self.check()?;
        let total = qs.len();
        let mut removed = [0usize; 4];
        let mut kept = Vec::with_capacity(total);
        for q in qs {
            match self.violation::<R>(&q) {
                Some(c) => removed[c] += 1,
                None => kept.push(q),
            }
        }
        if kept.len() >= poses && !kept.is_empty() {
            return Ok(kept);
        }
        let counts: Vec<String> = SETTINGS
            .iter()
            .zip(removed)
            .filter(|(_, n)| *n > 0)
            .map(|(c, n)| format!("{} removed {n}", c.name()))
            .collect();
        let counts = if counts.is_empty() {
            "no constraint removed any".to_string()
        } else {
            counts.join(", ")
        };
        // Applied in order: the last constraint that removed something removed the rest.
        let last = (0..4).rev().find(|&c| removed[c] > 0);
        let reason = match last {
            Some(c) if kept.is_empty() => format!(
                "{} removed every remaining candidate: none of the {total} candidates is feasible ({counts})",
                SETTINGS[c].name()
            ),
            None if kept.is_empty() => format!(
                "the candidates removed every remaining candidate: none of the {total} candidates is feasible ({counts})"
            ),
            _ => format!(
                "only {} of the {total} candidates satisfy the constraints, fewer than the {poses} poses asked ({counts})",
                kept.len()
            ),
        };
        // The error names the constraint to relax: the last one that removed candidates.
        Err(match last {
            Some(c) => Error::setting(SETTINGS[c], reason),
            None => Error::invalid("constraints", reason),
        })
    }
}

/// The angle (rad) between the SMR normal `n` (world) and the direction `to_tracker`.
pub fn incidence(n: &Vector3<f64>, to_tracker: &Vector3<f64>) -> f64 {
    n.angle(to_tracker)
}

/// The minimum joint-space distance between chosen poses, over the candidates' joint values.
#[derive(Debug, Clone)]
pub struct Separation {
    dof: usize,
    q: Vec<f64>,
    /// Per joint: whether it turns without end stops (no limits, or a range of 2π or more), so
    /// that its difference wraps to (−π, π] (q = 2.911 and −3.039 are 0.33 apart, not 5.95).
    wraps: Vec<bool>,
    /// The smallest allowed Euclidean distance between two chosen configurations.
    pub min: f64,
}

impl Separation {
    /// The separation of candidates `qs` (`None` for a zero distance: no constraint).
    pub fn new<R: Robot>(qs: &[R::Joints], min: f64) -> Option<Self> {
        (min > 0.0).then(|| Separation {
            dof: R::DOF,
            q: qs.iter().flat_map(|q| q.as_ref().iter().copied()).collect(),
            wraps: R::joints()
                .iter()
                .map(|j| {
                    j.kind == JointKind::Revolute
                        && j.limits
                            .is_none_or(|(lo, hi)| hi - lo >= std::f64::consts::TAU)
                })
                .collect(),
            min,
        })
    }

    /// The separation among candidates `idx` (in that order).
    pub fn subset(&self, idx: &[usize]) -> Separation {
        Separation {
            dof: self.dof,
            q: idx
                .iter()
                .flat_map(|&j| self.q[j * self.dof..(j + 1) * self.dof].iter().copied())
                .collect(),
            wraps: self.wraps.clone(),
            min: self.min,
        }
    }

    /// Whether candidates `a` and `b` are closer than the minimum distance.
    pub fn near(&self, a: usize, b: usize) -> bool {
        let (x, y) = (
            &self.q[a * self.dof..(a + 1) * self.dof],
            &self.q[b * self.dof..(b + 1) * self.dof],
        );
        let d2: f64 = x
            .iter()
            .zip(y)
            .zip(&self.wraps)
            .map(|((u, v), &wraps)| {
                let d = if wraps {
                    let t = std::f64::consts::TAU;
                    let d = (u - v).rem_euclid(t);
                    d.min(t - d)
                } else {
                    u - v
                };
                d * d
            })
            .sum();
        d2 < self.min * self.min
    }

    /// Adds `sign` to the count of every other candidate near `j`.
    pub(crate) fn mark(&self, j: usize, blocked: &mut [u32], sign: i32) {
        for (i, b) in blocked.iter_mut().enumerate() {
            if i != j && self.near(i, j) {
                *b = b.wrapping_add_signed(sign);
            }
        }
    }
}
