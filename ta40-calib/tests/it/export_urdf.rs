//! The exported URDF reproduces the calibrated FK: the file is reloaded through the tests crate's
//! independent URDF oracle (urdf-rs + a plain product of the joints' own origins and motions) and
//! compared with `fk_with_errors(q, ε)` to 1e-9 m / rad at many configurations, for random ε of
//! σ 1 mm / 1 mrad.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use ta40_calib::export_urdf::{calibrated_urdf, CalibratedUrdf};
use ta40_calib::simulate::random_configuration;
use ta40_model::{ErrorModel, FixedVector};
use ta40_tests::compare::pose_error;
use ta40_tests::oracle::urdf::UrdfOracle;
use ta40_tests::{Description, FixedContinuous, GripperTree, Model, Puma560Tool, SkewTilted, Ur5};

const TOL: f64 = 1e-9;
const CONFIGURATIONS: usize = 300;

/// The TA-40 relative to its own base (no E_0), from its URDF.
#[derive(ta40_model::Robot, Debug, Clone, Copy)]
#[robot(
    urdf = "../urdf/ta40.urdf",
    base = "base_link",
    tip = "tool0",
    relative_to_base
)]
struct Ta40UrdfRelative;

/// The TA-40 without its tool0 frame (tip = link 6), a fixed joint without `<origin>`, an origin
/// written as a start/end pair.
#[derive(ta40_model::Robot, Debug, Clone, Copy)]
#[robot(urdf = "tests/data/tip_without_tool.urdf")]
struct TipWithoutTool;

fn random_errors<R: ErrorModel>(seed: u64) -> R::Errors {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut eps = R::Errors::zeros();
    for v in eps.as_mut() {
        let n: f64 = StandardNormal.sample(&mut rng);
        *v = 1e-3 * n; // 1 mm or 1 mrad
    }
    eps
}

/// Writes the export to a temporary file and loads it with the oracle (`base`, `tip` as the
/// source description selects them; the added tip when the export made one).
fn reload(u: &CalibratedUrdf, base: Option<&str>, tip: Option<&str>) -> UrdfOracle {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("calibrated.urdf");
    std::fs::write(&path, &u.text).unwrap();
    let tip = u.added_tip.as_deref().or(tip);
    UrdfOracle::from_file(&path, base, tip).unwrap_or_else(|e| panic!("{e}\n{}", u.text))
}

/// Largest FK difference between the reloaded URDF and `fk_with_errors`, and the largest
/// difference between nominal and calibrated FK (the errors must matter).
fn check<R: ErrorModel>(
    eps: &R::Errors,
    base: Option<&str>,
    tip: Option<&str>,
    seed: u64,
) -> CalibratedUrdf {
    let u = calibrated_urdf::<R>(eps, "test").unwrap();
    let oracle = reload(&u, base, tip);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut worst, mut effect) = (0.0f64, 0.0f64);
    for _ in 0..CONFIGURATIONS {
        let q = random_configuration::<R>(&mut rng);
        let want = R::fk_with_errors(&q, eps).to_homogeneous();
        let got = oracle.fk(q.as_ref());
        let (dp, dr) = pose_error(&got, &want);
        worst = worst.max(dp).max(dr);
        let (np, _) = pose_error(&R::fk(&q).to_homogeneous(), &want);
        effect = effect.max(np);
    }
    assert!(
        worst <= TOL,
        "{}: the exported URDF differs from fk_with_errors by {worst:e}\n{}",
        R::NAME,
        u.text
    );
    assert!(effect > 1e-4, "{}: the errors had no effect", R::NAME);
    u
}

fn check_model<M: Model + ErrorModel>(seed: u64) -> CalibratedUrdf {
    let eps = random_errors::<M>(seed);
    match M::SOURCE {
        Description::Urdf { base, tip, .. } => check::<M>(&eps, base, tip, seed),
        Description::DhYaml { .. } => check::<M>(&eps, Some("base_link"), Some("tool0"), seed),
    }
}

#[test]
fn ta40_export_reproduces_the_calibrated_fk() {
    for seed in 0..4 {
        let eps = random_errors::<ta40_model::Ta40>(seed);
        let u = check::<ta40_model::Ta40>(&eps, Some("base_link"), Some("tool0"), seed);
        // Frames 0…6 leave through joint_1 … joint_6 and the flange joint.
        assert_eq!(
            u.changed,
            [
                "joint_1",
                "joint_2",
                "joint_3",
                "joint_4",
                "joint_5",
                "joint_6",
                "joint_6-tool0"
            ]
        );
        assert_eq!(u.added_tip, None);
    }
}

#[test]
fn export_keeps_the_rest_of_the_text() {
    let eps = random_errors::<ta40_model::Ta40>(9);
    let u = calibrated_urdf::<ta40_model::Ta40>(&eps, "kept").unwrap();
    let src = ta40_model::Ta40::DESCRIPTION;
    // Every line of the source that is not a corrected <origin> is still there, in order.
    let mut out = u.text.lines();
    for line in src
        .lines()
        .filter(|l| !l.trim_start().starts_with("<origin"))
    {
        assert!(
            out.any(|o| o == line),
            "line lost or reordered: {line:?}\n{}",
            u.text
        );
    }
    assert!(u
        .text
        .starts_with("<?xml version=\"1.0\"?>\n<!--\n  Calibrated by ta40"));
    assert_eq!(
        u.text.matches("<origin").count(),
        src.matches("<origin").count()
    );
}

#[test]
fn fixed_joints_between_moving_joints() {
    let u = check_model::<FixedContinuous>(11);
    // Frames whose link is left by a fixed joint are corrected on that fixed joint.
    assert!(
        u.changed.contains(&"pedestal_joint".to_string()),
        "{:?}",
        u.changed
    );
    assert!(
        u.changed.contains(&"joint_2_fixed".to_string()),
        "{:?}",
        u.changed
    );
    assert!(
        u.changed.contains(&"joint_5_fixed".to_string()),
        "{:?}",
        u.changed
    );
}

#[test]
fn skew_tilted_ur5_and_a_tree() {
    check_model::<SkewTilted>(12);
    check_model::<Ur5>(13);
    let u = check_model::<GripperTree>(14);
    assert!(u.text.contains("finger"), "the other branches are kept");
}

#[test]
fn no_base_errors() {
    let eps = random_errors::<Ta40UrdfRelative>(15);
    let u = check::<Ta40UrdfRelative>(&eps, Some("base_link"), Some("tool0"), 15);
    assert!(!u.changed.contains(&"joint_1".to_string()));
}

#[test]
fn tip_link_without_outgoing_joint_gets_a_calibrated_frame() {
    let eps = random_errors::<TipWithoutTool>(16);
    let u = check::<TipWithoutTool>(&eps, None, None, 16);
    assert_eq!(u.added_tip.as_deref(), Some("link_6_calibrated"));
    assert!(u.changed.contains(&"upper_arm".to_string()));
    // The comment that looks like a joint is untouched; the inserted origin is indented.
    assert!(u
        .text
        .contains("<!-- <joint name=\"joint_2\"> (a comment that looks like a joint) -->"));
    assert!(u
        .text
        .contains("<joint name=\"upper_arm\" type=\"fixed\">\n    <origin xyz=\""));
    // Without E_6 no frame is added.
    let mut e = eps;
    e.as_mut()[36..].fill(0.0);
    let u = check::<TipWithoutTool>(&e, None, None, 17);
    assert_eq!(u.added_tip, None);
}

#[test]
fn dh_table_robot_is_written_as_a_urdf_of_its_chain() {
    let u = check_model::<Puma560Tool>(18);
    assert!(u.text.contains("<link name=\"dh_frame_6\"/>"));
    assert!(u.text.contains("Written from the DH table"));
}

/// Axes 2 and 3 anti-parallel to within 1e-9 rad (a snapped pair: row 2 carries its constant
/// `K_2`), and parallel to within 1e-6 rad: the export of the URDF, with frame 2 after `K_2`.
#[derive(ta40_model::Robot, Debug, Clone, Copy)]
#[robot(urdf = "../tests/near_parallel/antiparallel_1e-9.urdf")]
struct NearAntiParallel;

#[derive(ta40_model::Robot, Debug, Clone, Copy)]
#[robot(urdf = "../tests/near_parallel/parallel_1e-6.urdf")]
struct NearParallel;

#[test]
fn nearly_parallel_axes_export_exactly() {
    assert!(NearAntiParallel::DH[1].post.is_some() && NearParallel::DH[1].post.is_some());
    check::<NearAntiParallel>(&random_errors::<NearAntiParallel>(91), None, None, 92);
    check::<NearParallel>(&random_errors::<NearParallel>(93), None, None, 94);
}
