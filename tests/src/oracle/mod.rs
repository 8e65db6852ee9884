//! Independent oracles for the generated code.
//!
//! - [`urdf::UrdfOracle`]: the URDF's own joints (origins and axis motions), read with urdf-rs
//!   (the `ta40-oracle` crate, shared with the model compiler's tests).
//! - [`yaml::YamlDh`]: a DH-YAML file read with serde_yaml, as a plain DH product.
//! - [`dh::dh_product`]: a plain runtime DH product over any table (e.g. the emitted one).
//!
//! None of them uses ta40-codegen; the elementary matrices are in [`mat`].

pub mod dh;
pub mod yaml;

pub use ta40_oracle::{mat, urdf, OracleJoint, OracleKind};

use crate::models::{Description, Model};
use nalgebra::Matrix4;

/// The oracle that fits a model's description.
#[derive(Debug, Clone)]
pub enum Oracle {
    Urdf(Box<urdf::UrdfOracle>),
    Yaml(Box<yaml::YamlDh>),
}

impl Oracle {
    /// Reads the model's description file.
    pub fn for_model<M: Model>() -> Oracle {
        let d = M::SOURCE;
        let file = d.file();
        let r = match d {
            Description::Urdf { base, tip, .. } => {
                urdf::UrdfOracle::from_file(&file, base, tip).map(|o| Oracle::Urdf(Box::new(o)))
            }
            Description::DhYaml { .. } => {
                yaml::YamlDh::from_file(&file).map(|o| Oracle::Yaml(Box::new(o)))
            }
        };
        r.unwrap_or_else(|e| panic!("{}: oracle cannot read the description: {e}", M::RUST_NAME))
    }

    pub fn robot_name(&self) -> &str {
        match self {
            Oracle::Urdf(o) => &o.robot,
            Oracle::Yaml(o) => &o.robot,
        }
    }

    pub fn joints(&self) -> Vec<OracleJoint> {
        match self {
            Oracle::Urdf(o) => o.joints(),
            Oracle::Yaml(o) => o.joints.clone(),
        }
    }

    /// Tool pose in the world at `q`.
    pub fn fk(&self, q: &[f64]) -> Matrix4<f64> {
        match self {
            Oracle::Urdf(o) => o.fk(q),
            Oracle::Yaml(o) => o.fk(q),
        }
    }
}
