//! Timing probe of the generalized identification (issue 13): prints iterations, evaluations
//! and wall times. `cargo run --release -p ta40-calib --example generalized_timing`
use std::time::Instant;
use ta40_calib::generalized::{fit, FitOptions};
use ta40_calib::identify::{identify_with, IdentifyOptions, Method};
use ta40_calib::param::Geometric;
use ta40_calib::simulate::elastic::ElasticArm;
use ta40_calib::simulate::{SimConfig, Simulator};
use ta40_model::{Measurement, Ta40};

fn main() {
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
    let t = Instant::now();
    let f = fit(&data, &FitOptions::default()).unwrap();
    println!(
        "fit: {:?}, {} terms",
        t.elapsed(),
        f.selection.selected.len()
    );
    let params = f.selection.parametrisation.clone();
    for method in [Method::LevenbergMarquardt, Method::GaussNewton] {
        let o = IdentifyOptions::pose().with_method(method);
        for _ in 0..3 {
            let t = Instant::now();
            let id = identify_with(&data, &Measurement::Pose, &params, &o, &mut |_| {}).unwrap();
            println!(
                "{method:?} generalized: {:?}, {} iterations, {} evaluations",
                t.elapsed(),
                id.iterations,
                id.evaluations
            );
        }
        let t = Instant::now();
        let id = identify_with(
            &data,
            &Measurement::Pose,
            &Geometric {
                observation: Measurement::Pose,
            },
            &o,
            &mut |_| {},
        )
        .unwrap();
        println!(
            "{method:?} geometric: {:?}, {} iterations, {} evaluations",
            t.elapsed(),
            id.iterations,
            id.evaluations
        );
    }
}
