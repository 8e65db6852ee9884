//! Measurement planning: the exchange's rank-k updates against recomputation, the
//! D-optimal search against 20 multi-starts and the greedy choice, the criteria's wiring,
//! constraints checked independently on every chosen pose, infeasible constraints named, and
//! the prediction checked by simulation (calibrated model against the simulated truth over
//! fresh noise-free poses). The full 20-seed figures: `examples/plan_acceptance.rs`.

use nalgebra::Vector3;
use ta40_calib::plan::{
    self, check, detmax, naive, CandidateRows, Constraints, Criterion, NoiseSpec, PlanOptions,
    Sight,
};
use ta40_calib::simulate::{SimConfig, Simulator};
use ta40_model::{Measurement, Robot, Ta40};

fn rows(n: usize, kind: Measurement, seed: u64) -> CandidateRows {
    let qs = plan::candidates::random::<Ta40>(n, 0.0, seed).unwrap();
    CandidateRows::build::<Ta40>(&qs, &kind, &NoiseSpec::tracker_default()).unwrap()
}

/// The Woodbury / determinant-lemma exchange makes the same exchanges as recomputing every
/// determinant from scratch, for both row counts (3 and 6).
#[test]
fn rank_k_updates_match_recomputation() {
    for (kind, n, poses) in [
        (Measurement::Position, 300, 12),
        (Measurement::Pose, 200, 8),
    ] {
        let r = rows(n, kind, 5);
        let start = detmax::random_start(&r, poses, 5, 1, None).unwrap();
        let (fast, made) = detmax::exchange(&r, &start, None, 1000).unwrap();
        let (slow, made_slow) = naive::exchange(&r, &start, 1000);
        assert!(
            made > 3,
            "{kind}: only {made} exchanges: the test would not test much"
        );
        assert_eq!((fast.clone(), made), (slow, made_slow), "{kind}");
        // A local optimum: no single add-then-remove improves it.
        let (again, none) = naive::exchange(&r, &fast, 10);
        assert_eq!((again, none), (fast, 0));
    }
}

/// The D-optimal plan's log det is within 1 % of the best of 20 multi-starts (and its
/// D-efficiency within 1 %), and at least the greedy sequential choice's.
#[test]
fn d_optimal_plan_against_twenty_starts_and_greedy() {
    let r = rows(500, Measurement::Position, 2);
    let p = r.params() as f64;
    let plan = detmax::d_optimal(
        &r,
        &detmax::ExchangeOptions {
            poses: 30,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let twenty = detmax::d_optimal(
        &r,
        &detmax::ExchangeOptions {
            poses: 30,
            starts: 20,
            seed: 9,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    let best = twenty
        .start_log_dets
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(twenty.start_log_dets.len(), 20);
    assert!(
        plan.log_det >= best - 0.01 * best.abs(),
        "{} vs best {best}",
        plan.log_det
    );
    let efficiency = ((plan.log_det - best) / p).exp();
    assert!(efficiency >= 0.99, "D-efficiency {efficiency}");
    let greedy = detmax::greedy(&r, 30, None).unwrap();
    let g = plan::criteria::log_det(&r.information(&greedy)).unwrap();
    assert!(plan.log_det >= g, "{} < greedy {g}", plan.log_det);
    assert!((plan.greedy_log_det - g).abs() < 1e-9);
    // Deterministic for a seed.
    let again = detmax::d_optimal(
        &r,
        &detmax::ExchangeOptions {
            poses: 30,
            ..Default::default()
        },
        None,
    )
    .unwrap();
    assert_eq!(again, plan);
}

/// E, O4 and test-pose improve their own criterion over the D-optimal design they start from.
#[test]
fn each_criterion_improves_its_own_value() {
    let cands = plan::candidates::random::<Ta40>(600, 0.0, 3).unwrap();
    // Working poses: the arm in front of it, joints near a working posture.
    let working: Vec<[f64; 6]> = (0..40)
        .map(|i| {
            let t = i as f64 / 40.0;
            [0.3 * t - 0.15, 0.4 + 0.2 * t, -0.3, 0.5 * t, 0.8, 0.0]
        })
        .collect();
    let run = |c: Criterion| {
        let o = PlanOptions {
            poses: 20,
            criterion: c,
            starts: 1,
            ..PlanOptions::default()
        };
        plan::plan::<Ta40>(cands.clone(), &Measurement::Position, Some(&working), &o).unwrap()
    };
    let d = run(Criterion::D);
    let e = run(Criterion::E);
    let o4 = run(Criterion::O4);
    let t = run(Criterion::TestPose);
    assert!(
        e.values.lambda_min > d.values.lambda_min,
        "{} {}",
        e.values.lambda_min,
        d.values.lambda_min
    );
    assert!(o4.values.o4 > d.values.o4);
    let (tw, dw) = (t.values.test_pose.unwrap(), d.values.test_pose.unwrap());
    assert!(tw < dw, "{tw} {dw}");
    // The test-pose value is the predicted working error.
    assert!((t.prediction.working_rms.unwrap() - tw).abs() < 1e-9 * tw);
    assert!(e.refinements > 0 && o4.refinements > 0 && t.refinements > 0);
    assert!(d.values.log_det > e.values.log_det);
}

/// Every chosen pose satisfies every constraint, checked here independently of the planner.
#[test]
fn constraints_hold_for_every_chosen_pose() {
    let tracker = Vector3::new(2.0, -0.5, 0.8);
    let axis = Vector3::new(1.0, 0.0, 0.0);
    let c = Constraints {
        margin: 0.15,
        workspace: Some([0.2, 1.2, -0.8, 0.8, 0.1, 1.4]),
        sight: Some(Sight {
            tracker,
            max_range: Some(2.2),
            max_incidence: Some(0.7),
            smr_axis: axis,
        }),
        min_distance: 0.8,
    };
    let cands = plan::candidates::random::<Ta40>(6000, c.margin, 4).unwrap();
    let o = PlanOptions {
        poses: 25,
        starts: 2,
        constraints: c,
        noise: NoiseSpec {
            tracker,
            ..NoiseSpec::tracker_default()
        },
        ..PlanOptions::default()
    };
    let p = plan::plan::<Ta40>(cands, &Measurement::Position, None, &o).unwrap();
    assert_eq!(p.configurations.len(), 25);
    assert!(
        p.candidates.1 < p.candidates.0 / 2,
        "the constraints should bite: {:?}",
        p.candidates
    );
    for (i, q) in p.configurations.iter().enumerate() {
        for (j, &v) in Ta40::joints().iter().zip(q) {
            if let Some((lo, hi)) = j.limits {
                assert!(
                    v >= lo + 0.15 - 1e-12 && v <= hi - 0.15 + 1e-12,
                    "pose {i}: {} = {v}",
                    j.name
                );
            }
        }
        let t = Ta40::fk(q);
        let pt = t.translation.vector;
        assert!(
            (0.2..=1.2).contains(&pt.x)
                && (-0.8..=0.8).contains(&pt.y)
                && (0.1..=1.4).contains(&pt.z),
            "pose {i}: {pt}"
        );
        let d = tracker - pt;
        assert!(d.norm() <= 2.2, "pose {i}: range {}", d.norm());
        let n = t.rotation * axis;
        let angle = (n.dot(&d) / d.norm()).clamp(-1.0, 1.0).acos();
        assert!(angle <= 0.7, "pose {i}: incidence {angle}");
        for (k, r) in p.configurations.iter().enumerate().skip(i + 1) {
            let dist = q
                .iter()
                .zip(r)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt();
            assert!(dist >= 0.8, "poses {i} and {k}: {dist}");
        }
    }
}

/// Infeasible constraints are errors that say which constraint: typed in the library (its
/// message names no flag), shown with the flag on the command line.
#[cfg(feature = "cli")]
#[test]
fn infeasible_constraints_are_named() {
    use ta40_calib::cli::hint::error_message;
    use ta40_calib::{Error, Setting};
    let shown = |e: Error, setting: Setting| {
        assert!(
            matches!(e, Error::Setting { setting: s, .. } if s == setting),
            "{e:?}"
        );
        assert!(!e.to_string().contains("--"), "{e}");
        error_message(&e)
    };
    let cands = plan::candidates::random::<Ta40>(500, 0.0, 1).unwrap();
    let run = |c: Constraints, poses: usize| {
        let o = PlanOptions {
            poses,
            constraints: c,
            ..PlanOptions::default()
        };
        plan::plan::<Ta40>(cands.clone(), &Measurement::Position, None, &o).unwrap_err()
    };
    let far_box = Constraints {
        workspace: Some([5.0, 6.0, 5.0, 6.0, 5.0, 6.0]),
        ..Constraints::default()
    };
    let e = shown(run(far_box, 20), Setting::WorkspaceBox);
    assert!(
        e.contains("workspace box (--box) removed every remaining candidate"),
        "{e}"
    );
    let sight = |r: Option<f64>, a: Option<f64>| Constraints {
        sight: Some(Sight {
            tracker: Vector3::new(2.5, 0.0, 0.5),
            max_range: r,
            max_incidence: a,
            smr_axis: Vector3::z(),
        }),
        ..Constraints::default()
    };
    let e = shown(run(sight(Some(0.5), None), 20), Setting::TrackerRange);
    assert!(
        e.contains("tracker range (--max-range) removed every remaining candidate"),
        "{e}"
    );
    let e = shown(run(sight(None, Some(0.05)), 20), Setting::Incidence);
    assert!(e.contains("SMR incidence (--max-incidence)"), "{e}");
    assert!(
        e.contains("fewer than the 20 poses") || e.contains("removed every remaining"),
        "{e}"
    );
    let e = shown(
        run(
            Constraints {
                min_distance: 6.0,
                ..Constraints::default()
            },
            20,
        ),
        Setting::MinDistance,
    );
    assert!(
        e.contains("min-distance") && e.contains("of the 20 poses can be chosen"),
        "{e}"
    );
    let e = shown(
        plan::candidates::random::<Ta40>(10, 2.0, 1).unwrap_err(),
        Setting::JointMargin,
    );
    assert!(
        e.contains("--margin) of 2") && e.contains("remove all of joint"),
        "{e}"
    );
}

/// The prediction against simulation (TA-40, true errors σ 1 mm / 1 mrad, tracker noise):
/// the predicted model error (covariance propagated to 1,000 random poses) and the predicted
/// held-out RMS within 15 % of the simulated ones, mean over seeds, for planned and random
/// sets; planned poses more accurate than as many random ones. Accuracy = the calibrated model
/// against the simulated truth over 1,000 fresh noise-free poses.
#[test]
fn prediction_checked_by_simulation() {
    let kind = Measurement::Position;
    let seeds = 6;
    let (mut sim_p, mut pred_p, mut sim_r, mut pred_r) = (0.0, 0.0, 0.0, 0.0);
    let (mut ho_sim, mut ho_pred) = (0.0, 0.0);
    for seed in 1..=seeds {
        let sim = Simulator::<Ta40>::new(SimConfig {
            seed,
            kind,
            ..SimConfig::default()
        })
        .unwrap();
        let fresh = check::fresh::<Ta40>(1000, seed);
        let cands = plan::candidates::random::<Ta40>(800, 0.0, seed).unwrap();
        let o = PlanOptions {
            poses: 30,
            seed,
            starts: 1,
            ..PlanOptions::default()
        };
        let p = plan::plan::<Ta40>(cands, &kind, None, &o).unwrap();
        let eps = check::calibrate_at(&sim, &p.configurations, 0, kind).unwrap();
        sim_p += check::model_error(&sim, &eps, &fresh);
        pred_p += p.prediction.random_rms;
        let heldout = sim.sample(1000, 1).unwrap().data;
        ho_sim += ta40_calib::validate::evaluate(&heldout, kind, &eps)
            .unwrap()
            .stats
            .position
            .rms;
        ho_pred += p.prediction.holdout_position;
        // 30 random poses of the same arm.
        let data = sim.sample(30, 0).unwrap().data;
        let qs: Vec<[f64; 6]> = data.samples().iter().map(|s| s.q).collect();
        let eps = check::calibrate_data(&data, kind).unwrap();
        sim_r += check::model_error(&sim, &eps, &fresh);
        let r = CandidateRows::build::<Ta40>(&qs, &kind, &o.noise).unwrap();
        let all: Vec<usize> = (0..30).collect();
        let cov = plan::covariance(&r, &r.information(&all)).unwrap();
        pred_r += plan::predict::predict::<Ta40>(&cov, kind, &o.noise, None, &fresh).random_rms;
    }
    for (what, pred, sim) in [
        ("planned", pred_p, sim_p),
        ("random", pred_r, sim_r),
        ("held-out", ho_pred, ho_sim),
    ] {
        let ratio = pred / sim;
        assert!(
            (0.85..=1.15).contains(&ratio),
            "{what}: predicted/simulated = {ratio}"
        );
    }
    assert!(
        sim_p < 0.85 * sim_r,
        "planned {} µm vs random {} µm",
        sim_p / 6e-6,
        sim_r / 6e-6
    );
}

/// A truth the error model did not make: the TA-40's DH table with every θ⁰, d, a and α
/// perturbed (σ 1 mm / 1 mrad), the base and tool offset perturbed, evaluated by the tests
/// crate's plain product of elementary DH factors. 30 planned position poses "measured" on it
/// with the tracker noise model; the calibrated model against that truth over 1,000 fresh
/// noise-free poses matches the prediction within 15 % (mean over seeds).
#[test]
fn prediction_holds_for_a_perturbed_dh_truth() {
    use rand_distr::{Distribution, StandardNormal};
    use ta40_calib::data::Sample;
    use ta40_calib::MeasurementSet;
    use ta40_tests::oracle::{dh::dh_product, mat};
    let noise = NoiseSpec::tracker_default();
    let (mut sim, mut pred) = (0.0, 0.0);
    let seeds = 12;
    for seed in 1..=seeds {
        let mut r = ta40_calib::simulate::rng(seed, 77);
        let mut n = || -> f64 { 1e-3 * Distribution::<f64>::sample(&StandardNormal, &mut r) };
        let rows: Vec<_> = Ta40::dh()
            .iter()
            .map(|row| {
                let mut row = *row;
                row.theta += n();
                row.d += n();
                row.a += n();
                row.alpha += n();
                row
            })
            .collect();
        let base = Ta40::base().to_homogeneous()
            * mat::translation(n(), n(), n())
            * mat::rx(n())
            * mat::ry(n())
            * mat::rz(n());
        let tool = Ta40::tool().to_homogeneous() * mat::translation(n(), n(), n());
        let truth = |q: &[f64; 6]| -> Vector3<f64> {
            dh_product(&rows, &base, &tool, q)
                .fixed_view::<3, 1>(0, 3)
                .into_owned()
        };
        let cands = plan::candidates::random::<Ta40>(800, 0.0, seed).unwrap();
        let o = PlanOptions {
            poses: 30,
            seed,
            starts: 1,
            ..PlanOptions::default()
        };
        let p = plan::plan::<Ta40>(cands, &Measurement::Position, None, &o).unwrap();
        let mut noise_rng = ta40_calib::simulate::rng(seed, 78);
        let samples: Vec<Sample<Ta40>> = p
            .configurations
            .iter()
            .map(|q| {
                let t = truth(q);
                let (sp, _) = noise.sigmas(&t);
                let e = Vector3::from_fn(|_, _| {
                    sp * Distribution::<f64>::sample(&StandardNormal, &mut noise_rng)
                });
                let mut s = Sample::position(*q, t + e);
                s.sigma_position = Some(sp);
                s
            })
            .collect();
        let data = MeasurementSet::new(Measurement::Position, samples).unwrap();
        let eps = check::calibrate_data(&data, Measurement::Position).unwrap();
        let fresh = check::fresh::<Ta40>(1000, seed);
        let ss: f64 = fresh
            .iter()
            .map(|q| (truth(q) - Ta40::fk_with_errors(q, &eps).translation.vector).norm_squared())
            .sum();
        sim += (ss / 1000.0).sqrt();
        pred += p.prediction.random_rms;
    }
    let ratio = pred / sim;
    eprintln!("perturbed DH truth: predicted/simulated = {ratio:.3} over {seeds} seeds");
    assert!(
        (0.85..=1.15).contains(&ratio),
        "predicted/simulated = {ratio} ({} µm simulated)",
        sim / seeds as f64 * 1e6
    );
}
