//! The target families the macro proves at compile time (`ErrorModel::TARGET_FAMILIES`, the
//! numerical rank of the stacked target rows on the description's own chain) against the
//! run-time elimination on data (`eliminate`: a different rank test, on the generated `G_e`
//! through the run-time row map), and the classification of a campaign's targets.

use nalgebra::Vector3;
use ta40_calib::data::{Reading, Sample};
use ta40_calib::eliminate::eliminate;
use ta40_calib::identify::IdentifyOptions;
use ta40_calib::param::Geometric;
use ta40_calib::setup::family::FamilyCheck;
use ta40_calib::setup::{TargetPositions, TargetSet};
use ta40_calib::simulate::{random_configuration, rng};
use ta40_calib::MeasurementSet;
use ta40_model::{ErrorModel, Measurement, Ta40, TargetFamily};
use ta40_tests::{Puma560Tool, Ur5};

fn runtime_count<R: ErrorModel>(offsets: &[Vector3<f64>]) -> usize {
    let mut r = rng(9, 0);
    let samples = (0..120)
        .flat_map(|_| {
            let q = random_configuration::<R>(&mut r);
            let pose = R::fk(&q);
            offsets
                .iter()
                .enumerate()
                .map(move |(t, o)| {
                    let p = pose.transform_point(&(*o).into()).coords;
                    Sample::<R>::position(q, p).with_target(t as u16)
                })
                .collect::<Vec<_>>()
        })
        .collect();
    let set = MeasurementSet::with_reading(Reading::Position, samples).unwrap();
    let kind = TargetPositions {
        targets: TargetSet::new(offsets.to_vec()).unwrap(),
    };
    let geometric = Geometric {
        observation: Measurement::Pose,
    };
    eliminate(&set, &kind, &geometric, &IdentifyOptions::pose())
        .unwrap()
        .count()
}

/// `axis`: a point on the last joint's axis in the tool frame for this arm.
fn agrees<R: ErrorModel>(axis: Vector3<f64>) -> [usize; 3] {
    let f = R::TARGET_FAMILIES.expect("generated models prove their families");
    let off = axis + Vector3::new(0.07, -0.03, 0.0);
    let three = [
        axis + Vector3::new(0.1, 0.0, 0.0),
        axis + Vector3::new(-0.05, 0.08, 0.02),
        axis + Vector3::new(-0.05, -0.08, 0.04),
    ];
    let cases: [(&[Vector3<f64>], TargetFamily); 3] = [
        (&[axis], TargetFamily::OnLastAxis),
        (&[off], TargetFamily::OffAxis),
        (&three, TargetFamily::Three),
    ];
    for (offsets, family) in cases {
        let check = FamilyCheck::of::<R>(&TargetSet::new(offsets.to_vec()).unwrap()).unwrap();
        assert_eq!(check.family, family, "{}: {offsets:?}", R::NAME);
        assert_eq!(
            runtime_count::<R>(offsets),
            f.count(family),
            "{}: {}",
            R::NAME,
            family.name()
        );
    }
    [f.on_last_axis, f.off_axis, f.three]
}

#[test]
fn compile_time_families_equal_the_runtime_rank() {
    let ta40 = agrees::<Ta40>(Vector3::new(0.0, 0.0, 0.05));
    let ur5 = agrees::<Ur5>(Vector3::new(0.0, 0.0, 0.05));
    let puma = agrees::<Puma560Tool>(Vector3::new(0.0, 0.0, 0.05));
    eprintln!("families (on axis, off axis, three): TA-40 {ta40:?}, UR5 {ur5:?}, PUMA 560 + tool {puma:?}");
    assert_eq!(ta40, [25, 27, 33]);
    // Two targets are no proven family.
    let two = TargetSet::new(vec![Vector3::x() * 0.1, Vector3::y() * 0.1]).unwrap();
    assert!(FamilyCheck::of::<Ta40>(&two).is_none());
}
