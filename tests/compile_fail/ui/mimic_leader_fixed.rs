// A mimic joint on the chain whose leader is a fixed joint.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/mimic_leader_fixed.urdf")]
pub struct Arm;

fn main() {}
