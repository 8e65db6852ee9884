//! The parametrisation a calibration asks for ([`ParamSpec`]) and what it prepares from the
//! data ([`Prepared`]): the unknowns and their map into `ε*` ([`Parametrisation`]), their start,
//! and what the summary, the report and the model file say about them.
//!
//! Every parametrisation goes through the same calibration ([`crate::workflow::calibrate`]): the data is
//! checked and registered, the spec prepares its unknowns from the world-frame data (a
//! selection included: the generalized model chooses its terms here), and identification,
//! outlier screening, validation, outputs and report follow for all alike. A new
//! parametrisation is a new [`ParamSpec`] variant with a [`ParametrisationSpec`] impl; what it
//! adds to the outputs are the [`Prepared`] methods it overrides.

pub mod generalized;

pub use generalized::GeneralizedSpec;

use crate::io::data::{Sample, Samples};
use crate::model::measure::MeasurementKind;
use crate::model::param::{LinearSpec, Parametrisation};
use crate::solve::identify::{Identification, IdentifyOptions};
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::validate::GroupKey;
use crate::Error;
use ta40_model::ErrorModel;

/// The unknowns asked for.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamSpec {
    /// Constant errors: all of `ε*` (the default), joint offsets, angular errors, with fixed
    /// values and priors.
    Linear(LinearSpec),
    /// The geometric errors plus the configuration- and load-dependent terms the data supports.
    Generalized(GeneralizedSpec),
}

impl Default for ParamSpec {
    fn default() -> Self {
        ParamSpec::Linear(LinearSpec::default())
    }
}

impl ParamSpec {
    /// Whether its unknowns include all of the geometric `ε*` (the base frame's errors among
    /// them), free: the plain [`LinearSpec::is_geometric`], and the generalized model (whose
    /// geometric part is all of `ε*`). Otherwise a registration's leftover needs the
    /// measurement frame fitted with it ([`crate::solve::frame`]).
    pub fn is_geometric(&self) -> bool {
        match self {
            ParamSpec::Linear(s) => s.is_geometric(),
            ParamSpec::Generalized(_) => true,
        }
    }
}

/// How a parametrisation description becomes the unknowns of one data set.
pub trait ParametrisationSpec {
    /// Prepares the unknowns for the rows of `kind` on `data` (world frame, after
    /// registration); `run_time_setup`: `kind` is a campaign's (targets, pivots, planes), not the
    /// compiled observation.
    fn prepare<R: ErrorModel>(
        &self,
        data: &dyn Samples<R>,
        kind: &dyn MeasurementKind<R>,
        run_time_setup: bool,
        options: &IdentifyOptions,
    ) -> Result<Box<dyn Prepared<R>>, Error>;
}

impl ParametrisationSpec for ParamSpec {
    fn prepare<R: ErrorModel>(
        &self,
        data: &dyn Samples<R>,
        kind: &dyn MeasurementKind<R>,
        run_time_setup: bool,
        options: &IdentifyOptions,
    ) -> Result<Box<dyn Prepared<R>>, Error> {
        match self {
            ParamSpec::Linear(s) => s.prepare(data, kind, run_time_setup, options),
            ParamSpec::Generalized(s) => s.prepare(data, kind, run_time_setup, options),
        }
    }
}

impl ParametrisationSpec for LinearSpec {
    fn prepare<R: ErrorModel>(
        &self,
        _: &dyn Samples<R>,
        kind: &dyn MeasurementKind<R>,
        _: bool,
        _: &IdentifyOptions,
    ) -> Result<Box<dyn Prepared<R>>, Error> {
        Ok(Box::new(PreparedLinear {
            params: self.build::<R>(kind.observation())?,
        }))
    }
}

/// A titled block of the summary and the report (e.g. the selected terms).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Section {
    /// Its heading (`selected terms (coefficient ± σ; t when added)`).
    pub title: String,
    /// The lines of the plain-text summary.
    pub lines: Vec<String>,
    /// The report's table: header and rows (no table when `head` is empty).
    pub head: Vec<String>,
    /// The table's rows.
    pub rows: Vec<Vec<String>>,
}

/// A parametrisation prepared for one data set (see the module documentation). Only
/// [`Self::parametrisation`] is required; the other methods add to the outputs. `Send + Sync`:
/// a [`crate::workflow::calibrate::Calibration`] holding one may be kept across threads.
pub trait Prepared<R: ErrorModel>: Send + Sync {
    /// The unknowns and their map into `ε*`.
    fn parametrisation(&self) -> &dyn Parametrisation<R>;
    /// Its name in summaries (`geometric`, `generalized`).
    fn name(&self) -> &str {
        "calibrated"
    }
    /// The start of the unknowns (`None`: [`Parametrisation::initial`]).
    fn initial(&self) -> Option<Vec<f64>> {
        None
    }
    /// Whether the summary lists the unknowns by name when they are not the compiled `ε*`
    /// (false when a [`Self::sections`] lists them).
    fn lists_unknowns(&self) -> bool {
        true
    }
    /// A line after the identification's in the summary (what was prepared).
    fn headline(&self, _id: &Identification<R>) -> Option<String> {
        None
    }
    /// Other models every set is also compared with (name, full errors): the geometric part
    /// of a generalized model.
    fn references(&self) -> Vec<(String, R::Errors)> {
        Vec::new()
    }
    /// The group of a held-out sample whose statistics are shown apart (e.g. its payload).
    fn group(&self, _sample: &Sample<R>) -> Option<GroupKey> {
        None
    }
    /// The values the report plots the held-out residuals against (payload, joints): chart
    /// title and axis label of each.
    fn covariate_names(&self) -> Vec<(String, String)> {
        Vec::new()
    }
    /// Those values for one sample, in the order of [`Self::covariate_names`].
    fn covariates(&self, _sample: &Sample<R>, _out: &mut Vec<f64>) {}
    /// Blocks of the summary and the report at the identified unknowns.
    fn sections(&self, _id: &Identification<R>) -> Vec<Section> {
        Vec::new()
    }
    /// Adds to the model file what it needs beyond `ε*` (the generalized terms).
    fn store(&self, _id: &Identification<R>, _model: &mut CalibratedModel) -> Result<(), Error> {
        Ok(())
    }
}

/// A linear parametrisation: nothing beyond its unknowns.
struct PreparedLinear<R: ErrorModel> {
    params: Box<dyn Parametrisation<R>>,
}

impl<R: ErrorModel> Prepared<R> for PreparedLinear<R> {
    fn parametrisation(&self) -> &dyn Parametrisation<R> {
        self.params.as_ref()
    }
}
