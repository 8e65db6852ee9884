//! Measured points known only at run time. The truth is the TA-40's URDF chain with
//! rigidly perturbed joint origins, read by an independent oracle (tests/it/common/truth.rs), the
//! targets at their true offsets, a laser tracker in its own frame.

use crate::common;

use common::truth::{configurations, TrueArm};
use nalgebra::Vector3;
use ta40_calib::eliminate::{eliminate, identify_eliminating};
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::param::Geometric;
use ta40_calib::register::register_targets;
use ta40_calib::setup::{TargetPositions, TargetSet};
use ta40_model::{ErrorModel, Measurement, Ta40};

fn options() -> IdentifyOptions {
    IdentifyOptions {
        kind: Measurement::Position,
        ..IdentifyOptions::pose()
    }
}

fn geometric() -> Geometric {
    Geometric {
        observation: Measurement::Pose,
    }
}

/// Counts on the nominal arm's own geometry: a target on the last joint's axis gives the
/// count the macro proved for the compiled tool point on that axis; one off it gives 27 (the
/// tool frame's six errors become the target's three offsets); three targets give 33 (the arm's
/// 30 with the tool frame, plus 9 offsets, less the 6 of the targets' common rigid motion).
#[test]
fn counts_follow_the_targets_geometry() {
    let qs = configurations(5, 60);
    let cases: [(Vec<Vector3<f64>>, usize); 4] = [
        (
            vec![Vector3::new(0.0, 0.0, 0.05)],
            Ta40::independent_count(Measurement::Position),
        ),
        (vec![Vector3::new(0.1, 0.0, 0.0)], 27),
        (
            vec![Vector3::new(0.1, 0.0, 0.0), Vector3::new(0.0, 0.08, 0.02)],
            30,
        ),
        (
            vec![
                Vector3::new(0.1, 0.0, 0.0),
                Vector3::new(-0.05, 0.08, 0.02),
                Vector3::new(-0.05, -0.08, 0.04),
            ],
            33,
        ),
    ];
    for (offsets, expected) in cases {
        let truth = TrueArm::new(1, 0.0, 0.0, &offsets, 0.0);
        let ids: Vec<usize> = (0..offsets.len()).collect();
        let set = truth.measure(&qs, &ids);
        let world = set.transformed(&truth.tracker_from_world.inverse());
        let kind = TargetPositions {
            targets: TargetSet::new(offsets.clone()).unwrap(),
        };
        let e = eliminate(&world, &kind, &geometric(), &options()).unwrap();
        assert_eq!(
            e.count(),
            expected,
            "{offsets:?}: dropped {:?}",
            e.dropped_names()
        );
    }
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (s / n as f64).sqrt()
}

/// One reflector 100 mm off the joint-6 axis, position only, 200 poses: held-out RMS within
/// 1.1× the noise floor, the calibrated target point within 10 µm RMS of the true one on 1,000
/// fresh poses, 27 unknowns.
#[test]
fn one_target_off_the_axis() {
    let nominal = [Vector3::new(0.1, 0.0, 0.0)];
    let truth = TrueArm::new(11, 1e-3, 1e-3, &nominal, 2e-3);
    let train = truth.measure(&configurations(21, 200), &[0]);
    let held = truth.measure(&configurations(22, 100), &[0]);
    let targets = TargetSet::new(nominal.to_vec()).unwrap();
    let reg = register_targets(&train, &targets).unwrap();
    let world = reg.to_world(&train);
    let kind = TargetPositions {
        targets: targets.clone(),
    };
    let out = identify_eliminating(&world, &kind, &geometric(), &options(), &mut |_| {}).unwrap();
    assert_eq!(out.elimination.count(), 27, "{:?}", out.elimination.dropped);
    let id = &out.identification;
    assert!(id.converged);
    let eps = id.errors().unwrap();
    let offset = targets.offsets()[0] + Vector3::from_column_slice(&out.setup[..3]);
    let model = |q| {
        Ta40::fk_with_errors(q, &eps)
            .transform_point(&offset.into())
            .coords
    };
    let held_world = reg.to_world(&held);
    let after = rms(held_world.iter().map(|s| (s.position - model(&s.q)).norm()));
    let floor = TrueArm::floor(&held);
    assert!(
        after <= 1.1 * floor,
        "held-out {after:e} vs floor {floor:e}"
    );
    // Against the truth in the world frame the registration's constant is part of E_0: compare
    // in the frame the model was identified in (world = registered tracker frame).
    let fresh = configurations(23, 1000);
    let to_model = reg.tracker_from_world.inverse() * truth.tracker_from_world;
    let err = rms(fresh.iter().map(|q| {
        let p = to_model.transform_point(&truth.point(q, 0).into()).coords;
        (p - model(q)).norm()
    }));
    eprintln!(
        "one target 100 mm off axis: held-out {:.2} µm (floor {:.2} µm, {:.3}×), calibrated vs true {:.2} µm RMS",
        after * 1e6,
        floor * 1e6,
        after / floor,
        err * 1e6
    );
    assert!(err <= 10e-6, "calibrated vs true target: {err:e} m RMS");

    // The calibrated URDF with the target frame, read back by the independent URDF chain.
    let mut urdf = ta40_calib::export_urdf::calibrated_urdf::<Ta40>(&eps, "test").unwrap();
    let names = ta40_calib::export_urdf::add_targets::<Ta40>(&mut urdf, &eps, &[offset]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("calibrated.urdf");
    std::fs::write(&path, &urdf.text).unwrap();
    let chain =
        ta40_tests::oracle::urdf::UrdfOracle::from_file(&path, Some("base_link"), Some(&names[0]))
            .unwrap();
    let err = rms(fresh.iter().map(|q| {
        let p = to_model.transform_point(&truth.point(q, 0).into()).coords;
        let m = chain.fk(q.as_ref());
        (p - Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)])).norm()
    }));
    eprintln!(
        "calibrated URDF's target frame vs the true target: {:.2} µm RMS",
        err * 1e6
    );
    assert!(
        err <= 10e-6,
        "calibrated URDF vs true target: {err:e} m RMS"
    );
}

/// Three reflectors per pose, position only: the arm's 30 parameters with the targets'
/// offsets (33); the tool's orientation from the calibrated model within 2× of what a
/// full-pose calibration with the same noise gives (the poses the same three readings give),
/// orientation judged up to the constant rotation between the true tool frame and the
/// targets' (see `orientation_spread`).
#[test]
fn three_targets_give_the_orientation() {
    let nominal = [
        Vector3::new(0.1, 0.0, 0.0),
        Vector3::new(-0.05, 0.08, 0.02),
        Vector3::new(-0.05, -0.08, 0.04),
    ];
    let truth = TrueArm::new(12, 1e-3, 1e-3, &nominal, 1e-3);
    let qs = configurations(31, 200);
    let train = truth.measure(&qs, &[0, 1, 2]);
    let targets = TargetSet::new(nominal.to_vec()).unwrap();
    let reg = register_targets(&train, &targets).unwrap();
    let world = reg.to_world(&train);
    let kind = TargetPositions {
        targets: targets.clone(),
    };
    let out = identify_eliminating(&world, &kind, &geometric(), &options(), &mut |_| {}).unwrap();
    assert_eq!(out.elimination.count(), 33, "{:?}", out.elimination.dropped);
    let eps = out.identification.errors().unwrap();
    let fresh = configurations(32, 500);
    let to_model = reg.tracker_from_world.inverse() * truth.tracker_from_world;
    let spread = orientation_spread(
        &fresh,
        |q| Ta40::fk_with_errors(q, &eps).rotation,
        |q| to_model.rotation * truth.pose(q).rotation,
    );
    let full = full_pose_spread(&truth, &qs, &fresh, &nominal);
    eprintln!(
        "three targets: orientation spread {:.2} µrad vs full pose {:.2} µrad ({:.2}×)",
        spread * 1e6,
        full * 1e6,
        spread / full
    );
    assert!(
        spread <= 2.0 * full,
        "three targets {spread:e} rad vs full pose {full:e} rad"
    );
}

/// RMS angle of `true(q)⁻¹·model(q)` (the model's tool orientation seen from the true tool
/// frame) about its mean over `qs`: a constant rotation between the true tool frame and the
/// frame the measurements define (the targets', the probe's) is not an error of the arm.
fn orientation_spread(
    qs: &[common::truth::Joints],
    model: impl Fn(&common::truth::Joints) -> nalgebra::UnitQuaternion<f64>,
    truth: impl Fn(&common::truth::Joints) -> nalgebra::UnitQuaternion<f64>,
) -> f64 {
    let d: Vec<_> = qs.iter().map(|q| truth(q).inverse() * model(q)).collect();
    let mean = d[0];
    let v: Vec<Vector3<f64>> = d
        .iter()
        .map(|r| (mean.inverse() * r).scaled_axis())
        .collect();
    let m = v.iter().sum::<Vector3<f64>>() / v.len() as f64;
    rms(v.iter().map(|x| (x - m).norm()))
}

/// The same spread after a full-pose calibration with the same noise: each pose is the rigid
/// fit (Kabsch) of the three nominal offsets to the same three tracker readings — what the
/// three reflectors give as a full pose — weighted with the σ that fit has (position σ/√3,
/// orientation σ/r_rms with r_rms the targets' RMS distance from their centroid).
fn full_pose_spread(
    truth: &TrueArm,
    qs: &[common::truth::Joints],
    fresh: &[common::truth::Joints],
    nominal: &[Vector3<f64>],
) -> f64 {
    use ta40_calib::data::{MeasurementSet, Sample};
    use ta40_calib::register::fit_rigid;
    let c = nominal.iter().sum::<Vector3<f64>>() / nominal.len() as f64;
    let r_rms =
        (nominal.iter().map(|r| (r - c).norm_squared()).sum::<f64>() / nominal.len() as f64).sqrt();
    let readings = truth.measure(qs, &[0, 1, 2]);
    let world_from_tracker = truth.tracker_from_world.inverse();
    let samples: Vec<Sample<Ta40>> = readings
        .samples()
        .chunks(3)
        .map(|rows| {
            let measured: Vec<Vector3<f64>> = rows
                .iter()
                .map(|s| {
                    world_from_tracker
                        .transform_point(&s.position.into())
                        .coords
                })
                .collect();
            let fit = fit_rigid(nominal, &measured).unwrap();
            let sigma = rows[0].sigma_position.unwrap();
            let mut sample = Sample::pose(rows[0].q, &fit.transform);
            sample.sigma_position = Some(sigma / 3f64.sqrt());
            sample.sigma_orientation = Some(sigma / r_rms);
            sample
        })
        .collect();
    let set = MeasurementSet::new(Measurement::Pose, samples).unwrap();
    let id = ta40_calib::identify::identify(&set, &IdentifyOptions::pose()).unwrap();
    let eps = id.errors().unwrap();
    orientation_spread(
        fresh,
        |q| Ta40::fk_with_errors(q, &eps).rotation,
        |q| truth.pose(q).rotation,
    )
}
