//! The generalized identification end to end: the geometric fit, the candidates of the chosen
//! basis families, their redundancy and selection ([`mod@super::select`]), and the identification of
//! the selected model with [`crate::solve::identify::identify_with`].

use super::basis::{candidates, Family};
use super::model::{Evaluator, GeneralizedModel};
use super::select::{select, SelectOptions, Selection};
use crate::io::data::MeasurementSet;
use crate::model::param::Geometric;
use crate::solve::identify::{identify_with, Identification, IdentifyOptions};
use crate::Error;
use ta40_model::ErrorModel;

/// Options of [`fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// The identification's options (kind, weights, robust loss, …), for both fits.
    pub identify: IdentifyOptions,
    /// The basis families of the candidates.
    pub families: Vec<Family>,
    /// Redundancy and selection.
    pub select: SelectOptions,
}

impl Default for FitOptions {
    /// Full pose, the default identification; families gravity and load.
    fn default() -> Self {
        FitOptions {
            identify: IdentifyOptions::pose(),
            families: vec![Family::Gravity, Family::Load],
            select: SelectOptions::default(),
        }
    }
}

/// The result of [`fit`].
pub struct GeneralizedFit<R: ErrorModel> {
    /// The geometric-only identification (the starting point, and the comparison).
    pub geometric: Identification<R>,
    /// Redundant and selected terms.
    pub selection: Selection,
    /// The identification of the geometric errors and the selected terms; its `estimate` is the
    /// geometric part `ε*_0`, its `unknowns` all of `θ`.
    pub identification: Identification<R>,
    /// The stored form of the generalized part.
    pub model: GeneralizedModel,
}

impl<R: ErrorModel> GeneralizedFit<R> {
    /// The model, ready to evaluate.
    pub fn evaluator(&self) -> Result<Evaluator, Error> {
        Evaluator::new::<R>(
            self.selection.parametrisation.clone(),
            self.identification
                .unknowns
                .iter()
                .map(|u| u.value)
                .collect(),
        )
    }
}

/// Identifies the geometric errors, selects the generalized terms the data supports and
/// identifies both together (see the module documentation).
pub fn fit<R: ErrorModel>(
    set: &MeasurementSet<R>,
    options: &FitOptions,
) -> Result<GeneralizedFit<R>, Error> {
    let kind = options.identify.kind;
    let geometric = identify_with(
        set,
        &kind,
        &Geometric { observation: kind },
        &options.identify,
        &mut |_| {},
    )?;
    let terms = candidates::<R>(&options.families);
    let selection = select(
        set,
        kind,
        &terms,
        &geometric.estimate,
        &options.identify.weights,
        &options.select,
    )?;
    let params = &selection.parametrisation;
    let mut start = geometric.estimate.clone();
    start.resize(crate::model::param::Parametrisation::<R>::len(params), 0.0);
    let id_options = IdentifyOptions {
        initial: Some(start),
        ..options.identify.clone()
    };
    let identification = identify_with(set, &kind, params, &id_options, &mut |_| {})?;
    let model = GeneralizedModel::from_identification(&identification, params, &options.families);
    Ok(GeneralizedFit {
        geometric,
        selection,
        identification,
        model,
    })
}
