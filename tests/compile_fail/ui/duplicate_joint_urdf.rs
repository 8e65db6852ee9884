// Two URDF joints with the same name.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/duplicate_joint.urdf")]
pub struct Arm;

fn main() {}
