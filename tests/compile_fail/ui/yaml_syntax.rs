// YAML syntax error: `alpha: 90.0: 0.0`.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/yaml_syntax.dh.yaml")]
pub struct Arm;

fn main() {}
