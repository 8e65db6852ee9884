//! The numerical IK (damped least squares): convergence, unreachable targets, joint limits.

use super::*;

fn numerical_converges<R: Robot>(count: usize, seed: u64) -> (usize, usize) {
    let mut rng = Rng::new(seed);
    let opts = IkOptions::default();
    let (mut iters, mut restarts) = (0, 0);
    for k in 0..count {
        let q = random_q::<R>(&mut rng);
        let x = R::fk(&q);
        let start = random_q::<R>(&mut rng);
        let s = ik::solve::<R>(&IkTarget::Pose(x), &opts, Some(&start))
            .unwrap_or_else(|e| panic!("{} pose #{k}: {e}", R::NAME));
        check_all::<R>(&[s.q], &x, 1e-11, "numerical pose");
        iters += s.iterations;
        restarts += s.start;
        let p = x.translation.vector;
        let s = ik::solve::<R>(&IkTarget::Position(p), &opts, Some(&start))
            .unwrap_or_else(|e| panic!("{} position #{k}: {e}", R::NAME));
        assert!(within_limits::<R>(&s.q));
        let e = (R::fk(&s.q).translation.vector - p).norm();
        assert!(e < 1e-11, "{} position #{k}: {e:e}", R::NAME);
        assert_eq!(s.orientation_residual, 0.0);
    }
    (iters, restarts)
}

#[test]
fn numerical_ik_converges_on_ur5_stanford_and_ta40() {
    for (name, (it, rs)) in [
        ("UR5", numerical_converges::<Ur5>(100, 31)),
        (
            "Stanford (prismatic joint 3)",
            numerical_converges::<Stanford>(100, 32),
        ),
        ("TA-40", numerical_converges::<Ta40>(100, 33)),
    ] {
        println!("{name}: 100 poses, {it} iterations on the successful starts, {rs} restarts");
    }
}

#[test]
fn numerical_ik_reports_the_best_residual_when_unreachable() {
    let far = Isometry3::translation(3.0, 0.0, 0.5);
    let opts = IkOptions {
        restarts: 3,
        ..IkOptions::default()
    };
    match ik::solve::<Ur5>(&IkTarget::Pose(far), &opts, None) {
        Err(IkError::Unreachable {
            best,
            position_residual,
            ..
        }) => {
            let reach = (Ur5::fk(&best).translation.vector - far.translation.vector).norm();
            assert!((reach - position_residual).abs() < 1e-9);
            assert!(position_residual > 1.5, "{position_residual}");
            assert!(within_limits::<Ur5>(&best));
        }
        other => panic!("expected Unreachable, got {other:?}"),
    }
    let e = ik::solve::<Stanford>(
        &IkTarget::Position(Vector3::new(0.0, 0.0, 5.0)),
        &opts,
        None,
    )
    .unwrap_err();
    assert!(e.to_string().contains("best residual"), "{e}");
}

#[test]
fn numerical_ik_respects_joint_limits() {
    // A pose reached only with joint 2 outside its limits is refused, not returned.
    let q = [0.2, -0.9, -0.5, 0.3, 0.4, 0.5]; // q2 = −52° < −30° limit of the TA-40
    let x = Ta40::fk(&q);
    let sols = Ta40::ik_all(&x, None);
    for s in sols.iter() {
        assert!(within_limits::<Ta40>(s));
    }
    match ik::solve::<Ta40>(&IkTarget::Pose(x), &IkOptions::default(), Some(&[0.0; 6])) {
        Ok(s) => {
            assert!(within_limits::<Ta40>(&s.q));
            check_all::<Ta40>(&[s.q], &x, 1e-11, "limits");
            assert!(sols.iter().any(|a| joint_dist::<Ta40>(a, &s.q) < 1e-6));
        }
        Err(IkError::Unreachable { best, .. }) => {
            assert!(within_limits::<Ta40>(&best));
            assert!(sols.is_empty(), "numerical missed {:?}", sols.as_slice());
        }
        Err(e) => panic!("{e}"),
    }
}
