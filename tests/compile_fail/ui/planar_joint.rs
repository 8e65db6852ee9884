// A planar joint in the chain.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/planar.urdf")]
pub struct Arm;

fn main() {}
