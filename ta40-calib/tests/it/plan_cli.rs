//! `ta40-calib plan` end to end: the configurations CSV (the measurement CSV's joint columns),
//! the report page, determinism, and errors that name the file, line or constraint.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common::cli::run;

#[test]
fn plan_writes_configurations_and_report() {
    let d = tempfile::tempdir().unwrap();
    let args = [
        "plan",
        "--poses",
        "12",
        "--candidates",
        "400",
        "--out",
        "p.csv",
        "-q",
    ];
    let (code, out, err) = run(&args, d.path());
    assert_eq!(code, 0, "{out}\n{err}");
    assert!(
        out.contains("12 position poses planned (criterion d)"),
        "{out}"
    );
    assert!(
        out.contains("predicted model error over 1000 random poses"),
        "{out}"
    );
    let csv = std::fs::read_to_string(d.path().join("p.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], "q1,q2,q3,q4,q5,q6");
    assert_eq!(lines.len(), 13);
    // The file is a configuration CSV the planner reads back (as candidates or working poses).
    let back =
        ta40_calib::plan::candidates::read::<ta40_model::Ta40>(&d.path().join("p.csv")).unwrap();
    assert_eq!(back.len(), 12);
    let html = std::fs::read_to_string(d.path().join("p.report.html")).unwrap();
    assert!(
        html.contains("Predicted σ per parameter") && html.contains("εx0"),
        "{html}"
    );
    // Same seed, same plan; existing outputs are refused.
    let (code, _, _) = run(
        &[
            "plan",
            "--poses",
            "12",
            "--candidates",
            "400",
            "--out",
            "q.csv",
            "-q",
        ],
        d.path(),
    );
    assert_eq!(code, 0);
    assert_eq!(
        std::fs::read_to_string(d.path().join("q.csv")).unwrap(),
        csv
    );
    let (code, _, err) = run(&args, d.path());
    assert_eq!(code, 1);
    assert!(err.contains("p.csv: already exists"), "{err}");
}

#[test]
fn plan_from_a_candidate_file_with_test_pose_and_pose_kind() {
    let d = tempfile::tempdir().unwrap();
    let (code, out, err) = run(
        &[
            "plan",
            "--poses",
            "40",
            "--candidates",
            "300",
            "--seed",
            "3",
            "--out",
            "cands.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = run(
        &[
            "plan",
            "--poses",
            "12",
            "--candidates",
            "60",
            "--seed",
            "4",
            "--out",
            "work.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = run(
        &[
            "plan",
            "--poses",
            "10",
            "--candidates-csv",
            "cands.csv",
            "--kind",
            "pose",
            "--criterion",
            "test-pose",
            "--working",
            "work.csv",
            "--out",
            "p.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains(
            "10 pose poses planned (criterion test-pose) from the 40 configurations of cands.csv"
        ),
        "{out}"
    );
    assert!(
        out.contains("test-pose RMS position error") && out.contains("over the working poses"),
        "{out}"
    );
    assert!(out.contains("held-out RMS ‖δφ‖"), "{out}");
}

#[test]
fn plan_errors_name_file_line_option_and_constraint() {
    let d = tempfile::tempdir().unwrap();
    std::fs::write(
        d.path().join("c.csv"),
        "# allowed\nq1,q2,q3,q4,q5,q6,x\n0,0,0,0,0,0,1\n0,abc,0,0,0,0,1\n",
    )
    .unwrap();
    let (code, _, err) = run(
        &[
            "plan",
            "--poses",
            "2",
            "--candidates-csv",
            "c.csv",
            "--out",
            "p.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 1);
    assert!(
        err.contains("c.csv: line 4: column `q2`: `abc` is not a number"),
        "{err}"
    );
    let (code, _, err) = run(
        &["plan", "--criterion", "test-pose", "--out", "p.csv"],
        d.path(),
    );
    assert_eq!(code, 1);
    assert!(err.contains("--working"), "{err}");
    let (code, _, err) = run(
        &[
            "plan",
            "--candidates",
            "300",
            "--max-range",
            "0.3",
            "--out",
            "p.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 1);
    assert!(
        err.contains("tracker range (--max-range) removed every remaining candidate"),
        "{err}"
    );
    let (code, _, err) = run(
        &[
            "plan",
            "--poses",
            "5",
            "--candidates",
            "300",
            "--out",
            "p.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 1);
    assert!(
        err.contains("5 poses give 15 rows for 25 parameters: plan at least 9 poses"),
        "{err}"
    );
    let (code, _, err) = run(
        &["plan", "--box", "1,0,0,1,0,1", "--out", "p.csv"],
        d.path(),
    );
    assert_eq!(code, 1);
    assert!(err.contains("box"), "{err}");
    assert!(!d.path().join("p.csv").exists());
}

/// `demo --planned N` calibrates from N planned poses and prints them against N random ones.
#[test]
fn demo_planned_prints_random_and_planned_side_by_side() {
    let d = tempfile::tempdir().unwrap();
    let args = [
        "demo",
        "--planned",
        "30",
        "--position-only",
        "--holdout",
        "50",
        "--out",
        "d",
        "-q",
    ];
    let (code, out, err) = run(&args, d.path());
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("30 identification + 50 held-out poses"),
        "{out}"
    );
    let row = |name: &str| -> Vec<f64> {
        let line = out
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("{name}: {out}"));
        line[16..]
            .split_whitespace()
            .filter_map(|v| v.parse().ok())
            .collect()
    };
    let (r, p) = (row("random"), row("planned (D-opt)"));
    assert_eq!((r.len(), p.len()), (5, 5), "{out}");
    // Seed 1: the planned poses give the more accurate model (and its prediction is close).
    assert!(p[1] < r[1], "{out}");
    assert!((p[2] / p[1] - 1.0).abs() < 0.3, "{out}");
    let csv = std::fs::read_to_string(d.path().join("d/identification.csv")).unwrap();
    assert_eq!(csv.lines().count(), 31);
    let (code, _, err) = run(
        &["demo", "--planned", "30", "--tracker-frame", "--out", "e"],
        d.path(),
    );
    assert_eq!(code, 1);
    assert!(
        err.contains("--planned needs the tracker in the world frame"),
        "{err}"
    );
}

/// Bounded plans: a candidate count or a start count beyond the documented caps is an error
/// at once (not gigabytes or minutes); a negative first value after a space is a value.
#[test]
fn plan_caps_and_negative_values() {
    let d = tempfile::tempdir().unwrap();
    let t = std::time::Instant::now();
    for (args, says) in [
        (&["--candidates", "10000000"][..], "at most 100000"),
        (&["--starts", "1000000"], "between 1 and 100"),
    ] {
        let mut a = vec!["plan", "--poses", "10", "--out", "p.csv"];
        a.extend_from_slice(args);
        let (code, _, err) = run(&a, d.path());
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
    assert!(t.elapsed().as_secs() < 30, "{:?}", t.elapsed());
    let (code, _, err) = run(
        &[
            "plan",
            "--poses",
            "10",
            "--candidates",
            "300",
            "--tracker",
            "-2,0.5,0.8",
            "--smr-axis",
            "-1,0,0",
            "--out",
            "n.csv",
        ],
        d.path(),
    );
    assert_eq!(code, 0, "{err}");
}
