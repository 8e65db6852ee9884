//! One calibration end to end: optional registration of tracker-frame data, identification,
//! before/after statistics on the identification set and on a held-out set, the model record
//! and a summary table — what the `calibrate` and `demo` commands run.
//!
//! ```
//! use ta40_calib::calibrate::{calibrate, CalibrationOptions};
//! use ta40_calib::simulate::{SimConfig, Simulator, TrackerPlacement};
//! use ta40_model::Ta40;
//! let sim = Simulator::<Ta40>::new(SimConfig {
//!     tracker: TrackerPlacement::Random,
//!     ..SimConfig::default()
//! })?;
//! let (train, test) = (sim.sample(80, 0)?.data, sim.sample(40, 1)?.data);
//! let options = CalibrationOptions { register: true, ..CalibrationOptions::default() };
//! let c = calibrate(&train, Some(&test), &options, &mut |_| {})?;
//! assert!(c.holdout.as_ref().unwrap().improvement() > 50.0);
//! println!("{}", c.summary_table());
//! let model = c.model()?; // write with model.write_yaml(path, Overwrite::Never)
//! assert!(model.registration.is_some());
//! # Ok::<(), ta40_calib::Error>(())
//! ```

use crate::data::MeasurementSet;
use crate::identify::{identify_with_progress, Identification, IdentifyOptions, IterationRecord};
use crate::model_io::CalibratedModel;
use crate::register::{register, Registration};
use crate::validate::{compare, Comparison, ErrorStats};
use crate::Error;
use std::fmt::Write;
use ta40_model::ErrorModel;

/// Options of [`calibrate`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CalibrationOptions {
    /// How to identify (kind, method, weights, robust loss, …).
    pub identify: IdentifyOptions,
    /// The data is in an unknown tracker frame: register it to the nominal model first (the
    /// held-out set is assumed to be in the same tracker frame).
    pub register: bool,
}

/// The result of [`calibrate`]. The comparisons are in the world frame (after registration).
pub struct Calibration<R: ErrorModel> {
    /// The tracker → world registration, when the data was registered.
    pub registration: Option<Registration>,
    /// The identification.
    pub identification: Identification<R>,
    /// The identification set before and after.
    pub training: Comparison,
    /// The held-out set before and after.
    pub holdout: Option<Comparison>,
}

/// Registers (optionally), identifies and validates.
pub fn calibrate<R: ErrorModel>(
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
    options: &CalibrationOptions,
    progress: &mut dyn FnMut(&IterationRecord),
) -> Result<Calibration<R>, Error> {
    let registration = options.register.then(|| register(data)).transpose()?;
    let world = |s: &MeasurementSet<R>| match &registration {
        Some(r) => r.to_world(s),
        None => s.clone(),
    };
    let train = world(data);
    let identification = identify_with_progress(&train, &options.identify, progress)?;
    let eps = identification.errors()?;
    let kind = options.identify.kind;
    let training = compare(&train, kind, &eps)?;
    let holdout = holdout
        .map(|h| compare(&world(h), kind, &eps))
        .transpose()?;
    Ok(Calibration {
        registration,
        identification,
        training,
        holdout,
    })
}

impl<R: ErrorModel> Calibration<R> {
    /// The model record (with the registration, if any) for [`CalibratedModel::write_yaml`].
    pub fn model(&self) -> Result<CalibratedModel, crate::Error> {
        let m = CalibratedModel::from_identification(&self.identification)?;
        Ok(match &self.registration {
            Some(r) => m.with_registration(&r.tracker_from_world),
            None => m,
        })
    }

    /// A plain-text table: RMS / mean / max of the position (µm) and orientation (µrad) errors
    /// before and after, per set, and the identification's figures.
    pub fn summary_table(&self) -> String {
        let mut t = String::new();
        let id = &self.identification;
        let _ = writeln!(
            t,
            "{}: {} parameters from {} poses ({:?}), {} iterations, {}; σ̂ = {:.3}, condition number {:.1}",
            R::NAME,
            id.estimate.len(),
            id.diagnostics.poses,
            id.method,
            id.iterations,
            if id.converged { "converged" } else { "NOT converged" },
            id.sigma0,
            id.diagnostics.condition_number,
        );
        let _ = writeln!(
            t,
            "{:<14} {:>6}  {:>27}  {:>27}",
            "set", "poses", "position µm rms/mean/max", "orientation µrad rms/mean/max"
        );
        let mut row = |name: &str, s: &ErrorStats| {
            let p = s.position;
            let o = s
                .orientation
                .map(|o| {
                    format!(
                        "{:>8.1} {:>8.1} {:>9.1}",
                        o.rms * 1e6,
                        o.mean * 1e6,
                        o.max * 1e6
                    )
                })
                .unwrap_or_else(|| format!("{:>27}", "–"));
            let _ = writeln!(
                t,
                "{name:<14} {:>6}  {:>8.1} {:>8.1} {:>9.1}  {o}",
                s.poses,
                p.rms * 1e6,
                p.mean * 1e6,
                p.max * 1e6
            );
        };
        row("train before", &self.training.before.stats);
        row("train after", &self.training.after.stats);
        if let Some(h) = &self.holdout {
            row("held-out bef.", &h.before.stats);
            row("held-out after", &h.after.stats);
        }
        t
    }
}
