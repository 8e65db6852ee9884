//! How many unknowns each run-time measurement setup identifies, per arm: the compiled
//! observations (tool pose, tool point) and the run-time elimination ([`identify`'s
//! `eliminate`]) on 200 random configurations of the nominal arm, for one target on the last
//! axis, one 100 mm off it, three targets, a ballbar (full geometric model) and contacts with
//! a horizontal plane (joint offsets, and the full geometric model: the arm's uniform scale is
//! among what contacts cannot see).
//!
//! `cargo run --release -p ta40-calib --example setup_counts`

use nalgebra::Vector3;
use rand::SeedableRng;
use ta40_calib::data::{MeasurementSet, Reading, Sample};
use ta40_calib::eliminate::eliminate;
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::measure::MeasurementKind;
use ta40_calib::param::{Geometric, Linear, Parametrisation};
use ta40_calib::setup::{
    Ballbar, BarLength, Contact, PlaneContacts, PlaneGuess, TargetPositions, TargetSet,
};
use ta40_calib::simulate::random_configuration;
use ta40_model::{ErrorModel, FixedVector, Measurement, Ta40};
use ta40_tests::{Puma560Tool, Ur5};

fn counts<R: ErrorModel>(axis_point: Vector3<f64>) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    let qs: Vec<R::Joints> = (0..200)
        .map(|_| random_configuration::<R>(&mut rng))
        .collect();
    let options = IdentifyOptions::pose();
    let geometric = Geometric {
        observation: Measurement::Pose,
    };
    let offsets = Linear::joint_offsets::<R>(Measurement::Pose).ok();
    let points = |targets: &TargetSet| -> MeasurementSet<R> {
        let samples = qs
            .iter()
            .flat_map(|q| {
                let pose = R::fk(q);
                (0..targets.len()).map(move |t| (q, pose, t))
            })
            .map(|(q, pose, t)| {
                let p = pose.transform_point(&targets.offsets()[t].into()).coords;
                Sample::position(*q, p).with_target(t as u16)
            })
            .collect();
        MeasurementSet::with_reading(Reading::Position, samples).unwrap()
    };
    let run = |name: &str,
               set: &MeasurementSet<R>,
               kind: &dyn MeasurementKind<R>,
               params: &dyn Parametrisation<R>| {
        match eliminate(set, kind, params, &options) {
            Ok(e) => println!(
                "  {name:<34} {:>3}   not identifiable: {}",
                e.count(),
                e.dropped_names().join(" ")
            ),
            Err(err) => println!("  {name:<34} error: {err}"),
        }
    };
    println!(
        "{} — compiled: pose {}, tool point {}",
        R::NAME,
        R::independent_count(Measurement::Pose),
        R::independent_count(Measurement::Position)
    );
    for (name, offs) in [
        ("one target on the last axis", vec![axis_point]),
        (
            "one target 100 mm off the axis",
            vec![axis_point + Vector3::new(0.1, 0.0, 0.0)],
        ),
        (
            "three targets",
            vec![
                Vector3::new(0.1, 0.0, 0.0),
                Vector3::new(-0.05, 0.08, 0.02),
                Vector3::new(-0.05, -0.08, 0.04),
            ],
        ),
    ] {
        let targets = TargetSet::new(offs).unwrap();
        let set = points(&targets);
        run(name, &set, &TargetPositions { targets }, &geometric);
    }
    let cup = TargetSet::new(vec![axis_point + Vector3::new(0.03, 0.0, 0.0)]).unwrap();
    let pivot = R::fk(&R::Joints::zeros()).translation.vector * 0.5 + Vector3::new(0.2, 0.3, 0.1);
    let dist: Vec<Sample<R>> = qs
        .iter()
        .map(|q| {
            let x = R::fk(q).transform_point(&cup.offsets()[0].into()).coords;
            Sample::distance(*q, (x - pivot).norm())
        })
        .collect();
    let dist = MeasurementSet::with_reading(Reading::Distance, dist).unwrap();
    let ballbar = Ballbar {
        targets: cup.clone(),
        pivots: vec![pivot],
        length: BarLength::Known,
        reading_offset: 0.0,
    };
    run("ballbar (geometric)", &dist, &ballbar, &geometric);
    // Contacts with the horizontal plane through the point at the zero configuration: joint 2
    // moved from each configuration until the cup touches it (Newton on the nominal arm).
    let point = |q: &R::Joints| R::fk(q).transform_point(&cup.offsets()[0].into()).coords;
    let h = point(&R::Joints::zeros()).z - 0.2;
    let contacts: Vec<Sample<R>> = qs
        .iter()
        .filter_map(|q0| {
            let mut q = *q0;
            for _ in 0..40 {
                let v = point(&q).z - h;
                if v.abs() < 1e-12 {
                    return Some(Sample::contact(q));
                }
                let mut qh = q;
                qh.as_mut()[1] += 1e-6;
                let dv = (point(&qh).z - h - v) / 1e-6;
                if dv.abs() < 1e-3 {
                    return None;
                }
                q.as_mut()[1] -= (v / dv).clamp(-0.3, 0.3);
            }
            None
        })
        .collect();
    let contacts = MeasurementSet::with_reading(Reading::Contact, contacts).unwrap();
    let guess = PlaneGuess::fit::<R>(&contacts, &cup, 0);
    match (guess, &offsets) {
        (Ok(g), Some(o)) => {
            let plane = PlaneContacts {
                targets: cup,
                planes: vec![g],
                contact: Contact::Point,
            };
            run("plane contacts (joint offsets)", &contacts, &plane, o);
            run("plane contacts (geometric)", &contacts, &plane, &geometric);
        }
        (Err(e), _) => println!("  plane contacts: {e}"),
        (_, None) => println!("  plane contacts: no joint offsets for this model"),
    }
}

fn main() {
    counts::<Ta40>(Vector3::new(0.0, 0.0, 0.05));
    counts::<Ur5>(Vector3::new(0.0, 0.0, 0.05));
    counts::<Puma560Tool>(Vector3::new(0.0, 0.0, 0.05));
}
