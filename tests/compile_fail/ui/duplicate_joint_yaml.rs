// Two YAML joints with the same name.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/duplicate_joint.dh.yaml")]
pub struct Arm;

fn main() {}
