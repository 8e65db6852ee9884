// A prismatic YAML joint without limits.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/prismatic_no_limits.dh.yaml")]
pub struct Arm;

fn main() {}
