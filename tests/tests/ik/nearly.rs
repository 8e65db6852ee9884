//! Arms with a snapped nearly parallel pair keep their family's generated solver: the Kinova
//! j2s6s200 (example-robot-data; axes 2 and 3 anti-parallel to 2.07e-13 rad, compiled with a
//! residual `K_2`) is solved by Pieper's closed form on the table with the pair exactly
//! anti-parallel, each solution polished on the exact chain. Checked through the URDF oracle
//! (an independent urdf-rs chain product), no seed.

use super::*;
use ta40_model::ik::IkFamily;
use ta40_tests::models::KinovaJ2s6s200 as Kinova;
use ta40_tests::oracle::Oracle;

#[test]
fn kinova_keeps_its_spherical_wrist_solver() {
    const { assert!(<Kinova as AnalyticIk>::HAS_ANALYTIC_IK) };
    assert_eq!(
        <Kinova as AnalyticIk>::IK_FAMILY,
        IkFamily::SphericalWristEnd
    );
    assert!(
        Kinova::DH[1].post.is_some(),
        "the pair 2, 3 carries its residual"
    );
    let o = Oracle::for_model::<Kinova>();
    let f =
        super::general::run::<Kinova>("Kinova j2s6s200", &o, 300, 91, |x| Kinova::ik_all(x, None));
    // A spherical-wrist arm has up to 8 solutions; the original must be among them (misses
    // only at singular poses: none in 300 random configurations).
    assert!(f.share >= 0.99, "found {:.2} %", 100.0 * f.share);
    assert!(f.mean >= 2.0, "{} solutions on average", f.mean);
    assert!(f.worst <= 1e-10, "worst FK(IK) {:e}", f.worst);
}

/// The generated reach equals the run-time one (same samples) and is the arm's size.
#[test]
fn reach_is_the_arms_size() {
    let r = ik::reach::<Kinova>();
    assert!(
        (r - Kinova::IK_REACH).abs() <= 1e-12 * r,
        "{r} vs {}",
        Kinova::IK_REACH
    );
    assert!((ik::reach::<Ur5>() - Ur5::IK_REACH).abs() <= 1e-12);
    // UR5: |a2| + |a3| + the wrist offsets bound the reach; the base height does not count.
    let reach = std::hint::black_box(Ur5::IK_REACH);
    assert!(reach > 0.8 && reach < 1.2, "{reach}");
}
