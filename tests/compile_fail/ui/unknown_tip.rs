// The tip link is not in the URDF.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/arm.urdf", tip = "flange")]
pub struct Arm;

fn main() {}
