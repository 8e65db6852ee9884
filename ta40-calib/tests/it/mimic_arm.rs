//! An arm with coupled (`<mimic>`) joints on the chain through the whole command line:
//! `urdf/mimic_gripper.urdf` to the fingertip pad, 7 independent joints driving 8 DH rows
//! (`left_inner_finger_joint` = −`finger_joint`). demo, simulate → calibrate → validate → export
//! (geometric, and generalized on an elastic arm), plan and compensate all run on it; the exported URDF keeps the `<mimic>` tags and reproduces the
//! calibrated arm (an independent URDF chain that applies the rule itself), and compensated
//! commands reach their targets on it.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use std::path::Path;
use ta40_calib::cli::{execute, Cli};
use ta40_calib::CalibratedModel;
use ta40_tests::compare::pose_error;
use ta40_tests::oracle::urdf::UrdfOracle;
use ta40_tests::MimicGripper as Arm;

fn run(args: &[&str], cwd: &Path) {
    let mut full = vec!["ta40-calib", "--quiet"];
    full.extend_from_slice(args);
    let cli = <Cli as clap::Parser>::try_parse_from(&full).unwrap();
    // Relative paths are the command's: run it from `cwd`.
    let here = std::env::current_dir().unwrap();
    std::env::set_current_dir(cwd).unwrap();
    let r = execute::<Arm>(&cli);
    std::env::set_current_dir(here).unwrap();
    r.unwrap_or_else(|e| panic!("{args:?}: {e}"));
}

/// The exported URDF reproduces `fk_with_errors` of the calibrated model (1e-9).
fn check_urdf(model: &Path, urdf: &Path) {
    let eps = CalibratedModel::read_yaml::<Arm>(model)
        .unwrap()
        .full_errors::<Arm>()
        .unwrap();
    let text = std::fs::read_to_string(urdf).unwrap();
    assert!(
        text.contains(r#"<mimic joint="finger_joint" multiplier="-1""#),
        "the coupling is kept"
    );
    let oracle =
        UrdfOracle::from_file(urdf, Some("base_link"), Some("left_inner_finger_pad")).unwrap();
    for q in ta40_tests::sample::random_qs::<Arm>(5, 50) {
        let (dp, dr) = pose_error(
            &oracle.fk(&q),
            &Arm::fk_with_errors(&q, &eps).to_homogeneous(),
        );
        assert!(dp < 1e-9 && dr < 1e-9, "{dp:e} m, {dr:e} rad");
    }
}

#[test]
fn every_command_runs_on_an_arm_with_coupled_joints() {
    assert_eq!((Arm::DOF, Arm::DH_ROWS), (7, 8));
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    run(
        &["demo", "--out", "d", "--poses", "80", "--holdout", "20"],
        cwd,
    );
    for f in ["calibrated.yaml", "calibrated.urdf", "report.html"] {
        assert!(cwd.join("d").join(f).is_file(), "{f} missing");
    }
    check_urdf(
        &cwd.join("d/calibrated.yaml"),
        &cwd.join("d/calibrated.urdf"),
    );

    run(
        &["simulate", "--poses", "80", "--out", "m.csv", "--seed", "3"],
        cwd,
    );
    let head = std::fs::read_to_string(cwd.join("m.csv")).unwrap();
    assert!(
        head.lines().any(|l| l.starts_with("q1,q2,q3,q4,q5,q6,q7,")),
        "one column per independent joint"
    );
    run(
        &[
            "calibrate",
            "--data",
            "m.csv",
            "--truth",
            "m.truth.yaml",
            "--out",
            "cal",
        ],
        cwd,
    );
    run(
        &[
            "validate",
            "--model",
            "cal/calibrated.yaml",
            "--data",
            "d/holdout.csv",
        ],
        cwd,
    );
    run(
        &[
            "export",
            "--model",
            "cal/calibrated.yaml",
            "--urdf-out",
            "x.urdf",
        ],
        cwd,
    );
    check_urdf(&cwd.join("cal/calibrated.yaml"), &cwd.join("x.urdf"));

    // Generalized errors: an elastic arm (per DH row) under payloads, identified with the
    // configuration-dependent terms (a coupled row's functions read its leader's q).
    run(
        &[
            "simulate",
            "--elastic",
            "--payload",
            "0,50,100",
            "--poses",
            "150",
            "--out",
            "e.csv",
        ],
        cwd,
    );
    run(
        &[
            "calibrate",
            "--data",
            "e.csv",
            "--model",
            "generalized",
            "--out",
            "gen",
        ],
        cwd,
    );
    assert!(cwd.join("gen/calibrated.yaml").is_file());

    // Planning: a D-optimal set over the independent joints.
    run(
        &[
            "plan",
            "--poses",
            "40",
            "--candidates",
            "400",
            "--out",
            "p.csv",
        ],
        cwd,
    );
    let plan = std::fs::read_to_string(cwd.join("p.csv")).unwrap();
    assert!(
        plan.lines().any(|l| l.starts_with("q1,q2,q3,q4,q5,q6,q7")),
        "{plan}"
    );

    // Compensation: nominal poses as targets; the commands bring the calibrated arm onto them.
    let qs = ta40_tests::sample::random_qs::<Arm>(9, 8);
    let mut csv = String::from("x,y,z,qw,qx,qy,qz\n");
    for q in &qs {
        let t = Arm::fk(q);
        let (r, p) = (t.rotation.quaternion(), t.translation.vector);
        csv += &format!(
            "{:?},{:?},{:?},{:?},{:?},{:?},{:?}\n",
            p.x, p.y, p.z, r.w, r.i, r.j, r.k
        );
    }
    std::fs::write(cwd.join("targets.csv"), csv).unwrap();
    run(
        &[
            "compensate",
            "--model",
            "cal/calibrated.yaml",
            "--targets",
            "targets.csv",
            "--out",
            "commands.csv",
        ],
        cwd,
    );
    let eps = CalibratedModel::read_yaml::<Arm>(&cwd.join("cal/calibrated.yaml"))
        .unwrap()
        .full_errors::<Arm>()
        .unwrap();
    let text = std::fs::read_to_string(cwd.join("commands.csv")).unwrap();
    let mut lines = text.lines();
    assert!(lines
        .next()
        .unwrap()
        .starts_with("target,q1,q2,q3,q4,q5,q6,q7,"));
    let mut reached = 0;
    for (line, q_nominal) in lines.zip(&qs) {
        let cells: Vec<&str> = line.split(',').collect();
        if cells.last() != Some(&"ok") {
            continue;
        }
        let q: [f64; 7] = std::array::from_fn(|i| cells[1 + i].parse().unwrap());
        let target = Arm::fk(q_nominal);
        let got = Arm::fk_with_errors(&q, &eps);
        let miss = (got.translation.vector - target.translation.vector).norm();
        assert!(miss < 1e-9, "compensated command misses by {miss:e} m");
        reached += 1;
    }
    assert!(reached >= 6, "{reached} of 8 targets reached:\n{text}");
}
