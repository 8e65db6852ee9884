//! Issue 10 through the command line: a tracker campaign with one reflector 100 mm off the
//! joint-6 axis, known only roughly (`--target`), calibrated with `--register`; `validate` on
//! held-out rows; `compensate --frame tracker` with position-only targets brings the true
//! arm (a perturbed-URDF truth, tests/common/truth.rs) onto them.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

mod common;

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
