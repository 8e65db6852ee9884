//! The generated closed-form IK of a spherical wrist at the start (axes 1, 2, 3 meeting): the
//! reversed chain's Pieper problem (tests/ik_wrist_start.dh.yaml: the quartic case, a
//! non-orthogonal "wrist", base and tool), checked against the YAML oracle.

use super::completeness::round_trip_oracle;
use super::families::report;
use super::*;
use ta40_model::ik::IkFamily;
use ta40_tests::oracle::yaml::YamlDh;

fn oracle() -> YamlDh {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/ik_wrist_start.dh.yaml");
    YamlDh::from_file(std::path::Path::new(path)).expect("oracle reads the file")
}

#[test]
fn wrist_start_is_classified_and_solved_in_closed_form() {
    const {
        assert!(matches!(
            WristStart::IK_FAMILY,
            IkFamily::SphericalWristStart
        ));
        assert!(WristStart::HAS_ANALYTIC_IK);
    };
    assert!(WristStart::IK_FAMILY_REASON.contains("axes 1, 2, 3 meet"));
    // The reversed arm's limits: joint 1′ is joint 6 negated.
    assert_eq!(
        WristStart::IK_REVERSED_JOINTS[0].limits,
        WristStart::JOINTS[5].limits.map(|(lo, hi)| (-hi, -lo))
    );
}

fn wrist_start(count: usize) {
    let o = oracle();
    let s = round_trip_oracle::<WristStart>(&|q| o.fk(q), count, 41);
    report::<WristStart>(&s);
}

#[test]
fn wrist_start_fk_of_ik_and_completeness() {
    wrist_start(2_000);
}

/// The acceptance count: `cargo test --release -p ta40-tests --test ik wrist_start_10k -- --ignored
/// --nocapture` (measured: 3.291 solutions, 100 % found, worst 2.5e-15).
#[test]
#[ignore = "10,000 configurations: run in release"]
fn wrist_start_10k() {
    wrist_start(10_000);
}

#[test]
fn wrist_start_singular_and_unreachable_targets() {
    // Generic poses are reproduced to rounding; θ2 = 0 puts axes 1, 2, 3 in one plane (the
    // start wrist's singularity, like θ5 = 0 of an end wrist): the two wrist branches merge
    // and the seed is reproduced to √rounding (~1e-7 rad), FK still to 1e-10.
    for (q, tol) in [
        ([0.3, 0.4, 0.2, -0.4, 0.5, 0.6], 1e-9),
        ([0.0, 0.3, 0.0, 0.0, 0.0, 0.0], 1e-9),
        ([0.3, 0.0, 0.2, -0.4, 0.5, 0.6], 1e-6),
    ] {
        let x = WristStart::fk(&q);
        let sols = WristStart::ik_all(&x, Some(&q));
        check_all::<WristStart>(&sols, &x, 1e-10, "wrist start");
        let d = joint_dist::<WristStart>(&sols[0], &q);
        assert!(d < tol, "{q:?}: {d:e} {:?}", sols.as_slice());
    }
    assert!(WristStart::ik_all(&Isometry3::translation(5.0, 0.0, 0.0), None).is_empty());
    let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
    assert!(WristStart::ik_all(&nan, None).is_empty());
}
