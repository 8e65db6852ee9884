//! The generalized model on the command line: `simulate --elastic --payload`, `calibrate --model
//! generalized`, `validate` per payload, `export` (geometric part), `compensate --payload`, and
//! bad arguments.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use std::path::Path;
use ta40_calib::CalibratedModel;
use ta40_model::Ta40;

/// Exit status, stdout, stderr; never a panic. Option errors found after parsing exit with 1
/// (clap's own with 2).
fn run(args: &[&str], cwd: &Path) -> (i32, String, String) {
    crate::common::cli::run(&[args, &["-q"]].concat(), cwd)
}

#[track_caller]
fn ok(args: &[&str], cwd: &Path) -> String {
    let (code, out, err) = run(args, cwd);
    assert_eq!(code, 0, "{args:?}:\n{out}\n{err}");
    out
}

/// The RMS of a table row `name  poses  rms …` (µm).
fn rms(table: &str, name: &str) -> f64 {
    let line = table
        .lines()
        .find(|l| l.starts_with(name))
        .unwrap_or_else(|| panic!("no row {name} in\n{table}"));
    let rest = line[name.len()..].split_whitespace().collect::<Vec<_>>();
    rest[1].parse().unwrap()
}

#[test]
fn simulate_calibrate_validate_export_compensate() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(
        &[
            "simulate",
            "--elastic",
            "--payload",
            "0,50,100",
            "--poses",
            "200",
            "--out",
            "id.csv",
        ],
        d,
    );
    ok(
        &[
            "simulate",
            "--elastic",
            "--payload",
            "0,75,100",
            "--poses",
            "90",
            "--stream",
            "1",
            "--out",
            "ho.csv",
        ],
        d,
    );
    let head = std::fs::read_to_string(d.join("ho.csv")).unwrap();
    assert!(head.lines().next().unwrap().ends_with(",payload_kg"));
    assert!(
        head.lines().nth(2).unwrap().ends_with(",30.0"),
        "75 % of 40 kg"
    );
    let truth = std::fs::read_to_string(d.join("id.truth.yaml")).unwrap();
    assert!(truth.contains("joint_stiffness"));

    // The geometric model hints at the generalized one.
    let (code, _, err) = run(&["calibrate", "--data", "id.csv", "--out", "geo"], d);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("try --model generalized"), "{err}");
    let out = ok(
        &[
            "calibrate",
            "--data",
            "id.csv",
            "--holdout",
            "ho.csv",
            "--model",
            "generalized",
            "--out",
            "cal",
        ],
        d,
    );
    assert!(out.contains("selected terms"), "{out}");
    assert!(out.contains("≡ no effect (zero column)"), "{out}");
    let (geo, gen) = (
        rms(&out, "held-out geometric"),
        rms(&out, "held-out generalized"),
    );
    assert!(geo > 10.0 * gen, "{out}");
    assert!(gen < 35.0, "{out}");
    let html = std::fs::read_to_string(d.join("cal/report.html")).unwrap();
    assert!(html.contains("Selected terms") && html.contains("against q6"));
    // The common report, then the residual charts of the generalized model.
    let charts = html
        .split("<h2>Held-out residuals</h2>")
        .nth(1)
        .and_then(|s| s.split("<h2>").next())
        .expect("a held-out residuals section");
    assert_eq!(charts.matches("<svg").count(), 7, "payload + 6 joints");
    // Residual CSVs like every calibration.
    for f in ["residuals_identification.csv", "residuals_holdout.csv"] {
        assert!(d.join("cal").join(f).exists(), "{f}");
    }
    let model = CalibratedModel::read_yaml::<Ta40>(d.join("cal/calibrated.yaml")).unwrap();
    let g = model.generalized.as_ref().expect("terms stored");
    assert!(!g.terms.is_empty());

    let v = ok(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "ho.csv",
        ],
        d,
    );
    assert!((rms(&v, "after") - gen).abs() < 0.05, "{v}");
    assert!(v.contains("payload 30 kg"), "{v}");

    let e = ok(
        &[
            "export",
            "--model",
            "cal/calibrated.yaml",
            "--urdf-out",
            "cal.urdf",
        ],
        d,
    );
    assert!(e.contains("geometric part only"), "{e}");

    std::fs::write(d.join("t.csv"), "x,y,z,qw,qx,qy,qz\n1.0,0.2,1.0,0,0,1,0\n").unwrap();
    let c = ok(
        &[
            "compensate",
            "--model",
            "cal/calibrated.yaml",
            "--targets",
            "t.csv",
            "--out",
            "c.csv",
            "--payload",
            "40",
        ],
        d,
    );
    assert!(c.contains("1 of 1 targets reached"), "{c}");
    // The load moves the commands: without payload they differ.
    ok(
        &[
            "compensate",
            "--model",
            "cal/calibrated.yaml",
            "--targets",
            "t.csv",
            "--out",
            "c0.csv",
        ],
        d,
    );
    let a = std::fs::read_to_string(d.join("c.csv")).unwrap();
    let b = std::fs::read_to_string(d.join("c0.csv")).unwrap();
    assert_ne!(a, b);
}

/// `compensate` says which payload it used: without `--payload` on a load-dependent model a
/// warning (no load assumed), `--payload` on a geometric model a warning that it has no
/// effect, an absurd payload an error naming the option.
#[test]
fn compensate_says_which_payload_it_used() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(&["simulate", "--poses", "60", "--out", "m.csv"], d);
    ok(&["calibrate", "--data", "m.csv", "--out", "geo"], d);
    std::fs::write(d.join("t.csv"), "x,y,z,qw,qx,qy,qz\n1.0,0.2,1.0,0,0,1,0\n").unwrap();
    let run = |extra: &[&str], out: &str| {
        let mut a = vec![
            "compensate",
            "--model",
            "geo/calibrated.yaml",
            "--targets",
            "t.csv",
            "--out",
            out,
        ];
        a.extend_from_slice(extra);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_ta40-calib"))
            .args(&a)
            .current_dir(d)
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        )
    };
    let (code, err) = run(&["--payload", "20"], "a.csv");
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("--payload 20 kg has no effect"), "{err}");
    let (code, err) = run(&["--payload", "1e300"], "b.csv");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("--payload: 1.000e300 is not a mass"), "{err}");
    let (code, err) = run(&["--payload", "-40"], "c.csv");
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("--payload: -4.000e1"), "{err}");
}

#[test]
fn tracker_frame_data_is_registered() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sim = ["--elastic", "--payload", "0,50,100", "--tracker-frame"];
    let id = [&["simulate", "--poses", "200", "--out", "id.csv"][..], &sim].concat();
    ok(&id, d);
    let ho = [
        &[
            "simulate", "--poses", "60", "--stream", "1", "--out", "ho.csv",
        ][..],
        &sim,
    ]
    .concat();
    ok(&ho, d);
    let out = ok(
        &[
            "calibrate",
            "--data",
            "id.csv",
            "--holdout",
            "ho.csv",
            "--register",
            "--model",
            "generalized",
            "--out",
            "cal",
        ],
        d,
    );
    let gen = rms(&out, "held-out generalized");
    assert!(gen < 35.0, "{out}");
    // validate applies the stored registration to tracker-frame data.
    let v = ok(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "ho.csv",
        ],
        d,
    );
    assert!((rms(&v, "after") - gen).abs() < 0.05, "{v}");
}

#[test]
fn bad_generalized_arguments_are_usage_errors() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    ok(
        &[
            "simulate",
            "--poses",
            "30",
            "--payload",
            "0,100",
            "--out",
            "m.csv",
        ],
        d,
    );
    let (code, _, err) = run(
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--model",
            "generalized",
            "--basis",
            "gravity,wind",
            "--out",
            "o",
        ],
        d,
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("`wind` is not a basis family"), "{err}");
    let (code, _, err) = run(
        &[
            "simulate",
            "--poses",
            "3",
            "--payload=0,-5",
            "--out",
            "n.csv",
        ],
        d,
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("-5 is not a percentage"), "{err}");
    let (code, _, err) = run(
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--model",
            "generalized",
            "--fix",
            "ey3=0",
            "--out",
            "o",
        ],
        d,
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not with --params, --fix or --prior"), "{err}");
    let (code, _, err) = run(
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--model",
            "generalized",
            "--stream",
            "--folds",
            "3",
            "--out",
            "o",
        ],
        d,
    );
    assert_eq!(code, 1, "{err}");
    assert!(!d.join("o").exists() && !d.join("n.csv").exists());
}

/// The values of `name:`-keyed records of a model file: (name, value) in file order.
fn values(model: &CalibratedModel) -> Vec<(String, f64)> {
    let mut v: Vec<(String, f64)> = model
        .parameters
        .iter()
        .map(|p| (p.name.clone(), p.value))
        .collect();
    for t in &model.generalized.as_ref().expect("terms").terms {
        v.push((t.term.to_string(), t.value));
    }
    v
}

#[test]
fn streamed_generalized_calibration_gives_the_same_model() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let sim = ["--elastic", "--payload", "0,50,100"];
    ok(
        &[&["simulate", "--poses", "150", "--out", "id.csv"][..], &sim].concat(),
        d,
    );
    ok(
        &[
            &[
                "simulate", "--poses", "60", "--stream", "1", "--out", "ho.csv",
            ][..],
            &sim,
        ]
        .concat(),
        d,
    );
    let args = |out: &'static str| {
        vec![
            "calibrate",
            "--data",
            "id.csv",
            "--holdout",
            "ho.csv",
            "--model",
            "generalized",
            "--out",
            out,
        ]
    };
    let loaded = ok(&args("loaded"), d);
    let streamed = ok(&[args("streamed"), vec!["--stream"]].concat(), d);
    assert!(streamed.contains("passes over the file"), "{streamed}");
    let read = |dir: &str| {
        CalibratedModel::read_yaml::<Ta40>(d.join(dir).join("calibrated.yaml")).unwrap()
    };
    let (a, b) = (values(&read("loaded")), values(&read("streamed")));
    assert!(a.len() > 30, "terms selected: {a:?}");
    assert_eq!(a.len(), b.len());
    for ((na, va), (nb, vb)) in a.iter().zip(&b) {
        assert_eq!(na, nb);
        assert!(
            (va - vb).abs() <= 1e-12 * (1.0 + va.abs()),
            "{na}: {va} vs {vb}"
        );
    }
    // The same held-out figures, and the generalized model far better than the geometric.
    let (gen, geo) = (
        rms(&streamed, "held-out generalized"),
        rms(&streamed, "held-out geometric"),
    );
    assert_eq!(gen, rms(&loaded, "held-out generalized"));
    assert!(geo > 10.0 * gen, "{streamed}");
    assert!(d.join("loaded/residuals_holdout.csv").exists());
}
