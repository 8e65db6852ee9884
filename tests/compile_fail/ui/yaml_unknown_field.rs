// A joint has a field the schema does not know.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/unknown_field.dh.yaml")]
pub struct Arm;

fn main() {}
