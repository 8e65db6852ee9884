//! Partial measurements. A telescoping ballbar (the distance from one pivot) and
//! contacts with one plane, against a truth the model did not make: the TA-40's URDF chain
//! read by an independent oracle, with joint zero offsets (a rotation about each joint's own
//! axis) or rigid perturbations of every joint origin (tests/it/common/truth.rs).

use crate::common;

use common::truth::{configurations, normal, TrueArm};
use nalgebra::Vector3;
use rand::SeedableRng;
use ta40_calib::eliminate::{identify_eliminating, Eliminated, Reason};
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::param::{Geometric, Linear};
use ta40_calib::setup::{Ballbar, BarLength, Contact, PlaneContacts, PlaneGuess, TargetSet};
use ta40_calib::system::Weights;
use ta40_calib::MeasurementSet;
use ta40_model::{Measurement, Ta40};

const SIGMA: f64 = 1e-6;

fn options() -> IdentifyOptions {
    IdentifyOptions {
        weights: Weights {
            position: SIGMA,
            orientation: SIGMA,
        },
        ..IdentifyOptions::pose()
    }
}

fn offsets(seed: u64) -> Vec<f64> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..6).map(|_| 1e-3 * normal(&mut rng)).collect()
}

/// The ballbar's cup or the probe's tip: 30 mm off the last joint's axis (on the axis, the
/// family drops εs5, εp5, whose equivalence with εx5, εy5 holds to first order only: a
/// 1.5 µm RMS second-order gap at 1 mm / 1 mrad errors, see the issue notes).
fn tool() -> TargetSet {
    TargetSet::new(vec![Vector3::new(0.03, 0.0, 0.05)]).unwrap()
}

/// `|estimate − truth| ≤ 4σ` for every kept joint offset; returns the largest |z|.
fn within_4_sigma(out: &Eliminated<Ta40>, truth: &[f64]) -> f64 {
    let mut worst: f64 = 0.0;
    for u in &out.identification.unknowns {
        let k: usize = u.name.trim_start_matches("δq").parse().unwrap();
        let z = (u.value - truth[k - 1]) / u.sigma;
        assert!(
            z.abs() <= 4.0,
            "{}: {} vs {} (σ {})",
            u.name,
            u.value,
            truth[k - 1],
            u.sigma
        );
        worst = worst.max(z.abs());
    }
    worst
}

fn ballbar(set: &MeasurementSet<Ta40>) -> Ballbar {
    let pivot = Ballbar::fit_pivot::<Ta40>(set, &tool(), 0, 0.0).unwrap();
    Ballbar {
        targets: tool(),
        pivots: vec![pivot],
        length: BarLength::Known,
        reading_offset: 0.0,
    }
}

/// 300 distances from one pivot, σ 1 µm, an arm whose errors are joint offsets: joint 1's
/// offset is named as not identifiable (turning the arm about joint 1's axis moves the
/// measured point like moving the pivot about that axis), and joint 6's as the cup's offset
/// turned about the last axis (the cup's offset is identified too); the other four are
/// recovered within 4σ, with the pivot.
#[test]
fn ballbar_recovers_joint_offsets() {
    let dq = offsets(3);
    let truth = TrueArm::new(1, 0.0, 0.0, tool().offsets(), 0.0).with_joint_offsets(&dq);
    let pivot = Vector3::new(0.7, 0.35, 0.25);
    let set = truth.ballbar(&configurations(41, 300), 0, &pivot, SIGMA);
    let kind = ballbar(&set);
    let params = Linear::joint_offsets::<Ta40>(Measurement::Pose).unwrap();
    let out = identify_eliminating(&set, &kind, &params, &options(), &mut |_| {}).unwrap();
    assert_eq!(
        out.elimination.dropped_names(),
        ["δq1", "δq6"],
        "{:?}",
        out.elimination.dropped
    );
    assert!(out.elimination.dropped[0]
        .like
        .iter()
        .all(|(n, _)| n.starts_with("p1.")));
    assert!(out.elimination.dropped[1]
        .like
        .iter()
        .all(|(n, _)| n.starts_with("t1.")));
    let worst = within_4_sigma(&out, &dq);
    // The pivot as the model sees it: held at δq1 = 0, the model's arm is the true one turned
    // by −δq1 about joint 1's (vertical) axis, and so is the pivot.
    let p = Vector3::from_column_slice(&out.setup[3..6]) + kind.pivots[0];
    let seen = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), -dq[0]) * pivot;
    eprintln!(
        "ballbar, joint offsets: largest |z| {worst:.2}; pivot found within {:.2} µm of the true one turned by −δq1; dropped {:?}",
        (p - seen).norm() * 1e6,
        out.elimination.dropped_names()
    );
    assert!((p - seen).norm() < 10e-6);
}

/// The full geometric model from a ballbar: what it cannot see is named (the base frame's
/// errors go with the pivot), the rest predicts held-out distances to the noise floor.
#[test]
fn ballbar_names_what_it_cannot_identify() {
    let truth = TrueArm::new(7, 1e-3, 1e-3, tool().offsets(), 0.0);
    let pivot = Vector3::new(0.7, 0.35, 0.25);
    let set = truth.ballbar(&configurations(42, 300), 0, &pivot, SIGMA);
    let held = truth.ballbar(&configurations(43, 100), 0, &pivot, SIGMA);
    let kind = ballbar(&set);
    let params = Geometric {
        observation: Measurement::Pose,
    };
    let out = identify_eliminating(&set, &kind, &params, &options(), &mut |_| {}).unwrap();
    let dropped = out.elimination.dropped_names();
    for base in ["εx0", "εy0", "εs0", "εp0"] {
        assert!(dropped.contains(&base), "{base} kept; dropped {dropped:?}");
    }
    let eps = out.identification.errors().unwrap();
    let c = kind.pivots[0] + Vector3::from_column_slice(&out.setup[3..6]);
    let r = tool().offsets()[0] + Vector3::from_column_slice(&out.setup[..3]);
    let res: Vec<f64> = held
        .iter()
        .map(|s| {
            let x = <Ta40 as ta40_model::ErrorModel>::fk_with_errors(&s.q, &eps)
                .transform_point(&r.into())
                .coords;
            s.distance.unwrap() - (x - c).norm()
        })
        .collect();
    let rms = (res.iter().map(|v| v * v).sum::<f64>() / res.len() as f64).sqrt();
    eprintln!(
        "ballbar, geometric: {} unknowns, held-out distance RMS {:.3} µm (σ 1 µm); dropped {dropped:?}",
        out.elimination.count(),
        rms * 1e6
    );
    assert!(rms <= 1.3 * SIGMA, "held-out {rms:e}");
}

/// 100 contacts with one horizontal plane, an arm whose errors are joint offsets: the
/// offset of joint 1 (a rotation about the vertical, which slides the point along the plane) is
/// named as not identifiable, the others are recovered within 4σ.
#[test]
fn plane_contacts_name_the_identifiable_subset() {
    let dq = offsets(5);
    let truth = TrueArm::new(2, 0.0, 0.0, tool().offsets(), 0.0).with_joint_offsets(&dq);
    let n = Vector3::z();
    let set = truth.contacts(&configurations(51, 160), 0, &n, 0.45, 1, SIGMA);
    assert!(set.len() >= 100, "{} contacts", set.len());
    let set = set.subset(&(0..100).collect::<Vec<_>>());
    let guess = PlaneGuess::fit::<Ta40>(&set, &tool(), 0).unwrap();
    let kind = PlaneContacts {
        targets: tool(),
        planes: vec![guess],
        contact: Contact::Point,
    };
    let params = Linear::joint_offsets::<Ta40>(Measurement::Pose).unwrap();
    let out = identify_eliminating(&set, &kind, &params, &options(), &mut |_| {}).unwrap();
    let dropped = out.elimination.dropped_names();
    assert!(dropped.contains(&"δq1"), "dropped {dropped:?}");
    let worst = within_4_sigma(&out, &dq);
    let mut plane = kind.plane_at(0, &out.setup);
    if plane.normal.dot(&n) < 0.0 {
        plane.normal = -plane.normal;
        plane.offset = -plane.offset;
    }

    assert!(plane.normal.angle(&n) < 1e-5 && (plane.offset - 0.45).abs() < 5e-6);
    // δq6 is named as the cup's offset turned about the last axis: t1.dy = 0.03·δq6.
    let dy = &out.identification.setup[1];
    assert_eq!(dy.name, "t1.dy");
    assert!(
        (dy.value - 0.03 * dq[5]).abs() <= 4.0 * dy.sigma,
        "{dy:?} vs {}",
        0.03 * dq[5]
    );
    eprintln!(
        "plane, joint offsets: kept {:?}, dropped {dropped:?}, largest |z| {worst:.2}, plane normal off by {:.2} µrad, height by {:.2} µm",
        out.elimination.kept,
        plane.normal.angle(&n) * 1e6,
        (plane.offset - 0.45).abs() * 1e6
    );
}

/// Contacts carry no length: the arm's uniform scale is named (the arm's unknown that carries
/// most of it, held, sets the calibrated arm's scale) and the lengths the contacts do see are
/// identified with the angles (the fit no longer slides towards a collapsed arm).
#[test]
fn plane_contacts_name_the_scale_and_identify_lengths() {
    let truth = TrueArm::new(4, 1e-3, 1e-3, tool().offsets(), 0.0);
    let set = truth.contacts(&configurations(52, 150), 0, &Vector3::z(), 0.45, 1, SIGMA);
    let guess = PlaneGuess::fit::<Ta40>(&set, &tool(), 0).unwrap();
    let kind = PlaneContacts {
        targets: tool(),
        planes: vec![guess],
        contact: Contact::Point,
    };
    let params = Geometric {
        observation: Measurement::Pose,
    };
    let out = identify_eliminating(&set, &kind, &params, &options(), &mut |_| {}).unwrap();
    let scale = &out.elimination.dropped[0];
    assert_eq!(scale.reason, Reason::UniformScale, "{scale}");
    assert!(scale.to_string().contains("uniform scale"), "{scale}");
    for length in ["εx3", "εx4", "εy4"] {
        assert!(
            out.elimination.kept.iter().any(|k| k == length),
            "{:?}",
            out.elimination.kept
        );
    }
    assert!(out.identification.converged && out.identification.sigma0 < 1.3);
}
