//! Singular continua: a solution at a singularity where the target leaves joints free is one
//! representative, flagged (`Solutions::free_joints`), with the continuum's direction
//! (`ik::continuum_tangent`) — on the TA-40 (aligned wrist), the UR5 (axis 6 parallel to axes
//! 2–4) and the wrist-at-the-start arm (the reversed chain's flags mapped back). Generic
//! configurations are never flagged.

use super::*;
use ta40_model::ik::continuum_tangent;

/// The configuration with joint `i`'s DH angle θ_i = `theta` (q = θ − θ⁰).
fn with_theta<R: Robot<Joints = [f64; 6]>>(mut q: [f64; 6], i: usize, theta: f64) -> [f64; 6] {
    q[i] = theta - R::dh()[i].theta;
    q
}

/// Checks the flagged solutions for target `x`: exact, flagged exactly `free`, a tangent that
/// moves the free joint; returns how many were flagged.
fn flagged<R: AnalyticIk<Joints = [f64; 6]>>(
    x: &Isometry3<f64>,
    seed: &[f64; 6],
    free: u32,
) -> usize {
    let sols = R::ik_analytic(x, Some(seed)).expect("an analytic solver");
    check_all::<R>(&sols, x, 1e-10, R::NAME);
    let mut n = 0;
    for (i, q) in sols.iter().enumerate() {
        if sols.is_continuum(i) {
            n += 1;
            assert_eq!(sols.free_joints(i), free, "{}: {q:?}", R::NAME);
            let t = continuum_tangent::<R>(q).expect("a flagged solution is singular");
            let j = free.trailing_zeros() as usize;
            assert!(
                t[j].abs() > 0.1,
                "{}: the tangent {t:?} does not move joint {j}",
                R::NAME
            );
        }
    }
    n
}

#[test]
fn aligned_wrist_is_a_flagged_continuum_along_theta4_minus_theta6() {
    // θ5 = 0: axes 4 and 6 aligned, only θ4 + θ6 is determined.
    let q = with_theta::<Ta40>([0.3, 0.4, -0.5, 0.6, 0.0, 0.8], 4, 0.0);
    let x = Ta40::fk(&q);
    assert!(flagged::<Ta40>(&x, &q, 1 << 3) >= 1);
    // The representative takes the seed's θ4: another seed gives another point of the
    // continuum, exact too; the tangent is (0, 0, 0, 1, 0, ∓1)/√2 and the continuum is a
    // straight line in joint space here.
    let mut seed = q;
    seed[3] += 0.5;
    let sols = Ta40::ik_all(&x, Some(&seed));
    assert!(sols.is_continuum(0));
    assert!((sols[0][3] - seed[3]).abs() < 1e-12, "{:?}", sols[0]);
    let t = continuum_tangent::<Ta40>(&sols[0]).unwrap();
    assert!((t[3].abs() - 0.5f64.sqrt()).abs() < 1e-9 && (t[5].abs() - 0.5f64.sqrt()).abs() < 1e-9);
    assert!(
        t[0].abs() + t[1].abs() + t[2].abs() + t[4].abs() < 1e-9,
        "{t:?}"
    );
    let mut moved = sols[0];
    for (m, d) in moved.iter_mut().zip(t.iter()) {
        *m += 0.7 * d;
    }
    let (p, o) = pose_err(&Ta40::fk(&moved), &x);
    assert!(p < 1e-12 && o < 1e-12, "{p:e} {o:e}");
}

#[test]
fn ur_wrist_singularity_is_flagged_with_theta6_free() {
    for t5 in [0.0, std::f64::consts::PI] {
        let q = with_theta::<Ur5>([0.3, -1.0, 1.2, 0.4, 0.0, 0.7], 4, t5);
        let x = Ur5::fk(&q);
        assert!(flagged::<Ur5>(&x, &q, 1 << 5) >= 1, "θ5 = {t5}");
        // Re-solving from a seed moved along the tangent gives another exact representative.
        let sols = Ur5::ik_all(&x, Some(&q));
        let t = continuum_tangent::<Ur5>(&sols[0]).unwrap();
        let seed: [f64; 6] = std::array::from_fn(|i| sols[0][i] + 0.3 * t[i]);
        let other = Ur5::ik_all(&x, Some(&seed));
        assert!(other.is_continuum(0));
        assert!(
            joint_dist::<Ur5>(&other[0], &sols[0]) > 0.05,
            "{:?}",
            other[0]
        );
        check_all::<Ur5>(&other, &x, 1e-10, "UR5 moved along the continuum");
    }
}

#[test]
fn wrist_start_singularity_flags_the_original_joint() {
    // Axes 1, 2, 3 meet, α1 = −α2: θ2 = 0 aligns axes 1 and 3. The reversed chain's free θ′4
    // is joint 3 of the arm (index 2). (The non-orthogonal wrist of `WristStart` never aligns.)
    const { assert!(WristStartOrthogonal::HAS_ANALYTIC_IK) };
    let q0 = [0.3, 0.0, -0.5, 0.6, 0.7, 0.8];
    let q = with_theta::<WristStartOrthogonal>(q0, 1, 0.0);
    let x = WristStartOrthogonal::fk(&q);
    let sols = WristStartOrthogonal::ik_all(&x, Some(&q));
    check_all::<WristStartOrthogonal>(&sols, &x, 1e-10, "wrist at the start");
    let n = (0..sols.len()).filter(|&i| sols.is_continuum(i)).count();
    assert!(n >= 1, "{:?}", sols.as_slice());
    for i in 0..sols.len() {
        if sols.is_continuum(i) {
            assert_eq!(sols.free_joints(i), 1 << 2);
        }
    }
}

#[test]
fn generic_configurations_are_never_flagged() {
    let mut rng = Rng::new(404);
    for _ in 0..300 {
        let q = random_q::<Ta40>(&mut rng);
        let sols = Ta40::ik_all(&Ta40::fk(&q), None);
        assert!((0..sols.len()).all(|i| !sols.is_continuum(i)));
        assert!(continuum_tangent::<Ta40>(&q).is_none(), "{q:?}");
        let q = random_q::<Ur5>(&mut rng);
        let sols = Ur5::ik_all(&Ur5::fk(&q), None);
        assert!((0..sols.len()).all(|i| !sols.is_continuum(i)));
    }
}
