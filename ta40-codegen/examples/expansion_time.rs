//! Measures the macro's expansion time (parse → convert → eliminate → rank proof → emit) for a
//! description, as `#[derive(Robot)]` runs it.
//!
//! `cargo run --release -p ta40-codegen --example expansion_time [urdf|dh path] [runs]`
//! Paths are relative to the workspace root; the default is the TA-40 URDF.

use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().unwrap_or_else(|| "urdf/ta40.urdf".to_string());
    let runs: usize = args.next().and_then(|r| r.parse().ok()).unwrap_or(20);
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    // SAFETY of set_var: single-threaded here; the macro reads this variable as cargo sets it.
    std::env::set_var("CARGO_MANIFEST_DIR", &root);
    let attr: proc_macro2::TokenStream = if path.ends_with(".urdf") {
        format!("#[robot(urdf = {path:?})] struct Arm;")
            .parse()
            .expect("tokens")
    } else {
        format!("#[robot(dh = {path:?})] struct Arm;")
            .parse()
            .expect("tokens")
    };
    let mut times = Vec::with_capacity(runs);
    let mut size = 0;
    for _ in 0..runs {
        let t = Instant::now();
        match ta40_codegen::derive_robot(attr.clone()) {
            Ok(tokens) => size = tokens.to_string().len(),
            Err(e) => {
                eprintln!("error: {e}");
                std::process::exit(1);
            }
        }
        times.push(t.elapsed().as_secs_f64() * 1e3);
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{path}: expansion median {:.2} ms, min {:.2} ms, max {:.2} ms over {runs} runs; {size} bytes of tokens",
        times[runs / 2],
        times[0],
        times[runs - 1]
    );
}
