//! The runtime is generic: other generated arms (prismatic joints, no base errors) calibrate too.

use ta40_calib::identify::{identify, IdentifyOptions};
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator};
use ta40_calib::validate::compare;
use ta40_model::{ErrorModel, Measurement, Robot};

/// SCARA, RRPR (prismatic quill): 20 full-pose, 15 position-only parameters.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/scara.dh.yaml")]
struct Scara;

/// Stanford arm, RRPRRR.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/stanford.dh.yaml")]
struct Stanford;

/// The TA-40 calibrated relative to its own base (no E_0).
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(dh = "../urdf/ta40.dh.yaml", relative_to_base)]
struct Ta40Relative;

const NOISE: f64 = 10e-6;

fn calibrates<R: ErrorModel>(seed: u64, kind: Measurement, count: usize) {
    let cfg = SimConfig {
        seed,
        kind,
        noise: NoiseModel::Gaussian {
            position: NOISE,
            orientation: NOISE,
        },
        ..SimConfig::default()
    };
    let sim = Simulator::<R>::new(cfg).unwrap();
    let train = sim.sample(150, 0).unwrap().data;
    let test = sim.sample(100, 1).unwrap().data;
    let opts = IdentifyOptions {
        kind,
        ..IdentifyOptions::pose()
    };
    let id = identify(&train, &opts).unwrap();
    assert_eq!(id.estimate.len(), count, "{}", R::NAME);
    assert!(id.converged);
    let eq = sim.equivalent_reduced(kind).unwrap();
    for (p, e) in id.parameters().iter().zip(&eq) {
        assert!(
            ((p.value - e) / p.sigma).abs() <= 4.0,
            "{} {}: {} vs {e} ± {}",
            R::NAME,
            p.id,
            p.value,
            p.sigma
        );
    }
    let c = compare(&test, kind, &id.errors().unwrap()).unwrap();
    assert!(
        c.after.stats.position.rms <= 1.5 * 3f64.sqrt() * NOISE,
        "{}: {:?}",
        R::NAME,
        c.after.stats
    );
    assert!(c.improvement() >= 50.0, "{}: {}", R::NAME, c.improvement());
}

#[test]
fn scara() {
    calibrates::<Scara>(71, Measurement::Pose, 20);
    calibrates::<Scara>(72, Measurement::Position, 15);
}

#[test]
fn stanford() {
    calibrates::<Stanford>(73, Measurement::Pose, 28);
    calibrates::<Stanford>(74, Measurement::Position, 23);
}

#[test]
fn ta40_relative_to_base() {
    const { assert!(!Ta40Relative::BASE_ERRORS) };
    calibrates::<Ta40Relative>(
        75,
        Measurement::Pose,
        Ta40Relative::independent_count(Measurement::Pose),
    );
}
