//! The TA-40's OPW parameters (for `rs-opw-kinematics`, the IK benchmark's baseline), checked
//! against our FK and analytic IK before anything is timed (tests/benches/ik.rs uses the same
//! parameters).

use rs_opw_kinematics::glam::{DQuat, DVec3};
use rs_opw_kinematics::kinematic_traits::Kinematics;
use rs_opw_kinematics::kinematics_impl::OPWKinematics;
use rs_opw_kinematics::parameters::opw_kinematics::Parameters;
use rs_opw_kinematics::pose::Pose;
use std::f64::consts::{PI, TAU};
use ta40_model::nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use ta40_model::{Robot, Ta40};

/// The TA-40 (assumed geometry) in OPW form (Brandstötter et al.): joint 2 at height c1 = d1 and
/// a1 = a1 ahead of axis 1, upper arm c2 = a2(DH) = 0.700, forearm c3 = d4 = 0.650 with the
/// elbow offset 0.085 (DH a3) *above* the forearm when it is horizontal, which OPW writes as
/// a2 = −0.085 (its zero pose has the forearm vertical), flange c4 = d6 = 0.200, no lateral
/// offset (b = 0). Joint senses agree (joints 2, 3 and 5 about +y, 1 about +z, 4 and 6 along the
/// forearm and flange); OPW's zero has the forearm vertical, ours horizontal: offset −π/2 on joint 3
/// (OPW uses q·sign − offset). Our tool0 frame is OPW's end frame turned by π about its z: offset
/// −π on joint 6.
pub fn ta40_opw() -> OPWKinematics {
    OPWKinematics::new(Parameters {
        a1: 0.140,
        a2: -0.085,
        b: 0.0,
        c1: 0.290,
        c2: 0.700,
        c3: 0.650,
        c4: 0.200,
        offsets: [0.0, 0.0, -PI / 2.0, 0.0, 0.0, -PI],
        sign_corrections: [1; 6],
        dof: 6,
    })
}

fn to_opw(x: &Isometry3<f64>) -> Pose {
    let t = x.translation.vector;
    let q = x.rotation.quaternion();
    Pose::from_parts(
        DVec3::new(t.x, t.y, t.z),
        DQuat::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

fn from_opw(p: &Pose) -> Isometry3<f64> {
    let (t, r) = (p.translation, p.rotation);
    Isometry3::from_parts(
        Translation3::new(t.x, t.y, t.z),
        UnitQuaternion::from_quaternion(Quaternion::new(r.w, r.x, r.y, r.z)),
    )
}

fn qs(n: usize) -> Vec<[f64; 6]> {
    let mut rng = ta40_tests::sample::rng(0x0b5e);
    let mut unit = || rand::RngExt::random_range(&mut rng, 0.0..1.0);
    (0..n)
        .map(|_| {
            let mut q = [0.0; 6];
            for (v, j) in q.iter_mut().zip(Ta40::joints()) {
                let (lo, hi) = j.limits.unwrap_or((-PI, PI));
                *v = lo + (hi - lo) * unit();
            }
            q
        })
        .collect()
}

#[test]
fn opw_parameters_reproduce_the_ta40_fk() {
    let opw = ta40_opw();
    for q in qs(500) {
        let a = Ta40::fk(&q);
        let b = from_opw(&opw.forward(&q));
        let dp = (a.translation.vector - b.translation.vector).norm();
        let dr = a.rotation.angle_to(&b.rotation);
        assert!(dp < 1e-12 && dr < 1e-12, "q = {q:?}: {dp:e} m, {dr:e} rad");
    }
}

fn same(a: &[f64; 6], b: &[f64; 6]) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).rem_euclid(TAU);
        d.min(TAU - d) < 1e-7
    })
}

#[test]
fn opw_and_generated_ik_agree() {
    let opw = ta40_opw();
    let (mut theirs, mut ours) = (0, 0);
    for q in qs(500) {
        let x = Ta40::fk(&q);
        let mine = Ta40::ik_all(&x, None);
        let other = opw.inverse(&to_opw(&x));
        // Ours are within the joint limits; compare with OPW's solutions that are.
        let inside: Vec<[f64; 6]> = other
            .iter()
            .filter(|s| {
                s.iter()
                    .zip(Ta40::joints())
                    .all(|(v, j)| ta40_model::ik::wrap_into_limits(j, *v, None).is_some())
            })
            .copied()
            .collect();
        for s in &inside {
            let (p, r) = {
                let f = Ta40::fk(s);
                (
                    (f.translation.vector - x.translation.vector).norm(),
                    f.rotation.angle_to(&x.rotation),
                )
            };
            if p < 1e-9 && r < 1e-9 {
                assert!(
                    mine.iter().any(|m| same(m, s)),
                    "OPW solution {s:?} missing from {:?}",
                    mine.as_slice()
                );
            }
        }
        for m in mine.iter() {
            assert!(
                inside.iter().any(|s| same(m, s)),
                "our solution {m:?} not among OPW's {inside:?}"
            );
        }
        theirs += inside.len();
        ours += mine.len();
    }
    println!("500 poses: {ours} solutions here, {theirs} from rs-opw-kinematics inside the limits");
    assert_eq!(ours, theirs);
}
