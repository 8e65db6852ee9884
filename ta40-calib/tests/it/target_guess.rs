//! The closed-form first guess of unknown target offsets (`setup::guess`) on exact data of the
//! nominal TA-40: recovered to rounding in the world frame and through a registration, and
//! refused when the tool only turns about one axis in a tracker frame.

use nalgebra::{Isometry3, Vector3};
use ta40_calib::data::Sample;
use ta40_calib::setup::guess::guess_offsets;
use ta40_calib::simulate::{random_configuration, rng};
use ta40_calib::MeasurementSet;
use ta40_model::{Robot, Ta40};

fn points(
    qs: &[<Ta40 as Robot>::Joints],
    t: &Vector3<f64>,
    frame: &Isometry3<f64>,
) -> MeasurementSet<Ta40> {
    let samples = qs
        .iter()
        .map(|q| {
            let p = frame * (Ta40::fk(q) * nalgebra::Point3::from(*t));
            Sample::position(*q, p.coords)
        })
        .collect();
    MeasurementSet::new(ta40_model::Measurement::Position, samples).unwrap()
}

#[test]
fn exact_offsets_are_recovered() {
    let mut r = rng(3, 0);
    let qs: Vec<_> = (0..50)
        .map(|_| random_configuration::<Ta40>(&mut r))
        .collect();
    let t = Vector3::new(0.1, -0.02, 0.07);
    let world = points(&qs, &t, &Isometry3::identity());
    let g = guess_offsets::<Ta40>(&world, &[None], false).unwrap();
    assert!((g[0] - t).norm() < 1e-12, "{:?}", g[0]);
    let tracker = Isometry3::new(Vector3::new(2.5, -1.0, 0.4), Vector3::new(0.3, -1.2, 2.0));
    let set = points(&qs, &t, &tracker);
    let g = guess_offsets::<Ta40>(&set, &[None], true).unwrap();
    assert!((g[0] - t).norm() < 1e-7, "{:?}", (g[0] - t).norm());
}

#[test]
fn one_axis_of_rotation_cannot_place_a_target_in_a_tracker_frame() {
    // Only joint 1 turns: every tool orientation is a rotation about the vertical.
    let mut r = rng(4, 0);
    let q0 = random_configuration::<Ta40>(&mut r);
    let qs: Vec<_> = (0..20)
        .map(|i| {
            let mut q = q0;
            q.as_mut()[0] = -1.0 + 0.1 * i as f64;
            q
        })
        .collect();
    let t = Vector3::new(0.1, 0.0, 0.0);
    let tracker = Isometry3::new(Vector3::new(2.5, -1.0, 0.4), Vector3::new(0.3, -1.2, 2.0));
    let set = points(&qs, &t, &tracker);
    let err = guess_offsets::<Ta40>(&set, &[None], true)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("hardly changes") || err.contains("about two axes"),
        "{err}"
    );
    // In the world frame one pose is enough: no registration to confuse it with.
    let world = points(&qs, &t, &Isometry3::identity());
    let g = guess_offsets::<Ta40>(&world, &[None], false).unwrap();
    assert!((g[0] - t).norm() < 1e-12);
}
