//! The calibration core's acceptance tests on the TA-40: accuracy against the noise floor,
//! both measurement kinds, large errors, and the source's linear step.
//!
//! Noise level: the data has σ = 10 µm per position coordinate (10 µrad per orientation
//! component), so the noise vector's RMS length — the held-out RMS of `‖Δp‖` that a perfect model
//! reaches — is `√3·σ`. "≤ 1.5 × the noise level" is asserted against that floor.
//!
//! True reduced errors: `reduce_pose(ε_true)` is the first-order equivalent of the true arm;
//! with exact error transforms the arm is reproduced exactly by a slightly different ε*
//! ([`Simulator::equivalent_reduced`]), O(ε²) away — about 1–5 µm here, several σ. The
//! statistical test (every |z| ≤ 4) is made against the equivalent vector, and the distance to
//! `reduce(ε_true)` is checked to be that second-order term.

use ta40_calib::diagnostics::RankDeficiency;
use ta40_calib::identify::{identify, IdentifyOptions, Method};
use ta40_calib::register::register;
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator, TrackerPlacement, TrueErrors};
use ta40_calib::validate::compare;
use ta40_calib::{Error, MeasurementSet};
use ta40_model::{ErrorModel, Measurement, Ta40};

const NOISE: f64 = 10e-6;

fn noise_level() -> f64 {
    3f64.sqrt() * NOISE
}

fn config(seed: u64, kind: Measurement, err: f64) -> SimConfig {
    SimConfig {
        seed,
        kind,
        true_errors: TrueErrors {
            sigma_translation: err,
            sigma_rotation: err,
        },
        noise: NoiseModel::Gaussian {
            position: NOISE,
            orientation: NOISE,
        },
        ..SimConfig::default()
    }
}

fn options(kind: Measurement) -> IdentifyOptions {
    IdentifyOptions {
        kind,
        ..IdentifyOptions::pose()
    }
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn recovers(kind: Measurement, seed: u64, count: usize) {
    let sim = Simulator::<Ta40>::new(config(seed, kind, 1e-3)).unwrap();
    let train = sim.sample(200, 0).unwrap().data;
    let holdout = sim.sample(200, 1).unwrap().data;
    let id = identify(&train, &options(kind)).unwrap();
    assert!(id.converged, "{:?}", id.termination);
    assert_eq!(id.estimate.len(), count);
    assert_eq!(id.ids(), Ta40::kept(kind));

    let equivalent = sim.equivalent_reduced(kind).unwrap();
    let first_order = sim.true_reduced(kind);
    for ((p, e), r) in id.parameters().iter().zip(&equivalent).zip(&first_order) {
        let z = (p.value - e) / p.sigma;
        assert!(
            z.abs() <= 4.0,
            "{}: estimate {} equivalent {e} σ {} z {z}",
            p.id,
            p.value,
            p.sigma
        );
        // Against reduce(ε_true): within 4σ plus the second-order term.
        assert!((p.value - r).abs() <= 4.0 * p.sigma + (e - r).abs());
    }
    // The second-order term is small against the errors themselves (1 mm / 1 mrad).
    assert!(max_abs_diff(&equivalent, &first_order) < 2e-5);
    assert!((0.7..1.3).contains(&id.sigma0), "σ̂ = {}", id.sigma0);

    let c = compare(&holdout, kind, &id.errors().unwrap()).unwrap();
    let (before, after) = (c.before.stats.position.rms, c.after.stats.position.rms);
    eprintln!(
        "{kind:?}: held-out RMS ‖Δp‖ {before:.3e} → {after:.3e} m ({:.2}× the noise floor), {} iterations",
        after / noise_level(),
        id.iterations
    );
    assert!(after <= 1.5 * noise_level(), "after {after}");
    assert!(before >= 50.0 * after, "before {before} after {after}");
    if kind == Measurement::Pose {
        let o = c.after.stats.orientation.unwrap();
        assert!(o.rms <= 1.5 * 3f64.sqrt() * NOISE, "orientation {}", o.rms);
    }
}

#[test]
fn full_pose_recovers_the_reduced_errors() {
    recovers(Measurement::Pose, 11, 30);
}

#[test]
fn position_only_recovers_its_25_parameters() {
    recovers(Measurement::Position, 12, 25);
}

/// `equivalent − reduce(ε)` is the linearisation of the reduction: second order in ε.
#[test]
fn equivalent_and_first_order_reduction_differ_at_second_order() {
    let cfg = config(5, Measurement::Pose, 1e-3);
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let gap = |scale: f64| {
        let mut eps = *sim.true_errors();
        eps.as_mut().iter_mut().for_each(|v| *v *= scale);
        let s = Simulator::<Ta40>::with_errors(cfg, eps).unwrap();
        let e = s.equivalent_reduced(Measurement::Pose).unwrap();
        max_abs_diff(&e, &s.true_reduced(Measurement::Pose))
    };
    let (g1, g2) = (gap(1.0), gap(0.5));
    assert!(g1 > 1e-7, "{g1}");
    let ratio = g1 / g2;
    assert!((3.5..4.5).contains(&ratio), "ratio {ratio}");
}

#[test]
fn large_errors_need_iterations_and_converge_to_the_noise_floor() {
    let sim = Simulator::<Ta40>::new(config(21, Measurement::Pose, 10e-3)).unwrap();
    let train = sim.sample(200, 0).unwrap().data;
    let holdout = sim.sample(200, 1).unwrap().data;
    for method in [Method::LevenbergMarquardt, Method::GaussNewton] {
        let it = identify(&train, &options(Measurement::Pose).with_method(method)).unwrap();
        assert!(
            it.converged && it.iterations <= 10,
            "{method:?}: {:?}",
            it.history
        );
        let lin = identify(
            &train,
            &options(Measurement::Pose).with_method(Method::Linear),
        )
        .unwrap();
        assert_eq!(lin.iterations, 1);
        let it_fit = it.final_record().rms_position;
        let lin_fit = lin.final_record().rms_position;
        // Iterative: at the noise floor on the identification set and on held-out poses.
        assert!(it_fit <= 1.5 * noise_level(), "{it_fit}");
        let c_it = compare(&holdout, Measurement::Pose, &it.errors().unwrap()).unwrap();
        let c_lin = compare(&holdout, Measurement::Pose, &lin.errors().unwrap()).unwrap();
        eprintln!(
            "10 mm / 10 mrad, {method:?}: {} iterations, fit {it_fit:.3e} m, held-out {:.3e} m; \
             one linear step: fit {lin_fit:.3e} m, held-out {:.3e} m",
            it.iterations, c_it.after.stats.position.rms, c_lin.after.stats.position.rms
        );
        assert!(c_it.after.stats.position.rms <= 1.5 * noise_level());
        // One linear step: visibly above it.
        assert!(
            lin_fit >= 5.0 * it_fit,
            "linear {lin_fit} iterative {it_fit}"
        );
        assert!(c_lin.after.stats.position.rms >= 5.0 * c_it.after.stats.position.rms);
    }
}

#[test]
fn registration_recovers_a_random_tracker_frame() {
    let cfg = SimConfig {
        seed: 31,
        true_errors: TrueErrors {
            sigma_translation: 0.0,
            sigma_rotation: 0.0,
        },
        noise: NoiseModel::None,
        tracker: TrackerPlacement::Random,
        ..SimConfig::default()
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let truth = sim.tracker_from_world().unwrap();
    assert!(truth.translation.vector.norm() > 1.0);
    let data = sim.sample(50, 0).unwrap().data;
    let reg = register(&data).unwrap();
    let d = reg.tracker_from_world.inverse() * truth;
    assert!(
        d.translation.vector.norm() < 1e-9,
        "{}",
        d.translation.vector.norm()
    );
    assert!(d.rotation.angle() < 1e-9, "{}", d.rotation.angle());
    assert!(reg.fit.rms < 1e-9);
    // Back in the world frame the data matches the nominal arm.
    let world = reg.to_world(&data);
    for s in world.iter() {
        assert!((s.position - Ta40::fk(&s.q).translation.vector).norm() < 1e-9);
    }
}

#[test]
fn registration_then_identification_in_a_tracker_frame() {
    let cfg = SimConfig {
        tracker: TrackerPlacement::Random,
        ..config(32, Measurement::Pose, 1e-3)
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let train = sim.sample(200, 0).unwrap().data;
    let holdout = sim.sample(100, 1).unwrap().data;
    let reg = register(&train).unwrap();
    let id = identify(&reg.to_world(&train), &options(Measurement::Pose)).unwrap();
    assert!(id.converged);
    // E_0 absorbs the registration's remainder: held-out data in the same tracker frame fits.
    let c = compare(
        &reg.to_world(&holdout),
        Measurement::Pose,
        &id.errors().unwrap(),
    )
    .unwrap();
    assert!(c.after.stats.position.rms <= 1.5 * noise_level());
}

fn rank_error(set: &MeasurementSet<Ta40>, kind: Measurement) -> RankDeficiency {
    match identify(set, &options(kind)) {
        Err(Error::RankDeficient(r)) => r,
        other => panic!("expected a rank deficiency, got {other:?}"),
    }
}

#[test]
fn too_few_poses_is_an_error_naming_the_poses_needed() {
    // Fewer rows than parameters, and exactly as many (no redundancy: σ would be 0/0).
    let sim = Simulator::<Ta40>::new(config(41, Measurement::Pose, 1e-3)).unwrap();
    for (poses, more) in [(4, 2), (5, 1)] {
        let data = sim.sample(poses, 0).unwrap().data;
        match identify(&data, &options(Measurement::Pose)) {
            Err(Error::TooFewRows(t)) => {
                assert_eq!((t.rows, t.parameters), (6 * poses, 30));
                let msg = t.to_string();
                assert!(
                    msg.contains(&format!("at least 6 poses ({more} more)")),
                    "{msg}"
                );
            }
            other => panic!("expected too few rows, got {other:?}"),
        }
    }
}

#[test]
fn a_joint_that_never_moves_is_an_error_naming_parameters() {
    let sim = Simulator::<Ta40>::new(config(42, Measurement::Pose, 1e-3)).unwrap();
    let mut qs = sim.sample(100, 0).unwrap().data.configurations();
    qs.iter_mut().for_each(|q| q[5] = 0.3);
    let data = sim.measure(&qs, 0).unwrap().data;
    let r = rank_error(&data, Measurement::Pose);
    assert!(r.rank < r.parameters);
    let names = r.names();
    // Frame 5 and frame 6 errors then act alike: the message names errors of those frames.
    assert!(
        names.iter().all(|n| n.ends_with('5') || n.ends_with('6')),
        "{names:?}"
    );
    let msg = Error::RankDeficient(r).to_string();
    assert!(msg.contains("cannot identify"), "{msg}");
    eprintln!("{msg}");
}
