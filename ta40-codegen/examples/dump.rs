//! Prints the code `#[derive(Robot)]` generates for a description (pipe through rustfmt).
//!
//! `cargo run -p ta40-codegen --example dump -- urdf/ta40.urdf | rustfmt --edition 2021`

fn main() {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "urdf/ta40.urdf".to_string());
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    std::env::set_var("CARGO_MANIFEST_DIR", &root);
    let key = if path.ends_with(".urdf") {
        "urdf"
    } else {
        "dh"
    };
    let attr: proc_macro2::TokenStream = format!("#[robot({key} = {path:?})] struct Arm;")
        .parse()
        .expect("tokens");
    match ta40_codegen::derive_robot(attr) {
        Ok(t) => println!("{t}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}
