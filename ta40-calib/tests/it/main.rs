//! ta40-calib's integration tests, one binary: each former test file is a module, the helpers
//! shared in `common` (one link of the crate instead of one per file).
//!
//! `cargo test -p ta40-calib --test it MODULE::` runs one module.

mod common;

mod acceptance;
mod bad_data_cli;
mod bad_inputs;
mod ballbar_plane;
mod cli;
mod compensate;
mod data_csv;
mod export_urdf;
mod fuzz_inputs;
mod generalized;
mod generalized_cli;
mod measurement_kind;
mod mimic_arm;
mod model_files;
mod other_robots;
mod parametrisation;
mod params_cli;
mod pipeline;
mod plan;
mod plan_cli;
mod plane_truth;
mod real_data;
mod real_proxy;
mod robust;
mod scaffold;
mod simulate_setups_cli;
mod target_families;
mod target_guess;
mod targets;
mod targets_cli;
