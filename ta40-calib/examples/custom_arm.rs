//! Your own arm with the full `ta40-calib` command line, in a few lines: derive the model from a
//! description (here the PUMA 560 with a 0.1 m tool, a DH table in YAML; a URDF works the same
//! way) and hand the type to `ta40_calib::cli::run`.
//!
//! ```sh
//! cargo run --release -p ta40-calib --example custom_arm -- --help
//! cargo run --release -p ta40-calib --example custom_arm -- demo --poses 150
//! ```

/// PUMA 560 (Corke's standard DH table) with a tool 0.1 m along z6. The path is relative to
/// this crate's Cargo.toml; the model is generated at compile time.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/puma560_tool.dh.yaml")]
pub struct Puma560;

fn main() -> std::process::ExitCode {
    ta40_calib::cli::run::<Puma560>()
}
