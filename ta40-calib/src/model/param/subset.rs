//! A parametrisation with some of its unknowns held at known values: what the run-time
//! elimination ([`crate::solve::eliminate`]) leaves of another parametrisation.

use super::{Parametrisation, Prior};
use crate::io::data::Sample;
use crate::Error;
use ta40_model::{ErrorModel, Measurement};

/// `base` with only the unknowns `free` (indices into `base`'s) identified; the others keep
/// their values in `values` (`base`'s full vector). `base`'s priors on free unknowns are kept.
pub struct Subset<'a, R: ErrorModel> {
    base: &'a dyn Parametrisation<R>,
    free: Vec<usize>,
    values: Vec<f64>,
    priors: Vec<Prior>,
}

impl<'a, R: ErrorModel> Subset<'a, R> {
    /// Errors when an index is out of range or `values` has the wrong length.
    pub fn new(
        base: &'a dyn Parametrisation<R>,
        free: Vec<usize>,
        values: Vec<f64>,
    ) -> Result<Self, Error> {
        if values.len() != base.len() || free.iter().any(|&j| j >= base.len()) {
            return Err(Error::invalid(
                "parametrisation",
                format!(
                    "{} values and free indices {free:?} for {} unknowns",
                    values.len(),
                    base.len()
                ),
            ));
        }
        let priors = base
            .priors()
            .iter()
            .filter_map(|p| {
                free.iter()
                    .position(|&j| j == p.index)
                    .map(|index| Prior { index, ..*p })
            })
            .collect();
        Ok(Subset {
            base,
            free,
            values,
            priors,
        })
    }

    /// `base`'s full vector of unknowns for the free values `theta`.
    pub fn full(&self, theta: &[f64]) -> Vec<f64> {
        let mut v = self.values.clone();
        for (&j, &x) in self.free.iter().zip(theta) {
            v[j] = x;
        }
        v
    }
}

impl<R: ErrorModel> Parametrisation<R> for Subset<'_, R> {
    fn len(&self) -> usize {
        self.free.len()
    }
    fn name(&self, j: usize) -> String {
        self.base.name(self.free[j])
    }
    fn depends_on_sample(&self) -> bool {
        self.base.depends_on_sample()
    }
    fn check(&self, observation: Measurement) -> Result<(), Error> {
        self.base.check(observation)
    }
    fn reduced(&self, theta: &[f64], sample: Option<&Sample<R>>, out: &mut [f64]) {
        self.base.reduced(&self.full(theta), sample, out)
    }
    fn derivative(&self, theta: &[f64], sample: Option<&Sample<R>>, out: &mut [f64]) {
        let pk = out.len() / self.free.len().max(1);
        let mut all = vec![0.0; pk * self.base.len()];
        self.base.derivative(&self.full(theta), sample, &mut all);
        for (c, &j) in self.free.iter().enumerate() {
            out[c * pk..(c + 1) * pk].copy_from_slice(&all[j * pk..(j + 1) * pk]);
        }
    }
    fn priors(&self) -> &[Prior] {
        &self.priors
    }
    fn initial(&self) -> Vec<f64> {
        self.free.iter().map(|&j| self.values[j]).collect()
    }
}
