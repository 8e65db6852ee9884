// A mimic joint inside the chain.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/mimic.urdf")]
pub struct Arm;

fn main() {}
