//! Running the `ta40-calib` binary as a user would: the one helper every command-line test uses.

use std::path::Path;
use std::process::{Command, Output};

/// The binary cargo built for these tests.
pub const BIN: &str = env!("CARGO_BIN_EXE_ta40-calib");

/// Lossy UTF-8 of a child's output.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Fails the test if the command panicked (message, backtrace hint or Rust's panic status 101).
#[track_caller]
pub fn no_panic(what: &str, o: &Output) {
    let err = text(&o.stderr);
    assert!(
        !err.contains("panicked")
            && !err.contains("RUST_BACKTRACE")
            && o.status.code() != Some(101),
        "{what} panicked:\n{err}"
    );
}

/// Runs the binary with `args` in `cwd`: (exit status, stdout, stderr); it never panics.
#[track_caller]
pub fn run(args: &[&str], cwd: &Path) -> (i32, String, String) {
    let o = Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs");
    no_panic(&format!("{args:?}"), &o);
    (
        o.status.code().unwrap_or(-1),
        text(&o.stdout),
        text(&o.stderr),
    )
}

/// [`run`] as (success, stdout, stderr).
#[track_caller]
pub fn bin(args: &[&str], cwd: &Path) -> (bool, String, String) {
    let (code, out, err) = run(args, cwd);
    (code == 0, out, err)
}
