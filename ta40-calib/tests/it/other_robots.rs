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

/// TALOS from its left sole to its left gripper: the six leg joints traversed up the URDF tree
/// (inverted), then the torso and the left arm down; 15 joints.
#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(
    urdf = "../urdf/talos_reduced.urdf",
    base = "left_sole_link",
    tip = "gripper_left_base_link"
)]
struct TalosSoleGripper;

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

#[test]
fn a_chain_up_and_down_the_tree_calibrates_to_the_noise_floor() {
    // 4 per revolute joint + 6 (full pose); the codegen tests check both counts against the
    // URDF chain's own numerical rank.
    assert_eq!(TalosSoleGripper::independent_count(Measurement::Pose), 66);
    for (seed, kind) in [(76, Measurement::Pose), (77, Measurement::Position)] {
        calibrates::<TalosSoleGripper>(seed, kind, TalosSoleGripper::independent_count(kind));
    }
    // Its URDF export would need corrections after the leg joints' motions: refused, not wrong.
    let eps = <<TalosSoleGripper as ErrorModel>::Errors as ta40_model::FixedVector>::zeros();
    let e = ta40_calib::export_urdf::calibrated_urdf::<TalosSoleGripper>(&eps, "x").unwrap_err();
    assert!(
        e.to_string().contains(
            "runs up the URDF tree (joint `leg_left_sole_fix_joint` leaves link `left_sole_link`"
        ),
        "{e}"
    );
}
