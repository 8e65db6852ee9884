//! Timing probe of the generalized identification: prints iterations, evaluations
//! and wall times, and the default TA-40's deflection. `cargo run --release -p ta40-calib --example generalized_timing`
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
    // Full horizontal reach: upper arm vertical (q2 = 90° is forward-horizontal), forearm
    // stretched along it (q3 = −90°): the deflection of the default TA-40.
    let arm = sim.elastic().unwrap();
    for (q2, q3, what) in [
        (
            std::f64::consts::FRAC_PI_2,
            -std::f64::consts::FRAC_PI_2,
            "full horizontal reach",
        ),
        (0.0, 0.0, "zero pose"),
    ] {
        let q = [0.0, q2, q3, 0.0, 0.0, 0.0];
        for pct in [0.0, 50.0, 100.0] {
            let load = ta40_calib::data::Load::payload(pct / 100.0 * rated);
            println!(
                "{what}, payload {pct} %: tool deflection {:.3} mm",
                1e3 * arm.tool_deflection::<Ta40>(&q, Some(&load))
            );
        }
    }
    let data = sim
        .sample_loaded(1_000, 0, &[0.0, 0.5 * rated, rated])
        .unwrap()
        .data;
    let t = Instant::now();
    let f = fit(&data, &FitOptions::default()).unwrap();
    // `generalized_timing N`: only N identifications of the selected model (for CPU time with
    // /usr/bin/time, whatever the machine's load).
    if let Some(n) = std::env::args()
        .nth(1)
        .and_then(|a| a.parse::<usize>().ok())
    {
        let params = f.selection.parametrisation.clone();
        let o = IdentifyOptions::pose();
        for _ in 0..n {
            identify_with(&data, &Measurement::Pose, &params, &o, &mut |_| {}).unwrap();
        }
        return;
    }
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
