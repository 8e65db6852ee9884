//! Inverse kinematics (source §2.8; numerical IK is practical with compiled code, unlike §2.8.1 says): numerical IK for every
//! description, the analytic solver the macro generates for arms with a spherical wrist, and
//! calibrated IK / error compensation (source Fig. 6).
//!
//! | what | items |
//! |---|---|
//! | numerical (damped least squares / Levenberg–Marquardt, any `R: Robot`) | [`solve`], [`solve_with`], [`IkOptions`], [`IkTarget`] |
//! | several branches numerically (multi-start, any `R: Robot`; no completeness guarantee) | [`solve_all`] |
//! | all solutions of the general 6R (Raghavan–Roth / Manocha–Canny elimination), generated for arms without special consecutive axes | [`general6r::General6r`] |
//! | geometric Jacobian from the DH frames | [`Jacobian`], [`geometric_jacobian`] |
//! | analytic, generated for Pieper (wrist at the end or, reversed, the start), UR-type and (1D search) offset-wrist arms | [`AnalyticIk`], [`IkFamily`], [`Solutions`], [`PieperParams`], [`ThreeParallelParams`], [`Search1dParams`] |
//! | singular continua: which joints a representative took freely, the continuum's direction | [`Solutions::free_joints`], [`continuum_tangent`] |
//! | polynomial root finding | [`poly`] |
//! | calibrated IK and compensation | [`CalibratedChain`], [`calibrated_ik`], [`first_order_command`] |
//! | every solution of the calibrated arm (continuation from the nominal family, certificates, branch flags) | [`CalibratedIk::solve_all`], [`Branch`], [`branch_of`], [`Certificate`] |
//! | the arm's reach (the IK tolerances' length); snapped nearly parallel pairs made exact | [`reach`], [`polish_exact`] |
//!
//! Conventions: metres and radians; a pose residual is `[Δp; δφ]` with
//! `Δp = p_target − p` and `R_target = exp([δφ]×)·R` (world frame).
//!
//! ```
//! use ta40_model::ik::{self, AnalyticIk, IkOptions, IkTarget};
//! use ta40_model::{Robot, Ta40};
//!
//! let q = [0.3, 0.4, -0.5, 0.6, 0.7, 0.8];
//! let target = Ta40::fk(&q);
//! // Generated analytic solver: all solutions (up to 8), nearest to the seed first.
//! let sols = Ta40::ik_all(&target, Some(&q));
//! assert!(sols.len() >= 2);
//! assert!(sols[0].iter().zip(&q).all(|(a, b)| (a - b).abs() < 1e-9));
//! // Numerical solver, generic over any Robot.
//! let s = ik::solve::<Ta40>(&IkTarget::Pose(target), &IkOptions::default(), Some(&[0.0; 6])).unwrap();
//! assert!(s.position_residual < 1e-10 && s.orientation_residual < 1e-10);
//! assert!(<Ta40 as AnalyticIk>::HAS_ANALYTIC_IK);
//! ```

mod calibrated;
mod calibrated_all;
mod continuum;
mod corrector;
mod exact;
pub mod general6r;
mod jacobian;
mod kernels;
mod multistart;
mod numerical;
pub(crate) mod pieper;
pub mod poly;
mod reach;
pub(crate) mod reversed;
pub(crate) mod search1d;
mod solutions;
pub(crate) mod three_parallel;

pub use calibrated::{calibrated_ik, first_order_command, CalibratedChain, CalibratedIk};
pub use calibrated_all::{
    branch_of, Branch, CalibratedSolution, CalibratedSolutions, Certificate, Fallback, HALVINGS,
};
pub use continuum::{continuum_tangent, NULL_RELATIVE};
pub use exact::polish_exact;
pub use jacobian::{geometric_jacobian, pose_residual, Jacobian, MAX_DOF};
pub use multistart::solve_all;
pub use numerical::{solve, solve_with, IkError, IkOptions, IkSolution, IkTarget};
pub use reach::reach;
pub use solutions::{wrap_into_limits, Solutions, MAX_SOLUTIONS};
pub use ta40_core::ik_family::{IkFamily, Search1dParams, ThreeParallelParams};
pub use ta40_core::pieper::{PieperCase, PieperParams};

use crate::Robot;
use nalgebra::Isometry3;

/// The analytic IK the macro generates (implemented for every `#[derive(Robot)]`).
///
/// [`Self::IK_FAMILY`] is the arm's family, classified at compile time from the DH table
/// (special consecutive axis pairs, scale-aware tolerances). [`Self::HAS_ANALYTIC_IK`] is true
/// when a solver returning all branches is generated: six revolute joints whose last three
/// axes meet in one point (a spherical wrist: `a4 = a5 = 0`, `d5 = 0`, `sin α4 ≠ 0`,
/// `sin α5 ≠ 0`; Pieper), whose first three do (the reversed chain's Pieper problem), or whose
/// axes 2, 3, 4 are parallel and axes 5, 6 meet (UR type) — closed forms — or, by a 1D search
/// over one joint (IK-Geo), whose axes 4 and 5 (or 2 and 3) intersect without a closed form
/// (an offset wrist), or — the general 6R, no special consecutive axes — by Raghavan–Roth
/// elimination as Manocha & Canny (1994) compute it ([`general6r`], up to 16 solutions). Other
/// descriptions (not 6R; two parallel axes elsewhere than 2, 3 / 4, 5 without an intersecting
/// pair there) return `None` and use [`solve`].
pub trait AnalyticIk: Robot {
    /// Whether [`Self::ik_analytic`] solves (closed form or the 1D search; see the trait docs).
    const HAS_ANALYTIC_IK: bool;
    /// The arm's IK family (decided by the model compiler).
    const IK_FAMILY: IkFamily;
    /// All joint solutions for the tool pose `target` (world frame), at most
    /// [`MAX_SOLUTIONS`], within the joint limits (revolute angles shifted by 2π when that
    /// brings them inside), nearest to `seed` first when one is given. `None` when the arm has
    /// no analytic solver; an empty list when the pose is out of reach.
    fn ik_analytic(
        target: &Isometry3<f64>,
        seed: Option<&Self::Joints>,
    ) -> Option<Solutions<Self::Joints>>;

    /// Starting points for the calibrated arm's IK ([`CalibratedIk::solve_all`]): the
    /// family's solutions without joint limits, the solver's residual tolerance raised to
    /// `slack` (m) so that near misses (a pair of branches just out of the nominal arm's
    /// reach, clamped) are returned too; they are starts, not solutions. `None` without an
    /// analytic solver. The default is [`Self::ik_analytic`] without a seed.
    fn ik_starts(target: &Isometry3<f64>, slack: f64) -> Option<Solutions<Self::Joints>> {
        let _ = slack;
        Self::ik_analytic(target, None)
    }
}

/// Six revolute joints without limits: the joints the starts of [`AnalyticIk::ik_starts`]
/// are solved for (a calibrated solution inside the limits may continue a nominal one just
/// outside them).
pub const FREE_JOINTS_6: [crate::JointSpec; 6] = [crate::JointSpec {
    name: "",
    kind: crate::JointKind::Revolute,
    limits: None,
}; 6];
