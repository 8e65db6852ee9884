// The tip link is on another branch than the base link.
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/tree.urdf", base = "link_1", tip = "camera")]
pub struct Arm;

fn main() {}
