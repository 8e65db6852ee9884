// The tip link is in another tree of the file than the base link (a chain may run up and down
// one tree, not jump between two).
#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/forest.urdf", base = "link_1", tip = "camera")]
pub struct Arm;

fn main() {}
