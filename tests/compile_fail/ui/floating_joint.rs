// A floating joint in the chain.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/floating.urdf")]
pub struct Arm;

fn main() {}
