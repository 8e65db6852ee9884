// The base link is not in the URDF.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/arm.urdf", base = "world", tip = "tool0")]
pub struct Arm;

fn main() {}
