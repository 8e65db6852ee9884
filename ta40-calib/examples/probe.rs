//! Instruction-count probe (run under `valgrind --tool=callgrind --toggle-collect=probe_*`):
//! deterministic counts of identification and the generated error model, comparable between
//! builds whatever else the machine is doing:
//!
//! ```text
//! cargo build --release -p ta40-calib --example probe
//! valgrind --tool=callgrind --toggle-collect=probe_identify target/release/examples/probe
//! ```

use std::hint::black_box;
use ta40_calib::identify::{identify, IdentifyOptions};
use ta40_calib::simulate::{NoiseModel, SimConfig, Simulator};
use ta40_model::Ta40;

#[inline(never)]
#[no_mangle]
pub fn probe_identify(data: &ta40_calib::MeasurementSet<Ta40>) -> usize {
    let id = identify(data, &IdentifyOptions::pose()).unwrap();
    id.iterations
}

#[inline(never)]
#[no_mangle]
pub fn probe_fk(qs: &[[f64; 6]]) -> f64 {
    qs.iter()
        .map(|q| Ta40::fk(black_box(q)).translation.x)
        .sum()
}

#[inline(never)]
#[no_mangle]
pub fn probe_je(qs: &[[f64; 6]]) -> f64 {
    qs.iter()
        .map(|q| Ta40::error_jacobian(black_box(q))[(0, 5)])
        .sum()
}

#[inline(never)]
#[no_mangle]
pub fn probe_je_at(qs: &[[f64; 6]], eps: &[f64; 42]) -> f64 {
    qs.iter()
        .map(|q| Ta40::error_jacobian_at(black_box(q), black_box(eps))[(0, 5)])
        .sum()
}

fn main() {
    let sim = Simulator::<Ta40>::new(SimConfig {
        seed: 2,
        noise: NoiseModel::Gaussian {
            position: 1e-5,
            orientation: 1e-5,
        },
        ..SimConfig::default()
    })
    .unwrap();
    let data = sim.sample(1000, 0).unwrap().data;
    let qs: Vec<[f64; 6]> = data.configurations();
    let mut eps = [0.0; 42];
    for (i, e) in eps.iter_mut().enumerate() {
        *e = 1e-3 * ((i as f64) * 0.7).sin();
    }
    println!("{}", probe_identify(&data));
    println!("{}", probe_fk(&qs) + probe_je(&qs) + probe_je_at(&qs, &eps));
}
