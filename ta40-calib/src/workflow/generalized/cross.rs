//! k-fold cross-validation of the whole generalized procedure — selection included — against
//! the geometric model: each fold is predicted by a model selected and identified without it.
//! A selection that overfits would predict the folds worse than the geometric model does.

use super::fit::{fit, FitOptions};
use crate::io::data::MeasurementSet;
use crate::model::residual::Residual;
use crate::workflow::validate::{compare, folds, ErrorStats};
use crate::Error;
use ta40_model::ErrorModel;

/// The result of [`cross_validate`].
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralizedCrossValidation {
    /// The geometric model's predictions of the held-out folds.
    pub geometric: ErrorStats,
    /// The generalized model's (selected per fold).
    pub generalized: ErrorStats,
    /// Terms selected in each fold.
    pub terms: Vec<usize>,
}

/// `k`-fold cross-validation of [`fit`] (folds shuffled with `seed`).
pub fn cross_validate<R: ErrorModel>(
    set: &MeasurementSet<R>,
    options: &FitOptions,
    k: usize,
    seed: u64,
) -> Result<GeneralizedCrossValidation, Error> {
    let parts = folds(set.len(), k, seed)?;
    let (mut geo, mut gen, mut terms) = (Vec::<Residual>::new(), Vec::new(), Vec::new());
    for held in &parts {
        let rest: Vec<usize> = (0..set.len())
            .filter(|i| held.binary_search(i).is_err())
            .collect();
        let f = fit(&set.subset(&rest), options)?;
        let test = set.subset(held);
        let kind = f.identification.kind;
        geo.extend(
            compare(&test, kind, &f.geometric.errors()?)?
                .after
                .residuals,
        );
        gen.extend(f.evaluator()?.residuals(&test));
        terms.push(f.selection.selected.len());
    }
    Ok(GeneralizedCrossValidation {
        geometric: ErrorStats::of(&geo),
        generalized: ErrorStats::of(&gen),
        terms,
    })
}
