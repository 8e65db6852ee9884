//! Run-time targets through the command line: a tracker campaign with one reflector 100 mm off the
//! joint-6 axis, known only roughly (`--target`), calibrated with `--register`; `validate` on
//! held-out rows; `compensate --frame tracker` with position-only targets brings the true
//! arm (a perturbed-URDF truth, tests/it/common/truth.rs) onto them.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common;

use common::bin;
use common::truth::{configurations, TrueArm};
use nalgebra::Vector3;
use ta40_calib::output::Overwrite;

#[test]
fn calibrate_validate_compensate_with_a_runtime_target() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let truth = TrueArm::new(11, 1e-3, 1e-3, &[Vector3::new(0.1, 0.0, 0.0)], 2e-3);
    truth
        .measure(&configurations(21, 200), &[0])
        .write_csv(cwd.join("m.csv"), Overwrite::Never)
        .unwrap();
    truth
        .measure(&configurations(22, 100), &[0])
        .write_csv(cwd.join("h.csv"), Overwrite::Never)
        .unwrap();
    let (ok, out, err) = bin(
        &[
            "calibrate",
            "--quiet",
            "--data",
            "m.csv",
            "--target",
            "0.1,0,0",
            "--register",
            "--out",
            "c",
        ],
        cwd,
    );
    assert!(ok, "{err}");
    assert!(
        out.contains(
            "target positions: 1 target; 27 unknowns identified (24 of the arm, 3 of the setup)"
        ),
        "{out}"
    );
    assert!(out.contains("εx6 ≈ +1.000·t1.dx"), "{out}");
    let model = std::fs::read_to_string(cwd.join("c/calibrated.yaml")).unwrap();
    assert!(model.contains("kind: target positions"), "{model}");
    let report = std::fs::read_to_string(cwd.join("c/report.html")).unwrap();
    assert!(report.contains("<h2>Measurement setup</h2>") && report.contains("t1.dx"));
    let urdf = std::fs::read_to_string(cwd.join("c/calibrated.urdf")).unwrap();
    assert!(urdf.contains("<link name=\"ta40_target_1\"/>"));

    // Held-out rows, in the tracker frame like the data.
    let (ok, out, err) = bin(
        &[
            "validate",
            "--model",
            "c/calibrated.yaml",
            "--data",
            "h.csv",
        ],
        cwd,
    );
    assert!(ok, "{err}");
    let after: f64 = out
        .lines()
        .find(|l| l.starts_with("after"))
        .and_then(|l| l.split_whitespace().nth(2))
        .unwrap()
        .parse()
        .unwrap();
    assert!(after < 40.0, "held-out RMS {after} µm\n{out}");

    // Position-only targets in the tracker frame, where the true arm's reflector can be.
    let goals = configurations(23, 20);
    let mut text = String::from("x,y,z\n");
    let points: Vec<Vector3<f64>> = goals
        .iter()
        .map(|q| {
            truth
                .tracker_from_world
                .transform_point(&truth.point(q, 0).into())
                .coords
        })
        .collect();
    for p in &points {
        text.push_str(&format!("{:?},{:?},{:?}\n", p.x, p.y, p.z));
    }
    std::fs::write(cwd.join("t.csv"), text).unwrap();
    let (ok, out, err) = bin(
        &[
            "compensate",
            "--model",
            "c/calibrated.yaml",
            "--targets",
            "t.csv",
            "--frame",
            "tracker",
            "--out",
            "q.csv",
        ],
        cwd,
    );
    assert!(ok, "{err}");
    assert!(out.contains("20 of 20 targets reached"), "{out}");
    assert!(out.contains("tracker frame"), "{out}");
    let q = std::fs::read_to_string(cwd.join("q.csv")).unwrap();
    let mut sq = 0.0;
    for (row, p) in q.lines().skip(1).zip(&points) {
        let v: Vec<f64> = row
            .split(',')
            .skip(1)
            .take(6)
            .map(|x| x.parse().unwrap())
            .collect();
        let qj: common::truth::Joints = v.try_into().unwrap();
        let reached = truth
            .tracker_from_world
            .transform_point(&truth.point(&qj, 0).into())
            .coords;
        sq += (reached - p).norm_squared();
    }
    let rms = (sq / points.len() as f64).sqrt();
    eprintln!(
        "compensate --frame tracker on the true arm: {:.2} µm RMS",
        rms * 1e6
    );
    assert!(rms <= 10e-6, "{rms:e}");
}

/// A target campaign in millimetres or with joints in degrees is refused by name, as the
/// tool-point data is (the joint check does not depend on the measured point, the unit check
/// looks only for a unit's factor, which a target offset cannot produce).
#[test]
fn campaign_data_in_millimetres_or_degrees_is_an_error() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let truth = TrueArm::new(11, 1e-3, 1e-3, &[Vector3::new(0.1, 0.0, 0.0)], 2e-3);
    let set = truth.measure(&configurations(21, 120), &[0]);
    set.write_csv(cwd.join("m.csv"), Overwrite::Never).unwrap();
    let text = std::fs::read_to_string(cwd.join("m.csv")).unwrap();
    let header: Vec<String> = text
        .lines()
        .next()
        .unwrap()
        .split(',')
        .map(String::from)
        .collect();
    let scaled = |columns: &[&str], f: f64| -> String {
        let mut out = vec![header.join(",")];
        for l in text.lines().skip(1) {
            let fields: Vec<String> = l
                .split(',')
                .zip(&header)
                .map(|(v, h)| {
                    if columns.contains(&h.as_str()) {
                        format!("{:?}", v.parse::<f64>().unwrap() * f)
                    } else {
                        v.to_string()
                    }
                })
                .collect();
            out.push(fields.join(","));
        }
        out.join("\n") + "\n"
    };
    std::fs::write(cwd.join("mm.csv"), scaled(&["x", "y", "z", "sigma_p"], 1e3)).unwrap();
    let q: Vec<String> = (1..=6).map(|k| format!("q{k}")).collect();
    let q: Vec<&str> = q.iter().map(String::as_str).collect();
    std::fs::write(
        cwd.join("deg.csv"),
        scaled(&q, 180.0 / std::f64::consts::PI),
    )
    .unwrap();
    let run = |data: &str, out: &str| {
        bin(
            &[
                "calibrate",
                "--quiet",
                "--data",
                data,
                "--target",
                "0.1,0,0",
                "--register",
                "--out",
                out,
            ],
            cwd,
        )
    };
    let (ok, _, err) = run("m.csv", "ok");
    assert!(ok, "{err}");
    let (ok, _, err) = run("mm.csv", "a");
    assert!(!ok && err.contains("--length-unit mm"), "{err}");
    let (ok, _, err) = run("deg.csv", "b");
    assert!(!ok && err.contains("--angle-unit deg"), "{err}");
    assert!(!cwd.join("a").exists() && !cwd.join("b").exists());
}
