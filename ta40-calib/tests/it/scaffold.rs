//! `ta40-calib new` end to end (one command from a vendor file to a calibration tool): for the
//! real-style descriptions of `urdf/` and the vendor-file reproductions, scaffold
//! a crate into a temporary folder, check what `new` printed against the derived models of
//! `ta40-tests`, build the crate with cargo and run its `demo`; a description that does not
//! compile gets the build's own error and no folder.
//!
//! The builds share one target folder of their own, `<target>/scaffold` (not the workspace's
//! `<target>/debug`: a second `ta40_model` built there under another workspace root would make
//! the doctests' crate lookup ambiguous, E0460), kept between runs; the scaffold copies the
//! workspace's `Cargo.lock`. So the first run compiles the dependencies once (minutes), and
//! every later build only its small `main.rs` (a few seconds).

// Runs `ta40-calib new` (feature `scaffold`).
#![cfg(feature = "scaffold")]

use std::path::{Path, PathBuf};
use std::process::Command;
use ta40_model::{ErrorModel, Measurement};
use ta40_tests::models::{
    Cobot7, Continuous6, GripperTree, LiftTree, MimicGripper, OffsetWrist6, PiRounded, Puma560Tool,
    Ur5,
};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `<workspace target>/scaffold`.
fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace().join("target"))
        .join("scaffold")
}

/// `ta40-calib new` with `args`: (status, stdout, stderr).
fn new(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_ta40-calib"))
        .arg("new")
        .args(args)
        .output()
        .expect("the binary runs");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        err,
    )
}

/// Builds the scaffolded crate and runs `demo`; returns the demo's output.
fn build_and_demo(dir: &Path) -> String {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let o = Command::new(&cargo)
        .args(["run", "--quiet", "--", "--quiet", "demo"])
        .args(["--poses", "60", "--holdout", "30", "--out", "demo-out"])
        .current_dir(dir)
        .env("CARGO_TARGET_DIR", target_dir())
        .output()
        .expect("cargo runs");
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    );
    assert!(
        o.status.success(),
        "{}: cargo run -- demo failed:\n{out}\n{err}",
        dir.display()
    );
    assert!(dir.join("demo-out/calibrated.urdf").is_file());
    out
}

/// The held-out RMS position error before and after, from the demo's last line.
fn improvement(demo: &str) -> (f64, f64) {
    let line = demo
        .lines()
        .find(|l| l.starts_with("held-out RMS position error"))
        .unwrap_or_else(|| panic!("no held-out line in\n{demo}"));
    let nums: Vec<f64> = line
        .split_whitespace()
        .filter_map(|w| w.parse().ok())
        .collect();
    (nums[0], nums[1])
}

struct Case {
    file: &'static str,
    tip: Option<&'static str>,
    /// (full pose, position only) as the derived model of ta40-tests has them; `None` for the
    /// reproductions (their counts are checked against a numerical rank in ta40-codegen).
    counts: Option<(usize, usize)>,
}

fn counts<M: ErrorModel>() -> Option<(usize, usize)> {
    Some((
        M::kept(Measurement::Pose).len(),
        M::kept(Measurement::Position).len(),
    ))
}

/// The descriptions whose scaffolded crate CI builds and runs (all of them are scaffolded and
/// checked; see the loop).
const BUILT_IN_CI: [&str; 6] = [
    // A 7-joint URDF arm, as cobot7 (which it replaced here at the same cost), whose chain also
    // runs through coupled (`<mimic>`) joints.
    "urdf/mimic_gripper.urdf",
    // A 6R with an offset wrist (KUKA/ABB style), a prismatic lift in a larger tree, π written
    // with 9 digits.
    "urdf/offset_wrist6.urdf",
    "urdf/lift_tree.urdf",
    "urdf/pi_rounded.urdf",
    "urdf/puma560_tool.dh.yaml",
    "ta40-codegen/tests/fixtures/repro/near_antiparallel_1e-9.urdf",
];

#[test]
fn new_then_demo_works_for_real_arms_and_the_reproductions() {
    let repro = |f: &'static str| Case {
        file: f,
        tip: None,
        counts: None,
    };
    let cases = [
        Case {
            file: "urdf/cobot7.urdf",
            tip: None,
            counts: counts::<Cobot7>(),
        },
        Case {
            file: "urdf/offset_wrist6.urdf",
            tip: None,
            counts: counts::<OffsetWrist6>(),
        },
        Case {
            file: "urdf/lift_tree.urdf",
            tip: Some("tool0"),
            counts: counts::<LiftTree>(),
        },
        Case {
            file: "urdf/continuous6.urdf",
            tip: None,
            counts: counts::<Continuous6>(),
        },
        Case {
            file: "urdf/pi_rounded.urdf",
            tip: None,
            counts: counts::<PiRounded>(),
        },
        Case {
            file: "urdf/gripper_tree.urdf",
            tip: Some("tool0"),
            counts: counts::<GripperTree>(),
        },
        Case {
            file: "urdf/ur5.urdf",
            tip: Some("tool0"),
            counts: counts::<Ur5>(),
        },
        Case {
            file: "urdf/mimic_gripper.urdf",
            tip: Some("left_inner_finger_pad"),
            counts: counts::<MimicGripper>(),
        },
        Case {
            file: "urdf/puma560_tool.dh.yaml",
            tip: None,
            counts: counts::<Puma560Tool>(),
        },
        repro("ta40-codegen/tests/fixtures/repro/near_antiparallel_1e-9.urdf"),
        repro("ta40-codegen/tests/fixtures/repro/near_parallel_1e-10.urdf"),
        repro("ta40-codegen/tests/fixtures/repro/near_intersecting_skew.urdf"),
        repro("ta40-codegen/tests/fixtures/repro/texture_without_filename.urdf"),
        repro("ta40-codegen/tests/fixtures/repro/limit_without_effort.urdf"),
    ];
    let tmp = tempfile::tempdir().unwrap();
    for (k, c) in cases.iter().enumerate() {
        let dir = tmp.path().join(format!("arm{k}"));
        let file = workspace().join(c.file);
        let flag = if c.file.ends_with(".urdf") {
            "--urdf"
        } else {
            "--dh"
        };
        let mut args = vec![
            dir.to_str().unwrap(),
            flag,
            file.to_str().unwrap(),
            "--ta40",
        ];
        let ws = workspace();
        args.push(ws.to_str().unwrap());
        if let Some(t) = c.tip {
            args.extend(["--tip", t]);
        }
        let (code, out, err) = new(&args);
        assert_eq!(code, 0, "{}: {out}\n{err}", c.file);
        let name = Path::new(c.file).file_name().unwrap();
        for f in ["Cargo.toml", "Cargo.lock", "src/main.rs", "README.md"] {
            assert!(dir.join(f).is_file(), "{}: no {f}", c.file);
        }
        assert!(
            dir.join(name).is_file(),
            "{}: description not copied",
            c.file
        );
        if let Some((p, q)) = c.counts {
            let want = format!("identifiable errors: {p} (full pose), {q} (position only)");
            assert!(
                out.contains(&want),
                "{}: expected `{want}` in\n{out}",
                c.file
            );
        }
        assert!(out.contains("cargo run --release -- demo"), "{out}");
        // Building is what costs (a cold `target/scaffold` compiles every dependency once):
        // CI builds and runs six — URDF arms of four classes, a DH table, a reproduction —
        // and `TA40_SCAFFOLD_ALL=1` all fourteen.
        let all = std::env::var_os("TA40_SCAFFOLD_ALL").is_some();
        if !all && !BUILT_IN_CI.contains(&c.file) {
            continue;
        }
        let demo = build_and_demo(&dir);
        let (before, after) = improvement(&demo);
        assert!(
            after < before / 20.0 && after < 100.0,
            "{}: held-out {before} µm → {after} µm\n{demo}",
            c.file
        );
        eprintln!("{}: held-out {before} µm → {after} µm", c.file);
    }
}

#[test]
fn a_description_that_does_not_compile_gets_the_builds_error_and_no_crate() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cyclic");
    let file = workspace().join("ta40-codegen/tests/fixtures/repro/cycle_beside_root.urdf");
    let ws = workspace();
    let (code, out, err) = new(&[
        dir.to_str().unwrap(),
        "--urdf",
        file.to_str().unwrap(),
        "--tip",
        "c",
        "--ta40",
        ws.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{out}\n{err}");
    // The same message as the derive's compile error (file as the attribute would name it).
    let build = ta40_codegen::load::load(
        &ta40_codegen::attr::Source::Urdf {
            path: "cycle_beside_root.urdf".into(),
            base: None,
            tip: Some("c".into()),
        },
        file.parent().unwrap(),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains(&build), "{err}\nvs the build's\n{build}");
    assert!(err.contains("cycle"), "{err}");
    assert!(!dir.exists());
    // Usage (clap, status 2): neither or both descriptions; a bad type name (status 1).
    let d = dir.to_str().unwrap();
    assert_eq!(new(&[d]).0, 2);
    assert_eq!(new(&[d, "--urdf", "a.urdf", "--dh", "b.yaml"]).0, 2);
    let ta40 = workspace().join("urdf/ta40.urdf");
    let (code, _, err) = new(&[d, "--urdf", ta40.to_str().unwrap(), "--name", "1x"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--name"), "{err}");
    assert!(!dir.exists());
}

/// The scaffold never replaces the description with its own file, never writes a type that is
/// a keyword or a primitive, and reads at most a bounded description (`/dev/zero` is an error
/// naming the cap, not a read that grows without end).
#[test]
fn scaffold_names_keywords_and_unbounded_descriptions_are_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("arm");
    let d = dir.to_str().unwrap();
    let ws = workspace();
    let ta40 = std::fs::read(ws.join("urdf/ta40.urdf")).unwrap();
    for name in ["Cargo.lock", "README.md", "cargo.toml"] {
        let f = tmp.path().join(name);
        std::fs::write(&f, &ta40).unwrap();
        let (code, _, err) = new(&[d, "--urdf", f.to_str().unwrap()]);
        assert_eq!(code, 1, "{name}: {err}");
        assert!(err.contains("rename the file"), "{name}: {err}");
        assert!(!dir.exists());
    }
    let urdf = ws.join("urdf/ta40.urdf");
    for name in ["fn", "self", "struct", "f64", "_"] {
        let (code, _, err) = new(&[d, "--urdf", urdf.to_str().unwrap(), "--name", name]);
        assert_eq!(code, 1, "{name}: {err}");
        assert!(err.contains("--name"), "{name}: {err}");
        assert!(!dir.exists());
    }
    #[cfg(unix)]
    {
        let t = std::time::Instant::now();
        let (code, _, err) = new(&[d, "--urdf", "/dev/zero"]);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains("larger than 64 MiB"), "{err}");
        assert!(t.elapsed().as_secs() < 60);
        assert!(!dir.exists());
    }
}

/// The derive's loader: a DH table nested 60,000 deep (a quote before the brackets hides none
/// of them) or indented 200 columns is refused before the YAML parser sees it; `/dev/zero` as
/// a description is an error naming the size cap.
#[test]
fn deep_dh_yaml_and_unbounded_files_are_refused_by_the_loader() {
    use ta40_codegen::attr::Source;
    let source = Source::Dh {
        path: "deep.yaml".into(),
    };
    let deep = format!(
        "name: \"a\nrows: {}1{}\n",
        "[".repeat(60_000),
        "]".repeat(60_000)
    );
    let t = std::time::Instant::now();
    let e = ta40_codegen::load::load_text(&source, &deep, PathBuf::from("deep.yaml")).unwrap_err();
    assert!(e.to_string().contains("nested more than 64"), "{e}");
    assert!(t.elapsed().as_secs() < 2);
    let indented = format!("a:\n{}b: 1\n", " ".repeat(200));
    let e =
        ta40_codegen::load::load_text(&source, &indented, PathBuf::from("deep.yaml")).unwrap_err();
    assert!(e.to_string().contains("nested more than 64"), "{e}");
    #[cfg(unix)]
    {
        let zero = Source::Dh {
            path: "/dev/zero".into(),
        };
        let e = ta40_codegen::load::load(&zero, Path::new("/")).unwrap_err();
        assert!(e.to_string().contains("larger than 64 MiB"), "{e}");
    }
}

/// `new --python`: a maturin package whose `cdylib` derives the arm and calls
/// `ta40_python::arm_module!` (CI builds one and runs its smoke test); the Cargo profile is the
/// Rust scaffold's, so the two kinds share compiled ta40 crates in one target folder; a folder
/// named like a Python keyword gets a module name that imports.
#[test]
fn new_python_writes_a_maturin_package_of_the_derived_arm() {
    let tmp = tempfile::tempdir().unwrap();
    let ws = workspace();
    let urdf = ws.join("urdf/ur5.urdf");
    let u = urdf.to_str().unwrap();
    let (py, rs) = (tmp.path().join("ur5-py"), tmp.path().join("ur5-rs"));
    let tip = ["--base", "base_link", "--tip", "tool0"];
    let (code, out, err) =
        new(&[&[py.to_str().unwrap(), "--python", "--urdf", u], &tip[..]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("module `ur5_py`"), "{out}");
    let (code, _, err) = new(&[&[rs.to_str().unwrap(), "--urdf", u], &tip[..]].concat());
    assert_eq!(code, 0, "{err}");
    let read = |p: &Path| std::fs::read_to_string(p).unwrap();
    let pyproject = read(&py.join("pyproject.toml"));
    assert!(
        pyproject.contains("build-backend = \"maturin\""),
        "{pyproject}"
    );
    assert!(pyproject.contains("name = \"ur5-py\""), "{pyproject}");
    assert!(
        pyproject.contains("module-name = \"ur5_py\""),
        "{pyproject}"
    );
    let cargo = read(&py.join("Cargo.toml"));
    assert!(cargo.contains("crate-type = [\"cdylib\"]"), "{cargo}");
    let python = ws.canonicalize().unwrap().join("python");
    assert!(
        cargo.contains(&format!(
            "path = {:?}, default-features = false",
            python.display().to_string()
        )),
        "{cargo}"
    );
    // The same profile text ends both manifests.
    let rust_cargo = read(&rs.join("Cargo.toml"));
    let profile = &rust_cargo[rust_cargo.find("# Standalone").unwrap()..];
    assert!(cargo.ends_with(profile), "{cargo}\n---\n{profile}");
    let lib = read(&py.join("src/lib.rs"));
    assert!(
        lib.contains("#[robot(urdf = \"ur5.urdf\", base = \"base_link\", tip = \"tool0\")]"),
        "{lib}"
    );
    assert!(
        lib.contains("ta40_python::arm_module!(ur5_py, Ur5);"),
        "{lib}"
    );
    assert_eq!(read(&py.join("ur5.urdf")), read(&urdf));
    assert_eq!(read(&py.join("Cargo.lock")), read(&ws.join("Cargo.lock")));
    assert!(!py.join("src/main.rs").exists());
    // A keyword as the folder name: the module is prefixed.
    let class = tmp.path().join("class");
    let (code, out, err) = new(&[
        &[class.to_str().unwrap(), "--python", "--urdf", u],
        &tip[..],
    ]
    .concat());
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("module `arm_class`"), "{out}");
    assert!(read(&class.join("src/lib.rs")).contains("arm_module!(arm_class, Ur5);"));
}
