//! The generated batch functions (`*_x4`, four configurations at once, structure of arrays)
//! equal the per-configuration functions bit for bit, on arms with revolute and prismatic joints,
//! constant residuals, tool offsets and without `E_0`.

use ta40_model::Robot;
use ta40_tests::sample::random_qs;

macro_rules! check_batch {
    ($ty:ty) => {{
        type R = $ty;
        let qs = random_qs::<R>(0xba7c, 64);
        for four in qs.chunks_exact(4) {
            let q: [<R as Robot>::Joints; 4] = [four[0], four[1], four[2], four[3]];
            let (je, gp, gq) = (
                <R>::error_jacobian_x4(&q),
                <R>::independent_jacobian_pose_x4(&q),
                <R>::independent_jacobian_position_x4(&q),
            );
            for l in 0..4 {
                let bits = |m: &[f64]| m.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                let name = stringify!($ty);
                assert_eq!(
                    bits(je[l].as_slice()),
                    bits(<R>::error_jacobian(&q[l]).as_slice()),
                    "{name} J_e lane {l} at {:?}",
                    q[l]
                );
                assert_eq!(
                    bits(gp[l].as_slice()),
                    bits(<R>::independent_jacobian_pose(&q[l]).as_slice()),
                    "{name} G_e pose lane {l}"
                );
                assert_eq!(
                    bits(gq[l].as_slice()),
                    bits(<R>::independent_jacobian_position(&q[l]).as_slice()),
                    "{name} G_e position lane {l}"
                );
            }
        }
    }};
}

/// TA-40 calibrated relative to its own base: no E_0 columns.
#[derive(ta40_model::Robot)]
#[robot(urdf = "../urdf/ta40.urdf", tip = "tool0", relative_to_base)]
struct Ta40RelativeToBase;

#[test]
fn batch_jacobians_equal_single_calls_bit_for_bit() {
    use ta40_tests::models::*;
    check_batch!(ta40_model::Ta40);
    check_batch!(Ta40Dh);
    check_batch!(Puma560OffsetTool);
    check_batch!(Stanford);
    check_batch!(Scara);
    check_batch!(SkewTilted);
    check_batch!(Cobot7);
    check_batch!(PiRounded);
    check_batch!(Ta40RelativeToBase);
}
