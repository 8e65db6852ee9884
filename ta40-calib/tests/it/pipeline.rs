//! The pieces together: robust loss against outliers, per-row σ of the laser-tracker model,
//! k-fold validation, diagnostics, residual tables and the errors of misuse.

use ta40_calib::diagnostics::{analyze, AnalyzeOptions};
use ta40_calib::identify::{identify, IdentifyOptions};
use ta40_calib::robust::RobustLoss;
use ta40_calib::simulate::{tracker_mpe, NoiseModel, Outliers, SimConfig, Simulator};
use ta40_calib::validate::{compare, folds, k_fold};
use ta40_calib::{Error, Overwrite};
use ta40_model::{Measurement, Ta40};

const NOISE: f64 = 10e-6;

fn gaussian(seed: u64) -> SimConfig {
    SimConfig {
        seed,
        noise: NoiseModel::Gaussian {
            position: NOISE,
            orientation: NOISE,
        },
        ..SimConfig::default()
    }
}

#[test]
fn robust_losses_discount_outliers() {
    let cfg = SimConfig {
        outliers: Some(Outliers {
            fraction: 0.05,
            position: 2e-3,
            orientation: 2e-3,
        }),
        ..gaussian(61)
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let train = sim.sample(200, 0).unwrap();
    assert_eq!(train.outliers.len(), 10);
    let clean = Simulator::<Ta40>::new(SimConfig {
        outliers: None,
        ..cfg
    })
    .unwrap()
    .sample(200, 1)
    .unwrap()
    .data;
    let floor = 3f64.sqrt() * NOISE;
    let ls_options = IdentifyOptions {
        robust: RobustLoss::None,
        ..IdentifyOptions::pose()
    };
    let ls = identify(&train.data, &ls_options).unwrap();
    // Flagging does not depend on the loss: every planted outlier stands out of the LS fit too.
    for &i in &train.outliers {
        assert!(ls.outliers.contains(&i), "pose {i} not flagged by LS");
    }
    let ls_rms = compare(&clean, Measurement::Pose, &ls.errors().unwrap())
        .unwrap()
        .after
        .stats
        .position
        .rms;
    assert!(ls_rms > 2.0 * floor, "least squares is spoilt: {ls_rms}");
    for robust in [RobustLoss::Huber { k: 2.0 }, RobustLoss::Cauchy { c: 2.0 }] {
        let opts = IdentifyOptions {
            robust,
            ..IdentifyOptions::pose()
        };
        let id = identify(&train.data, &opts).unwrap();
        assert!(id.converged, "{robust:?}");
        let rms = compare(&clean, Measurement::Pose, &id.errors().unwrap())
            .unwrap()
            .after
            .stats
            .position
            .rms;
        assert!(rms <= 1.5 * floor, "{robust:?}: {rms}");
        for &i in &train.outliers {
            assert!(
                id.pose_weights[i] < 0.1,
                "{robust:?}: pose {i} weight {}",
                id.pose_weights[i]
            );
        }
        assert!(id.history.iter().any(|h| h.robust));
    }
}

#[test]
fn laser_tracker_noise_with_per_row_sigma() {
    let cfg = SimConfig {
        seed: 62,
        ..SimConfig::default()
    };
    assert!(matches!(cfg.noise, NoiseModel::LaserTracker { .. }));
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let data = sim.sample(200, 0).unwrap().data;
    for s in data.iter() {
        let d = (sim.true_pose(&s.q).translation.vector - sim.tracker_origin()).norm();
        assert_eq!(s.sigma_position, Some(tracker_mpe(d) / 2.0));
        assert!((0.5..5.0).contains(&d), "{d}");
    }
    let id = identify(&data, &IdentifyOptions::pose()).unwrap();
    // The rows' own σ are used: the unit-weight σ̂ is about 1.
    assert!((0.8..1.2).contains(&id.sigma0), "{}", id.sigma0);
}

#[test]
fn k_fold_validation() {
    let sim = Simulator::<Ta40>::new(gaussian(63)).unwrap();
    let data = sim.sample(150, 0).unwrap().data;
    let cv = k_fold(&data, 5, 1, &IdentifyOptions::pose()).unwrap();
    assert_eq!(cv.folds.len(), 5);
    assert_eq!(cv.after.poses, 150);
    let mut seen: Vec<usize> = cv.folds.iter().flat_map(|f| f.held_out.clone()).collect();
    seen.sort_unstable();
    assert_eq!(seen, (0..150).collect::<Vec<_>>());
    assert!(cv.folds.iter().all(|f| f.converged));
    assert!(cv.after.position.rms <= 1.5 * 3f64.sqrt() * NOISE);
    assert!(cv.before.position.rms >= 50.0 * cv.after.position.rms);
    assert!(folds(10, 11, 0).is_err() && folds(10, 1, 0).is_err());
}

#[test]
fn diagnostics_of_a_campaign() {
    let sim = Simulator::<Ta40>::new(gaussian(64)).unwrap();
    let data = sim.sample(100, 0).unwrap().data;
    let d = analyze(&data, Measurement::Pose, &AnalyzeOptions::default()).unwrap();
    assert_eq!(d.singular_values.len(), 30);
    assert_eq!(d.rank, 30);
    assert!(d.singular_values.windows(2).all(|w| w[0] >= w[1]));
    let (smax, smin) = (d.singular_values[0], d.singular_values[29]);
    assert_eq!(d.condition_number, smax / smin);
    assert_eq!(d.observability.o3, smin);
    assert_eq!(d.observability.o4, smin * smin / smax);
    assert!(d.condition_number > 1.0 && d.condition_number < 1e4);
    // Unit-norm columns: Σσ² = number of parameters.
    let ss: f64 = d.singular_values.iter().map(|s| s * s).sum();
    assert!((ss - 30.0).abs() < 1e-9);
    // Position-only on a full-pose set works; full pose on a position set does not.
    let p = analyze(&data, Measurement::Position, &AnalyzeOptions::default()).unwrap();
    assert_eq!(p.singular_values.len(), 25);
    let id = identify(&data.positions_only(), &IdentifyOptions::position()).unwrap();
    assert_eq!(id.estimate.len(), 25);
    assert!(matches!(
        identify(&data.positions_only(), &IdentifyOptions::pose()),
        Err(Error::KindMismatch { .. })
    ));
}

#[test]
fn residual_table_csv() {
    let sim = Simulator::<Ta40>::new(gaussian(65)).unwrap();
    let data = sim.sample(40, 0).unwrap().data;
    let id = identify(&data, &IdentifyOptions::pose()).unwrap();
    let c = compare(&data, Measurement::Pose, &id.errors().unwrap()).unwrap();
    let mut out = Vec::new();
    c.write_to(&mut out).unwrap();
    let text = String::from_utf8(out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 41);
    assert_eq!(lines[0].split(',').count(), 17);
    assert!(lines[0].starts_with("pose,before_dx,before_dy,before_dz,before_position"));
    let row: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(row[4], c.before.residuals[0].position_error());
    assert_eq!(row[12], c.after.residuals[0].position_error());
    let path = std::env::temp_dir().join(format!("ta40-calib-res-{}.csv", std::process::id()));
    let _ = std::fs::remove_file(&path);
    c.write_csv(&path, Overwrite::Never).unwrap();
    assert!(matches!(
        c.write_csv(&path, Overwrite::Never),
        Err(Error::OutputExists(_))
    ));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn invalid_options_are_errors() {
    let sim = Simulator::<Ta40>::new(gaussian(66)).unwrap();
    let data = sim.sample(30, 0).unwrap().data;
    let bad = [
        IdentifyOptions {
            step_tolerance: 0.0,
            ..IdentifyOptions::pose()
        },
        IdentifyOptions {
            max_iterations: 0,
            ..IdentifyOptions::pose()
        },
        IdentifyOptions {
            initial: Some(vec![0.0; 3]),
            ..IdentifyOptions::pose()
        },
        IdentifyOptions {
            robust: RobustLoss::Huber { k: -1.0 },
            ..IdentifyOptions::pose()
        },
        IdentifyOptions {
            weights: ta40_calib::system::Weights {
                position: f64::NAN,
                orientation: 1e-5,
            },
            ..IdentifyOptions::pose()
        },
    ];
    for o in bad {
        assert!(
            matches!(identify(&data, &o), Err(Error::InvalidOption { .. })),
            "{o:?}"
        );
    }
    let cfg = SimConfig {
        outliers: Some(Outliers {
            fraction: 2.0,
            position: 0.0,
            orientation: 0.0,
        }),
        ..gaussian(1)
    };
    assert!(Simulator::<Ta40>::new(cfg).is_err());
}

#[test]
fn calibrate_end_to_end_with_registration() {
    use ta40_calib::calibrate::{calibrate, CalibrationOptions};
    use ta40_calib::simulate::TrackerPlacement;
    let cfg = SimConfig {
        tracker: TrackerPlacement::Random,
        ..gaussian(67)
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let (train, test) = (
        sim.sample(120, 0).unwrap().data,
        sim.sample(60, 1).unwrap().data,
    );
    let options = CalibrationOptions {
        register: true,
        ..CalibrationOptions::default()
    };
    let mut seen = 0;
    let c = calibrate(&train, Some(&test), &options, &mut |_| seen += 1).unwrap();
    assert_eq!(seen, c.identification.history.len());
    let h = c.holdout.as_ref().unwrap();
    assert!(h.after.stats.position.rms <= 1.5 * 3f64.sqrt() * NOISE);
    let table = c.summary_table();
    eprintln!("{table}");
    assert_eq!(table.lines().count(), 7);
    assert!(table.contains("held-out after"));
    assert!(table.contains("outliers: 0 of 120 identification poses flagged"));
    let model = c.model().unwrap();
    assert!(model.registration.is_some());
    model.check::<Ta40>().unwrap();
}

#[test]
fn empty_and_extreme_data_are_errors_not_panics() {
    use ta40_calib::data::Sample;
    use ta40_calib::MeasurementSet;
    use ta40_model::nalgebra::{Isometry3, Vector3};
    let empty = MeasurementSet::<Ta40>::empty(Measurement::Pose);
    match identify(&empty, &IdentifyOptions::pose()) {
        Err(Error::TooFewRows(t)) => assert_eq!((t.poses, t.rows, t.parameters), (0, 0, 30)),
        other => panic!("{other:?}"),
    }
    assert!(ta40_calib::register::register(&empty).is_err());
    let huge = Isometry3::translation(1e300, -1e300, 1e300);
    let samples = (0..10)
        .map(|i| Sample::pose([0.1 * i as f64; 6], &huge))
        .collect();
    // Values whose squares overflow are refused when the set is made, naming the sample.
    let e = MeasurementSet::<Ta40>::new(Measurement::Pose, samples).unwrap_err();
    assert!(
        e.to_string().starts_with("sample 0: column `x`: 1e300"),
        "{e}"
    );
    let bad = Sample::<Ta40>::position([0.0; 6], Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(MeasurementSet::new(Measurement::Position, vec![bad]).is_err());
}
