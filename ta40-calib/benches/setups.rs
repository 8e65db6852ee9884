//! Identification time of the run-time measurement setups: 1,000 samples of each
//! kind on the TA-40, from the perturbed-URDF truth of the tests (tests/it/common/truth.rs):
//! one reflector 100 mm off the last axis, three reflectors (334 poses × 3), a ballbar
//! (σ 1 µm) and plane contacts (joint offsets). Each run is the
//! whole [`identify_eliminating`]: the run-time
//! elimination, then Levenberg–Marquardt from the nominal model to convergence.
//!
//! `cargo bench -p ta40-calib --bench setups`

#[path = "../tests/it/common/truth.rs"]
mod truth;

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use std::hint::black_box;
use std::time::Duration;
use ta40_calib::eliminate::identify_eliminating;
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::measure::MeasurementKind;
use ta40_calib::param::{Geometric, Linear, Parametrisation};
use ta40_calib::setup::{
    Ballbar, BarLength, Contact, PlaneContacts, PlaneGuess, TargetPositions, TargetSet,
};
use ta40_calib::system::Weights;
use ta40_calib::MeasurementSet;
use ta40_model::{Measurement, Ta40};
use truth::{configurations, TrueArm};

fn bench(c: &mut Criterion) {
    let geometric = Geometric {
        observation: Measurement::Pose,
    };
    let tracker = IdentifyOptions::pose();
    let fine = IdentifyOptions {
        weights: Weights {
            position: 1e-6,
            orientation: 1e-6,
        },
        ..IdentifyOptions::pose()
    };
    let one = [Vector3::new(0.1, 0.0, 0.0)];
    let three = [
        Vector3::new(0.1, 0.0, 0.0),
        Vector3::new(-0.05, 0.08, 0.02),
        Vector3::new(-0.05, -0.08, 0.04),
    ];
    let cup = [Vector3::new(0.03, 0.0, 0.05)];
    // Plane contacts: the joint offsets (with the target and the plane), the figure the
    // documentation quotes.
    let offsets = Linear::joint_offsets::<Ta40>(Measurement::Pose).unwrap();
    type Case<'a> = (
        &'a str,
        MeasurementSet<Ta40>,
        Box<dyn MeasurementKind<Ta40>>,
        &'a IdentifyOptions,
        &'a dyn Parametrisation<Ta40>,
    );
    let mut cases: Vec<Case> = Vec::new();
    let t = TrueArm::new(1, 1e-3, 1e-3, &one, 1e-3);
    let set = t.measure(&configurations(1, 1000), &[0]);
    let set = set.transformed(&t.tracker_from_world.inverse());
    let kind = TargetPositions {
        targets: TargetSet::new(one.to_vec()).unwrap(),
    };
    cases.push(("one_target", set, Box::new(kind), &tracker, &geometric));
    let t = TrueArm::new(2, 1e-3, 1e-3, &three, 1e-3);
    let set = t.measure(&configurations(2, 334), &[0, 1, 2]);
    let set = set
        .transformed(&t.tracker_from_world.inverse())
        .subset(&(0..1000).collect::<Vec<_>>());
    let kind = TargetPositions {
        targets: TargetSet::new(three.to_vec()).unwrap(),
    };
    cases.push(("three_targets", set, Box::new(kind), &tracker, &geometric));
    let targets = TargetSet::new(cup.to_vec()).unwrap();
    let t = TrueArm::new(3, 1e-3, 1e-3, &cup, 0.0);
    let set = t.ballbar(
        &configurations(3, 1000),
        0,
        &Vector3::new(0.7, 0.35, 0.25),
        1e-6,
    );
    let pivot = Ballbar::fit_pivot::<Ta40>(&set, &targets, 0, 0.0).unwrap();
    let kind = Ballbar {
        targets: targets.clone(),
        pivots: vec![pivot],
        length: BarLength::Known,
        reading_offset: 0.0,
    };
    cases.push(("ballbar", set, Box::new(kind), &fine, &geometric));
    let t = TrueArm::new(4, 1e-3, 1e-3, &cup, 0.0);
    let set = t.contacts(&configurations(4, 1600), 0, &Vector3::z(), 0.45, 1, 1e-6);
    let set = set.subset(&(0..1000).collect::<Vec<_>>());
    let guess = PlaneGuess::fit::<Ta40>(&set, &targets, 0).unwrap();
    let kind = PlaneContacts {
        targets,
        planes: vec![guess],
        contact: Contact::Point,
    };
    cases.push(("plane_joint_offsets", set, Box::new(kind), &fine, &offsets));

    // The same-run reference: the compiled observation (the tool point, 25 parameters) on
    // 1,000 position samples of the same kind of truth.
    let t = TrueArm::new(5, 1e-3, 1e-3, &[Vector3::zeros()], 0.0);
    let reference = t.measure(&configurations(5, 1000), &[0]);
    let reference = reference.transformed(&t.tracker_from_world.inverse());
    let position = IdentifyOptions {
        kind: Measurement::Position,
        ..IdentifyOptions::pose()
    };

    let mut g = c.benchmark_group("identify_setup_1000_samples");
    g.sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("reference_compiled_position", |b| {
        b.iter(|| ta40_calib::identify::identify(black_box(&reference), &position).unwrap())
    });
    for (name, set, kind, options, params) in &cases {
        assert_eq!(set.len(), 1000, "{name}");
        let out = identify_eliminating(set, kind.as_ref(), *params, options, &mut |_| {}).unwrap();
        assert!(out.identification.converged, "{name}");
        eprintln!(
            "{name}: {} unknowns, {} iterations, {} evaluations",
            out.elimination.count(),
            out.identification.iterations,
            out.identification.evaluations
        );
        g.bench_function(*name, |b| {
            b.iter(|| {
                identify_eliminating(black_box(set), kind.as_ref(), *params, options, &mut |_| {})
                    .unwrap()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
