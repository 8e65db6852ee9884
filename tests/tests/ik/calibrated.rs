//! Calibrated IK and compensation on the errored chain.

use super::*;

pub(super) fn random_eps<R: ErrorModel>(rng: &mut Rng, sigma_m: f64, sigma_rad: f64) -> R::Errors {
    let mut e = R::Errors::zeros();
    for (v, id) in e.as_mut().iter_mut().zip(R::error_ids()) {
        let s = if id.component.is_rotation() {
            sigma_rad
        } else {
            sigma_m
        };
        *v = s * rng.gauss();
    }
    e
}

#[test]
fn calibrated_chain_equals_fk_with_errors() {
    let mut rng = Rng::new(41);
    for _ in 0..200 {
        let eps = random_eps::<Ta40>(&mut rng, 1e-2, 1e-2);
        let chain = CalibratedChain::<Ta40>::new(&eps).expect("6 joints");
        let q = random_q::<Ta40>(&mut rng);
        let (p, o) = pose_err(&chain.fk(&q), &Ta40::fk_with_errors(&q, &eps));
        assert!(p < 1e-12 && o < 1e-12, "{p:e} {o:e}");
        // Its geometric Jacobian against central differences of fk_with_errors.
        let (_, j) = chain.fk_and_jacobian(&q);
        let h = 1e-6;
        for i in 0..6 {
            let (mut a, mut b) = (q, q);
            a[i] += h;
            b[i] -= h;
            let (xa, xb) = (
                Ta40::fk_with_errors(&a, &eps),
                Ta40::fk_with_errors(&b, &eps),
            );
            let dp = (xa.translation.vector - xb.translation.vector) / (2.0 * h);
            let dw = (xa.rotation * xb.rotation.inverse()).scaled_axis() / (2.0 * h);
            for r in 0..3 {
                assert!((j.cols[i][r] - dp[r]).abs() < 1e-7, "col {i} row {r}");
                assert!(
                    (j.cols[i][3 + r] - dw[r]).abs() < 1e-7,
                    "col {i} row {}",
                    3 + r
                );
            }
        }
    }
    let mut rng = Rng::new(42);
    for _ in 0..50 {
        let eps = random_eps::<Stanford>(&mut rng, 1e-2, 1e-2);
        let q = random_q::<Stanford>(&mut rng);
        let (p, o) = pose_err(
            &CalibratedChain::<Stanford>::new(&eps)
                .expect("6 joints")
                .fk(&q),
            &Stanford::fk_with_errors(&q, &eps),
        );
        assert!(p < 1e-12 && o < 1e-12, "Stanford {p:e} {o:e}");
    }
}

/// A configuration whose pose the errored arm (mm / mrad errors) also reaches, with the real
/// arm's solution on the same branch: 0.05 rad inside the limits and away from singularities
/// (smallest singular value of the geometric Jacobian > 0.05). Near the stretched elbow or the
/// PUMA's inner cylinder (wrist centre at distance d3 from axis 1) a nominal pose lies within
/// millimetres of the workspace boundary, and near θ5 = 0 the real arm's θ4, θ6 move far.
fn reachable_q<R: Robot>(rng: &mut Rng) -> R::Joints {
    loop {
        let q = random_q_margin::<R>(rng, 0.05);
        let (_, j) = ik::geometric_jacobian::<R>(&q);
        let smin = j.to_dmatrix().singular_values().min();
        if smin > 0.05 {
            return q;
        }
    }
}

fn compensation<R: ErrorModel + AnalyticIk>(count: usize, seed: u64) -> [f64; 3] {
    let mut rng = Rng::new(seed);
    let mut worst = [0.0f64; 3];
    let mut sum = [0.0f64; 3];
    for k in 0..count {
        let eps = random_eps::<R>(&mut rng, 1e-3, 1e-3);
        let q = reachable_q::<R>(&mut rng);
        let target = R::fk(&q);
        // Uncompensated: the nominal IK's command on the real (errored) arm.
        let nominal = R::ik_analytic(&target, Some(&q))
            .and_then(|s| s.first().copied())
            .unwrap_or_else(|| {
                ik::solve::<R>(&IkTarget::Pose(target), &IkOptions::default(), Some(&q))
                    .unwrap()
                    .q
            });
        let miss = pose_err(&R::fk_with_errors(&nominal, &eps), &target).0;
        // Compensated (Newton on the errored chain).
        let s = calibrated_ik::<R>(&target, &eps, Some(&q))
            .unwrap_or_else(|e| panic!("{} #{k}: {e}", R::NAME));
        assert!(within_limits::<R>(&s.q));
        let (p, o) = pose_err(&R::fk_with_errors(&s.q, &eps), &target);
        assert!(
            p < 1e-9 && o < 1e-9,
            "{} #{k}: compensated residual {p:e} m, {o:e} rad",
            R::NAME
        );
        // The source's first-order scheme.
        let f = first_order_command::<R>(&target, &eps, Some(&q)).expect("first order");
        let fo = pose_err(&R::fk_with_errors(&f, &eps), &target).0;
        assert!(
            miss > 1e-4,
            "{} #{k}: uncompensated miss only {miss:e}",
            R::NAME
        );
        assert!(
            fo < miss && fo > p,
            "{} #{k}: first order {fo:e} not between {p:e} and {miss:e}",
            R::NAME
        );
        for (i, v) in [p, fo, miss].into_iter().enumerate() {
            worst[i] = worst[i].max(v);
            sum[i] += v;
        }
    }
    let n = count as f64;
    println!(
        "{}: compensated worst {:.1e} m (mean {:.1e}); first-order worst {:.1e} m (mean {:.1e}); uncompensated worst {:.2e} m (mean {:.2e})",
        R::NAME, worst[0], sum[0] / n, worst[1], sum[1] / n, worst[2], sum[2] / n
    );
    worst
}

#[test]
fn compensated_commands_reach_the_target_on_the_real_arm() {
    compensation::<Ta40>(300, 51);
    compensation::<Puma>(300, 52);
    // Without an analytic solver the nominal start is numerical.
    compensation::<Ur5>(50, 53);
}

#[test]
fn calibrated_ik_reuses_its_chain() {
    let mut rng = Rng::new(54);
    let eps = random_eps::<Ta40>(&mut rng, 1e-3, 1e-3);
    let c = CalibratedIk::<Ta40>::new(&eps).expect("6 joints");
    for _ in 0..100 {
        let q = reachable_q::<Ta40>(&mut rng);
        let target = Ta40::fk(&q);
        let s = c.solve(&target, Some(&q)).unwrap();
        assert!(s.position_residual < 1e-11 && s.orientation_residual < 1e-11);
        assert!(
            joint_dist::<Ta40>(&s.q, &q) < 0.1,
            "stays on the seed's branch"
        );
    }
    let far = Isometry3::translation(4.0, 0.0, 0.0);
    assert!(matches!(
        c.solve(&far, None),
        Err(IkError::Unreachable { .. })
    ));
}
