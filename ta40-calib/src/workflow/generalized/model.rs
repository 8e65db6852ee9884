//! An identified generalized model: the geometric `ε*_0` and the coefficients of the selected
//! terms with their σ — what the calibrated YAML stores (`generalized:`), what validation and
//! compensation evaluate.
//!
//! Evaluating it (the formula a controller implements): for a configuration q and load w,
//! compute the nominal DH frames and tool point, each term's `φ_t(q, w)` ([`super::basis`]),
//! then `ε = expand(ε*_0 + Σ_t c_t·φ_t·M·e_t)` — equivalently, add `c_t·φ_t` to error `e_t` of the
//! full vector of the geometric model — and the tool pose `fk_with_errors(q, ε)`.

use super::basis::{Context, Term};
use super::Generalized;
use crate::io::data::{Load, MeasurementSet};
use crate::model::residual::Residual;
use crate::solve::identify::Identification;
use crate::workflow::validate::ErrorStats;
use crate::Error;
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use ta40_model::{ErrorModel, Measurement};

/// One identified term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TermRecord {
    /// The term, by its name (`εr1·w(o3)`, see [`Term`]).
    pub term: Term,
    /// Coefficient (rad or m per unit of φ: per metre of lever arm for weights, per N·m for the
    /// load, per unit for harmonics and powers).
    pub value: f64,
    /// Its standard deviation.
    pub sigma: f64,
}

/// The generalized part of a calibrated model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralizedModel {
    /// The basis families the candidates came from (information only).
    #[serde(default)]
    pub families: Vec<String>,
    /// The selected terms and their coefficients.
    pub terms: Vec<TermRecord>,
}

impl GeneralizedModel {
    /// The terms of an identification with `params` (its unknowns beyond the geometric ones).
    pub fn from_identification<R: ErrorModel>(
        id: &Identification<R>,
        params: &Generalized,
        families: &[super::Family],
    ) -> Self {
        let pk = params.geometric_len();
        GeneralizedModel {
            families: families.iter().map(|f| f.name().to_string()).collect(),
            terms: params
                .terms()
                .iter()
                .zip(&id.unknowns[pk..])
                .map(|(t, u)| TermRecord {
                    term: *t,
                    value: u.value,
                    sigma: u.sigma,
                })
                .collect(),
        }
    }

    /// Whether a term depends on the load at the tool (`εp4·load`): such a model needs the
    /// payload it is used under.
    pub fn depends_on_load(&self) -> bool {
        self.terms
            .iter()
            .any(|t| t.term.function == super::basis::Function::Load)
    }

    /// Checks the values (finite, σ ≥ 0) and the terms against `R`.
    pub fn check<R: ErrorModel>(&self) -> Result<(), Error> {
        for t in &self.terms {
            super::basis::check_term::<R>(&t.term)?;
            if !(t.value.is_finite() && t.sigma.is_finite() && t.sigma >= 0.0) {
                return Err(Error::invalid(
                    "generalized term",
                    format!("{}: value {} ± {} is not finite", t.term, t.value, t.sigma),
                ));
            }
        }
        Ok(())
    }

    /// The parametrisation and unknowns `θ = [ε*_0; c]` of this model with geometric part
    /// `geometric` (ε* of `observation`).
    pub fn unknowns<R: ErrorModel>(
        &self,
        observation: Measurement,
        geometric: &[f64],
    ) -> Result<(Generalized, Vec<f64>), Error> {
        self.check::<R>()?;
        if geometric.len() != R::independent_count(observation) {
            return Err(Error::invalid(
                "generalized model",
                format!(
                    "{} geometric values for the {} {observation} errors",
                    geometric.len(),
                    R::independent_count(observation)
                ),
            ));
        }
        let params =
            Generalized::new::<R>(observation, self.terms.iter().map(|t| t.term).collect())?;
        let theta = geometric
            .iter()
            .copied()
            .chain(self.terms.iter().map(|t| t.value))
            .collect();
        Ok((params, theta))
    }
}

/// A generalized model ready to evaluate: its parametrisation and unknowns.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluator {
    params: Generalized,
    theta: Vec<f64>,
}

impl Evaluator {
    /// From a parametrisation and its unknowns (`θ = [ε*_0; c]`).
    pub fn new<R: ErrorModel>(params: Generalized, theta: Vec<f64>) -> Result<Self, Error> {
        if theta.len() != crate::model::param::Parametrisation::<R>::len(&params) {
            return Err(Error::invalid(
                "generalized model",
                format!(
                    "{} unknowns for {} terms",
                    theta.len(),
                    params.terms().len()
                ),
            ));
        }
        Ok(Evaluator { params, theta })
    }

    /// From a stored model.
    pub fn of<R: ErrorModel>(
        model: &GeneralizedModel,
        observation: Measurement,
        geometric: &[f64],
    ) -> Result<Self, Error> {
        let (params, theta) = model.unknowns::<R>(observation, geometric)?;
        Ok(Evaluator { params, theta })
    }

    /// The full error vector at a configuration and load.
    pub fn errors<R: ErrorModel>(&self, q: &R::Joints, load: Option<&Load>) -> R::Errors {
        self.params
            .errors_at::<R>(&self.theta, &Context::<R>::new(q, load))
    }

    /// The calibrated tool pose at a configuration and load.
    pub fn pose<R: ErrorModel>(&self, q: &R::Joints, load: Option<&Load>) -> Isometry3<f64> {
        R::fk_with_errors(q, &self.errors::<R>(q, load))
    }

    /// The residual of every sample of `set` (world frame) against this model.
    pub fn residuals<R: ErrorModel>(&self, set: &MeasurementSet<R>) -> Vec<Residual> {
        set.iter()
            .map(|s| Residual::of(s, set.kind(), &self.pose::<R>(&s.q, s.load.as_ref())))
            .collect()
    }

    /// RMS / mean / max of the residuals of `set`.
    pub fn stats<R: ErrorModel>(&self, set: &MeasurementSet<R>) -> ErrorStats {
        ErrorStats::of(&self.residuals(set))
    }

    /// The statistics per payload (`None`: rows without a payload), payloads ascending.
    pub fn stats_by_payload<R: ErrorModel>(
        &self,
        set: &MeasurementSet<R>,
    ) -> Vec<(Option<f64>, ErrorStats)> {
        let res = self.residuals(set);
        let key = |i: usize| set.samples()[i].load.and_then(|l| l.payload_kg);
        let mut payloads: Vec<Option<f64>> = (0..set.len()).map(key).collect();
        payloads.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        payloads.dedup();
        payloads
            .into_iter()
            .map(|p| {
                let group: Vec<Residual> = (0..set.len())
                    .filter(|&i| key(i) == p)
                    .map(|i| res[i])
                    .collect();
                (p, ErrorStats::of(&group))
            })
            .collect()
    }
}
