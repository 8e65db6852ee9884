// The path must be a string literal.
#[derive(ta40_model::Robot)]
#[robot(urdf = 42)]
pub struct Arm;

fn main() {}
