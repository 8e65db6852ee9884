// inf in a YAML field.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/inf_field.dh.yaml")]
pub struct Arm;

fn main() {}
