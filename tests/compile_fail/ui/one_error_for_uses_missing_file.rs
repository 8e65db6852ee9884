// A description that cannot be read gives one error, even where the struct is used as a robot:
// the derive emits placeholder items beside the error, so its uses do not cascade.
use ta40_model::{ErrorModel, Robot};

#[derive(ta40_model::Robot)]
#[robot(urdf = "ui/descriptions/does_not_exist.urdf")]
pub struct Arm;

fn generic<R: ErrorModel>() -> usize {
    R::DOF
}

fn main() {
    let _ = Arm::fk(&[0.0; 6]);
    let _ = <Arm as Robot>::frames(&[0.0; 6]);
    let _ = generic::<Arm>();
}
