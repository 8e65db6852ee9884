//! The parametrisation seam: joint offsets only, fixed parameters and priors plug into the same
//! identification. The truth here is physical, not drawn from the model's ε: the "real" arm is
//! the nominal arm whose encoders read `q − δ` (zero offsets δ), measured with Gaussian noise.

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use ta40_calib::data::{MeasurementSet, Sample};
use ta40_calib::identify::{identify, identify_with, IdentifyOptions};
use ta40_calib::param::{Geometric, Linear};
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator};
use ta40_calib::system::Weights;
use ta40_model::{ErrorModel, Measurement, Robot, SplitMix64, Ta40};

const NOISE: f64 = 5e-6;
const OFFSETS: [f64; 6] = [1.2e-3, -0.8e-3, 0.5e-3, 2.0e-3, -1.5e-3, 0.7e-3];

/// `n` poses of the TA-40 whose joint i is really at `q_i + OFFSETS[i]`, with noise.
fn offset_arm(n: usize, seed: u64) -> MeasurementSet<Ta40> {
    let mut g = SplitMix64::new(seed);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, NOISE).unwrap();
    let samples = (0..n)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(Ta40::joints()) {
                *v = g.uniform(j.sample_range());
            }
            let mut real = q;
            for (r, d) in real.iter_mut().zip(OFFSETS) {
                *r += d;
            }
            let t = Ta40::fk(&real);
            let dp = Vector3::from_fn(|_, _| noise.sample(&mut rng));
            let dr = Vector3::from_fn(|_, _| noise.sample(&mut rng));
            let measured = Translation3::from(dp) * t;
            let measured = nalgebra::Isometry3::from_parts(
                measured.translation,
                UnitQuaternion::from_scaled_axis(dr) * measured.rotation,
            );
            Sample::pose(q, &measured)
        })
        .collect();
    MeasurementSet::new(Measurement::Pose, samples).unwrap()
}

fn options() -> IdentifyOptions {
    IdentifyOptions {
        weights: Weights {
            position: NOISE,
            orientation: NOISE,
        },
        ..IdentifyOptions::pose()
    }
}

#[test]
fn joint_offsets_only_recover_the_offsets() {
    let data = offset_arm(60, 7);
    let params = Linear::joint_offsets::<Ta40>(Measurement::Pose).unwrap();
    let id = identify_with(&data, &Measurement::Pose, &params, &options(), &mut |_| {}).unwrap();
    assert!(id.converged);
    assert_eq!(id.unknowns.len(), 6);
    for (u, truth) in id.unknowns.iter().zip(OFFSETS) {
        assert_eq!(u.name.chars().next(), Some('δ'));
        let z = (u.value - truth) / u.sigma;
        assert!(
            z.abs() <= 4.0,
            "{}: {} vs {truth} ± {}",
            u.name,
            u.value,
            u.sigma
        );
    }
    assert!((0.7..1.4).contains(&id.sigma0), "σ̂ = {}", id.sigma0);
    // The identified ε* reproduces the real arm: held-out poses to the noise floor.
    let test = offset_arm(40, 8);
    let c = ta40_calib::validate::compare(&test, Measurement::Pose, &id.errors().unwrap()).unwrap();
    assert!(
        c.after.stats.position.rms < 3.0 * NOISE * 3f64.sqrt(),
        "{:?}",
        c.after.stats
    );
    assert!(c.before.stats.position.rms > 100.0 * c.after.stats.position.rms);
}

#[test]
fn relative_to_base_models_refuse_joint_offsets_naming_joint_1() {
    #[derive(Robot, Debug, Clone, Copy)]
    #[robot(dh = "../urdf/ta40.dh.yaml", relative_to_base)]
    struct Ta40Relative;
    let e = Linear::joint_offsets::<Ta40Relative>(Measurement::Pose).unwrap_err();
    assert!(e.to_string().contains("shoulder_azimuth"), "{e}");
}

fn geometric_campaign(seed: u64) -> (Simulator<Ta40>, MeasurementSet<Ta40>, MeasurementSet<Ta40>) {
    let cfg = SimConfig {
        seed,
        noise: NoiseModel::Gaussian {
            position: NOISE,
            orientation: NOISE,
        },
        write_sigma: false,
        ..SimConfig::default()
    };
    let sim = Simulator::<Ta40>::new(cfg).unwrap();
    let train = sim.sample(40, 0).unwrap().data;
    let test = sim.sample(100, 1).unwrap().data;
    (sim, train, test)
}

#[test]
fn fixed_parameters_keep_their_values_and_the_rest_is_identified() {
    let (sim, train, _) = geometric_campaign(41);
    let truth = sim.equivalent_reduced(Measurement::Pose).unwrap();
    let kept = Ta40::kept(Measurement::Pose);
    let fixed = [
        (kept[0].to_string(), truth[0]),
        (kept[7].to_string(), truth[7]),
    ];
    let fixed: Vec<(&str, f64)> = fixed.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let params = Linear::with_fixed::<Ta40>(Measurement::Pose, &fixed).unwrap();
    let id = identify_with(&train, &Measurement::Pose, &params, &options(), &mut |_| {}).unwrap();
    assert_eq!(id.unknowns.len(), kept.len() - 2);
    assert_eq!((id.estimate[0], id.sigma[0]), (truth[0], 0.0));
    assert_eq!((id.estimate[7], id.sigma[7]), (truth[7], 0.0));
    for (k, (e, t)) in id.estimate.iter().zip(&truth).enumerate() {
        if k != 0 && k != 7 {
            assert!(
                ((e - t) / id.sigma[k]).abs() <= 4.5,
                "{}: {e} vs {t}",
                kept[k]
            );
        }
    }
    // A name that is not an independent error of the model is refused by name.
    let e = Linear::with_fixed::<Ta40>(Measurement::Pose, &[("εz0", 0.0)]).unwrap_err();
    assert!(e.to_string().contains("εz0"), "{e}");
}

#[test]
fn a_prior_at_the_truth_tightens_and_never_hurts() {
    let (sim, train, test) = geometric_campaign(42);
    let truth = sim.equivalent_reduced(Measurement::Pose).unwrap();
    let plain = identify(&train, &options()).unwrap();
    // The worst-determined parameter gets a prior at its true value with σ a fifth of its own.
    let (k, _) = plain
        .sigma
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap();
    let name = Ta40::kept(Measurement::Pose)[k].to_string();
    let params = Linear::with_fixed::<Ta40>(Measurement::Pose, &[])
        .unwrap()
        .with_prior(&name, truth[k], plain.sigma[k] / 5.0)
        .unwrap();
    let map = identify_with(&train, &Measurement::Pose, &params, &options(), &mut |_| {}).unwrap();
    assert!(
        map.sigma[k] < 0.3 * plain.sigma[k],
        "{} vs {}",
        map.sigma[k],
        plain.sigma[k]
    );
    assert!((map.estimate[k] - truth[k]).abs() <= 4.0 * map.sigma[k]);
    let rms = |e: &<Ta40 as ErrorModel>::Errors| {
        ta40_calib::validate::compare(&test, Measurement::Pose, e)
            .unwrap()
            .after
            .stats
            .position
            .rms
    };
    let (with, without) = (rms(&map.errors().unwrap()), rms(&plain.errors().unwrap()));
    assert!(with <= without * 1.02, "{with} vs {without}");
    // Geometric through the general entry point is the plain identification.
    let g = Geometric {
        observation: Measurement::Pose,
    };
    let same = identify_with(&train, &Measurement::Pose, &g, &options(), &mut |_| {}).unwrap();
    assert_eq!(same.estimate, plain.estimate);
}
