// YAML limits with lower >= upper.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/inverted_limits.dh.yaml")]
pub struct Arm;

fn main() {}
