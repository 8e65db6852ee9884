//! The measurement seam: how one measured configuration becomes rows of the identification
//! system.
//!
//! A [`MeasurementKind`] is a value. It names the *observation* of the generated model it is
//! built on ([`Measurement::Pose`]: the tool pose, `G_e` with 6 rows and the full-pose kept set;
//! [`Measurement::Position`]: the tool point, 3 rows and the position kept set) — the generated
//! code stays specialised and straight-line per observation — and says, per sample, which
//! residual rows the measurement gives, their weights, and how those rows depend on the
//! observation: the identity (the observation's own rows) or a row map `L` with
//! `∂rows/∂ε* = L·G_e`. The identification ([`crate::solve::identify::identify_kind`]), the stacked
//! system and the diagnostics are written once over this trait.
//!
//! [`Measurement`] itself is the kind of the two built-in measurements (full pose, position);
//! a new kind (a distance from a pivot, a plane contact, a point seen along fixed directions, …)
//! implements the trait in one place. Cost for the built-in kinds: one dynamic call per sample
//! and no row map (the identity path is the one the system took before the seam).

use crate::io::data::{Sample, Samples};
use crate::model::residual::Residual;
use crate::model::weights::Weights;
use crate::Error;
use nalgebra::Isometry3;
use ta40_model::{ErrorModel, Measurement};

/// Most rows one sample may give (a full pose).
pub const MAX_ROWS: usize = 6;

/// Most setup unknowns a kind may have (e.g. four targets' offsets, or a pivot and a length).
pub const MAX_SETUP: usize = 16;

/// `∂rows/∂s` of one sample for the setup unknowns `s` ([`MeasurementKind::setup_names`]): row
/// r, unknown j (unweighted, in the rows' units per the unknown's).
pub type SetupRows = [[f64; MAX_SETUP]; MAX_ROWS];

/// One sample's rows: residuals (measured − model), their weights `1/σ`, and their dependence
/// on the observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleRows {
    /// Number of rows used, ≤ [`MAX_ROWS`].
    pub rows: usize,
    /// Measured minus model, per row (m or rad).
    pub residual: [f64; MAX_ROWS],
    /// `1/σ` per row.
    pub weight: [f64; MAX_ROWS],
    /// `None`: row r is the observation's row r (`ΔX_r` or `Δp_r`), its Jacobian row `G_e`'s
    /// row r. `Some(L)`: row r's Jacobian is `Σ_k L[r][k]·G_e[k]`, k over the observation's rows.
    pub map: Option<[[f64; 6]; MAX_ROWS]>,
}

impl SampleRows {
    /// No rows yet.
    pub const EMPTY: SampleRows = SampleRows {
        rows: 0,
        residual: [0.0; MAX_ROWS],
        weight: [0.0; MAX_ROWS],
        map: None,
    };
}

/// A kind of measurement (see the module documentation).
pub trait MeasurementKind<R: ErrorModel> {
    /// The kind's name in messages and files.
    fn name(&self) -> &str;
    /// The generated observation the rows are built on: its kept errors are the unknowns.
    fn observation(&self) -> Measurement;
    /// Rows per sample, ≤ [`MAX_ROWS`].
    fn rows(&self) -> usize;
    /// Whether `set` holds what this kind reads (e.g. orientations for a full pose, distances
    /// for a ballbar): a check of [`Samples::reading`] and the set's size, without a pass over
    /// the samples.
    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error>;
    /// Names of the kind's *setup unknowns*: quantities of the measurement setup identified
    /// with the arm (a target's offset on the flange, a ballbar pivot, a plane). None by
    /// default; at most [`MAX_SETUP`].
    fn setup_names(&self) -> Vec<String> {
        Vec::new()
    }
    /// When the readings carry no length (contacts with planes of unknown place: an arm scaled
    /// about any point touches the scaled planes at the same joint values): the setup unknowns'
    /// change per unit of a uniform scale of the cell about the world origin, at `setup`
    /// ([`crate::solve::scale`]). `None` (the default): the readings carry a length.
    fn scale_setup(&self, _setup: &[f64]) -> Option<Vec<f64>> {
        None
    }
    /// Whether this kind can use `sample` (e.g. its target number exists); the message says
    /// what is wrong, the caller adds the place.
    fn check(&self, _sample: &Sample<R>) -> Result<(), String> {
        Ok(())
    }
    /// The setup unknowns' starting values (zeros by default: the nominal setup).
    fn setup_initial(&self) -> Vec<f64> {
        vec![0.0; self.setup_names().len()]
    }
    /// The rows of `sample` against the model pose `model` (= `fk_with_errors` at the current
    /// estimate) and the setup unknowns `setup`, with `weights` as the σ of rows that do not
    /// carry their own.
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        weights: &Weights,
    ) -> SampleRows;
    /// `∂rows/∂setup` of `sample` (only called for a kind with setup unknowns).
    fn setup_rows(
        &self,
        _sample: &Sample<R>,
        _model: &Isometry3<f64>,
        _setup: &[f64],
        _out: &mut SetupRows,
    ) {
    }
    /// The position (and orientation) error of the sample, for the RMS figures of the
    /// iteration history and the residual tables.
    fn residual(&self, sample: &Sample<R>, model: &Isometry3<f64>, _setup: &[f64]) -> Residual {
        Residual::of(sample, self.observation(), model)
    }
}

/// The built-in kinds: the full pose (6 rows, `ΔX = [Δp; δφ]`) and the position (3 rows, `Δp`),
/// each row weighted by the sample's own σ or the declared [`Weights`].
impl<R: ErrorModel> MeasurementKind<R> for Measurement {
    fn name(&self) -> &str {
        Measurement::name(*self)
    }

    fn observation(&self) -> Measurement {
        *self
    }

    fn rows(&self) -> usize {
        Measurement::rows(*self)
    }

    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error> {
        let reading = set.reading();
        if !reading.has_position() || (self.has_orientation() && !set.kind().has_orientation()) {
            return Err(Error::KindMismatch {
                requested: Measurement::name(*self),
                available: if reading.has_position() {
                    set.kind().name()
                } else {
                    reading.name()
                },
            });
        }
        Ok(())
    }

    #[inline]
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        _setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        let res = Residual::of(sample, *self, model);
        let wp = 1.0 / sample.sigma_position.unwrap_or(weights.position);
        let wr = 1.0 / sample.sigma_orientation.unwrap_or(weights.orientation);
        let mut out = SampleRows {
            rows: Measurement::rows(*self),
            ..SampleRows::EMPTY
        };
        out.residual[..3].copy_from_slice(res.position.as_slice());
        out.weight[..3].fill(wp);
        if self.has_orientation() {
            // Weighted even without a measured orientation (residual 0): planning a campaign
            // ([`crate::solve::diagnostics::analyze`]) reads only the rows of G.
            out.weight[3..].fill(wr);
            if let Some(o) = &res.orientation {
                out.residual[3..].copy_from_slice(o.as_slice());
            }
        }
        out
    }
}
