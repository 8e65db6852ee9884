// A joint axis that is the zero vector.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/zero_axis.urdf")]
pub struct Arm;

fn main() {}
