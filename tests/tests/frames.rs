//! The generated `frames()`: frame 0 is `BASE`, frame n times `TOOL` is `fk`, and every frame is
//! the runtime DH partial product `B·A_1⋯A_i` over the emitted table. Also: the inherent
//! constants and the `Robot` trait methods describe the same model.

use ta40_model::Robot;
use ta40_tests::compare::{assert_pose_eq, matrix};
use ta40_tests::oracle::dh::dh_frames;
use ta40_tests::{for_each_model, sample, Model, TOL_M, TOL_RAD};

fn check_frames<M: Model>() {
    let base = matrix(&M::base());
    let mut rng = sample::rng(0xf4a3e5);
    for k in 0..1000 {
        let q = sample::random_q::<M>(&mut rng);
        let frames = M::frames(&q);
        let frames = frames.as_ref();
        let at = |what: String| format!("{} sample {k}: {what}", M::RUST_NAME);
        assert_eq!(frames.len(), M::DH_ROWS + 1, "{}", M::RUST_NAME);
        assert_pose_eq(
            &matrix(&frames[0]),
            &base,
            TOL_M,
            TOL_RAD,
            &at("frames()[0] vs BASE".into()),
        );
        assert_pose_eq(
            &matrix(&(frames[M::DH_ROWS] * M::tool())),
            &matrix(&M::fk(&q)),
            TOL_M,
            TOL_RAD,
            &at("frames()[n]·TOOL vs fk".into()),
        );
        for (i, (g, r)) in frames
            .iter()
            .zip(dh_frames(
                M::dh(),
                &base,
                &ta40_model::row_values(M::row_joints(), q.as_ref()),
            ))
            .enumerate()
        {
            assert_pose_eq(
                &matrix(g),
                &r,
                TOL_M,
                TOL_RAD,
                &at(format!("frames()[{i}] vs B·A_1⋯A_{i}")),
            );
        }
    }
}

#[test]
fn frames_start_at_base_end_at_fk_and_follow_the_table() {
    for_each_model!(check_frames);
}

/// `impl Robot` hands out exactly the inherent constants.
macro_rules! consts_agree {
    ($($m:ident),*) => {$(
        {
            use ta40_tests::$m as M;
            assert_eq!(<M as Robot>::NAME, M::NAME);
            assert_eq!(<M as Robot>::DOF, M::DOF);
            assert_eq!(M::JOINTS.len(), M::DOF);
            assert_eq!(M::DH.len(), M::DH_ROWS);
            assert_eq!(<M as Robot>::DH_ROWS, M::DH_ROWS);
            assert_eq!(<M as Robot>::row_joints(), &M::ROW_JOINTS[..]);
            assert_eq!(<M as Robot>::joints(), &M::JOINTS[..]);
            assert_eq!(<M as Robot>::dh(), &M::DH[..]);
            assert_eq!(<M as Robot>::base(), M::BASE);
            assert_eq!(<M as Robot>::tool(), M::TOOL);
            let q = [0.1; { M::DOF }];
            assert_eq!(<M as Robot>::fk(&q), M::fk(&q));
            assert_eq!(<M as Robot>::frames(&q), M::frames(&q));
        }
    )*};
}

#[test]
fn inherent_constants_and_trait_agree() {
    consts_agree!(
        Ta40Urdf,
        Ta40Dh,
        Puma560,
        Puma560Tool,
        Puma560OffsetTool,
        Stanford,
        Scara,
        Ur5,
        SkewTilted,
        GripperTree,
        FixedContinuous,
        MimicGripper
    );
}
