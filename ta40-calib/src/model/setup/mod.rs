//! Measurement setups known at run time, as measurement kinds with *setup unknowns*
//! ([`crate::model::measure::MeasurementKind::setup_names`]) identified with the arm:
//!
//! | kind | rows per sample | setup unknowns | reading |
//! |---|---|---|---|
//! | [`TargetPositions`] | 3 | each target's offset on the tool (`tK.dx, tK.dy, tK.dz`) | `x, y, z` (+ `target`) |
//! | [`Ballbar`] | 1 | target offsets, each pivot (`pK.x, pK.y, pK.z`), optionally the bar's offset (`bar`) | `distance` (+ `pivot`, `target`) |
//! | [`PlaneContacts`] | 1 (3 flush: [`Contact::Flush`]) | target offsets, each plane (`planeK.a, planeK.b, planeK.h`) | `plane` (+ `target`) |
//!
//! All are built on the full-pose `G_e` through the row map of a point at a run-time offset
//! (`point`): the measured point need not be the one the model was compiled for. Which of the
//! unknowns a data set determines (a target on the last joint's axis, one target or several,
//! what a ballbar or a plane cannot see) is decided by the run-time elimination
//! ([`crate::solve::eliminate`]), with the same rank test as the diagnostics.

mod ballbar;
pub mod family;
mod fixed;
mod flush;
pub mod guess;
mod plane;
pub(crate) mod point;
mod targets;

pub use ballbar::{Ballbar, BarLength};
pub use fixed::FixedSetup;
pub use plane::{Contact, PlaneContacts, PlaneGuess};
pub use targets::{TargetPositions, TargetSet};

use crate::io::data::{Reading, Sample, Samples};
use crate::Error;

/// What a kind with fixed stations (ballbar pivots, planes) accepts: `set` reads `reading`
/// and the kind has at least one station.
pub(crate) fn accepts_stations<R: ta40_model::Robot>(
    set: &dyn Samples<R>,
    reading: Reading,
    requested: &'static str,
    stations: usize,
    station: &str,
) -> Result<(), Error> {
    if set.reading() != reading {
        return Err(Error::KindMismatch {
            requested,
            available: set.reading().name(),
        });
    }
    if stations == 0 {
        return Err(Error::invalid(requested, format!("no {station}")));
    }
    Ok(())
}

/// `sample`'s station exists among `stations` (named `station` in the message).
pub(crate) fn check_station<R: ta40_model::Robot>(
    sample: &Sample<R>,
    stations: usize,
    station: &str,
) -> Result<(), String> {
    if usize::from(sample.station) >= stations {
        return Err(format!(
            "{station} {} does not exist (the campaign has {stations})",
            sample.station + 1
        ));
    }
    Ok(())
}
