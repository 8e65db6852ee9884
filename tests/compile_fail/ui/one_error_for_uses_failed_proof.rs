// A description whose identifiability proof fails gives one error, even where the struct is
// used: the placeholder items have the description's own joint count.
use ta40_model::ErrorModel;

#[derive(ta40_model::Robot)]
#[robot(dh = "ui/descriptions/narrow_range.dh.yaml")]
pub struct Arm;

fn main() {
    let q = [0.0; Arm::DOF];
    let _ = Arm::fk_with_errors(&q, &[0.0; <Arm as ErrorModel>::N_ERRORS]);
    let _ = Arm::error_jacobian(&q);
}
