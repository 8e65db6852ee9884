//! Identification time against the number of poses: TA-40, full pose, errors σ 1 mm / 1 mrad,
//! noise σ 10 µm / 10 µrad, Levenberg–Marquardt from the nominal model to convergence
//! (all iterations, the final fit and the covariance included).
//!
//! `cargo bench -p ta40-calib --bench identify`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;
use std::time::Duration;
use ta40_calib::identify::{identify, IdentifyOptions, Method};
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator};
use ta40_model::Ta40;

fn bench(c: &mut Criterion) {
    let config = SimConfig {
        seed: 2,
        noise: NoiseModel::Gaussian {
            position: 1e-5,
            orientation: 1e-5,
        },
        ..SimConfig::default()
    };
    let sim = Simulator::<Ta40>::new(config).unwrap();
    let mut g = c.benchmark_group("identify_ta40_pose");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    for n in [100usize, 1_000, 10_000, 100_000] {
        let data = sim.sample(n, 0).unwrap().data;
        g.throughput(Throughput::Elements(n as u64));
        for method in [Method::LevenbergMarquardt, Method::GaussNewton] {
            let options = IdentifyOptions::pose().with_method(method);
            let id = identify(&data, &options).unwrap();
            assert!(id.converged);
            g.bench_with_input(BenchmarkId::new(format!("{method:?}"), n), &data, |b, d| {
                b.iter(|| identify(black_box(d), &options).unwrap())
            });
        }
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
