// URDF limits with lower >= upper.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/inverted_limits.urdf")]
pub struct Arm;

fn main() {}
