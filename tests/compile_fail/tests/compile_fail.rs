//! Bad descriptions and bad attributes are compile errors (trybuild): `ui/*.rs`, each deriving
//! `Robot` on a file in `ui/descriptions/`, with the expected message in `ui/*.stderr`; the
//! cases of `ui/pass/` compile and run.
//!
//! trybuild compiles the cases in its own crate, `<target>/tests/trybuild/ta40-tests/`, so that
//! is the manifest directory the macro resolves `ui/descriptions/...` against: the descriptions
//! are copied there first. The messages then name the files as the attributes write them, and
//! the `.stderr` files hold no machine-specific path.
//!
//! Regenerate the `.stderr` files with `TRYBUILD=overwrite cargo test -p ta40-compile-fail`.

use std::path::{Path, PathBuf};

/// trybuild's project directory for this crate (`<target>/tests/trybuild/<package name>`).
fn trybuild_project_dir() -> PathBuf {
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let target = tmp.parent().expect("CARGO_TARGET_TMPDIR is <target>/tmp");
    target
        .join("tests")
        .join("trybuild")
        .join(env!("CARGO_PKG_NAME"))
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
    }
}

/// One `TestCases` (trybuild's project directory is shared): the bad cases fail with their
/// messages, and `ui/pass/` (generated code beside a user's lowercase constants) compiles and runs.
#[test]
fn bad_descriptions_are_compile_errors_and_generated_code_is_hygienic() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("ui/descriptions");
    copy_dir(&src, &trybuild_project_dir().join("ui/descriptions"));
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
}
