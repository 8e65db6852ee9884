// Both a URDF and a DH table.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/arm.urdf", dh = "ui/descriptions/arm.dh.yaml")]
pub struct Arm;

fn main() {}
