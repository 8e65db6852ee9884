//! On the command line: bad campaign data never gives a silently wrong calibration.
//! One corrupted row is flagged by its line and leaves the held-out result within 1.2× the
//! clean one; data in millimetres or joints in degrees are errors naming the unit, and the unit
//! flags convert them to the clean result. The binary is spawned as a user runs it.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common::cli::run;
use std::path::Path;

#[track_caller]
fn ok(args: &[&str], cwd: &Path) -> String {
    let (code, out, err) = run(args, cwd);
    assert_eq!(code, 0, "{args:?}:\n{out}\n{err}");
    out
}

/// An identification set (200 poses) and a clean held-out set (100) of one simulated arm.
fn campaign(cwd: &Path) {
    ok(&["simulate", "--poses", "200", "--out", "t.csv"], cwd);
    ok(
        &[
            "simulate", "--poses", "100", "--stream", "1", "--out", "h.csv",
        ],
        cwd,
    );
}

/// The held-out RMS position error after calibration (µm) from the summary table.
fn holdout_after(out: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with("held-out after"))
        .unwrap_or_else(|| panic!("no held-out row in\n{out}"));
    line.split_whitespace().nth(3).unwrap().parse().unwrap()
}

fn calibrate(cwd: &Path, data: &str, out: &str, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "calibrate",
        "--data",
        data,
        "--holdout",
        "h.csv",
        "--out",
        out,
    ];
    args.extend_from_slice(extra);
    run(&args, cwd)
}

/// `t.csv` with one field of data line `row` (0-based after the header) replaced.
fn corrupt(cwd: &Path, name: &str, row: usize, column: &str, f: impl Fn(f64) -> f64) -> u64 {
    let text = std::fs::read_to_string(cwd.join("t.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let col = lines[0].split(',').position(|c| c == column).unwrap();
    let mut fields: Vec<String> = lines[row + 1].split(',').map(str::to_string).collect();
    fields[col] = format!("{:?}", f(fields[col].parse().unwrap()));
    lines[row + 1] = fields.join(",");
    std::fs::write(cwd.join(name), lines.join("\n") + "\n").unwrap();
    row as u64 + 2
}

/// Every numeric field of the named columns transformed.
fn rewrite(cwd: &Path, name: &str, columns: &[&str], f: impl Fn(f64) -> f64) {
    let text = std::fs::read_to_string(cwd.join("t.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let cols: Vec<usize> = header
        .split(',')
        .enumerate()
        .filter(|(_, c)| columns.contains(c))
        .map(|(i, _)| i)
        .collect();
    let mut out = vec![header.to_string()];
    for l in lines {
        let fields: Vec<String> = l
            .split(',')
            .enumerate()
            .map(|(i, v)| {
                if cols.contains(&i) {
                    format!("{:?}", f(v.parse().unwrap()))
                } else {
                    v.to_string()
                }
            })
            .collect();
        out.push(fields.join(","));
    }
    std::fs::write(cwd.join(name), out.join("\n") + "\n").unwrap();
}

#[test]
fn one_corrupted_row_is_flagged_by_line_and_does_not_spoil_the_result() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let (code, out, err) = calibrate(cwd, "t.csv", "clean", &[]);
    assert_eq!(code, 0, "{err}");
    let clean = holdout_after(&out);
    assert!(out.contains("outliers: 0 of 200"), "{out}");

    for (name, column, f) in [
        (
            "y.csv",
            "y",
            Box::new(|v: f64| v + 0.1) as Box<dyn Fn(f64) -> f64>,
        ),
        ("q2.csv", "q2", Box::new(|_| 100.0)),
    ] {
        let line = corrupt(cwd, name, 57, column, f);
        let dir = format!("out_{column}");
        let (code, out, err) = calibrate(cwd, name, &dir, &[]);
        assert_eq!(code, 0, "{name}: {err}");
        assert!(
            out.contains("outliers: 1 of 200 identification poses flagged")
                && out.contains(&format!(": line {line} (")),
            "{name}: {out}"
        );
        let after = holdout_after(&out);
        assert!(
            after <= 1.2 * clean,
            "{name}: held-out {after} µm, clean {clean} µm"
        );
        // The CSV names the same line, and the report lists it.
        let csv = std::fs::read_to_string(cwd.join(&dir).join("outliers.csv")).unwrap();
        let rows: Vec<&str> = csv.lines().collect();
        assert_eq!(rows.len(), 2, "{csv}");
        assert!(
            rows[1].starts_with(&format!("identification,{line},57,")),
            "{csv}"
        );
        let html = std::fs::read_to_string(cwd.join(&dir).join("report.html")).unwrap();
        assert!(html.contains(&format!(">line {line}</td>")), "{name}");
        // Least squares, asked for, is spoilt by the same row (the finding).
        let (code, out, _) = calibrate(cwd, name, &format!("l2_{column}"), &["--loss", "l2"]);
        assert_eq!(code, 0);
        assert!(holdout_after(&out) > 10.0 * clean, "{name}: {out}");
        // The flag does not depend on the loss.
        assert!(out.contains(&format!(": line {line} (")), "{name}: {out}");
    }
}

#[test]
fn exclude_outliers_and_thresholds_on_the_command_line() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let line = corrupt(cwd, "y.csv", 10, "y", |v| v + 0.1);
    let (code, out, err) = calibrate(
        cwd,
        "y.csv",
        "ex",
        &["--exclude-outliers", "--loss", "cauchy"],
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("from 199 poses"), "{out}");
    assert!(
        out.contains(&format!("line {line} (")) && out.contains("excluded"),
        "{out}"
    );
    for bad in ["0", "-1", "nan", "inf"] {
        let arg = format!("--outlier-threshold={bad}");
        let (code, _, err) = calibrate(cwd, "y.csv", "bad", &[&arg]);
        assert_ne!(code, 0, "{bad}");
        assert!(err.contains("outlier"), "{bad}: {err}");
        assert!(!cwd.join("bad").exists());
    }
    let (code, _, err) = calibrate(cwd, "y.csv", "bad", &["--loss", "tukey"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn millimetres_are_an_error_naming_mm_and_convert_to_the_clean_result() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let (_, out, _) = calibrate(cwd, "t.csv", "clean", &[]);
    let clean = holdout_after(&out);
    rewrite(cwd, "mm.csv", &["x", "y", "z", "sigma_p"], |v| v * 1000.0);
    // The held-out set in metres, the identification set in mm: one file at a time.
    let (code, out, err) = run(&["calibrate", "--data", "mm.csv", "--out", "o"], cwd);
    assert_eq!(code, 1, "{out}");
    assert!(
        err.contains("millimetres") && err.contains("--length-unit mm"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!cwd.join("o").exists());
    // Converted on load: the clean result (the same numbers up to rounding of ×1000/1000).
    rewrite_file(cwd, "h.csv", "hmm.csv", &["x", "y", "z", "sigma_p"], |v| {
        v * 1000.0
    });
    let out = ok(
        &[
            "calibrate",
            "--data",
            "mm.csv",
            "--holdout",
            "hmm.csv",
            "--out",
            "mm",
            "--length-unit",
            "mm",
        ],
        cwd,
    );
    let after = holdout_after(&out);
    assert!((after - clean).abs() <= 0.1, "{after} vs {clean}");
    // Metres declared as millimetres: an error too.
    let (code, _, err) = run(
        &[
            "calibrate",
            "--data",
            "t.csv",
            "--out",
            "o",
            "--length-unit",
            "mm",
        ],
        cwd,
    );
    assert_eq!(code, 1);
    assert!(err.contains("converted twice"), "{err}");
}

#[test]
fn degrees_are_a_clear_error_and_convert_with_angle_unit_deg() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let (_, out, _) = calibrate(cwd, "t.csv", "clean", &[]);
    let clean = holdout_after(&out);
    let q = ["q1", "q2", "q3", "q4", "q5", "q6"];
    rewrite(cwd, "deg.csv", &q, f64::to_degrees);
    let (code, out, err) = run(&["calibrate", "--data", "deg.csv", "--out", "o"], cwd);
    assert_eq!(code, 1, "{out}");
    assert!(
        err.contains("look like degrees") && err.contains("--angle-unit deg"),
        "{err}"
    );
    assert_eq!(
        err.lines().count(),
        1,
        "no joint-limit warnings on top: {err}"
    );
    rewrite_file(cwd, "h.csv", "hdeg.csv", &q, f64::to_degrees);
    let out = ok(
        &[
            "calibrate",
            "--data",
            "deg.csv",
            "--holdout",
            "hdeg.csv",
            "--out",
            "deg",
            "--angle-unit",
            "deg",
        ],
        cwd,
    );
    assert!((holdout_after(&out) - clean).abs() <= 0.1, "{out}");
    // Radians declared as degrees: every joint within ±6.3°, an error.
    let (code, _, err) = run(
        &[
            "calibrate",
            "--data",
            "t.csv",
            "--out",
            "o",
            "--angle-unit",
            "deg",
        ],
        cwd,
    );
    assert_eq!(code, 1);
    assert!(err.contains("--angle-unit deg"), "{err}");
    // validate converts too.
    let out = ok(
        &[
            "validate",
            "--model",
            "clean/calibrated.yaml",
            "--data",
            "hdeg.csv",
            "--angle-unit",
            "deg",
        ],
        cwd,
    );
    assert!(out.contains("after"), "{out}");
}

/// Like [`rewrite`] for another source file.
fn rewrite_file(cwd: &Path, from: &str, to: &str, columns: &[&str], f: impl Fn(f64) -> f64) {
    let tmp = cwd.join(".t.csv.orig");
    std::fs::rename(cwd.join("t.csv"), &tmp).unwrap();
    std::fs::copy(cwd.join(from), cwd.join("t.csv")).unwrap();
    rewrite(cwd, to, columns, f);
    std::fs::rename(&tmp, cwd.join("t.csv")).unwrap();
}

/// `--stream` (read the file again per pass, memory independent of its length): the same
/// model as in memory, outliers flagged by line, no per-pose residual CSVs; a bad line is an
/// error naming it before any identification; `--stream-above 0` streams automatically.
#[test]
fn streamed_calibration_equals_the_in_memory_one() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let line = corrupt(cwd, "y.csv", 120, "y", |v| v + 0.1);
    let (code, mem, err) = calibrate(cwd, "y.csv", "mem", &[]);
    assert_eq!(code, 0, "{err}");
    for (dir, flags) in [
        ("st", &["--stream"][..]),
        ("auto", &["--stream-above", "0"][..]),
    ] {
        let (code, out, err) = calibrate(cwd, "y.csv", dir, flags);
        assert_eq!(code, 0, "{err}");
        assert!(out.contains("passes over the file"), "{out}");
        assert!(out.contains(&format!(": line {line} (")), "{out}");
        assert_eq!(holdout_after(&out), holdout_after(&mem));
        let read = |d: &str, f: &str| std::fs::read_to_string(cwd.join(d).join(f)).unwrap();
        assert_eq!(read("mem", "calibrated.yaml"), read(dir, "calibrated.yaml"));
        assert_eq!(read("mem", "outliers.csv"), read(dir, "outliers.csv"));
        assert!(!cwd.join(dir).join("residuals_identification.csv").exists());
        assert!(cwd
            .join("mem")
            .join("residuals_identification.csv")
            .exists());
    }
    // A malformed line deep in a streamed file: its line, nothing written.
    let text = std::fs::read_to_string(cwd.join("t.csv")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[150] = "1,2,3";
    std::fs::write(cwd.join("bad.csv"), lines.join("\n") + "\n").unwrap();
    let (code, _, err) = calibrate(cwd, "bad.csv", "bad", &["--stream"]);
    assert_eq!(code, 1);
    assert!(err.contains("bad.csv: line 151: 3 fields"), "{err}");
    assert!(!cwd.join("bad").exists());
    // Units and plausibility apply to streamed files as well.
    rewrite(cwd, "mm.csv", &["x", "y", "z", "sigma_p"], |v| v * 1000.0);
    let (code, _, err) = run(
        &["calibrate", "--data", "mm.csv", "--out", "o", "--stream"],
        cwd,
    );
    assert_eq!(code, 1);
    assert!(err.contains("--length-unit mm"), "{err}");
    let (code, out, err) = run(
        &[
            "calibrate",
            "--data",
            "mm.csv",
            "--out",
            "o",
            "--stream",
            "--length-unit",
            "mm",
        ],
        cwd,
    );
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("outliers: 0 of 200"), "{out}");
}

/// Every unknown fixed (all 30 errors, or the six joint offsets): an error saying there is
/// nothing to identify, no output folder, never nalgebra's panic on an empty SVD.
#[test]
fn every_unknown_fixed_is_an_error_not_a_panic() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let offsets: Vec<String> = (1..=6).map(|k| format!("dq{k}=0")).collect();
    let mut args = vec!["--params", "joint-offsets"];
    for f in &offsets {
        args.extend(["--fix", f.as_str()]);
    }
    let every: Vec<String> =
        <ta40_model::Ta40 as ta40_model::ErrorModel>::kept(ta40_model::Measurement::Pose)
            .iter()
            .map(|id| format!("{id}=0"))
            .collect();
    assert_eq!(every.len(), 30, "{every:?}");
    let mut fix_all = Vec::new();
    for f in &every {
        fix_all.extend(["--fix", f.as_str()]);
    }
    for (extra, out) in [(args, "a"), (fix_all, "b")] {
        let (code, _, err) = calibrate(cwd, "t.csv", out, &extra);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains("every unknown is fixed"), "{err}");
        assert!(!cwd.join(out).exists());
    }
}

/// A fit that is doubtful prints a warning naming the likely causes: below the recommended
/// pose count, a fixed value or prior that the data contradicts (a fit worse than the nominal
/// model, σ̂ far above 1, no convergence); a sound fit prints none.
#[test]
fn doubtful_fits_are_warnings() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let (code, _, err) = calibrate(cwd, "t.csv", "sound", &["-q"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    // 6 poses: 36 rows for 30 parameters, allowed, but below the 15 recommended.
    let text = std::fs::read_to_string(cwd.join("t.csv")).unwrap();
    let few: Vec<&str> = text.lines().take(7).collect();
    std::fs::write(cwd.join("few.csv"), few.join("\n") + "\n").unwrap();
    let (code, _, err) = calibrate(cwd, "few.csv", "few", &["-q"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("6 poses for 30 parameters: fewer than the 15 recommended"),
        "{err}"
    );
    // ε_y3 held at 0.5 m: the fit is far worse than the nominal model.
    let (code, out, err) = calibrate(cwd, "t.csv", "fixed", &["-q", "--fix", "ey3=0.5"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("worse than the nominal model") && err.contains("--fix"),
        "{out}\n{err}"
    );
    assert!(err.contains("σ̂ = "), "{err}");
}

/// Messages that name the cause: joints off by a whole turn are not "degrees"; identical
/// configurations are not a unit problem; a fixed value of 1e300 names `--fix`; a target index
/// beyond the campaign names the CSV line; a payload of 1e300 is printed short.
#[test]
fn messages_name_the_cause() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    campaign(cwd);
    let fails = |data: &str, extra: &[&str], says: &str| {
        let (code, out, err) = calibrate(cwd, data, "x", extra);
        assert_eq!(code, 1, "{data} {extra:?}: {out}\n{err}");
        assert!(err.contains(says), "{data} {extra:?}: {err}");
        assert!(err.len() < 600, "{err}");
        assert!(!cwd.join("x").exists());
    };
    rewrite(cwd, "turn.csv", &["q1"], |v| v + std::f64::consts::TAU);
    fails("turn.csv", &[], "shifted by whole turns");
    let text = std::fs::read_to_string(cwd.join("t.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let row = lines.next().unwrap();
    let same = format!("{header}\n{}", format!("{row}\n").repeat(200));
    std::fs::write(cwd.join("same.csv"), same).unwrap();
    fails("same.csv", &[], "all 200 rows have the same joint values");
    fails(
        "t.csv",
        &["--fix", "ey3=1e300"],
        "invalid fixed parameter (--fix): ey3 = 1e300",
    );
    let mut with_target = vec![format!("{header},target")];
    for (k, l) in text.lines().skip(1).enumerate() {
        with_target.push(format!("{l},{}", if k == 4 { 2 } else { 1 }));
    }
    std::fs::write(cwd.join("tg.csv"), with_target.join("\n") + "\n").unwrap();
    fails("tg.csv", &[], "line 6: target 2 does not exist");
    let mut heavy = vec![format!("{header},payload_kg")];
    for l in text.lines().skip(1) {
        heavy.push(format!("{l},1e300"));
    }
    std::fs::write(cwd.join("heavy.csv"), heavy.join("\n") + "\n").unwrap();
    fails("heavy.csv", &[], "1e300 is not a valid load");
}
