//! Arms beyond the calibrated IK's fixed-size chain get an error, not a panic.

use ta40_model::ik::{calibrated_ik, CalibratedChain, CalibratedIk, IkError};
use ta40_model::{ErrorModel, FixedVector, Robot};

#[derive(Robot, Debug, Clone, Copy)]
#[robot(dh = "tests/long_chain_13.dh.yaml")]
struct LongChain;

#[test]
fn thirteen_joints_are_an_error() {
    let eps = <LongChain as ErrorModel>::Errors::zeros();
    assert!(matches!(
        CalibratedChain::<LongChain>::new(&eps),
        Err(IkError::TooManyJoints(13))
    ));
    let e = CalibratedIk::<LongChain>::new(&eps).unwrap_err();
    assert_eq!(e.to_string(), "13 joints: the solver handles at most 12");
    let target = LongChain::fk(&[0.1; 13]);
    assert!(matches!(
        calibrated_ik::<LongChain>(&target, &eps, None),
        Err(IkError::TooManyJoints(13))
    ));
}
