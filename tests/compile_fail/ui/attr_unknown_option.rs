// An option the attribute does not know.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/arm.urdf", tcp = "tool0")]
pub struct Arm;

fn main() {}
