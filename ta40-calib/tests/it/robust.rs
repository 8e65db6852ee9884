//! Robust identification by default: gross outliers are flagged by line and do not
//! spoil the calibration; clean data gives the least-squares result with nothing flagged.
//! The truth is the simulator's: its outliers are added to the measurement after the noise,
//! independent of any model.

use ta40_calib::calibrate::{calibrate, Calibration, CalibrationOptions};
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::robust::RobustLoss;
use ta40_calib::simulate::{Outliers, SimConfig, Simulator};
use ta40_calib::MeasurementSet;
use ta40_model::Ta40;

const GROSS: Outliers = Outliers {
    fraction: 0.05,
    position: 3e-3,
    orientation: 3e-3,
};

fn sim(seed: u64, outliers: Option<Outliers>) -> Simulator<Ta40> {
    Simulator::new(SimConfig {
        seed,
        outliers,
        ..SimConfig::default()
    })
    .unwrap()
}

fn run(
    train: &MeasurementSet<Ta40>,
    holdout: &MeasurementSet<Ta40>,
    options: &CalibrationOptions,
) -> Calibration<Ta40> {
    calibrate(train, Some(holdout), options, &mut |_| {}).unwrap()
}

fn holdout_rms(c: &Calibration<Ta40>) -> f64 {
    c.holdout.as_ref().unwrap().after.stats.position.rms
}

/// 5 % outliers of 3 mm / 3 mrad in 200 poses, 20 seeds: every planted outlier flagged, no clean
/// row flagged (at the default threshold, also on the clean set), held-out RMS within 1.2× the
/// clean calibration's; least squares on the same data is far worse.
#[test]
fn five_percent_gross_outliers_on_20_seeds() {
    let default = CalibrationOptions::default();
    let l2 = CalibrationOptions {
        identify: IdentifyOptions {
            robust: RobustLoss::None,
            ..IdentifyOptions::pose()
        },
        ..CalibrationOptions::default()
    };
    let (mut worst_ratio, mut max_clean_z, mut clean_rows) = (0.0f64, 0.0f64, 0usize);
    for seed in 1..=20 {
        let clean_sim = sim(seed, None);
        let clean = clean_sim.sample(200, 0).unwrap().data;
        let holdout = clean_sim.sample(100, 1).unwrap().data;
        let dirty = sim(seed, Some(GROSS)).sample(200, 0).unwrap();
        assert_eq!(dirty.outliers.len(), 10);
        // The planted errors are exactly 3 mm on the measured position, nothing else changed.
        for (i, (d, c)) in dirty.data.iter().zip(clean.iter()).enumerate() {
            let off = (d.position - c.position).norm();
            if dirty.outliers.contains(&i) {
                assert!((off - 3e-3).abs() < 1e-12, "seed {seed} pose {i}: {off}");
            } else {
                assert_eq!(d, c, "seed {seed} pose {i}");
            }
        }
        let base = run(&clean, &holdout, &default);
        assert!(
            base.outliers.identification.is_empty(),
            "seed {seed}: clean rows flagged: {:?}",
            base.outliers.identification
        );
        let c = run(&dirty.data, &holdout, &default);
        let flagged: Vec<usize> = c.outliers.identification.iter().map(|f| f.index).collect();
        assert_eq!(flagged, dirty.outliers, "seed {seed}");
        let ratio = holdout_rms(&c) / holdout_rms(&base);
        assert!(
            ratio <= 1.2,
            "seed {seed}: held-out {ratio}× the clean result"
        );
        worst_ratio = worst_ratio.max(ratio);
        for (i, z) in c.identification.standardised.iter().enumerate() {
            if !dirty.outliers.contains(&i) {
                max_clean_z = max_clean_z.max(*z);
                clean_rows += 1;
            }
        }
        for z in &base.identification.standardised {
            max_clean_z = max_clean_z.max(*z);
            clean_rows += 1;
        }
        if seed <= 3 {
            let ls = run(&dirty.data, &holdout, &l2);
            assert!(
                holdout_rms(&ls) > 2.0 * holdout_rms(&base),
                "seed {seed}: least squares is not spoilt"
            );
        }
    }
    eprintln!(
        "worst held-out ratio {worst_ratio:.3}; largest clean standardised residual {max_clean_z:.2} \
         over {clean_rows} clean rows"
    );
}

/// `--exclude-outliers`: the refit without the flagged poses is the clean set's least-squares
/// fit minus those poses; the flags are the first fit's.
#[test]
fn excluding_outliers_refits_without_them() {
    let dirty = sim(5, Some(GROSS)).sample(200, 0).unwrap();
    let holdout = sim(5, None).sample(100, 1).unwrap().data;
    let options = CalibrationOptions {
        exclude_outliers: true,
        ..CalibrationOptions::default()
    };
    let c = run(&dirty.data, &holdout, &options);
    assert!(c.outliers.excluded);
    assert_eq!(c.outliers.identification.len(), 10);
    assert_eq!(c.identification.diagnostics.poses, 190);
    let keep: Vec<usize> = (0..200).filter(|i| !dirty.outliers.contains(i)).collect();
    let direct = run(
        &dirty.data.subset(&keep),
        &holdout,
        &CalibrationOptions::default(),
    );
    for (a, b) in c
        .identification
        .estimate
        .iter()
        .zip(&direct.identification.estimate)
    {
        assert_eq!(a, b);
    }
}

/// Clean data: the default (Huber) fit is the least-squares fit, bit for bit.
#[test]
fn clean_data_gives_the_least_squares_fit() {
    let s = sim(1, None);
    let data = s.sample(200, 0).unwrap().data;
    let holdout = s.sample(100, 1).unwrap().data;
    let robust = run(&data, &holdout, &CalibrationOptions::default());
    let l2 = run(
        &data,
        &holdout,
        &CalibrationOptions {
            identify: IdentifyOptions {
                robust: RobustLoss::None,
                ..IdentifyOptions::pose()
            },
            ..CalibrationOptions::default()
        },
    );
    assert_eq!(robust.identification.estimate, l2.identification.estimate);
    assert_eq!(robust.identification.sigma, l2.identification.sigma);
    assert!(robust.identification.pose_weights.iter().all(|&w| w == 1.0));
    assert!(!robust.identification.history.iter().any(|h| h.robust));
}

/// Position-only data (3 rows per pose, the larger false-positive rate, `P(χ²_3 > 27)` ≈ 6e-6):
/// on 10 seeds, 3 mm outliers all flagged, no clean pose flagged, held-out within 1.2×.
#[test]
fn position_only_outliers_on_10_seeds() {
    let mut max_clean_z = 0.0f64;
    for seed in 101..=110 {
        let cfg = |outliers| SimConfig {
            seed,
            outliers,
            kind: ta40_model::Measurement::Position,
            ..SimConfig::default()
        };
        let clean_sim = Simulator::<Ta40>::new(cfg(None)).unwrap();
        let clean = clean_sim.sample(200, 0).unwrap().data;
        let holdout = clean_sim.sample(100, 1).unwrap().data;
        let dirty = Simulator::<Ta40>::new(cfg(Some(GROSS)))
            .unwrap()
            .sample(200, 0)
            .unwrap();
        let options = CalibrationOptions {
            identify: IdentifyOptions::position(),
            ..CalibrationOptions::default()
        };
        let base = run(&clean, &holdout, &options);
        assert!(base.outliers.identification.is_empty(), "seed {seed}");
        let c = run(&dirty.data, &holdout, &options);
        let flagged: Vec<usize> = c.outliers.identification.iter().map(|f| f.index).collect();
        assert_eq!(flagged, dirty.outliers, "seed {seed}");
        let ratio = holdout_rms(&c) / holdout_rms(&base);
        assert!(ratio <= 1.2, "seed {seed}: {ratio}");
        max_clean_z = base
            .identification
            .standardised
            .iter()
            .fold(max_clean_z, |m, z| m.max(*z));
    }
    eprintln!("position only: largest clean standardised residual {max_clean_z:.2}");
}

/// The model's RMS position error against a noise-free truth (1000 configurations of another
/// stream of the same simulated arm), metres.
fn model_error(c: &Calibration<Ta40>, seed: u64) -> f64 {
    let truth = Simulator::<Ta40>::new(SimConfig {
        seed,
        noise: ta40_calib::simulate::NoiseModel::None,
        ..SimConfig::default()
    })
    .unwrap()
    .sample(1000, 1)
    .unwrap()
    .data;
    let eps = c.identification.errors().unwrap();
    let ss: f64 = truth
        .iter()
        .map(|s| {
            let p = <Ta40 as ta40_model::ErrorModel>::fk_with_errors(&s.q, &eps);
            (p.translation.vector - s.position).norm_squared()
        })
        .sum();
    (ss / truth.len() as f64).sqrt()
}

/// 5 % gross errors of 1–10 mm with the default options: the model against a noise-free truth
/// within 1.2× the clean run's. Huber alone keeps each gross pose's pull at k σ (up to 2× the
/// clean model error); the Hampel stage after it drops them. Returns the ratios.
fn gross_errors_leave_no_pull(seeds: std::ops::RangeInclusive<u64>) -> Vec<f64> {
    let mut ratios = Vec::new();
    for seed in seeds {
        let size = 1e-3 + 9e-3 * ((seed * 7919) % 100) as f64 / 99.0;
        let gross = Outliers {
            fraction: 0.05,
            position: size,
            orientation: size,
        };
        let clean_sim = sim(seed, None);
        let clean = clean_sim.sample(200, 0).unwrap().data;
        let holdout = clean_sim.sample(100, 1).unwrap().data;
        let dirty = sim(seed, Some(gross)).sample(200, 0).unwrap();
        let base = run(&clean, &holdout, &CalibrationOptions::default());
        assert!(base.identification.redescending.is_none(), "seed {seed}");
        let c = run(&dirty.data, &holdout, &CalibrationOptions::default());
        let flagged: Vec<usize> = c.outliers.identification.iter().map(|f| f.index).collect();
        assert_eq!(flagged, dirty.outliers, "seed {seed}");
        for &i in &dirty.outliers {
            assert_eq!(
                c.identification.pose_weights[i], 0.0,
                "seed {seed} pose {i}"
            );
        }
        let ratio = model_error(&c, seed) / model_error(&base, seed);
        assert!(
            ratio <= 1.2,
            "seed {seed} ({size} m): model error {ratio}× the clean run's"
        );
        ratios.push(ratio);
    }
    ratios
}

/// The CI-sized check (3 seeds).
#[test]
fn gross_errors_leave_no_pull_on_the_model() {
    gross_errors_leave_no_pull(1..=3);
}

/// The acceptance run: 24 seeds (`cargo test --release -p ta40-calib --test robust -- --ignored`).
#[test]
#[ignore = "24 seeds; run in release"]
fn gross_errors_leave_no_pull_on_the_model_24_seeds() {
    let mut r = gross_errors_leave_no_pull(1..=24);
    r.sort_by(f64::total_cmp);
    eprintln!(
        "model error vs the clean run: median {:.3}, worst {:.3} over 24 seeds",
        r[12], r[23]
    );
}
