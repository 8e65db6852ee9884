// Two joints on the chain that mimic each other.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/mimic_cycle.urdf")]
pub struct Arm;

fn main() {}
