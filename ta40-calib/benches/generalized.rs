//! Generalized identification time: elastic TA-40, full pose, laser-tracker noise,
//! 1,000 poses under payloads of 0 / 50 / 100 % of the rated load. Measured: the identification
//! of the selected generalized model (`identify_with` over the `Generalized` parametrisation,
//! from the nominal model to convergence, covariance included; target ≤ 50 ms), and separately
//! the whole `fit` (geometric fit, rank test and selection of the candidates, final fit).
//!
//! `cargo bench -p ta40-calib --bench generalized`

use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;
use ta40_calib::generalized::{fit, FitOptions};
use ta40_calib::identify::{identify_with, IdentifyOptions};
use ta40_calib::simulate::elastic::ElasticArm;
use ta40_calib::simulate::{SimConfig, Simulator};
use ta40_model::{Measurement, Ta40};

fn bench(c: &mut Criterion) {
    let sim = Simulator::<Ta40>::new(SimConfig {
        seed: 2,
        ..SimConfig::default()
    })
    .unwrap()
    .with_elastic(ElasticArm::ta40::<Ta40>().unwrap())
    .unwrap();
    let rated = sim.elastic().unwrap().rated_payload;
    let data = sim
        .sample_loaded(1_000, 0, &[0.0, 0.5 * rated, rated])
        .unwrap()
        .data;
    let options = FitOptions::default();
    let f = fit(&data, &options).unwrap();
    let params = f.selection.parametrisation.clone();
    let terms = params.terms().len();
    let id_options = IdentifyOptions::pose();
    let mut g = c.benchmark_group("generalized_ta40_1000_poses");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    g.bench_function(format!("identify_{terms}_terms"), |b| {
        b.iter(|| {
            let id = identify_with(
                black_box(&data),
                &Measurement::Pose,
                &params,
                &id_options,
                &mut |_| {},
            )
            .unwrap();
            assert!(id.converged);
            id
        })
    });
    g.bench_function("fit_with_selection", |b| {
        b.iter(|| fit(black_box(&data), &options).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
