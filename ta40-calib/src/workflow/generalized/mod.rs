//! Generalized errors that depend on the configuration and the load (source §2.4: deflections
//! under heavy loads are *repeatable* errors to be corrected; §2.5: "if non-geometric factors
//! are considered, more parameters are needed in ε* as functions of the configuration").
//!
//! This is the approach of Meggiolaro, Dubowsky and Mavroidis ("Error identification and
//! compensation in large manipulators with application in cancer proton therapy", Revista
//! Controle & Automação; Meggiolaro's MIT thesis, 2000, the source's Apêndice A): the
//! generalized errors are identified as functions of the joint variables and of the measured
//! wrench, without a structural model of the arm, and used to compensate. Here each kept error is
//!
//! `ε*_k(q, w) = c_k0 + Σ_j c_kj·φ_j(q, w)`
//!
//! with `c_k0` the geometric `ε*` and the basis `φ_j` of [`basis`] (gravity and load moments
//! about each joint, harmonics and powers of the joint variables). A [`Term`] places one
//! function on one error of the full vector `ε`; the generated reduction `M` carries it into
//! `ε*` (`c_kj = Σ_t M_{k,e_t}·c_t`), so the redundancy of the geometric model is respected.
//!
//! [`Generalized`] is the [`Parametrisation`] (`depends_on_sample` = true): the unknowns are the
//! geometric `ε*` followed by one coefficient per term; [`select()`] removes the terms that
//! duplicate others (numerical rank) and keeps only those the data supports (significance).

pub mod basis;
pub mod compensate;
pub mod cross;
pub mod fit;
pub mod model;
pub mod select;

pub use basis::{candidates, Context, Family, Function, Point, Term};
pub use cross::{cross_validate, GeneralizedCrossValidation};
pub use fit::{fit, FitOptions, GeneralizedFit};
pub use model::{Evaluator, GeneralizedModel, TermRecord};
pub use select::{select, Redundant, SelectOptions, Selected, Selection};

use crate::io::data::Sample;
use crate::model::param::Parametrisation;
use crate::Error;
use ta40_model::{ErrorModel, FixedVector, Measurement};

/// The generalized parametrisation: unknowns `θ = [ε*_0; c_1 … c_K]` (see the module
/// documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Generalized {
    observation: Measurement,
    geometric: Vec<String>,
    terms: Vec<Term>,
    /// `M·e_t` per term: the term's direction in `ε*`.
    directions: Vec<Vec<f64>>,
}

impl Generalized {
    /// The parametrisation of `terms` for the kept errors of `observation`. Errors name a term
    /// that does not fit `R`.
    pub fn new<R: ErrorModel>(observation: Measurement, terms: Vec<Term>) -> Result<Self, Error> {
        let mut directions = Vec::with_capacity(terms.len());
        for t in &terms {
            basis::check_term::<R>(t)?;
            let index = t
                .error
                .index(R::BASE_ERRORS)
                .expect("checked by check_term");
            let mut e = R::Errors::zeros();
            e.as_mut()[index] = 1.0;
            directions.push(R::reduce_dyn(observation, &e));
        }
        Ok(Generalized {
            observation,
            geometric: R::kept(observation)
                .iter()
                .map(|id| id.to_string())
                .collect(),
            terms,
            directions,
        })
    }

    /// The observation whose `ε*` this parametrises.
    pub fn observation(&self) -> Measurement {
        self.observation
    }

    /// The terms, in the order of their coefficients.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Number of geometric unknowns (`len(ε*)`).
    pub fn geometric_len(&self) -> usize {
        self.geometric.len()
    }

    /// `ε*(q, w)` for unknowns `theta` in a context.
    pub fn reduced_at<R: ErrorModel>(&self, theta: &[f64], ctx: &Context<R>, out: &mut [f64]) {
        let pk = self.geometric.len();
        out.copy_from_slice(&theta[..pk]);
        for (t, (term, dir)) in self.terms.iter().zip(&self.directions).enumerate() {
            let v = ctx.value(term) * theta[pk + t];
            if v != 0.0 {
                for (o, d) in out.iter_mut().zip(dir) {
                    *o += v * d;
                }
            }
        }
    }

    /// The full error vector `expand(ε*(q, w))` at a configuration and load.
    pub fn errors_at<R: ErrorModel>(&self, theta: &[f64], ctx: &Context<R>) -> R::Errors {
        let mut red = vec![0.0; self.geometric.len()];
        self.reduced_at(theta, ctx, &mut red);
        R::expand_dyn(self.observation, &red).expect("ε* has the observation's length")
    }
}

impl<R: ErrorModel> Parametrisation<R> for Generalized {
    fn len(&self) -> usize {
        self.geometric.len() + self.terms.len()
    }
    fn name(&self, j: usize) -> String {
        match self.geometric.get(j) {
            Some(n) => n.clone(),
            None => self.terms[j - self.geometric.len()].to_string(),
        }
    }
    fn depends_on_sample(&self) -> bool {
        !self.terms.is_empty()
    }
    fn check(&self, observation: Measurement) -> Result<(), Error> {
        if observation != self.observation || self.geometric.len() != R::kept(observation).len() {
            return Err(Error::invalid(
                "parametrisation",
                format!(
                    "generalized errors of {} measurements used with {observation} rows",
                    self.observation
                ),
            ));
        }
        Ok(())
    }
    fn reduced(&self, theta: &[f64], sample: Option<&Sample<R>>, out: &mut [f64]) {
        match sample {
            Some(s) => self.reduced_at(theta, &Context::<R>::of(s), out),
            None => out.copy_from_slice(&theta[..self.geometric.len()]),
        }
    }
    fn derivative(&self, _: &[f64], sample: Option<&Sample<R>>, out: &mut [f64]) {
        let pk = self.geometric.len();
        out.fill(0.0);
        for j in 0..pk {
            out[j * pk + j] = 1.0;
        }
        if let Some(s) = sample {
            let ctx = Context::<R>::of(s);
            for (t, (term, dir)) in self.terms.iter().zip(&self.directions).enumerate() {
                let v = ctx.value(term);
                let col = &mut out[(pk + t) * pk..(pk + t + 1) * pk];
                for (o, d) in col.iter_mut().zip(dir) {
                    *o = v * d;
                }
            }
        }
    }
}
