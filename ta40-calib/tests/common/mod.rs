//! Helpers shared by the integration tests.
pub mod truth;

/// Runs the `ta40-calib` binary with `args` in `cwd`: (success, stdout, stderr).
#[allow(dead_code)]
#[cfg(feature = "cli")]
pub fn bin(args: &[&str], cwd: &std::path::Path) -> (bool, String, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_ta40-calib"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs");
    let t = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (o.status.success(), t(&o.stdout), t(&o.stderr))
}
