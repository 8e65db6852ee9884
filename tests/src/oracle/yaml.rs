//! A DH-YAML file (`urdf/SCHEMA.md`) read with serde_yaml at run time, evaluated as a plain
//! product of DH matrices. Its own reader: shares nothing with ta40-codegen's parser.

use super::mat;
use super::{OracleJoint, OracleKind};
use nalgebra::Matrix4;
use serde::Deserialize;
use std::path::Path;
use ta40_model::{DhRow, JointKind};

#[derive(Debug, Deserialize)]
struct File {
    robot: String,
    angle_unit: String,
    base: Option<PoseYaml>,
    tool: Option<PoseYaml>,
    joints: Vec<JointYaml>,
}

#[derive(Debug, Deserialize)]
struct PoseYaml {
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
}

#[derive(Debug, Deserialize)]
struct JointYaml {
    name: String,
    #[serde(rename = "type")]
    kind: String,
    theta: f64,
    d: f64,
    a: f64,
    alpha: f64,
    limits: Option<[f64; 2]>,
}

/// A DH table read from YAML, in metres and radians.
#[derive(Debug, Clone)]
pub struct YamlDh {
    pub robot: String,
    pub rows: Vec<DhRow>,
    pub joints: Vec<OracleJoint>,
    pub base: Matrix4<f64>,
    pub tool: Matrix4<f64>,
}

impl YamlDh {
    pub fn from_file(path: &Path) -> Result<YamlDh, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let f: File =
            serde_yaml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let unit = match f.angle_unit.as_str() {
            "deg" => std::f64::consts::PI / 180.0,
            "rad" => 1.0,
            u => return Err(format!("unknown angle_unit {u}")),
        };
        let pose = |p: &Option<PoseYaml>| match p {
            None => Matrix4::identity(),
            Some(p) => {
                let rpy = p.rpy.unwrap_or([0.0; 3]).map(|v| v * unit);
                mat::origin(p.xyz.unwrap_or([0.0; 3]), rpy)
            }
        };
        let mut rows = Vec::new();
        let mut joints = Vec::new();
        for j in &f.joints {
            let (kind, okind, lim_unit) = match j.kind.as_str() {
                "revolute" => (JointKind::Revolute, OracleKind::Revolute, unit),
                "prismatic" => (JointKind::Prismatic, OracleKind::Prismatic, 1.0),
                k => return Err(format!("joint {}: unknown type {k}", j.name)),
            };
            rows.push(DhRow {
                kind,
                theta: j.theta * unit,
                d: j.d,
                a: j.a,
                alpha: j.alpha * unit,
                post: None,
            });
            joints.push(OracleJoint {
                name: j.name.clone(),
                kind: okind,
                limits: j.limits.map(|[lo, hi]| (lo * lim_unit, hi * lim_unit)),
            });
        }
        Ok(YamlDh {
            robot: f.robot,
            rows,
            joints,
            base: pose(&f.base),
            tool: pose(&f.tool),
        })
    }

    /// Tool pose in the world.
    pub fn fk(&self, q: &[f64]) -> Matrix4<f64> {
        super::dh::dh_product(&self.rows, &self.base, &self.tool, q)
    }
}
