// The chain has no moving joint.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/only_fixed.urdf")]
pub struct Arm;

fn main() {}
