//! The compiler's verdict on a description without generating code — what `ta40-calib new`
//! prints before it scaffolds a crate: the chain, the DH table, the identifiable counts, or the
//! error the build would stop with (the same [`DescError`], from the same stages as
//! [`crate::derive_robot`]: [`crate::load`] then [`crate::prove`]).

use crate::attr::Source;
use crate::convert::SnappedPair;
use crate::dh::{DhModel, JointKind};
use crate::error::{show, DescError};
use std::fmt;
use std::path::Path;

/// What the description compiles into.
#[derive(Debug, Clone)]
pub struct Report {
    /// The DH model (rows of nearly parallel pairs with their `K_i`).
    pub model: DhModel,
    /// The chain's links and the joints between them, base to tip (URDF only).
    pub links: Vec<String>,
    /// The joints the chain traverses up the URDF tree (inverted), base side first.
    pub up_joints: Vec<String>,
    /// Pairs of axes taken as parallel ([`crate::convert`]).
    pub snapped: Vec<SnappedPair>,
    /// Independent errors for full-pose measurements (proven).
    pub pose: usize,
    /// Independent errors for position-only measurements (proven).
    pub position: usize,
    /// The IK family and why ([`crate::ik::classify`]).
    pub ik_family: String,
}

/// Loads and proves `source` (paths relative to `manifest_dir`), as the derive would.
pub fn check(
    source: &Source,
    manifest_dir: &Path,
    relative_to_base: bool,
) -> Result<Report, DescError> {
    let loaded = crate::load::load(source, manifest_dir)?;
    let proven = crate::prove::prove(source.path(), &loaded.model, relative_to_base)?;
    let c = crate::ik::classify(&loaded.model);
    Ok(Report {
        links: loaded
            .chain
            .as_ref()
            .map(|ch| ch.links.iter().map(|(l, _)| l.clone()).collect())
            .unwrap_or_default(),
        up_joints: loaded
            .chain
            .as_ref()
            .map(|ch| ch.up_joints.clone())
            .unwrap_or_default(),
        snapped: loaded.snapped,
        pose: proven.pose.count(),
        position: proven.position.count(),
        ik_family: format!("{} ({})", c.family.name(), c.reason),
        model: loaded.model,
    })
}

impl fmt::Display for Report {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let m = &self.model;
        // Names as messages show them: control characters escaped, long ones capped.
        if m.is_coupled() {
            writeln!(
                f,
                "robot `{}`: {} independent joints, {} DH rows (coupled `<mimic>` joints follow their leaders)",
                show(&m.name),
                m.dof(),
                m.rows()
            )?;
        } else {
            writeln!(f, "robot `{}`: {} moving joints", show(&m.name), m.dof())?;
        }
        if !self.links.is_empty() {
            let mut chain = show(&self.links[0]);
            for (j, l) in m.joints.iter().zip(&self.links[1..]) {
                chain += &format!(" —{}→ {}", show(&j.name), show(l));
            }
            writeln!(f, "chain: {chain}")?;
        }
        if !self.up_joints.is_empty() {
            let names: Vec<String> = self.up_joints.iter().map(|j| show(j)).collect();
            writeln!(
                f,
                "runs up the tree through {} (each inverted; q keeps the URDF joint's sign)",
                names.join(", ")
            )?;
        }
        writeln!(
            f,
            "{:<20} {:>4} {:>12} {:>12} {:>12} {:>12}",
            "joint", "type", "θ⁰ (deg)", "d (m)", "a (m)", "α (deg)"
        )?;
        for j in &m.joints {
            let kind = match j.kind {
                JointKind::Revolute if j.limits.is_none() => "R∞",
                JointKind::Revolute => "R",
                JointKind::Prismatic => "P",
            };
            writeln!(
                f,
                "{:<20} {:>4} {:>12.6} {:>12.6} {:>12.6} {:>12.6}{}",
                show(&j.name),
                kind,
                j.theta.to_degrees(),
                j.d,
                j.a,
                j.alpha.to_degrees(),
                if j.post.is_some() {
                    "  · K (near-parallel residual)"
                } else {
                    ""
                }
            )?;
            if let Some(c) = &j.mimic {
                writeln!(
                    f,
                    "{:<20} coupled: q = {}·q({}) + {}",
                    "",
                    c.multiplier,
                    show(&m.joints[c.leader].name),
                    c.offset
                )?;
            }
        }
        for s in &self.snapped {
            writeln!(
                f,
                "nearly parallel: `{}` and `{}` within {:.3e} rad (taken as parallel, exact with K_{})",
                show(&s.joints.0),
                show(&s.joints.1),
                s.angle,
                s.frame
            )?;
        }
        writeln!(
            f,
            "identifiable errors: {} (full pose), {} (position only) — proven by the rank of the stacked Jacobian",
            self.pose, self.position
        )?;
        write!(f, "IK family: {}", self.ik_family)
    }
}
