//! Parameter subsets through the command line: `--params joint-offsets` on an arm
//! whose only errors are joint zero offsets (a perturbed-URDF truth, tests/it/common/truth.rs),
//! `--prior`, `--fix`, and their errors.

// Runs the command line (feature `cli`).
#![cfg(feature = "cli")]

use crate::common;

use common::bin;
use common::truth::{configurations, TrueArm};
use ta40_calib::output::Overwrite;
use ta40_calib::CalibratedModel;
use ta40_model::Ta40;

const DQ: [f64; 6] = [1.2e-3, -0.8e-3, 0.5e-3, 2.0e-3, -1.5e-3, 0.7e-3];

#[test]
fn joint_offsets_priors_and_fixed_values() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    // The tool point itself (the compiled model's observation), in the world frame.
    let truth =
        TrueArm::new(3, 0.0, 0.0, &[nalgebra::Vector3::zeros()], 0.0).with_joint_offsets(&DQ);
    let set = truth.measure(&configurations(61, 150), &[0]);
    set.transformed(&truth.tracker_from_world.inverse())
        .write_csv(cwd.join("m.csv"), Overwrite::Never)
        .unwrap();
    let run = |extra: &[&str], out: &str| {
        let mut args = vec!["calibrate", "--quiet", "--data", "m.csv", "--out", out];
        args.extend_from_slice(extra);
        bin(&args, cwd)
    };
    // Joint 6's offset does not move the tool point on the last axis: named, refused.
    let (ok, _, err) = run(&["--params", "joint-offsets"], "z");
    assert!(!ok && err.contains("cannot identify δq6"), "{err}");
    let (ok, out, err) = run(&["--params", "joint-offsets", "--fix", "dq6=0"], "a");
    assert!(ok, "{err}");
    assert!(out.contains("unknowns: δq1 = "), "{out}");
    let model = CalibratedModel::read_yaml::<Ta40>(cwd.join("a/calibrated.yaml")).unwrap();
    let unknowns = model
        .unknowns
        .clone()
        .expect("the joint offsets are recorded");
    for u in &unknowns {
        let k: usize = u.name.trim_start_matches("δq").parse().unwrap();
        let z = (u.value - DQ[k - 1]) / u.sigma;
        assert!(
            z.abs() <= 4.0,
            "{}: {} vs {} (σ {})",
            u.name,
            u.value,
            DQ[k - 1],
            u.sigma
        );
    }

    // A prior at the truth: the σ shrinks, the estimate stays within 4σ.
    let prior = format!("dq2={}+-1e-5", DQ[1]);
    let (ok, _, err) = run(
        &[
            "--params",
            "joint-offsets",
            "--fix",
            "dq6=0",
            "--prior",
            &prior,
        ],
        "b",
    );
    assert!(ok, "{err}");
    let with = CalibratedModel::read_yaml::<Ta40>(cwd.join("b/calibrated.yaml")).unwrap();
    let (a, b) = (&unknowns[1], &with.unknowns.unwrap()[1]);
    assert!(b.sigma < a.sigma, "{b:?} vs {a:?}");
    assert!((b.value - DQ[1]).abs() <= 4.0 * b.sigma);

    // Fixed at the truth: one unknown fewer.
    let fix = format!("dq3={}", DQ[2]);
    let (ok, _, err) = run(
        &["--params", "joint-offsets", "--fix", "dq6=0", "--fix", &fix],
        "c",
    );
    assert!(ok, "{err}");
    let fixed = CalibratedModel::read_yaml::<Ta40>(cwd.join("c/calibrated.yaml")).unwrap();
    assert_eq!(fixed.unknowns.unwrap().len(), unknowns.len() - 1);

    // Errors name what is wrong.
    let (ok, _, err) = run(&["--params", "joint-offsets", "--fix", "ey3=0"], "d");
    assert!(
        !ok && err.contains("`ey3` is not an unknown (they are δq1"),
        "{err}"
    );
    let (ok, _, err) = run(&["--prior", "ey3=0"], "e");
    assert!(!ok && err.contains("expected NAME=VALUE±SIGMA"), "{err}");
    let (ok, _, err) = run(&["--params", "offsets"], "f");
    assert!(
        !ok && err.contains("expected `all`, `joint-offsets` or `angular`"),
        "{err}"
    );
}
