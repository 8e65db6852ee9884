//! DH YAML → [`DhModel`]. The schema is documented in docs/descriptions.md.

use crate::dh::{DhJoint, DhModel, JointKind};
use crate::error::{line_of, show, yaml_name_line, DescError};
use crate::parse::urdf::pose;
use nalgebra::Isometry3;
use serde::Deserialize;
use std::collections::BTreeSet;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DhFile {
    robot: String,
    angle_unit: AngleUnit,
    #[serde(default)]
    base: Option<PoseYaml>,
    #[serde(default)]
    tool: Option<PoseYaml>,
    joints: Vec<JointYaml>,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum AngleUnit {
    Deg,
    Rad,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseYaml {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointYaml {
    name: String,
    #[serde(rename = "type")]
    kind: KindYaml,
    theta: f64,
    d: f64,
    a: f64,
    alpha: f64,
    #[serde(default)]
    limits: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize, Clone, Copy)]
#[serde(rename_all = "lowercase")]
enum KindYaml {
    Revolute,
    Prismatic,
}

/// A parser message may quote the input: keep it to a few lines.
fn show_long(m: &str) -> String {
    if m.chars().count() > 400 {
        m.chars().take(400).collect::<String>() + "…"
    } else {
        m.to_owned()
    }
}

/// Parses a DH table in YAML (`file` names it in messages).
pub fn parse_dh_yaml(file: &str, text: &str) -> Result<DhModel, DescError> {
    let raw: DhFile = serde_yaml::from_str(text).map_err(|e| {
        let line = e.location().map(|l| l.line());
        DescError::new(
            file,
            format!("invalid DH description: {}", show_long(&e.to_string())),
        )
        .at_line(line)
    })?;
    let scale = match raw.angle_unit {
        AngleUnit::Deg => std::f64::consts::PI / 180.0,
        AngleUnit::Rad => 1.0,
    };
    let transform = |p: &Option<PoseYaml>, field: &str| -> Result<Isometry3<f64>, DescError> {
        match p {
            None => Ok(Isometry3::identity()),
            Some(p) => pose(&p.xyz, &p.rpy.map(|v| v * scale)).ok_or_else(|| {
                DescError::new(
                    file,
                    format!("`{field}` has a non-finite value (NaN or inf)"),
                )
                .at_line(line_of(text, &format!("{field}:")))
            }),
        }
    };
    let base = transform(&raw.base, "base")?;
    let tool = transform(&raw.tool, "tool")?;
    if raw.joints.is_empty() {
        return Err(
            DescError::new(file, "`joints` is empty: the arm needs at least one joint")
                .at_line(line_of(text, "joints:")),
        );
    }
    let mut names = BTreeSet::new();
    let mut joints = Vec::with_capacity(raw.joints.len());
    for (i, j) in raw.joints.iter().enumerate() {
        // A duplicate is reported where it is repeated, everything else at the joint's entry.
        let nth = raw.joints[..i].iter().filter(|o| o.name == j.name).count();
        let line = yaml_name_line(text, &j.name, nth);
        let bad = |msg: String| {
            DescError::new(file, format!("joint {} `{}`: {msg}", i + 1, show(&j.name)))
                .at_line(line)
        };
        if j.name.trim().is_empty() {
            return Err(bad("`name` is empty".into()));
        }
        if !names.insert(j.name.as_str()) {
            return Err(bad("duplicate joint name".into()));
        }
        for (field, v) in [
            ("theta", j.theta),
            ("d", j.d),
            ("a", j.a),
            ("alpha", j.alpha),
        ] {
            if !v.is_finite() {
                return Err(bad(format!("`{field}` is {v}; expected a finite number")));
            }
        }
        let kind = match j.kind {
            KindYaml::Revolute => JointKind::Revolute,
            KindYaml::Prismatic => JointKind::Prismatic,
        };
        // The angle unit applies to revolute limits; prismatic limits are metres.
        let lim_scale = match kind {
            JointKind::Revolute => scale,
            JointKind::Prismatic => 1.0,
        };
        let limits = match j.limits {
            None => None,
            Some([lo, hi]) if lo.is_finite() && hi.is_finite() && lo < hi => {
                Some((lo * lim_scale, hi * lim_scale))
            }
            Some([lo, hi]) => {
                return Err(bad(format!(
                    "`limits` must be finite with lower < upper (got [{lo}, {hi}])"
                )))
            }
        };
        if kind.requires_limits() && limits.is_none() {
            return Err(bad("a prismatic joint needs `limits` (metres)".into()));
        }
        joints.push(DhJoint {
            name: j.name.clone(),
            kind,
            theta: j.theta * scale,
            d: j.d,
            a: j.a,
            alpha: j.alpha * scale,
            limits,
            post: None,
            mimic: None,
        });
    }
    Ok(DhModel {
        name: raw.robot,
        joints,
        base,
        tool,
    })
}
