//! Description readers: URDF (its kinematic subset, read with `roxmltree`) and DH tables in YAML (via serde).
pub mod dh_yaml;
pub mod urdf;
