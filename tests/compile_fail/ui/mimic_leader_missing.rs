// A mimic joint on the chain whose leader is not in the file.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/mimic_leader_missing.urdf")]
pub struct Arm;

fn main() {}
