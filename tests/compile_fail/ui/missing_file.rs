// The description file does not exist.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/does_not_exist.urdf")]
pub struct Arm;

fn main() {}
