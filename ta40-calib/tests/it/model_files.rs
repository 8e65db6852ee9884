//! YAML files: the calibrated model and the simulation's ground truth.

use ta40_calib::identify::{identify, IdentifyOptions};
use ta40_calib::simulate::{GroundTruth, NoiseModel, SimConfig, Simulator, TrackerPlacement};
use ta40_calib::{CalibratedModel, Error, Overwrite};
use ta40_model::{ErrorModel, Measurement, Ta40};

fn tempdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("ta40-calib-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn calibrated(kind: Measurement) -> (CalibratedModel, ta40_calib::Identification<Ta40>) {
    let cfg = SimConfig {
        seed: 51,
        kind,
        noise: NoiseModel::Gaussian {
            position: 1e-5,
            orientation: 1e-5,
        },
        ..SimConfig::default()
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let data = sim.sample(80, 0).unwrap().data;
    let opts = IdentifyOptions {
        kind,
        ..IdentifyOptions::pose()
    };
    let id = identify(&data, &opts).unwrap();
    (CalibratedModel::from_identification(&id).unwrap(), id)
}

#[test]
fn calibrated_model_round_trips_and_reproduces_the_fk() {
    let dir = tempdir("model");
    for kind in [Measurement::Pose, Measurement::Position] {
        let (model, id) = calibrated(kind);
        assert_eq!(model.parameters.len(), Ta40::independent_count(kind));
        assert_eq!(model.errors.len(), Ta40::N_ERRORS);
        let path = dir.join(format!("{kind:?}.yaml"));
        model.write_yaml(&path, Overwrite::Never).unwrap();
        // Outputs go to new paths only.
        assert!(matches!(
            model.write_yaml(&path, Overwrite::Never),
            Err(Error::OutputExists(_))
        ));
        let back = CalibratedModel::read_yaml::<Ta40>(&path).unwrap();
        assert_eq!(back, model);
        assert_eq!(back.estimate(), id.estimate);
        let q = [0.1, 0.2, -0.3, 0.4, 0.5, 0.6];
        let a = back.fk::<Ta40>(&q).unwrap();
        let b = Ta40::fk_with_errors(&q, &id.errors().unwrap());
        assert_eq!(a, b);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.contains("name: εx0") || text.contains("name: \"εx0\""),
            "{text}"
        );
    }
}

#[test]
fn model_files_are_checked_against_the_robot() {
    let (model, _) = calibrated(Measurement::Pose);
    let text = model.to_yaml();
    let p = std::path::Path::new("m.yaml");
    assert!(CalibratedModel::from_yaml::<Ta40>(&text, p).is_ok());

    let unknown = format!("{text}extra: 1\n");
    let e = CalibratedModel::from_yaml::<Ta40>(&unknown, p).unwrap_err();
    assert!(matches!(e, Error::Yaml { .. }), "{e}");
    assert!(e.to_string().contains("extra"), "{e}");

    let other = text.replacen(&format!("robot: {}", Ta40::NAME), "robot: UR5", 1);
    assert_ne!(other, text);
    let e = CalibratedModel::from_yaml::<Ta40>(&other, p).unwrap_err();
    assert!(
        matches!(e.root(), Error::ModelMismatch { what: "robot", .. }),
        "{e}"
    );
    // The file and the line of the field.
    assert!(e.to_string().starts_with("m.yaml: line 1: robot:"), "{e}");

    let mut renamed = model.clone();
    renamed.parameters[3].name = "εz1".into();
    let e = renamed.check::<Ta40>().unwrap_err();
    assert!(e.to_string().contains("parameters"), "{e}");

    let mut short = model.clone();
    short.errors.pop();
    assert!(short.full_errors::<Ta40>().is_err());

    let mut nan = model;
    nan.parameters[0].value = f64::NAN;
    assert!(nan.check::<Ta40>().is_err());
}

#[test]
fn ground_truth_round_trips() {
    let dir = tempdir("truth");
    let cfg = SimConfig {
        seed: 52,
        tracker: TrackerPlacement::Random,
        outliers: Some(ta40_calib::simulate::Outliers {
            fraction: 0.1,
            position: 1e-3,
            orientation: 1e-3,
        }),
        ..SimConfig::default()
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let s = sim.sample(30, 0).unwrap();
    assert_eq!(s.outliers.len(), 3);
    let truth = sim.ground_truth(&s).unwrap();
    let path = dir.join("truth.yaml");
    truth.write_yaml(&path, Overwrite::Never).unwrap();
    let back = GroundTruth::read_yaml(&path).unwrap();
    assert_eq!(back, truth);
    assert_eq!(back.errors::<Ta40>().unwrap(), *sim.true_errors());
    assert_eq!(back.config, cfg);
    assert_eq!(back.true_reduced_pose.len(), 30);
    assert_eq!(back.true_reduced_position.len(), 25);
    let t = back.tracker_from_world.unwrap().to_isometry();
    let d = t.inverse() * sim.tracker_from_world().unwrap();
    assert!(d.translation.vector.norm() < 1e-15 && d.rotation.angle() < 1e-15);
    // Data and truth written side by side; the data file is new too.
    s.data
        .write_csv(dir.join("m.csv"), Overwrite::Never)
        .unwrap();
}

/// A hand-edited model: a value changed in `parameters` but not in `errors` (or the other way)
/// is refused on load, naming both values; the unedited file loads.
#[test]
fn parameters_and_errors_are_cross_checked_on_load() {
    let (model, _) = calibrated(Measurement::Pose);
    let text = model.to_yaml();
    let path = std::path::Path::new("m.yaml");
    assert!(CalibratedModel::from_yaml::<Ta40>(&text, path).is_ok());
    let mut edited = model.clone();
    edited.parameters[3].value += 1e-3;
    let changed = edited.to_yaml();
    let e = CalibratedModel::from_yaml::<Ta40>(&changed, path)
        .unwrap_err()
        .to_string();
    assert!(e.contains("is not the expansion of `parameters`"), "{e}");
}
