// A tree with two leaves and no tip.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/tree.urdf")]
pub struct Arm;

fn main() {}
