//! Description readers: URDF (via `urdf-rs`) and DH tables in YAML (via serde).
pub mod dh_yaml;
pub mod urdf;
