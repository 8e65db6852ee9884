//! Inverse kinematics: the generated analytic solver (`analytic.rs`; the IK families and the
//! UR-type solver in `families.rs`), the numerical solver
//! (`numerical.rs`), calibrated IK and compensation (`calibrated.rs`). One test binary so that
//! the models (here) are derived once; the shared sampling and comparison helpers are here too.
//!
//! Time: the workspace crates build at opt-level 0 in `cargo test`, so counts are scaled to keep
//! the whole file under ~60 s on the loaded 2-core machine (50 s measured with the 1D search
//! added; 78–87 s at load ≈ 4 with the general-6R tests, ~12 s of it theirs;
//! 10,000 poses per closed-form arm for FK(IK(x)) = x, 1,000 for the 1D search, 50 per
//! general-6R arm; 200 poses × 50 seeds for "no solution missed").

use std::f64::consts::TAU;
use ta40_model::ik::{
    self, calibrated_ik, first_order_command, AnalyticIk, CalibratedChain, CalibratedIk, IkError,
    IkOptions, IkTarget,
};
use ta40_model::nalgebra::{Isometry3, Vector3};
use ta40_model::{ErrorModel, FixedVector, JointKind, Robot};

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/ta40.dh.yaml")]
struct Ta40Dh;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/puma560.dh.yaml")]
struct Puma;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_puma_base_tool.dh.yaml")]
struct PumaBaseTool;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_skew_general.dh.yaml")]
struct SkewGeneral;

/// Synthetic general 6R (random DH values; tests/ik_general_random.dh.yaml).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_general_random.dh.yaml")]
struct GeneralRandom;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_parallel_shoulder.dh.yaml")]
struct ParallelShoulder;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "../urdf/stanford.dh.yaml")]
struct Stanford;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "../urdf/ur5.urdf", base = "base_link", tip = "tool0")]
struct Ur5;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_ur10.dh.yaml")]
struct Ur10BaseTool;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_three_parallel_skew.dh.yaml")]
struct ThreeParallelSkew;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(urdf = "tests/ik_z1_type.urdf")]
struct Z1Type;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_wrist_start.dh.yaml")]
struct WristStart;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_wrist_start_orthogonal.dh.yaml")]
struct WristStartOrthogonal;

/// Synthetic arms of the special families without a dedicated solver (tests/ik_fam_*.dh.yaml;
/// ik/fam_general6r.rs).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par12.dh.yaml")]
struct FamPar12;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par34.dh.yaml")]
struct FamPar34;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_meet56.dh.yaml")]
struct FamMeet56;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_meet12.dh.yaml")]
struct FamMeet12;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par123.dh.yaml")]
struct FamPar123;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par234.dh.yaml")]
struct FamPar234;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par23.dh.yaml")]
struct FamPar23;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par45.dh.yaml")]
struct FamPar45;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_meet34.dh.yaml")]
struct FamMeet34;

#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_fam_par345.dh.yaml")]
struct FamPar345;

/// KUKA KR 16 from its published geometry (tests/ik_kr16.dh.yaml; spherical wrist).
#[derive(ta40_model::Robot, Debug, Clone, Copy, Default)]
#[robot(dh = "tests/ik_kr16.dh.yaml")]
struct Kr16;

/// The URDF-derived TA-40 of ta40-model (what the benchmark times).
use ta40_model::Ta40;

// ---------------------------------------------------------------------------------------------
// helpers

/// The seeded generator of the cross-crate tests (ChaCha8, `ta40_tests::sample::rng`).
struct Rng(rand_chacha::ChaCha8Rng);
impl Rng {
    fn new(seed: u64) -> Self {
        Rng(ta40_tests::sample::rng(seed))
    }
    fn unit(&mut self) -> f64 {
        rand::RngExt::random_range(&mut self.0, 0.0..1.0)
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.unit().max(1e-300), self.unit());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

fn random_q<R: Robot>(rng: &mut Rng) -> R::Joints {
    random_q_margin::<R>(rng, 0.0)
}

/// Inside the limits by `margin` (rad or m): the real arm's solution, a few mrad from the
/// nominal one, must still be within the limits.
fn random_q_margin<R: Robot>(rng: &mut Rng, margin: f64) -> R::Joints {
    let mut q = R::Joints::zeros();
    for (v, j) in q.as_mut().iter_mut().zip(R::joints()) {
        let (lo, hi) = match (j.limits, j.kind) {
            (Some((lo, hi)), _) => (lo + margin, hi - margin),
            (None, JointKind::Revolute) => (-TAU, TAU),
            (None, JointKind::Prismatic) => (-1.0, 1.0),
        };
        *v = rng.range(lo, hi);
    }
    q
}

/// (position m, orientation rad) between two poses.
fn pose_err(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation),
    )
}

/// Joint distance with revolute joints compared modulo 2π (max-abs).
fn joint_dist<R: Robot>(a: &R::Joints, b: &R::Joints) -> f64 {
    a.as_ref()
        .iter()
        .zip(b.as_ref())
        .zip(R::joints())
        .map(|((x, y), j)| match j.kind {
            JointKind::Revolute => {
                let d = (x - y).rem_euclid(TAU);
                d.min(TAU - d)
            }
            JointKind::Prismatic => (x - y).abs(),
        })
        .fold(0.0, f64::max)
}

fn within_limits<R: Robot>(q: &R::Joints) -> bool {
    q.as_ref()
        .iter()
        .zip(R::joints())
        .all(|(v, j)| v.is_finite() && j.within_limits(*v))
}

/// Checks every solution: finite, within limits, FK within `tol` m / rad of the target.
fn check_all<R: Robot>(sols: &[R::Joints], target: &Isometry3<f64>, tol: f64, what: &str) {
    for q in sols {
        assert!(within_limits::<R>(q), "{what}: {q:?} outside the limits");
        let (p, o) = pose_err(&R::fk(q), target);
        assert!(
            p < tol && o < tol,
            "{what}: FK(IK) off by {p:e} m, {o:e} rad at {q:?}"
        );
    }
}

mod analytic;
mod calibrated;
mod calibrated_all;
mod completeness;
mod continuum;
mod fam_general6r;
mod families;
mod general;
mod general6r;
mod nearly;
mod numerical;
mod puma_misses;
mod search;
mod wrist_start;
