// The derive goes on a unit struct, not on an enum.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/arm.urdf")]
pub enum Arm {
    Left,
    Right,
}

fn main() {}
