//! A measurement kind with some of its setup unknowns held at known values (the run-time
//! elimination's choice, or the user's: a pivot measured beforehand).

use crate::io::data::{Sample, Samples};
use crate::model::measure::{MeasurementKind, SampleRows, SetupRows, MAX_ROWS, MAX_SETUP};
use crate::model::residual::Residual;
use crate::model::weights::Weights;
use crate::Error;
use nalgebra::Isometry3;
use ta40_model::{ErrorModel, Measurement};

/// `inner` with only the setup unknowns `free` (indices into `inner`'s) identified; the others
/// keep their value in `values` (`inner`'s full setup vector).
pub struct FixedSetup<'a, R: ErrorModel> {
    inner: &'a dyn MeasurementKind<R>,
    free: Vec<usize>,
    values: Vec<f64>,
}

impl<'a, R: ErrorModel> FixedSetup<'a, R> {
    /// Errors when an index is out of range or `values` has the wrong length.
    pub fn new(
        inner: &'a dyn MeasurementKind<R>,
        free: Vec<usize>,
        values: Vec<f64>,
    ) -> Result<Self, Error> {
        let n = inner.setup_names().len();
        if values.len() != n || free.iter().any(|&j| j >= n) {
            return Err(Error::invalid(
                "setup",
                format!(
                    "{} values and free indices {free:?} for {n} setup unknowns",
                    values.len()
                ),
            ));
        }
        Ok(FixedSetup {
            inner,
            free,
            values,
        })
    }

    /// The full setup vector of `inner` for the free values `setup`.
    pub fn full(&self, setup: &[f64]) -> Vec<f64> {
        let mut v = self.values.clone();
        for (&j, &x) in self.free.iter().zip(setup) {
            v[j] = x;
        }
        v
    }

    fn with_full<T>(&self, setup: &[f64], f: impl FnOnce(&[f64]) -> T) -> T {
        let mut buf = [0.0; MAX_SETUP];
        let n = self.values.len().min(MAX_SETUP);
        buf[..n].copy_from_slice(&self.values[..n]);
        for (&j, &x) in self.free.iter().zip(setup) {
            buf[j] = x;
        }
        f(&buf[..n])
    }
}

impl<R: ErrorModel> MeasurementKind<R> for FixedSetup<'_, R> {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn observation(&self) -> Measurement {
        self.inner.observation()
    }
    fn rows(&self) -> usize {
        self.inner.rows()
    }
    fn accepts(&self, set: &dyn Samples<R>) -> Result<(), Error> {
        self.inner.accepts(set)
    }
    fn scale_setup(&self, setup: &[f64]) -> Option<Vec<f64>> {
        // A held setup value the scale would move carries a length.
        let all = self.inner.scale_setup(&self.full(setup))?;
        if (0..all.len()).any(|j| !self.free.contains(&j) && all[j] != 0.0) {
            return None;
        }
        Some(self.free.iter().map(|&j| all[j]).collect())
    }
    fn setup_names(&self) -> Vec<String> {
        let names = self.inner.setup_names();
        self.free.iter().map(|&j| names[j].clone()).collect()
    }
    fn setup_initial(&self) -> Vec<f64> {
        self.free.iter().map(|&j| self.values[j]).collect()
    }
    fn check(&self, sample: &Sample<R>) -> Result<(), String> {
        self.inner.check(sample)
    }
    fn sample_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        weights: &Weights,
    ) -> SampleRows {
        self.with_full(setup, |s| self.inner.sample_rows(sample, model, s, weights))
    }
    fn setup_rows(
        &self,
        sample: &Sample<R>,
        model: &Isometry3<f64>,
        setup: &[f64],
        out: &mut SetupRows,
    ) {
        let mut all: SetupRows = [[0.0; MAX_SETUP]; MAX_ROWS];
        self.with_full(setup, |s| self.inner.setup_rows(sample, model, s, &mut all));
        for (o, a) in out.iter_mut().zip(&all) {
            o.fill(0.0);
            for (k, &j) in self.free.iter().enumerate() {
                o[k] = a[j];
            }
        }
    }
    fn residual(&self, sample: &Sample<R>, model: &Isometry3<f64>, setup: &[f64]) -> Residual {
        self.with_full(setup, |s| self.inner.residual(sample, model, s))
    }
}
