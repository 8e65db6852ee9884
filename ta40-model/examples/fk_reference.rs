//! Prints the TA-40's FK (`fk_matrix`) and `J_e` at seeded configurations as JSON, every
//! number in its shortest round-trip form: the reference the Python bindings' tests compare
//! with bit for bit (`cargo run -p ta40-model --example fk_reference -- [N]`).

use ta40_model::{ErrorModel, SplitMix64, Ta40};

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = v.into_iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(","))
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("N: a number of configurations"))
        .unwrap_or(16);
    let mut rng = SplitMix64::new(7);
    let mut entries = Vec::new();
    for _ in 0..n {
        let q: [f64; 6] = std::array::from_fn(|_| rng.uniform((-2.0, 2.0)));
        let m = Ta40::fk_matrix(&q);
        let fk = (0..16).map(|i| m[(i / 4, i % 4)]);
        let j = Ta40::error_jacobian(&q);
        let cols = <Ta40 as ErrorModel>::N_ERRORS;
        let je = (0..6 * cols).map(|i| j.as_slice()[(i % cols) * 6 + i / cols]);
        entries.push(format!(
            "{{\"q\":{},\"fk\":{},\"error_jacobian\":{}}}",
            list(q),
            list(fk),
            list(je)
        ));
    }
    println!("[{}]", entries.join(",\n"));
}
