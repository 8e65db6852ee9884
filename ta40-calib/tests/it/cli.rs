//! The command line: the demo end to end (library entry and binary), the simulate → calibrate →
//! validate → export chain, and user errors (missing file, malformed CSV, existing outputs, bad
//! arguments) as clear messages on stderr with a non-zero status and no panic.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common::cli::run;
use std::path::{Path, PathBuf};
use ta40_calib::cli::{execute, Cli};
use ta40_calib::CalibratedModel;
use ta40_model::{ErrorModel, Ta40};
use ta40_tests::compare::pose_error;
use ta40_tests::oracle::urdf::UrdfOracle;

#[track_caller]
fn ok(args: &[&str], cwd: &Path) -> String {
    let (code, out, err) = run(args, cwd);
    assert_eq!(code, 0, "{args:?} failed:\n{out}\n{err}");
    out
}

#[track_caller]
fn fails(args: &[&str], cwd: &Path, expected: i32) -> String {
    let (code, out, err) = run(args, cwd);
    assert_eq!(code, expected, "{args:?}: status {code}\n{out}\n{err}");
    assert!(
        out.is_empty() || expected == 2,
        "{args:?} printed results: {out}"
    );
    err
}

/// The exported URDF of a calibrated model file reproduces its FK (oracle reload, 1e-9).
fn check_urdf(model: &Path, urdf: &Path) {
    let m = CalibratedModel::read_yaml::<Ta40>(model).unwrap();
    let eps = m.full_errors::<Ta40>().unwrap();
    let oracle = UrdfOracle::from_file(urdf, Some("base_link"), Some("tool0")).unwrap();
    for q in ta40_tests::sample::random_qs::<Ta40>(5, 50) {
        let (dp, dr) = pose_error(
            &oracle.fk(&q),
            &Ta40::fk_with_errors(&q, &eps).to_homogeneous(),
        );
        assert!(dp < 1e-9 && dr < 1e-9, "{dp:e} m, {dr:e} rad");
    }
}

#[test]
fn demo_runs_end_to_end_and_writes_its_report() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("demo");
    let dir_s = dir.to_str().unwrap();
    let cli = <Cli as clap::Parser>::try_parse_from([
        "ta40-calib",
        "--quiet",
        "demo",
        "--out",
        dir_s,
        "--poses",
        "60",
        "--holdout",
        "30",
    ])
    .unwrap();
    execute::<Ta40>(&cli).unwrap();
    for f in [
        "identification.csv",
        "holdout.csv",
        "ground_truth.yaml",
        "calibrated.yaml",
        "calibrated.urdf",
        "residuals_identification.csv",
        "residuals_holdout.csv",
        "summary.txt",
        "report.html",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.matches("<svg").count() >= 8, "charts missing");
    for id in Ta40::kept(ta40_model::Measurement::Pose) {
        assert!(html.contains(&id.name()), "{id} missing from the report");
    }
    for word in [
        "condition number",
        "O1",
        "O4",
        "held-out set after",
        "ground truth",
    ] {
        assert!(html.contains(word), "{word} missing from the report");
    }
    assert!(!html.contains("chart not drawn"));
    check_urdf(&dir.join("calibrated.yaml"), &dir.join("calibrated.urdf"));
    let summary = std::fs::read_to_string(dir.join("summary.txt")).unwrap();
    assert!(summary.contains("held-out after"));

    // A second run into the same (now non-empty) folder is refused; nothing is touched.
    let before = std::fs::read(dir.join("report.html")).unwrap();
    let err = fails(
        &["demo", "--out", dir_s, "--poses", "30", "--holdout", "0"],
        tmp.path(),
        1,
    );
    assert!(err.contains("not empty"), "{err}");
    assert_eq!(std::fs::read(dir.join("report.html")).unwrap(), before);
}

#[test]
fn demo_binary_prints_the_table_and_picks_a_new_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let args = [
        "demo",
        "--poses",
        "40",
        "--holdout",
        "20",
        "--position-only",
    ];
    let out = ok(&args, tmp.path());
    for line in [
        "train before",
        "train after",
        "held-out bef.",
        "held-out after",
    ] {
        assert!(out.contains(line), "{line} missing:\n{out}");
    }
    assert!(out.contains("25 parameters"), "{out}");
    ok(&args, tmp.path());
    // Two runs, two folders ta40-demo-<time>[-2].
    let dirs: Vec<PathBuf> = std::fs::read_dir(tmp.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert_eq!(dirs.len(), 2, "{dirs:?}");
    for d in &dirs {
        let name = d.file_name().unwrap().to_str().unwrap();
        assert!(name.starts_with("ta40-demo-"), "{name}");
        assert!(d.join("report.html").is_file());
    }
}

#[test]
fn simulate_calibrate_validate_export() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let out = ok(
        &["simulate", "--poses", "80", "--out", "m.csv", "--seed", "4"],
        cwd,
    );
    assert!(out.contains("m.truth.yaml"), "{out}");
    ok(
        &[
            "simulate", "--poses", "30", "--stream", "1", "--out", "h.csv", "--seed", "4",
        ],
        cwd,
    );
    // The same file again: refused.
    let err = fails(&["simulate", "--poses", "5", "--out", "m.csv"], cwd, 1);
    assert!(err.contains("already exists"), "{err}");

    let out = ok(
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--holdout",
            "h.csv",
            "--truth",
            "m.truth.yaml",
            "--out",
            "cal",
        ],
        cwd,
    );
    assert!(out.contains("held-out after"), "{out}");
    let html = std::fs::read_to_string(cwd.join("cal/report.html")).unwrap();
    assert!(html.contains("(value − truth)/σ"));
    check_urdf(
        &cwd.join("cal/calibrated.yaml"),
        &cwd.join("cal/calibrated.urdf"),
    );

    let out = ok(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "h.csv",
            "--residuals",
            "r.csv",
        ],
        cwd,
    );
    assert!(out.contains("before") && out.contains("after"), "{out}");
    assert!(cwd.join("r.csv").is_file());

    let out = ok(
        &[
            "export",
            "--model",
            "cal/calibrated.yaml",
            "--urdf-out",
            "x.urdf",
        ],
        cwd,
    );
    assert!(out.contains("joint_6-tool0"), "{out}");
    check_urdf(&cwd.join("cal/calibrated.yaml"), &cwd.join("x.urdf"));
    let err = fails(
        &[
            "export",
            "--model",
            "cal/calibrated.yaml",
            "--urdf-out",
            "x.urdf",
        ],
        cwd,
        1,
    );
    assert!(
        err.contains("x.urdf") && err.contains("already exists"),
        "{err}"
    );

    // Position-only identification of the same full-pose data: 25 parameters.
    let out = ok(
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--position-only",
            "--out",
            "pos",
        ],
        cwd,
    );
    assert!(out.contains("25 parameters"), "{out}");
    // Into a non-empty folder: refused.
    let err = fails(&["calibrate", "--data", "m.csv", "--out", "pos"], cwd, 1);
    assert!(err.contains("not empty"), "{err}");
}

#[test]
fn tracker_frame_data_is_registered() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    ok(
        &[
            "simulate",
            "--poses",
            "80",
            "--tracker-frame",
            "--out",
            "t.csv",
        ],
        cwd,
    );
    // Without --register: the nominal model misses the data by metres, an error that names the
    // fix (plausibility before identification); nothing is written.
    let err = fails(&["calibrate", "--data", "t.csv", "--out", "raw"], cwd, 1);
    assert!(err.contains("pass --register"), "{err}");
    assert!(!cwd.join("raw").exists());
    // --no-plausibility calibrates all the same (E_0 absorbs the tracker transform), with a
    // warning.
    let (code, _, err) = run(
        &[
            "calibrate",
            "--data",
            "t.csv",
            "--out",
            "raw",
            "--no-plausibility",
        ],
        cwd,
    );
    assert_eq!(code, 0);
    assert!(err.contains("--register"), "{err}");
    let out = ok(
        &["calibrate", "--data", "t.csv", "--register", "--out", "cal"],
        cwd,
    );
    assert!(out.contains("converged"), "{out}");
    let m = CalibratedModel::read_yaml::<Ta40>(cwd.join("cal/calibrated.yaml")).unwrap();
    assert!(m.registration.is_some());
    // validate applies the stored registration to tracker-frame data.
    let out = ok(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "t.csv",
        ],
        cwd,
    );
    let after = out.lines().find(|l| l.starts_with("after")).unwrap();
    let rms: f64 = after.split_whitespace().nth(2).unwrap().parse().unwrap();
    assert!(rms < 60.0, "{out}");
}

#[test]
fn user_errors_are_messages_not_panics() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    // Missing input file.
    let err = fails(&["calibrate", "--data", "nope.csv", "--out", "o"], cwd, 1);
    assert!(err.starts_with("error: nope.csv:"), "{err}");
    assert!(
        !cwd.join("o").exists(),
        "no output folder for a failed read"
    );
    // Malformed CSV: the line-numbered message reaches stderr.
    std::fs::write(
        cwd.join("bad.csv"),
        "# a comment line\nq1,q2,q3,q4,q5,q6,x,y,z\n0,0,0,0,0,0,0.99,zero,1.075\n",
    )
    .unwrap();
    let err = fails(&["calibrate", "--data", "bad.csv", "--out", "o"], cwd, 1);
    assert!(
        err.contains("bad.csv: line 3: column `y`: `zero` is not a number"),
        "{err}"
    );
    // Too few poses: rows and parameters counted, the poses needed named.
    ok(&["simulate", "--poses", "3", "--out", "few.csv"], cwd);
    let err = fails(&["calibrate", "--data", "few.csv", "--out", "o2"], cwd, 1);
    assert!(
        err.contains("18 rows for 30 parameters") && err.contains("at least 6 poses (3 more)"),
        "{err}"
    );
    assert!(
        !cwd.join("o2").exists(),
        "no output folder for a failed calibration"
    );
    // A model file of the wrong shape.
    std::fs::write(cwd.join("m.yaml"), "robot: someone-else\n").unwrap();
    let err = fails(
        &["export", "--model", "m.yaml", "--urdf-out", "o.urdf"],
        cwd,
        1,
    );
    assert!(err.starts_with("error: m.yaml:"), "{err}");
    // Invalid option values.
    let err = fails(&["demo", "--sigma-rotation=-1", "--out", "d"], cwd, 1);
    assert!(err.contains("invalid"), "{err}");
    assert!(!cwd.join("d").exists());
    // Usage errors: clap's message, status 2.
    let err = fails(&["calibrate", "--out", "o"], cwd, 2);
    assert!(err.contains("--data"), "{err}");
    let err = fails(&["frobnicate"], cwd, 2);
    assert!(err.contains("unrecognized subcommand"), "{err}");
    let err = fails(&["demo", "--poses", "many"], cwd, 2);
    assert!(err.contains("invalid value"), "{err}");
}

#[test]
fn every_command_has_help() {
    let tmp = tempfile::tempdir().unwrap();
    let top = ok(&["--help"], tmp.path());
    for c in ["demo", "simulate", "calibrate", "validate", "export"] {
        assert!(top.contains(c), "{c} missing from --help");
        let h = ok(&[c, "--help"], tmp.path());
        assert!(h.contains("Usage:"), "{c} --help:\n{h}");
    }
    assert!(top.contains("ta40"), "the robot is named: {top}");
}

/// `validate --residuals` writes the per-pose table for every kind of model (geometric full
/// pose, position only, joint offsets, run-time targets, generalized): one row per data row,
/// and the RMS of its `after_position` column is the printed `after` RMS.
#[test]
fn validate_writes_residuals_for_every_model() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let targets = ["--target", "0.1,0,0", "--target", "0,0.1,0.05"];
    let elastic = ["--elastic", "--payload", "0,100"];
    let sets: [(&str, &str, &[&str]); 3] = [
        ("p", "80", &[]),
        ("t", "60", &targets),
        ("g", "120", &elastic),
    ];
    for (name, poses, extra) in sets {
        let id = format!("{name}.csv");
        let ho = format!("{name}h.csv");
        ok(
            &[&["simulate", "--poses", poses, "--out", &id][..], extra].concat(),
            d,
        );
        ok(
            &[
                &["simulate", "--poses", "30", "--stream", "1", "--out", &ho][..],
                extra,
            ]
            .concat(),
            d,
        );
    }
    let cases: [(&str, &str, &[&str]); 5] = [
        ("pose", "p", &[]),
        ("position", "p", &["--position-only"]),
        ("offsets", "p", &["--params", "joint-offsets"]),
        ("targets", "t", &targets),
        ("generalized", "g", &["--model", "generalized"]),
    ];
    for (model, set, extra) in cases {
        let data = format!("{set}.csv");
        let calibrate = [
            &["calibrate", "-q", "--data", &data, "--out", model][..],
            extra,
        ]
        .concat();
        ok(&calibrate, d);
        let yaml = format!("{model}/calibrated.yaml");
        let (holdout, residuals) = (format!("{set}h.csv"), format!("{model}.csv"));
        let out = ok(
            &[
                "validate",
                "--model",
                &yaml,
                "--data",
                &holdout,
                "--residuals",
                &residuals,
            ],
            d,
        );
        if model == "targets" {
            let m = CalibratedModel::read_yaml::<Ta40>(d.join(&yaml)).unwrap();
            let n = m.unknowns.as_ref().map_or(30, Vec::len)
                + m.setup.as_ref().map_or(0, |s| s.unknowns.len());
            assert!(
                out.contains(&format!("target positions model ({n} parameters)")),
                "{out}"
            );
        }
        let table = std::fs::read_to_string(d.join(&residuals))
            .unwrap_or_else(|e| panic!("{model}: no residual file ({e})\n{out}"));
        let rows = std::fs::read_to_string(d.join(&holdout))
            .unwrap()
            .lines()
            .count()
            - 1;
        let mut lines = table.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = head.iter().position(|h| *h == "after_position").unwrap();
        let after: Vec<f64> = lines
            .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
            .collect();
        assert_eq!(after.len(), rows, "{model}");
        let rms = (after.iter().map(|v| v * v).sum::<f64>() / rows as f64).sqrt() * 1e6;
        let printed: f64 = out
            .lines()
            .find(|l| l.starts_with("after"))
            .and_then(|l| l.split_whitespace().nth(2))
            .unwrap()
            .parse()
            .unwrap();
        assert!(
            (rms - printed).abs() <= 0.051 + 1e-3 * printed,
            "{model}: {rms} vs {printed}\n{out}"
        );
    }
}
