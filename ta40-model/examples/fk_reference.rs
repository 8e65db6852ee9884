//! Prints an arm's FK (`fk_matrix`) and `J_e` at seeded configurations as JSON, every number
//! in its shortest round-trip form: the reference the Python bindings' tests compare with bit
//! for bit (`cargo run -p ta40-model --example fk_reference -- [N] [ARM]`). ARM is `ta40`
//! (the default) or `ur5` (urdf/ur5.urdf, base_link → tool0: the arm CI scaffolds a Python
//! package for).

use ta40_model::{ErrorModel, FixedMatrix, FixedVector, SplitMix64, Ta40};

/// The UR5 of `urdf/`, derived here as a scaffolded package derives it.
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../urdf/ur5.urdf", base = "base_link", tip = "tool0")]
pub struct Ur5;

fn list(v: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = v.into_iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(","))
}

/// `n` entries `{q, fk, error_jacobian}` of the arm `R` (matrices row-major).
fn entries<R: ErrorModel>(n: usize) -> Vec<String> {
    let mut rng = SplitMix64::new(7);
    let mut entries = Vec::new();
    for _ in 0..n {
        let values: Vec<f64> = (0..R::DOF).map(|_| rng.uniform((-2.0, 2.0))).collect();
        let q = R::Joints::from_slice(&values).expect("DOF values");
        let m = R::fk_matrix(&q);
        let fk = (0..16).map(|i| m[(i / 4, i % 4)]);
        let j = R::error_jacobian(&q);
        let cols = R::N_ERRORS;
        let je = (0..6 * cols).map(|i| j.as_slice()[(i % cols) * 6 + i / cols]);
        entries.push(format!(
            "{{\"q\":{},\"fk\":{},\"error_jacobian\":{}}}",
            list(values),
            list(fk),
            list(je)
        ));
    }
    entries
}

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args
        .next()
        .map(|a| a.parse().expect("N: a number of configurations"))
        .unwrap_or(16);
    let entries = match args.next().as_deref() {
        None | Some("ta40") => entries::<Ta40>(n),
        Some("ur5") => entries::<Ur5>(n),
        Some(other) => panic!("ARM: expected ta40 or ur5, got {other:?}"),
    };
    println!("[{}]", entries.join(",\n"));
}
