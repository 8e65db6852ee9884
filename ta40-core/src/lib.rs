//! The vocabulary and maths shared by the ta40 model compiler (`ta40-codegen`, run inside the
//! proc-macro) and the runtime (`ta40-model`, `ta40-calib`) — the pattern of `sqlx-core` under
//! `sqlx-macros-core` and `sqlx`: the macro runs at compile time the same code the runtime uses,
//! and nothing here is defined twice.
//!
//! # Glossary
//!
//! The words the code and the messages use, in one sense each:
//!
//! - **observation**: what one row of data says about the arm — a tool pose, a point, a
//!   distance or a contact — at one joint configuration.
//! - **kind**: the kind of observation a data set holds. [`Measurement`] is the compiled kind
//!   (pose or position of the tool, what the generated error model differentiates); the
//!   calibration runtime's `MeasurementKind` trait is a run-time kind built from a setup (it
//!   maps observations to residual rows through the compiled kind).
//! - **reading**: the numbers an instrument gives for one observation (six for a pose, three for
//!   a point, one for a distance), the columns of a data file.
//! - **station**: one placement of the instrument's fixed part (a ball-bar pivot, a plane, a
//!   tracker position); an observation names the station it was taken from.
//! - **setup**: the measurement arrangement of a campaign — the kind, the targets on the tool,
//!   the stations — from which the runtime builds its `MeasurementKind`.
//! - **family**: a class the compiler proves something for. An *IK family* ([`IkFamily`]) is the
//!   closed-form solver an arm's geometry admits; a *target family* ([`TargetFamily`]) is where
//!   run-time targets sit on the tool, with the counts of unknowns they determine.
//!
//! | module | what |
//! |---|---|
//! | [`dh`] | [`DhRow`] and its transform, [`dh_matrix`] / [`dh_transform`] (Eq. 2.3.2–2.3.3) |
//! | [`joint`] | [`JointKind`] with its behaviour (θ/d split, motion, units, sampling range) |
//! | [`measurement`] | [`Measurement`]: what the generated error model observes (pose or point) |
//! | [`error_id`] | [`ErrorComponent`] and [`ErrorId`]: the names of the generalized errors |
//! | [`mod@error_transform`] | the exact error transform `E_i` and its derivative (SO(3) left Jacobian) |
//! | [`rng`] | [`SplitMix64`]: the deterministic generator of the compile-time proof and the IK restarts |
//! | [`pieper`] | [`PieperParams`]: the constants of the generated spherical-wrist IK |
//! | [`target_family`] | [`TargetFamilies`]: the run-time target families' counts the compiler proves |
//! | [`ik_family`] | [`IkFamily`] (the compile-time classification) and [`ThreeParallelParams`] (UR-type IK) |
//!
//! ```
//! use ta40_core::{ErrorComponent, ErrorId, JointKind, Measurement};
//! let id = ErrorId::new(3, ErrorComponent::S);
//! assert_eq!(id.to_string(), "εs3");
//! assert_eq!(ErrorId::parse("ey0"), Some(ErrorId::new(0, ErrorComponent::Y)));
//! assert_eq!(JointKind::Prismatic.split(0.2, 0.25, 0.5), (0.2, 0.75)); // (θ, d) = (θ⁰, q + d⁰)
//! assert_eq!(Measurement::Position.rows(), 3);
//! ```
#![warn(missing_docs)]
#![deny(unsafe_op_in_unsafe_fn)]

pub mod dh;
pub mod error_id;
pub mod error_transform;
pub mod ik_family;
pub mod joint;
pub mod measurement;
pub mod pieper;
pub mod rng;
pub mod target_family;

pub use dh::{dh_matrix, dh_transform, DhRow};
pub use error_id::{ErrorComponent, ErrorId};
pub use error_transform::{error_transform, exp_and_left_jacobian, left_jacobian};
pub use ik_family::{IkFamily, Search1dParams, ThreeParallelParams};
pub use joint::JointKind;
pub use measurement::Measurement;
pub use pieper::{PieperCase, PieperParams, Rigid};
pub use rng::SplitMix64;
pub use target_family::{TargetFamilies, TargetFamily};
