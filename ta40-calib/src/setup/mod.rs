//! Measurement setups known at run time, as measurement kinds with *setup unknowns*
//! ([`crate::measure::MeasurementKind::setup_names`]) identified with the arm:
//!
//! | kind | rows per sample | setup unknowns | reading |
//! |---|---|---|---|
//! | [`TargetPositions`] | 3 | each target's offset on the tool (`tK.dx, tK.dy, tK.dz`) | `x, y, z` (+ `target`) |
//! | [`Ballbar`] | 1 | target offsets, each pivot (`pK.x, pK.y, pK.z`), optionally the bar's offset (`bar`) | `distance` (+ `pivot`, `target`) |
//! | [`PlaneContacts`] | 1 | target offsets, each plane (`planeK.a, planeK.b, planeK.h`) | `plane` (+ `target`) |
//!
//! All are built on the full-pose `G_e` through the row map of a point at a run-time offset
//! ([`point`]): the measured point need not be the one the model was compiled for. Which of the
//! unknowns a data set determines (a target on the last joint's axis, one target or several,
//! what a ballbar or a plane cannot see) is decided by the run-time elimination
//! ([`crate::eliminate`]), with the same rank test as the diagnostics.

mod ballbar;
mod fixed;
mod plane;
pub(crate) mod point;
mod targets;

pub use ballbar::{Ballbar, BarLength};
pub use fixed::FixedSetup;
pub use plane::{PlaneContacts, PlaneGuess};
pub use targets::{TargetPositions, TargetSet};
