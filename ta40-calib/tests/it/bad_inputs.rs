//! A campaign's bad data never produces a silently wrong calibration, and outputs are
//! all or nothing. Every test spawns the binary, as a user would, and checks the exit status,
//! the message and what is (not) left on disk.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common::cli::{no_panic, run, text, BIN};
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};
use ta40_calib::CalibratedModel;
use ta40_model::Ta40;

#[track_caller]
fn ok(args: &[&str], cwd: &Path) -> String {
    let (code, out, err) = run(args, cwd);
    assert_eq!(code, 0, "{args:?}:\n{out}\n{err}");
    out
}

/// Fails with status 1, prints nothing on stdout; returns stderr.
#[track_caller]
fn fails(args: &[&str], cwd: &Path) -> String {
    let (code, out, err) = run(args, cwd);
    assert_eq!(code, 1, "{args:?}: status {code}\n{out}\n{err}");
    assert!(out.is_empty(), "{args:?} printed results: {out}");
    assert!(err.starts_with("error: "), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    err
}

/// A shell line (bash, `$B` is the binary) in `cwd`.
fn shell(script: &str, cwd: &Path) -> Output {
    let o = Command::new("bash")
        .args(["-c", script])
        .env("B", BIN)
        .current_dir(cwd)
        .output()
        .expect("bash runs");
    no_panic(script, &o);
    o
}

/// Every entry of `dir`, hidden ones included, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

fn has_partial(dir: &Path) -> bool {
    entries(dir).iter().any(|e| e.ends_with(".partial"))
}

/// A folder with a simulated identification set `m.csv` (+ `m.truth.yaml`) and a model
/// `cal/calibrated.yaml` calibrated from it.
fn campaign(poses: &str) -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    ok(
        &["simulate", "--poses", poses, "--out", "m.csv"],
        tmp.path(),
    );
    ok(
        &["calibrate", "--data", "m.csv", "--out", "cal"],
        tmp.path(),
    );
    tmp
}

const CAL_FILES: [&str; 5] = [
    "calibrated.urdf",
    "calibrated.yaml",
    "report.html",
    "residuals_identification.csv",
    "summary.txt",
];

#[test]
fn no_redundancy_is_an_error_and_non_finite_models_are_refused() {
    let tmp = campaign("60");
    let cwd = tmp.path();
    // Exactly as many rows as parameters: 5 poses × 6 rows = 30 parameters.
    ok(&["simulate", "--poses", "5", "--out", "five.csv"], cwd);
    let err = fails(&["calibrate", "--data", "five.csv", "--out", "o"], cwd);
    assert!(err.contains("30 rows for 30 parameters"), "{err}");
    assert!(err.contains("at least 6 poses (1 more)"), "{err}");
    assert!(err.contains("15 or more recommended"), "{err}");
    assert!(!cwd.join("o").exists());
    // Position only: 25 parameters, 3 rows per pose.
    let err = fails(
        &[
            "calibrate",
            "--data",
            "five.csv",
            "--position-only",
            "--out",
            "o",
        ],
        cwd,
    );
    assert!(
        err.contains("15 rows for 25 parameters") && err.contains("at least 9 poses"),
        "{err}"
    );
    // The library says the same.
    let set = ta40_calib::MeasurementSet::<Ta40>::read_csv(cwd.join("five.csv"))
        .unwrap()
        .set;
    let e = ta40_calib::identify::identify(&set, &ta40_calib::IdentifyOptions::pose()).unwrap_err();
    assert!(matches!(e, ta40_calib::Error::TooFewRows(_)), "{e}");

    // A model with a NaN σ (as the old code wrote for 0 degrees of freedom) is never accepted.
    let good = std::fs::read_to_string(cwd.join("cal/calibrated.yaml")).unwrap();
    let sigma0 = good.lines().find(|l| l.starts_with("sigma0:")).unwrap();
    let nan = good.replacen(sigma0, "sigma0: .nan", 1);
    let line = nan.lines().position(|l| l == "sigma0: .nan").unwrap() + 1;
    std::fs::write(cwd.join("nan.yaml"), &nan).unwrap();
    std::fs::write(
        cwd.join("t.csv"),
        "x,y,z,qw,qx,qy,qz\n0.9,0.1,1.0,1,0,0,0\n",
    )
    .unwrap();
    for args in [
        &["validate", "--model", "nan.yaml", "--data", "m.csv"][..],
        &["export", "--model", "nan.yaml", "--urdf-out", "n.urdf"],
        &[
            "compensate",
            "--model",
            "nan.yaml",
            "--targets",
            "t.csv",
            "--out",
            "n.csv",
        ],
    ] {
        let err = fails(args, cwd);
        assert!(err.contains(&format!("nan.yaml: line {line}")), "{err}");
        assert!(err.contains("not a finite number"), "{err}");
    }
    assert!(!cwd.join("n.urdf").exists() && !cwd.join("n.csv").exists());
    // Nor written.
    let mut m = CalibratedModel::from_yaml::<Ta40>(&good, Path::new("g.yaml")).unwrap();
    m.parameters[2].sigma = f64::NAN;
    assert!(m
        .write_yaml(cwd.join("w.yaml"), ta40_calib::Overwrite::Never)
        .is_err());
    assert!(!cwd.join("w.yaml").exists());
}

#[test]
fn a_closed_stdout_or_stderr_never_panics_nor_loses_files() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    ok(&["simulate", "--poses", "60", "--out", "m.csv"], cwd);
    ok(
        &[
            "simulate",
            "--poses",
            "60",
            "--tracker-frame",
            "--out",
            "t.csv",
        ],
        cwd,
    );
    let scripts = [
        ("\"$B\" calibrate --data m.csv --out a | true", "a"),
        ("\"$B\" calibrate --data m.csv --out b | head -1", "b"),
        // The frame warning (tracker data without --register, checks off) goes to a closed
        // stderr, the table to a closed stdout.
        (
            "(\"$B\" calibrate --data t.csv --out c --no-plausibility 2>&1; echo $? > c.status) | true",
            "c",
        ),
        ("\"$B\" demo --poses 40 --holdout 10 --out d | true", "d"),
    ];
    for (script, dir) in scripts {
        let o = shell(&format!("set -o pipefail; {script}"), cwd);
        assert_eq!(o.status.code(), Some(0), "{script}: {}", text(&o.stderr));
        for f in CAL_FILES {
            assert!(cwd.join(dir).join(f).is_file(), "{script}: {f} missing");
        }
    }
    let status = std::fs::read_to_string(cwd.join("c.status")).unwrap();
    assert_eq!(status.trim(), "0");
    assert!(cwd.join("d/ground_truth.yaml").is_file());
    let o = shell(
        "set -o pipefail; \"$B\" validate --model a/calibrated.yaml --data m.csv --residuals r.csv | true",
        cwd,
    );
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert_eq!(
        std::fs::read_to_string(cwd.join("r.csv"))
            .unwrap()
            .lines()
            .count(),
        61
    );
    // Another stdout failure (a full device): files written, documented status 3.
    if Path::new("/dev/full").exists() {
        let o = shell("\"$B\" calibrate --data m.csv --out e > /dev/full", cwd);
        assert_eq!(o.status.code(), Some(3), "{}", text(&o.stderr));
        assert!(text(&o.stderr).contains("files are written"));
        for f in CAL_FILES {
            assert!(cwd.join("e").join(f).is_file(), "{f} missing");
        }
    }
    assert!(!has_partial(cwd), "{:?}", entries(cwd));
}

#[test]
fn failed_writes_leave_nothing() {
    let tmp = campaign("200");
    let cwd = tmp.path();
    std::fs::write(
        cwd.join("t.csv"),
        format!("x,y,z,qw,qx,qy,qz\n{}", "0.9,0.1,1.0,0,0,1,0\n".repeat(300)),
    )
    .unwrap();
    let before = entries(cwd);
    // File size limit (SIGXFSZ ignored, so writes fail with EFBIG): report.html, the CSVs.
    for (cmd, limit) in [
        ("\"$B\" calibrate --data m.csv --out lim", 40),
        ("\"$B\" demo --poses 60 --out dem", 40),
        (
            "\"$B\" validate --model cal/calibrated.yaml --data m.csv --residuals r.csv",
            8,
        ),
        (
            "\"$B\" compensate --model cal/calibrated.yaml --targets t.csv --out q.csv",
            8,
        ),
        ("\"$B\" simulate --poses 300 --out s.csv", 8),
        (
            "\"$B\" export --model cal/calibrated.yaml --urdf-out x.urdf",
            1,
        ),
    ] {
        let o = shell(&format!("trap '' XFSZ; ulimit -f {limit}; exec {cmd}"), cwd);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{cmd}: {err}");
        assert!(
            err.contains("File too large") && !err.contains(".partial"),
            "{cmd}: {err}"
        );
        assert!(
            text(&o.stdout).is_empty(),
            "{cmd}: printed before its files were safe"
        );
        assert_eq!(entries(cwd), before, "{cmd} left something");
    }
    // A read-only output folder (root writes anyway: then an unwritable path under /proc).
    let ro = cwd.join("ro");
    std::fs::create_dir(&ro).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    }
    let privileged = std::fs::write(ro.join("probe"), b"").is_ok();
    let _ = std::fs::remove_file(ro.join("probe"));
    let out = if privileged {
        "/proc/ta40-calib-test/cal".to_string()
    } else {
        ro.join("cal").to_string_lossy().into_owned()
    };
    for args in [
        &["calibrate", "--data", "m.csv", "--out", &out][..],
        &["demo", "--poses", "40", "--out", &out],
    ] {
        fails(args, cwd);
    }
    if !privileged {
        assert!(entries(&ro).is_empty(), "{:?}", entries(&ro));
        let f = ro.join("r.csv");
        let f = f.to_str().unwrap();
        fails(
            &[
                "validate",
                "--model",
                "cal/calibrated.yaml",
                "--data",
                "m.csv",
                "--residuals",
                f,
            ],
            cwd,
        );
        assert!(entries(&ro).is_empty());
    }
    // demo checks its options before writing anything.
    let empty = tempfile::tempdir().unwrap();
    for (args, says) in [
        (&["demo", "--poses", "3"][..], "at least 6 poses"),
        (&["demo", "--poses", "5"], "30 rows for 30 parameters"),
        (
            &["demo", "--poses", "8", "--position-only"],
            "at least 9 poses",
        ),
        (&["demo", "--poses", "0"], "--poses"),
        (&["demo", "--max-iterations", "0"], "--max-iterations"),
    ] {
        let err = fails(args, empty.path());
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(
            entries(empty.path()).is_empty(),
            "{args:?} wrote {:?}",
            entries(empty.path())
        );
    }
}

#[test]
fn model_files_name_their_description_and_are_checked_on_load() {
    let tmp = campaign("60");
    let cwd = tmp.path();
    let good = std::fs::read_to_string(cwd.join("cal/calibrated.yaml")).unwrap();
    let sha = ta40_calib::model_io::sha256_hex(Ta40::DESCRIPTION);
    assert_eq!(sha.len(), 64);
    assert!(
        good.contains(&format!("description_sha256: {sha}")),
        "{good}"
    );
    assert!(good.contains(&format!(
        "written_by: ta40-calib {}",
        env!("CARGO_PKG_VERSION")
    )));
    let sha_line = good
        .lines()
        .position(|l| l.starts_with("description_sha256:"))
        .unwrap()
        + 1;

    // Another description: refused, or used with a warning under --force.
    let other = good.replace(&sha, &"0".repeat(64));
    std::fs::write(cwd.join("other.yaml"), &other).unwrap();
    let err = fails(
        &["validate", "--model", "other.yaml", "--data", "m.csv"],
        cwd,
    );
    assert!(
        err.contains(&format!("other.yaml: line {sha_line}: description")),
        "{err}"
    );
    assert!(err.contains("--force"), "{err}");
    let (code, out, err) = run(
        &[
            "validate",
            "--model",
            "other.yaml",
            "--data",
            "m.csv",
            "--force",
        ],
        cwd,
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        err.starts_with("warning: ") && err.contains("description"),
        "{err}"
    );
    assert!(out.contains("after"));
    fails(
        &["export", "--model", "other.yaml", "--urdf-out", "o.urdf"],
        cwd,
    );
    ok(
        &[
            "export",
            "--model",
            "other.yaml",
            "--urdf-out",
            "o.urdf",
            "--force",
        ],
        cwd,
    );
    // No fingerprint at all (an older file): refused too.
    let old: String = good
        .lines()
        .filter(|l| !l.starts_with("description_sha256:"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(cwd.join("old.yaml"), &old).unwrap();
    let err = fails(&["validate", "--model", "old.yaml", "--data", "m.csv"], cwd);
    assert!(err.contains("no description fingerprint"), "{err}");

    // Registrations: a zero quaternion, a NaN translation; both with their line.
    let reg = "registration:\n  translation:\n  - 0.5\n  - 0.0\n  - 0.0\n  rotation:\n  - 0.0\n  - 0.0\n  - 0.0\n  - 0.0\n";
    let with_reg = good.replace("registration: null\n", reg);
    assert_ne!(with_reg, good);
    let line_of = |t: &str, pat: &str| t.lines().position(|l| l.starts_with(pat)).unwrap() + 1;
    std::fs::write(cwd.join("q0.yaml"), &with_reg).unwrap();
    let err = fails(&["validate", "--model", "q0.yaml", "--data", "m.csv"], cwd);
    assert!(err.contains("norm 0, expected 1"), "{err}");
    let reg_line = line_of(&with_reg, "registration:");
    assert!(
        (reg_line..reg_line + 11).any(|l| err.contains(&format!("line {l} "))),
        "{err}"
    );
    let nan_t = with_reg.replacen("  - 0.5\n", "  - .nan\n", 1).replace(
        "  - 0.0\n  - 0.0\n  - 0.0\n  - 0.0\n",
        "  - 1.0\n  - 0.0\n  - 0.0\n  - 0.0\n",
    );
    std::fs::write(cwd.join("tn.yaml"), &nan_t).unwrap();
    let err = fails(
        &[
            "compensate",
            "--model",
            "tn.yaml",
            "--targets",
            "m.csv",
            "--out",
            "c.csv",
        ],
        cwd,
    );
    assert!(
        err.contains("not a finite number") && err.contains("line "),
        "{err}"
    );
    // A good registration passes.
    let unit = nan_t.replacen("  - .nan\n", "  - 0.5\n", 1);
    std::fs::write(cwd.join("unit.yaml"), &unit).unwrap();
    ok(
        &["export", "--model", "unit.yaml", "--urdf-out", "u.urdf"],
        cwd,
    );

    // 100,000-deep nesting: rejected before the parser sees it, in milliseconds.
    for (name, deep) in [
        (
            "flow.yaml",
            format!(
                "robot: {}\nparameters: {}\n",
                "[".repeat(100_000),
                "]".repeat(100_000)
            ),
        ),
        (
            "block.yaml",
            format!("errors:\n{}x\n", "- ".repeat(100_000)),
        ),
        // Block mappings nest by indentation: 300 levels need 300 columns.
        (
            "map.yaml",
            (0..300).map(|i| format!("{}k:\n", " ".repeat(i))).collect(),
        ),
    ] {
        let t = Instant::now();
        let e = CalibratedModel::from_yaml::<Ta40>(&deep, Path::new(name)).unwrap_err();
        assert!(
            t.elapsed() < Duration::from_millis(200),
            "{name}: {:?}",
            t.elapsed()
        );
        assert!(e.to_string().contains("line "), "{e}");
        std::fs::write(cwd.join(name), &deep).unwrap();
        let t = Instant::now();
        let err = fails(&["validate", "--model", name, "--data", "m.csv"], cwd);
        assert!(
            t.elapsed() < Duration::from_secs(2),
            "{name}: {:?}",
            t.elapsed()
        );
        assert!(err.contains("nested") || err.contains("indented"), "{err}");
    }
}

#[test]
fn messages_are_capped_escaped_and_keep_their_line() {
    let tmp = campaign("60");
    let cwd = tmp.path();
    // A 10 MB column name.
    let big = format!(
        "q1,q2,q3,q4,q5,q6,x,y,{}\n0,0,0,0,0,0,1,0,1\n",
        "z".repeat(10_000_000)
    );
    std::fs::write(cwd.join("big.csv"), big).unwrap();
    let err = fails(&["calibrate", "--data", "big.csv", "--out", "o"], cwd);
    assert!(err.len() < 400, "{} bytes", err.len());
    assert!(
        err.contains("line 1: unknown column `zzzz") && err.contains("…`"),
        "{err}"
    );
    // A CSV given as the model: not echoed whole.
    let err = fails(&["validate", "--model", "m.csv", "--data", "m.csv"], cwd);
    assert!(err.len() < 400 && err.contains("m.csv: line 1"), "{err}");
    // NUL and CR bytes are escaped.
    std::fs::write(
        cwd.join("nul.csv"),
        b"q1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,1\0\r,0,1\n",
    )
    .unwrap();
    let (_, _, err) = run(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "nul.csv",
        ],
        cwd,
    );
    assert!(
        err.contains("line 2: column `x`: `1\\0` is not a number"),
        "{err}"
    );
    std::fs::write(
        cwd.join("cr.csv"),
        b"q1,q2,q3,q4,q5,q6,x,y,z\r\n0,0,0,0,0,0,1,0,1\rx\n",
    )
    .unwrap();
    let err = fails(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "cr.csv",
        ],
        cwd,
    );
    assert!(
        err.contains("\\r") && !err.trim_end().contains('\r'),
        "{err:?}"
    );
    assert!(!err.contains('\0'));
    // Values the identification would overflow on: refused at load, with the line.
    let head = "q1,q2,q3,q4,q5,q6,x,y,z,sigma_p\n";
    for (row, says) in [
        (
            "0,0,0,0,0,0,1e300,0,1,\n",
            "line 3: column `x`: 1e300 is outside",
        ),
        (
            "0,0,0,0,0,0,1,0,1,1e-300\n",
            "line 3: sigma_p = 1e-300 is below",
        ),
        ("0,0,0,0,0,-5e12,1,0,1,\n", "line 3: column `q6`"),
    ] {
        std::fs::write(
            cwd.join("v.csv"),
            format!("{head}0,0,0,0,0,0,1,0,1,\n{row}"),
        )
        .unwrap();
        let err = fails(&["calibrate", "--data", "v.csv", "--out", "o"], cwd);
        assert!(err.contains(says), "{err}");
        assert!(!err.contains("numerical failure"), "{err}");
    }
    // Zero-pose inputs are errors everywhere.
    std::fs::write(
        cwd.join("zero.csv"),
        "# nothing measured\nq1,q2,q3,q4,q5,q6,x,y,z\n",
    )
    .unwrap();
    std::fs::write(cwd.join("zt.csv"), "x,y,z,qw,qx,qy,qz\n").unwrap();
    for args in [
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "zero.csv",
        ][..],
        &["calibrate", "--data", "zero.csv", "--out", "o"],
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--holdout",
            "zero.csv",
            "--out",
            "o",
        ],
        &[
            "compensate",
            "--model",
            "cal/calibrated.yaml",
            "--targets",
            "zt.csv",
            "--out",
            "o.csv",
        ],
    ] {
        let err = fails(args, cwd);
        assert!(
            err.contains("no measurements") || err.contains("no targets"),
            "{err}"
        );
        assert!(!err.contains("NaN"), "{err}");
    }
    // simulate refuses what demo refuses.
    for cmd in ["simulate", "demo"] {
        let err = fails(&[cmd, "--poses", "0", "--out", "p0.csv"], cwd);
        assert!(err.contains("--poses must be at least 1"), "{err}");
    }
    assert!(!cwd.join("o").exists() && !cwd.join("o.csv").exists() && !cwd.join("p0.csv").exists());
    assert!(!has_partial(cwd));
}

/// Spawns the binary in `cwd` with the publishing step delayed by `delay_ms`.
fn spawn_delayed(args: &[&str], cwd: &Path, delay_ms: u64) -> std::process::Child {
    Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .env("TA40_CALIB_TEST_COMMIT_DELAY_MS", delay_ms.to_string())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("the binary runs")
}

/// The model file's identification σ̂ line: tells two runs on different data apart.
fn model_text(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("calibrated.yaml")).unwrap()
}

/// Publishing is one rename: two runs into one new `--out`, or into one existing empty folder,
/// with the rename slowed: exactly one succeeds and the folder holds that run's files only; a
/// kill while publishing leaves the target absent (or still empty) and no staging folder; a
/// kill between simulate's two files never leaves the CSV without its ground truth.
#[test]
fn concurrent_runs_and_kills_never_leave_a_mixed_or_partial_output() {
    let tmp = campaign("120");
    let cwd = tmp.path();
    ok(
        &[
            "simulate", "--poses", "120", "--seed", "9", "--out", "n.csv",
        ],
        cwd,
    );
    for (k, existing) in [(0, false), (1, true)] {
        let out = format!("race{k}");
        if existing {
            std::fs::create_dir(cwd.join(&out)).unwrap();
        }
        let runs: Vec<_> = ["m.csv", "n.csv"]
            .iter()
            .map(|d| spawn_delayed(&["calibrate", "-q", "--data", d, "--out", &out], cwd, 1500))
            .collect();
        let results: Vec<Output> = runs
            .into_iter()
            .map(|c| c.wait_with_output().unwrap())
            .collect();
        let won: Vec<usize> = (0..2).filter(|&i| results[i].status.success()).collect();
        assert_eq!(
            won.len(),
            1,
            "{:?}",
            results.iter().map(|o| text(&o.stderr)).collect::<Vec<_>>()
        );
        let lost = &results[1 - won[0]];
        no_panic("the losing run", lost);
        assert!(
            text(&lost.stderr).contains("not empty"),
            "{}",
            text(&lost.stderr)
        );
        // The folder is the winner's alone: recalibrate the winner's data elsewhere and compare.
        let data = ["m.csv", "n.csv"][won[0]];
        let check = format!("check{k}");
        ok(&["calibrate", "-q", "--data", data, "--out", &check], cwd);
        assert_eq!(entries(&cwd.join(&out)), entries(&cwd.join(&check)));
        let strip = |t: String| {
            t.lines()
                .filter(|l| !l.contains("created") && !l.contains("date"))
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(
            strip(model_text(&cwd.join(&out))),
            strip(model_text(&cwd.join(&check)))
        );
        assert!(!has_partial(cwd), "{:?}", entries(cwd));
    }
    // Killed while publishing: nothing visible, no staging folder.
    for existing in [false, true] {
        let out = if existing { "killed-e" } else { "killed" };
        if existing {
            std::fs::create_dir(cwd.join(out)).unwrap();
        }
        let mut c = spawn_delayed(
            &["calibrate", "-q", "--data", "m.csv", "--out", out],
            cwd,
            20_000,
        );
        let t = Instant::now();
        // Wait until the run has staged its files (the staging folder exists), then kill it.
        while !has_partial(cwd) && t.elapsed() < Duration::from_secs(120) {
            std::thread::sleep(Duration::from_millis(50));
        }
        std::thread::sleep(Duration::from_millis(500));
        c.kill().unwrap();
        c.wait().unwrap();
        if existing {
            assert!(
                entries(&cwd.join(out)).is_empty(),
                "{:?}",
                entries(&cwd.join(out))
            );
        } else {
            assert!(!cwd.join(out).exists(), "{:?}", entries(cwd));
        }
        // A killed run cannot clean up its staging folder; it is hidden and named `.partial`.
        for e in entries(cwd) {
            if e.ends_with(".partial") {
                let _ = std::fs::remove_dir_all(cwd.join(&e));
                let _ = std::fs::remove_file(cwd.join(&e));
            }
        }
    }
    // simulate: the ground truth is published first; a kill before the CSV leaves no CSV.
    let mut c = spawn_delayed(&["simulate", "--poses", "50", "--out", "k.csv"], cwd, 3000);
    let t = Instant::now();
    while !cwd.join("k.truth.yaml").exists() && t.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(300));
    c.kill().unwrap();
    c.wait().unwrap();
    assert!(!cwd.join("k.csv").exists() || cwd.join("k.truth.yaml").exists());
    assert!(!cwd.join("k.csv").exists(), "{:?}", entries(cwd));
}

/// The YAML nesting guard is not hidden by a stray quote inside a plain scalar (`a"b`, `[a'b`):
/// 100,000 levels after one are refused at once, not parsed for half a minute.
#[test]
fn a_stray_quote_does_not_hide_deep_yaml() {
    let tmp = campaign("60");
    let cwd = tmp.path();
    for stray in ["note: a\"b\n", "note: [a'b, 1]\n"] {
        let deep = format!(
            "{stray}x: {}1{}\n",
            "[".repeat(100_000),
            "]".repeat(100_000)
        );
        std::fs::write(cwd.join("deep.yaml"), deep).unwrap();
        let t = Instant::now();
        let err = fails(
            &["validate", "--model", "deep.yaml", "--data", "m.csv"],
            cwd,
        );
        assert!(err.contains("nested more than 64 levels"), "{err}");
        assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    }
}
