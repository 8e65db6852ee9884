// The derive without a #[robot(...)] attribute.
#[derive(ta40_model::Robot)]
pub struct Arm;

fn main() {}
