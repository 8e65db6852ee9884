//! A simulated proxy of a real mobile manipulator measured by motion capture: the TIAGo
//! description (prismatic torso + 7 revolute joints, `base_footprint` → `arm_tool_link`),
//! geometric errors σ 1 mm / 1 mrad, joint compliance under gravity (the URDF's inertials,
//! stiffness 2·10³–1.5·10⁴ N·m/rad), a backlash of 0.5–2 mrad per joint whose side changes from
//! posture to posture, position-only mocap noise σ 0.3 mm; training postures in one region (the
//! middle half of each joint's range), held-out postures half inside it, half outside (drawn
//! from the whole range). Ignored in CI (a release run: `cargo test --release -p ta40-calib
//! --test real_proxy -- --ignored --nocapture`).

use ta40_calib::calibrate::{calibrate, CalibrationOptions};
use ta40_calib::data::{MeasurementSet, Sample};
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::model_selection::{calibrate_selected, SelectionOptions};
use ta40_calib::prepare::ParamSpec;
use ta40_calib::simulate::elastic::ElasticArm;
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator, TrackerPlacement, TrueErrors};
use ta40_calib::system::Weights;
use ta40_model::{Measurement, Robot, SplitMix64};

#[derive(Robot, Debug, Clone, Copy, Default, PartialEq, Eq)]
#[robot(
    urdf = "tests/data/tiago_no_hand.urdf",
    base = "base_footprint",
    tip = "arm_tool_link"
)]
struct Tiago;

const NOISE: f64 = 3e-4;
const BACKLASH: [f64; 8] = [0.0, 2e-3, 1.5e-3, 1e-3, 1e-3, 0.5e-3, 0.5e-3, 0.5e-3];

/// `n` postures with each joint in `[lo, hi]` of its range (fractions), measured on the
/// simulated arm with backlash on a random side per posture.
fn measure(
    sim: &Simulator<Tiago>,
    n: usize,
    seed: u64,
    region: (f64, f64),
) -> MeasurementSet<Tiago> {
    let mut g = SplitMix64::new(seed);
    let qs: Vec<[f64; 8]> = (0..n)
        .map(|_| {
            let mut q = [0.0; 8];
            for (v, j) in q.iter_mut().zip(Tiago::joints()) {
                let (a, b) = j.sample_range();
                *v = g.uniform((a + region.0 * (b - a), a + region.1 * (b - a)));
            }
            q
        })
        .collect();
    let data = sim.measure(&qs, seed).unwrap().data;
    // The encoders read the commanded side of the backlash: the arm sits ±b off it.
    let samples = data
        .iter()
        .map(|s| {
            let mut q = s.q;
            for (v, b) in q.iter_mut().zip(BACKLASH) {
                *v += if g.uniform((0.0, 1.0)) < 0.5 { -b } else { b };
            }
            Sample::<Tiago>::position(q, s.position)
        })
        .collect();
    MeasurementSet::new(Measurement::Position, samples).unwrap()
}

fn holdout_rms(c: &ta40_calib::calibrate::Calibration<Tiago>) -> f64 {
    c.holdout.as_ref().unwrap().after.stats.position.rms
}

#[test]
#[ignore = "release: the TIAGo proxy (a minute)"]
fn default_generalises_on_the_tiago_proxy() {
    let config = SimConfig {
        seed: 21,
        kind: Measurement::Position,
        true_errors: TrueErrors {
            sigma_translation: 1e-3,
            sigma_rotation: 1e-3,
        },
        noise: NoiseModel::Gaussian {
            position: NOISE,
            orientation: 0.0,
        },
        tracker: TrackerPlacement::World {
            position: [2.0, 0.0, 1.0],
        },
        write_sigma: false,
        ..SimConfig::default()
    };
    let mut arm = ElasticArm::default_for::<Tiago>().unwrap();
    arm.joint_stiffness = vec![0.0, 1.5e4, 1.5e4, 8e3, 8e3, 3e3, 3e3, 2e3];
    arm.bending_compliance = vec![0.0; 8];
    let sim = Simulator::<Tiago>::new(config)
        .unwrap()
        .with_elastic(arm)
        .unwrap();
    let train = measure(&sim, 200, 1, (0.25, 0.75));
    let inside = measure(&sim, 100, 2, (0.25, 0.75));
    let outside = measure(&sim, 100, 3, (0.0, 1.0));
    let options = CalibrationOptions {
        identify: IdentifyOptions {
            weights: Weights {
                position: NOISE,
                orientation: 1.0,
            },
            ..IdentifyOptions::position()
        },
        ..CalibrationOptions::default()
    };
    let selection = SelectionOptions {
        tolerance: Some((1e-3, 1e-3)),
    };
    let (c, s) =
        calibrate_selected(&train, Some(&inside), &options, &selection, &mut |_| {}).unwrap();
    let s = s.unwrap();
    let (d, _) =
        calibrate_selected(&train, Some(&outside), &options, &selection, &mut |_| {}).unwrap();
    let mut table = String::new();
    let mut best = [f64::INFINITY; 2];
    for cand in &s.candidates {
        let o = CalibrationOptions {
            params: ParamSpec::Linear(cand.spec.clone()),
            ..options.clone()
        };
        let a = holdout_rms(&calibrate(&train, Some(&inside), &o, &mut |_| {}).unwrap());
        let b = holdout_rms(&calibrate(&train, Some(&outside), &o, &mut |_| {}).unwrap());
        table += &format!(
            "{:<40} inside {:8.1} µm  outside {:8.1} µm\n",
            cand.name,
            a * 1e6,
            b * 1e6
        );
        best = [best[0].min(a), best[1].min(b)];
    }
    let (a, b) = (holdout_rms(&c), holdout_rms(&d));
    println!(
        "{}{table}default: inside {:.1} µm, outside {:.1} µm\n{}\n{}",
        s.table(),
        a * 1e6,
        b * 1e6,
        s.prediction_line(Some(a)),
        s.prediction_line(Some(b))
    );
    assert!(a <= 1.05 * best[0], "inside: {a} vs best {}", best[0]);
    assert!(b <= 1.05 * best[1], "outside: {b} vs best {}", best[1]);
    // The cross-validated prediction of the held-out error (it includes the floor the
    // geometric model cannot represent) within 15 % of the measured one, on both strata.
    // The floor: backlash up to 2 mrad at ~0.8 m and compliance, far above the 0.3 mm noise.
    let floor = s.floor(NOISE);
    println!("unmodelled floor {:.1} µm per coordinate", floor * 1e6);
    assert!(floor > 2.0 * NOISE, "{floor}");
    let (p_in, p_out) = s.predicted();
    assert!(
        (p_in / a - 1.0).abs() < 0.15,
        "inside: predicted {p_in}, measured {a}"
    );
    assert!(
        (p_out / b - 1.0).abs() < 0.15,
        "outside: predicted {p_out}, measured {b}"
    );
}
