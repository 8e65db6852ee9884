// NaN in a joint origin.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/nan_origin.urdf")]
pub struct Arm;

fn main() {}
