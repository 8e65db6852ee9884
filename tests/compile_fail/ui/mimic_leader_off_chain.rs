// A mimic joint on the chain whose leader is on another branch of the tree.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/mimic_leader_off_chain.urdf", tip = "tool0")]
pub struct Arm;

fn main() {}
