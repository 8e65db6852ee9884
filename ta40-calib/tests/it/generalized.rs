//! Acceptance of the generalized errors on an elastic TA-40 (figures in
//! docs/generalized.md): 200 identification poses under payloads of 0 / 50 / 100 % of the rated
//! load, laser-tracker noise, held-out poses under 0 / 50 / 75 / 100 % (75 % is not in the
//! identification set).

use ta40_calib::data::{Load, MeasurementSet};
use ta40_calib::generalized::{
    compensate, cross_validate, fit, Family, FitOptions, GeneralizedFit,
};
use ta40_calib::simulate::elastic::ElasticArm;
use ta40_calib::simulate::{SimConfig, Simulator};
use ta40_calib::validate::compare;
use ta40_model::{ErrorModel, Ta40};

/// RMS over the poses of `‖noise‖` (√3·σ per pose): what a perfect model reaches on `set`.
fn noise_floor<R: ErrorModel>(set: &MeasurementSet<R>) -> f64 {
    let ss: f64 = set
        .iter()
        .map(|s| 3.0 * s.sigma_position.expect("simulated σ").powi(2))
        .sum();
    (ss / set.len() as f64).sqrt()
}

fn sim(seed: u64, elastic: bool) -> Simulator<Ta40> {
    let s = Simulator::<Ta40>::new(SimConfig {
        seed,
        ..SimConfig::default()
    })
    .unwrap();
    if elastic {
        s.with_elastic(ElasticArm::ta40::<Ta40>().unwrap()).unwrap()
    } else {
        s
    }
}

const RATED: f64 = 40.0;

struct Campaign {
    train: MeasurementSet<Ta40>,
    test: MeasurementSet<Ta40>,
    fit: GeneralizedFit<Ta40>,
}

fn campaign(seed: u64, elastic: bool) -> Campaign {
    let s = sim(seed, elastic);
    assert_eq!(ElasticArm::ta40::<Ta40>().unwrap().rated_payload, RATED);
    let train = s
        .sample_loaded(200, 0, &[0.0, 0.5 * RATED, RATED])
        .unwrap()
        .data;
    let test = s
        .sample_loaded(200, 1, &[0.0, 0.5 * RATED, 0.75 * RATED, RATED])
        .unwrap()
        .data;
    let fit = fit(&train, &FitOptions::default()).unwrap();
    Campaign { train, test, fit }
}

fn geometric_rms(c: &Campaign) -> f64 {
    let eps = c.fit.geometric.errors().unwrap();
    compare(&c.test, c.test.kind(), &eps)
        .unwrap()
        .after
        .stats
        .position
        .rms
}

#[test]
fn elastic_arm_geometric_plateaus_and_generalized_reaches_the_noise_floor() {
    for seed in [1, 2] {
        let c = campaign(seed, true);
        let floor = noise_floor(&c.test);
        let geo = geometric_rms(&c);
        let ev = c.fit.evaluator().unwrap();
        let gen = ev.stats(&c.test).position.rms;
        println!(
            "seed {seed}: floor {:.1} µm, geometric {:.1} µm ({:.1}×), generalized {:.1} µm ({:.2}×), {} terms",
            floor * 1e6,
            geo * 1e6,
            geo / floor,
            gen * 1e6,
            gen / floor,
            c.fit.selection.selected.len()
        );
        assert!(geo >= 10.0 * floor, "geometric {geo} vs floor {floor}");
        assert!(gen <= 1.3 * floor, "generalized {gen} vs floor {floor}");
        // Per payload, including the 75 % never seen in identification.
        let groups = ev.stats_by_payload(&c.test);
        assert_eq!(groups.len(), 4);
        for (p, st) in groups {
            let subset: Vec<usize> = (0..c.test.len())
                .filter(|&i| c.test.samples()[i].load.and_then(|l| l.payload_kg) == p)
                .collect();
            let f = noise_floor(&c.test.subset(&subset));
            println!(
                "  payload {p:?} kg: {:.1} µm ({:.2}×)",
                st.position.rms * 1e6,
                st.position.rms / f
            );
            assert!(
                st.position.rms <= 1.3 * f,
                "payload {p:?}: {} vs {f}",
                st.position.rms
            );
        }
        // The training fit is at the noise level too (σ̂ ≈ 1), the geometric one far above.
        assert!(
            c.fit.identification.sigma0 < 1.2,
            "{}",
            c.fit.identification.sigma0
        );
        assert!(c.fit.geometric.sigma0 > 5.0, "{}", c.fit.geometric.sigma0);
        assert!(c.train.len() == 200);
    }
}

#[test]
fn rigid_arm_selects_no_generalized_terms_and_is_not_worse() {
    for seed in [1, 2, 3] {
        let c = campaign(seed, false);
        let ev = c.fit.evaluator().unwrap();
        let geo = geometric_rms(&c);
        let gen = ev.stats(&c.test).position.rms;
        let pk = c.fit.selection.parametrisation.geometric_len();
        for u in &c.fit.identification.unknowns[pk..] {
            assert!(
                u.value.abs() <= 3.0 * u.sigma,
                "{} = {} ± {}",
                u.name,
                u.value,
                u.sigma
            );
        }
        println!(
            "seed {seed}: {} terms selected, geometric {:.2} µm, generalized {:.2} µm",
            c.fit.selection.selected.len(),
            geo * 1e6,
            gen * 1e6
        );
        assert!(gen <= geo * 1.005, "{gen} vs {geo}");
    }
}

#[test]
fn compensation_with_payload_reaches_targets_on_the_elastic_truth() {
    let c = campaign(1, true);
    let s = sim(1, true);
    let ev = c.fit.evaluator().unwrap();
    let floor = noise_floor(&c.test);
    let mut ss = 0.0;
    let mut nominal_ss = 0.0;
    let count = 60;
    // Reachable targets: nominal poses of held-out configurations under their loads (the 75 %
    // payload included), away from the stretched-elbow singularity (q3 ≈ −90°: at full reach a
    // sagging arm cannot be lifted back) and the wrist singularity (q5 ≈ 0).
    let reachable = c
        .test
        .iter()
        .filter(|s| (s.q[2] + std::f64::consts::FRAC_PI_2).abs() > 0.3 && s.q[4].abs() > 0.1);
    for (k, sample) in reachable.take(count).enumerate() {
        let target = Ta40::fk(&sample.q);
        let load = sample.load;
        let q = compensate::command::<Ta40>(&ev, &target, load.as_ref(), Some(&sample.q))
            .unwrap_or_else(|e| panic!("target {k} at {:?}: {e}", sample.q))
            .q;
        let reached = s.true_pose_loaded(&q, load.as_ref());
        ss += (reached.translation.vector - target.translation.vector).norm_squared();
        let uncompensated = s.true_pose_loaded(&sample.q, load.as_ref());
        nominal_ss += (uncompensated.translation.vector - target.translation.vector).norm_squared();
    }
    let rms = (ss / count as f64).sqrt();
    let nominal = (nominal_ss / count as f64).sqrt();
    println!(
        "compensated {:.1} µm (floor {:.1} µm), nominal commands {:.1} µm",
        rms * 1e6,
        floor * 1e6,
        nominal * 1e6
    );
    assert!(rms <= 1.5 * floor, "{rms} vs {floor}");
    assert!(nominal > 20.0 * rms);
}

#[test]
fn redundant_terms_are_named_with_the_columns_they_duplicate() {
    let c = campaign(4, true);
    let red = &c.fit.selection.redundant;
    let find = |name: &str| red.iter().find(|r| r.term.to_string() == name);
    // Joint 1's axis is vertical: no gravity moment about it (a zero column).
    assert!(find("εr0·w(o3)").unwrap().combination.is_empty());
    // The wrist centre is frames 4 and 5's common origin: the same weight twice.
    let r = find("εp1·w(o5)").unwrap();
    assert_eq!(r.combination[0].0, "εp1·w(o4)");
    assert!((r.combination[0].1 - 1.0).abs() < 1e-9);
    // Selected terms are never among the redundant ones.
    for s in &c.fit.selection.selected {
        assert!(find(&s.term.to_string()).is_none());
    }

    // trig: cos q_i / sin q_i on frame i−1's translations duplicate frame i's geometric errors.
    let opts = FitOptions {
        families: vec![Family::Trig],
        ..FitOptions::default()
    };
    let f = fit(&c.train, &opts).unwrap();
    let r = f
        .selection
        .redundant
        .iter()
        .find(|r| r.term.to_string() == "εy1·cos(q2)")
        .expect("cos q2 on εy1 is redundant");
    // θ2 = q2 − 90°: a translation along x2 is εx1·cos θ2 + εy1·sin θ2 = εx1·sin q2 − εy1·cos q2.
    let partners: Vec<&str> = r.combination.iter().map(|(n, _)| n.as_str()).collect();
    assert!(partners.contains(&"εx1·sin(q2)"), "{partners:?}");
    assert!(
        partners
            .iter()
            .any(|p| p.starts_with("εx2") || p.starts_with("εy2")),
        "{partners:?}"
    );
}

#[test]
fn load_columns_round_trip_and_bad_loads_name_the_line() {
    let s = sim(5, true);
    let set = s.sample_loaded(5, 0, &[0.0, 12.5]).unwrap().data;
    let text = set.to_csv_string();
    assert!(
        text.lines().next().unwrap().ends_with(",payload_kg"),
        "{text}"
    );
    let back = MeasurementSet::<Ta40>::from_reader(text.as_bytes())
        .unwrap()
        .set;
    assert_eq!(back, set);
    assert_eq!(back.samples()[1].load, Some(Load::payload(12.5)));

    let head = "q1,q2,q3,q4,q5,q6,x,y,z,payload_kg,fx,fy,fz,tx,ty,tz\n";
    let ok = format!("{head}0,0,0,0,0,0,0.99,0,1.075,,1,2,3,0,0,0\n");
    let l = MeasurementSet::<Ta40>::from_reader(ok.as_bytes()).unwrap();
    let load = l.set.samples()[0].load.unwrap();
    assert_eq!(
        (load.payload_kg, load.wrench),
        (None, Some([1.0, 2.0, 3.0, 0.0, 0.0, 0.0]))
    );
    let bad = format!("{head}0,0,0,0,0,0,0.99,0,1.075,-2,,,,,,\n");
    let e = MeasurementSet::<Ta40>::from_reader(bad.as_bytes())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("line 2: column `payload_kg`: -2"), "{e}");
    let bad = format!("{head}0,0,0,0,0,0,0.99,0,1.075,1,1,2,,0,0,0\n");
    let e = MeasurementSet::<Ta40>::from_reader(bad.as_bytes())
        .unwrap_err()
        .to_string();
    assert_eq!(e, "line 2: the wrench needs all of fx, fy, fz, tx, ty, tz");
    let e = MeasurementSet::<Ta40>::from_reader("q1,q2,q3,q4,q5,q6,x,y,z,fx\n".as_bytes())
        .unwrap_err()
        .to_string();
    assert_eq!(e, "line 1: the wrench needs all of fx, fy, fz, tx, ty, tz");
}

#[test]
fn cross_validation_of_the_selection_never_loses_to_the_geometric_model() {
    for (seed, elastic) in [(6, false), (6, true)] {
        let s = sim(seed, elastic);
        let set = s
            .sample_loaded(120, 0, &[0.0, 0.5 * RATED, RATED])
            .unwrap()
            .data;
        let cv = cross_validate(&set, &FitOptions::default(), 4, 1).unwrap();
        let (geo, gen) = (cv.geometric.position.rms, cv.generalized.position.rms);
        println!(
            "elastic {elastic}: 4-fold geometric {:.1} µm, generalized {:.1} µm, terms {:?}",
            geo * 1e6,
            gen * 1e6,
            cv.terms
        );
        assert!(gen <= geo * 1.005, "{gen} vs {geo}");
        if elastic {
            assert!(gen * 10.0 < geo);
        } else {
            assert!(cv.terms.iter().all(|&t| t <= 1), "{:?}", cv.terms);
        }
    }
}

#[test]
fn urdf_inertials_give_the_elastic_arms_masses() {
    use ta40_tests::models::Cobot7;
    let arm = ElasticArm::default_for::<Cobot7>().unwrap();
    assert_eq!(arm.links.len(), 7);
    assert!(arm.links.iter().all(|l| l.mass > 0.0), "{:?}", arm.links);
    // The TA-40 URDF has no <inertial>: the stated assumptions.
    let ta40 = ElasticArm::default_for::<ta40_tests::models::Ta40Urdf>().unwrap();
    assert_eq!(ta40.links.iter().map(|l| l.mass).sum::<f64>(), 94.0);
    // An elastic cobot deflects under its own weight.
    let q = [0.3, 0.5, 0.0, -1.5, 0.0, 1.8, 0.0];
    assert!(arm.tool_deflection::<Cobot7>(&q, None) > 1e-5);
}

#[test]
fn off_axis_centres_of_mass_need_the_com_family_and_position_only_works() {
    // COMs 6 cm off the frame-origin segments (motors on the side of the links).
    let mut arm = ElasticArm::ta40::<Ta40>().unwrap();
    for l in &mut arm.links {
        l.com[1] += 0.06;
    }
    let s = Simulator::<Ta40>::new(SimConfig {
        seed: 7,
        ..SimConfig::default()
    })
    .unwrap()
    .with_elastic(arm)
    .unwrap();
    let train = s
        .sample_loaded(200, 0, &[0.0, 0.5 * RATED, RATED])
        .unwrap()
        .data;
    let test = s
        .sample_loaded(200, 1, &[0.0, 0.5 * RATED, 0.75 * RATED, RATED])
        .unwrap()
        .data;
    let floor = noise_floor(&test);
    let mut rms = Vec::new();
    for families in [
        vec![Family::Gravity, Family::Load],
        vec![Family::Gravity, Family::Load, Family::Com],
    ] {
        let f = fit(
            &train,
            &FitOptions {
                families: families.clone(),
                ..FitOptions::default()
            },
        )
        .unwrap();
        let r = f.evaluator().unwrap().stats(&test).position.rms;
        println!(
            "{families:?}: {} terms, held-out {:.1} µm ({:.2}×)",
            f.selection.selected.len(),
            r * 1e6,
            r / floor
        );
        rms.push(r);
    }
    assert!(
        rms[1] <= 1.3 * floor && rms[1] < rms[0],
        "{rms:?} vs {floor}"
    );
    // Position-only identification of the same data.
    let opts = FitOptions {
        identify: ta40_calib::IdentifyOptions::position(),
        families: vec![Family::Gravity, Family::Load, Family::Com],
        ..FitOptions::default()
    };
    let f = fit(&train.positions_only(), &opts).unwrap();
    let r = f
        .evaluator()
        .unwrap()
        .stats(&test.positions_only())
        .position
        .rms;
    println!(
        "position only: {} terms, held-out {:.1} µm ({:.2}×)",
        f.selection.selected.len(),
        r * 1e6,
        r / floor
    );
    // Position-only (3 rows per pose, half the information): not an acceptance figure.
    assert!(r <= 1.4 * floor, "{r} vs {floor}");
}

#[test]
fn too_few_poses_for_the_selection_is_an_error_not_a_panic() {
    use ta40_calib::generalized::{candidates, select, SelectOptions};
    use ta40_model::Measurement;
    let s = sim(8, true);
    let set = s.sample_loaded(3, 0, &[RATED]).unwrap().data;
    let terms = candidates::<Ta40>(&[Family::Gravity, Family::Load]);
    let e = select(
        &set,
        Measurement::Pose,
        &terms,
        &[0.0; 30],
        &Default::default(),
        &SelectOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("18 rows for 30 parameters"), "{e}");
    let empty = MeasurementSet::<Ta40>::empty(Measurement::Pose);
    assert!(select(
        &empty,
        Measurement::Pose,
        &terms,
        &[0.0; 30],
        &Default::default(),
        &SelectOptions::default()
    )
    .is_err());
}
