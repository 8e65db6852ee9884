// The analytic redundancy elimination and the numerical rank disagree (a joint that barely
// moves): the compile-time identifiability proof stops the build.
#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/narrow_range.dh.yaml")]
pub struct Arm;

fn main() {}
