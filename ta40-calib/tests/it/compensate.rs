//! `ta40-calib compensate`: the joint commands it writes bring the calibrated arm
//! (`fk_with_errors` with the model's errors) onto the targets; the nominal commands miss.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common::cli::bin;
use std::path::Path;
use ta40_calib::CalibratedModel;
use ta40_model::Ta40;

#[test]
fn compensated_commands_reach_the_targets_on_the_calibrated_arm() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let (ok, _, err) = bin(
        &[
            "demo",
            "--quiet",
            "--out",
            "d",
            "--poses",
            "60",
            "--holdout",
            "0",
        ],
        cwd,
    );
    assert!(ok, "{err}");
    let model = cwd.join("d/calibrated.yaml");
    let eps = CalibratedModel::read_yaml::<Ta40>(&model)
        .unwrap()
        .full_errors::<Ta40>()
        .unwrap();

    // Targets: nominal poses of configurations well inside the limits.
    let qs: Vec<[f64; 6]> = (0..12)
        .map(|k| {
            let f = k as f64;
            [
                0.3 * (f * 0.7).sin(),
                0.6 + 0.3 * (f * 0.3).cos(),
                -0.6 + 0.3 * (f * 0.5).sin(),
                0.5 * f.cos(),
                0.8 + 0.2 * f.sin(),
                0.4 * f,
            ]
        })
        .collect();
    let mut csv = String::from("x,y,z,qw,qx,qy,qz\n");
    for q in &qs {
        let t = Ta40::fk(q);
        let r = t.rotation.quaternion();
        let p = t.translation.vector;
        csv += &format!(
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n",
            p.x, p.y, p.z, r.w, r.i, r.j, r.k
        );
    }
    std::fs::write(cwd.join("targets.csv"), csv).unwrap();
    let (ok, out, err) = bin(
        &[
            "compensate",
            "--model",
            "d/calibrated.yaml",
            "--targets",
            "targets.csv",
            "--out",
            "commands.csv",
        ],
        cwd,
    );
    assert!(ok, "{err}");
    assert!(out.contains("12 of 12 targets reached"), "{out}");

    let text = std::fs::read_to_string(cwd.join("commands.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("target,q1,q2,q3,q4,q5,q6,"));
    for (line, q_nominal) in lines.zip(&qs) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.last(), Some(&"ok"));
        let q: [f64; 6] = std::array::from_fn(|i| cells[1 + i].parse().unwrap());
        let target = Ta40::fk(q_nominal);
        let reached = Ta40::fk_with_errors(&q, &eps);
        let miss = (reached.translation.vector - target.translation.vector).norm();
        assert!(miss < 1e-9, "compensated command misses by {miss:e} m");
        assert!(reached.rotation.angle_to(&target.rotation) < 1e-9);
        // The nominal command on the calibrated arm misses by the calibration's size.
        let uncompensated = Ta40::fk_with_errors(q_nominal, &eps);
        let miss0 = (uncompensated.translation.vector - target.translation.vector).norm();
        assert!(
            miss0 > 1e-4,
            "nominal command should miss by ~mm, got {miss0:e} m"
        );
    }

    // Refuses to overwrite; bad target files name the line.
    let (ok, _, err) = bin(
        &[
            "compensate",
            "--model",
            "d/calibrated.yaml",
            "--targets",
            "targets.csv",
            "--out",
            "commands.csv",
        ],
        cwd,
    );
    assert!(!ok && err.contains("commands.csv"), "{err}");
    std::fs::write(
        cwd.join("bad.csv"),
        "x,y,z,qw,qx,qy,qz\n1,2,3,1,0,0,0\n1,2,three,1,0,0,0\n",
    )
    .unwrap();
    let (ok, _, err) = bin(
        &[
            "compensate",
            "--model",
            "d/calibrated.yaml",
            "--targets",
            "bad.csv",
            "--out",
            "c2.csv",
        ],
        cwd,
    );
    assert!(
        !ok && err.contains("bad.csv:3") && err.contains("three"),
        "{err}"
    );
    branches(cwd, &qs, &eps);
}

/// `--branch SEW`: every command on the branch asked for reaches its target on the calibrated
/// arm (≤ 1e-9 m / rad), for all eight sign patterns; each target is reached on several
/// branches; a malformed branch is refused with the expected form.
fn branches(cwd: &Path, qs: &[[f64; 6]], eps: &<Ta40 as ta40_model::ErrorModel>::Errors) {
    let reach = ta40_model::ik::reach::<Ta40>();
    let mut reached = vec![0usize; qs.len()];
    for (k, b) in ["+++", "++-", "+-+", "+--", "-++", "-+-", "--+", "---"]
        .iter()
        .enumerate()
    {
        let out = format!("branch{k}.csv");
        // A value starting with `-` is given as `--branch=-++`.
        let arg = format!("--branch={b}");
        let (ok, _, err) = bin(
            &[
                "compensate",
                "--model",
                "d/calibrated.yaml",
                "--targets",
                "targets.csv",
                &arg,
                "--out",
                &out,
            ],
            cwd,
        );
        assert!(ok, "{err}");
        let want = ta40_model::ik::Branch::parse(b).unwrap();
        let text = std::fs::read_to_string(cwd.join(&out)).unwrap();
        for (i, (line, q_nominal)) in text.lines().skip(1).zip(qs).enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.last() != Some(&"ok") {
                continue;
            }
            let q: [f64; 6] = std::array::from_fn(|i| cells[1 + i].parse().unwrap());
            let target = Ta40::fk(q_nominal);
            let x = Ta40::fk_with_errors(&q, eps);
            let miss = (x.translation.vector - target.translation.vector).norm();
            assert!(
                miss < 1e-9 && x.rotation.angle_to(&target.rotation) < 1e-9,
                "{b}: {miss:e}"
            );
            assert_eq!(ta40_model::ik::branch_of::<Ta40>(&q, reach), want, "{b}");
            reached[i] += 1;
        }
    }
    assert!(
        reached.iter().all(|&n| n >= 2),
        "branches per target: {reached:?}"
    );
    let (ok, _, err) = bin(
        &[
            "compensate",
            "--model",
            "d/calibrated.yaml",
            "--targets",
            "targets.csv",
            "--branch",
            "up",
            "--out",
            "bad_branch.csv",
        ],
        cwd,
    );
    assert!(!ok && err.contains("three signs"), "{err}");
}
