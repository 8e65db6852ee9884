//! The parametrisation seam: what the unknowns of an identification are and how they enter the
//! independent errors `ε*` of the observation (and so `ε = expand(ε*)`, the vector the generated
//! `fk_with_errors` and `G_e` take).
//!
//! * [`Geometric`]: the unknowns are `ε*` itself (the source's method; the default). The system
//!   then uses `G_e` as generated, with no extra work per row.
//! * [`Linear`]: `ε* = T·θ + c` with a constant `T` and `c`: a subset of `ε*` (the others fixed
//!   at known values), joint offsets only ([`Linear::joint_offsets`]), and Gaussian priors on
//!   any unknown (MAP: a prior is one more weighted row, so the reported σ reflects prior and
//!   data).
//! * A configuration- or load-dependent model (`ε*(q, w) = c₀ + Σ c_j φ_j(q, w)`) implements
//!   [`Parametrisation`] with [`Parametrisation::depends_on_sample`] returning true: the map
//!   is then evaluated per sample.
//!
//! The identification ([`crate::solve::identify::identify_with`]), the diagnostics and everything
//! downstream see only this trait; the identified `ε*` and its covariance `T·Cov(θ)·Tᵀ` are what
//! validation, the model file and the report use.

mod spec;
mod subset;
pub use spec::{LinearSpec, ParamSet};
pub use subset::Subset;

use crate::error::Setting;
use crate::io::data::Sample;
use crate::Error;
use nalgebra::{DMatrix, DVector};
use ta40_model::{ErrorComponent, ErrorId, ErrorModel, JointKind, Measurement};

/// A Gaussian prior on one unknown: a pseudo-observation `θ_j = value ± sigma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prior {
    /// Index of the unknown.
    pub index: usize,
    /// Prior mean (m or rad).
    pub value: f64,
    /// Prior standard deviation (> 0).
    pub sigma: f64,
}

/// The unknowns and how they enter `ε*` (see the module documentation).
pub trait Parametrisation<R: ErrorModel>: Send + Sync {
    /// Number of unknowns.
    fn len(&self) -> usize;
    /// Whether there are no unknowns.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Name of unknown `j` (`εy3`, `δθ2`, …).
    fn name(&self, j: usize) -> String;
    /// Whether the map is `ε* = θ` (the system then skips the chain rule).
    fn is_identity(&self) -> bool {
        false
    }
    /// Whether `ε*` depends on the sample (configuration, load); false: evaluated once.
    fn depends_on_sample(&self) -> bool {
        false
    }
    /// Checks that the map fits the observation's `ε*` (its length, the names it uses).
    fn check(&self, observation: Measurement) -> Result<(), Error>;
    /// `ε*` for unknowns `theta` at `sample` (`None`: the nominal, sample-independent value).
    fn reduced(&self, theta: &[f64], sample: Option<&Sample<R>>, out: &mut [f64]);
    /// `∂ε*/∂θ` (`len(ε*) × len()`, column-major) at `sample`.
    fn derivative(&self, theta: &[f64], sample: Option<&Sample<R>>, out: &mut [f64]);
    /// Gaussian priors (none by default).
    fn priors(&self) -> &[Prior] {
        &[]
    }
    /// The starting value of the unknowns (zeros: the nominal model).
    fn initial(&self) -> Vec<f64> {
        vec![0.0; self.len()]
    }
}

/// The unknowns are the observation's independent errors `ε*` (Eq. 2.5.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Geometric {
    /// The observation whose kept errors are the unknowns.
    pub observation: Measurement,
}

impl<R: ErrorModel> Parametrisation<R> for Geometric {
    fn len(&self) -> usize {
        R::independent_count(self.observation)
    }
    fn name(&self, j: usize) -> String {
        R::kept(self.observation)[j].to_string()
    }
    fn is_identity(&self) -> bool {
        true
    }
    fn check(&self, observation: Measurement) -> Result<(), Error> {
        if observation != self.observation {
            return Err(Error::invalid(
                "parametrisation",
                format!(
                    "the geometric errors of {} measurements used with {observation} rows",
                    self.observation
                ),
            ));
        }
        Ok(())
    }
    fn reduced(&self, theta: &[f64], _: Option<&Sample<R>>, out: &mut [f64]) {
        out.copy_from_slice(theta);
    }
    fn derivative(&self, theta: &[f64], _: Option<&Sample<R>>, out: &mut [f64]) {
        let p = theta.len();
        out.fill(0.0);
        for j in 0..p {
            out[j * p + j] = 1.0;
        }
    }
}

/// Largest magnitude of a fixed value or prior (m or rad): an error of a kilometre or a thousand
/// radians is no geometric error, and 1e300 would overflow the fit into a "numerical failure".
pub const MAX_VALUE: f64 = 1e3;

/// Refuses a non-finite `value` or one beyond ±[`MAX_VALUE`], naming the option.
fn check_magnitude(setting: Setting, name: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() && value.abs() <= MAX_VALUE {
        return Ok(());
    }
    Err(Error::setting(
        setting,
        format!(
            "invalid {setting}: {} = {value:e}: expected a finite value within ±{MAX_VALUE} \
             (m or rad)",
            crate::message::echo(name.trim())
        ),
    ))
}

/// `ε* = T·θ + c` with constant `T` and `c` (subsets, fixed values, joint offsets), with priors.
#[derive(Debug, Clone, PartialEq)]
pub struct Linear {
    observation: Measurement,
    names: Vec<String>,
    /// `T`: `len(ε*) × len(θ)`.
    map: DMatrix<f64>,
    /// `c`: `len(ε*)`.
    offset: Vec<f64>,
    priors: Vec<Prior>,
}

/// Position of the kept error named `name` (`εy3` or `ey3`) in `R::kept(observation)`.
fn kept_index<R: ErrorModel>(observation: Measurement, name: &str) -> Result<usize, Error> {
    let id = ErrorId::parse(name.trim()).ok_or_else(|| {
        Error::invalid(
            "parameter",
            format!("`{name}` is not an error name (expected e.g. εy3 or ey3)"),
        )
    })?;
    R::kept(observation)
        .iter()
        .position(|&k| k == id)
        .ok_or_else(|| {
            Error::invalid(
                "parameter",
                format!(
                    "{id} is not one of the {} independent errors of {} for {observation} measurements",
                    R::independent_count(observation),
                    R::NAME
                ),
            )
        })
}

impl Linear {
    /// All of `ε*` free except `fixed` (name, known value): the fixed errors keep their values.
    pub fn with_fixed<R: ErrorModel>(
        observation: Measurement,
        fixed: &[(&str, f64)],
    ) -> Result<Self, Error> {
        let p = R::independent_count(observation);
        let mut offset = vec![0.0; p];
        let mut is_fixed = vec![false; p];
        for &(name, value) in fixed {
            check_magnitude(Setting::FixedParameter, name, value)?;
            let k = kept_index::<R>(observation, name)?;
            if !value.is_finite() {
                return Err(Error::invalid("fixed value", format!("{name} = {value}")));
            }
            if is_fixed[k] {
                return Err(Error::invalid(
                    "fixed value",
                    format!("{name} is given twice"),
                ));
            }
            is_fixed[k] = true;
            offset[k] = value;
        }
        let free: Vec<usize> = (0..p).filter(|&k| !is_fixed[k]).collect();
        let mut map = DMatrix::zeros(p, free.len());
        for (j, &k) in free.iter().enumerate() {
            map[(k, j)] = 1.0;
        }
        Ok(Linear {
            observation,
            names: free
                .iter()
                .map(|&k| R::kept(observation)[k].to_string())
                .collect(),
            map,
            offset,
            priors: Vec::new(),
        })
    }

    /// The angular errors only: the rotation components (s, r, p) of the full ε, mapped to `ε*`
    /// by the generated reduction `ε* = M·ε`, an independent subset of them (in the order of the
    /// full vector, each kept when it adds to the rank of those before it; SVD, relative
    /// tolerance 1e-9). Every translation error is zero: an arm whose DH lengths are right (a
    /// rotation error of a URDF joint origin moves the DH lengths too, which this subset
    /// cannot describe).
    pub fn angular<R: ErrorModel>(observation: Measurement) -> Result<Self, Error> {
        let p = R::independent_count(observation);
        let mut columns: Vec<DVector<f64>> = Vec::new();
        let mut names = Vec::new();
        for (index, id) in R::error_ids().iter().enumerate() {
            if !id.component.is_rotation() {
                continue;
            }
            let mut eps = <R::Errors as ta40_model::FixedVector>::zeros();
            eps.as_mut()[index] = 1.0;
            let c = DVector::from_vec(R::reduce_dyn(observation, &eps));
            let mut trial = columns.clone();
            trial.push(c);
            let m = DMatrix::from_columns(&trial);
            let sv = m.svd(false, false).singular_values;
            let top = sv.max();
            if top > 0.0 && sv.iter().filter(|&&v| v > 1e-9 * top).count() == trial.len() {
                columns = trial;
                names.push(id.to_string());
            }
        }
        if columns.is_empty() {
            return Err(Error::invalid(
                "parametrisation",
                format!(
                    "{} has no angular errors for {observation} measurements",
                    R::NAME
                ),
            ));
        }
        Ok(Linear {
            observation,
            names,
            map: DMatrix::from_columns(&columns),
            offset: vec![0.0; p],
            priors: Vec::new(),
        })
    }

    /// Joint offsets only: unknown `δq_i` is joint i's zero offset (a rotation about, or a slide
    /// along, its axis `z_{i−1}`: the error `ε_r,(i−1)` or `ε_z,(i−1)` of the full vector), mapped
    /// to `ε*` by the generated reduction `ε* = M·ε`. Every other error is zero.
    ///
    /// Errors for a model without base errors (`relative_to_base`): joint 1's offset is a
    /// rotation of frame 0, which that model does not have.
    ///
    /// With coupled (`<mimic>`) rows there is one unknown per DH row: `δq{k}` for independent
    /// joint k's row, `δo_{name}` for a coupled row's own zero (its `<mimic offset>` error); an
    /// encoder offset of a leader that the coupling carries over is `δq{k}` plus m·`δq{k}` on
    /// the follower, within this span.
    pub fn joint_offsets<R: ErrorModel>(observation: Measurement) -> Result<Self, Error> {
        let p = R::independent_count(observation);
        let n = R::DH_ROWS;
        let mut map = DMatrix::zeros(p, n);
        let mut names = Vec::with_capacity(n);
        for (i, joint) in R::row_joints().iter().enumerate() {
            let component = match joint.kind {
                JointKind::Revolute => ErrorComponent::R,
                JointKind::Prismatic => ErrorComponent::Z,
            };
            let index = ErrorId::new(i as u16, component)
                .index(R::BASE_ERRORS)
                .ok_or_else(|| {
                    Error::invalid(
                        "parametrisation",
                        format!(
                            "joint offsets need the base frame's errors: {} is compiled \
                             relative to its base, where joint `{}`'s offset has no error term",
                            R::NAME,
                            joint.name
                        ),
                    )
                })?;
            let mut eps = <R::Errors as ta40_model::FixedVector>::zeros();
            eps.as_mut()[index] = 1.0;
            for (k, v) in R::reduce_dyn(observation, &eps).into_iter().enumerate() {
                map[(k, i)] = v;
            }
            names.push(if joint.coupled {
                format!("δo_{}", joint.name)
            } else {
                format!("δq{}", joint.joint + 1)
            });
        }
        Ok(Linear {
            observation,
            names,
            map,
            offset: vec![0.0; p],
            priors: Vec::new(),
        })
    }

    /// Adds the prior `name = value ± sigma` on an unknown.
    pub fn with_prior(mut self, name: &str, value: f64, sigma: f64) -> Result<Self, Error> {
        let index = self.position(name, "prior")?;
        check_magnitude(Setting::Prior, name, value)?;
        check_magnitude(Setting::Prior, name, sigma)?;
        if !(value.is_finite() && sigma.is_finite() && sigma > 0.0) {
            return Err(Error::invalid(
                "prior",
                format!("{name} = {value} ± {sigma}: needs a finite value and σ > 0"),
            ));
        }
        self.priors.push(Prior {
            index,
            value,
            sigma,
        });
        Ok(self)
    }

    /// Holds the unknown `name` (`εy3`, `δq2`, ASCII `ey3`, `dq2`) at `value`: its column of
    /// `T` moves into `c`. Priors on later unknowns keep their targets.
    pub fn fix(mut self, name: &str, value: f64) -> Result<Self, Error> {
        let j = self.position(name, "fixed value")?;
        check_magnitude(Setting::FixedParameter, name, value)?;
        if self.priors.iter().any(|p| p.index == j) {
            return Err(Error::invalid(
                "fixed value",
                format!("{name} has a prior; give either a prior or a fixed value"),
            ));
        }
        for (k, o) in self.offset.iter_mut().enumerate() {
            *o += self.map[(k, j)] * value;
        }
        self.map = self.map.remove_column(j);
        self.names.remove(j);
        for p in &mut self.priors {
            if p.index > j {
                p.index -= 1;
            }
        }
        Ok(self)
    }

    /// Index of the unknown `name` (Greek or ASCII spelling).
    fn position(&self, name: &str, what: &'static str) -> Result<usize, Error> {
        let name = name.trim();
        let ascii = name.replacen("dq", "δq", 1);
        let wanted = ErrorId::parse(name).map(|id| id.to_string());
        self.names
            .iter()
            .position(|n| n == name || *n == ascii || Some(n) == wanted.as_ref())
            .ok_or_else(|| {
                Error::invalid(
                    what,
                    format!(
                        "`{name}` is not an unknown (they are {})",
                        self.names.join(", ")
                    ),
                )
            })
    }

    /// The unknowns' names.
    pub fn names(&self) -> &[String] {
        &self.names
    }
}

impl<R: ErrorModel> Parametrisation<R> for Linear {
    fn len(&self) -> usize {
        self.names.len()
    }
    fn name(&self, j: usize) -> String {
        self.names[j].clone()
    }
    fn check(&self, observation: Measurement) -> Result<(), Error> {
        if observation != self.observation || self.map.nrows() != R::independent_count(observation)
        {
            return Err(Error::invalid(
                "parametrisation",
                format!(
                    "built for {} measurements, used with {observation} rows",
                    self.observation
                ),
            ));
        }
        Ok(())
    }
    fn reduced(&self, theta: &[f64], _: Option<&Sample<R>>, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.offset[k]
                + theta
                    .iter()
                    .enumerate()
                    .map(|(j, t)| self.map[(k, j)] * t)
                    .sum::<f64>();
        }
    }
    fn derivative(&self, _: &[f64], _: Option<&Sample<R>>, out: &mut [f64]) {
        out.copy_from_slice(self.map.as_slice());
    }
    fn priors(&self) -> &[Prior] {
        &self.priors
    }
}

/// The errors of an identified model at a sample: one vector for a sample-independent
/// parametrisation, else its map evaluated per sample (configuration, load).
pub enum ModelErrors<'a, R: ErrorModel> {
    /// The same full `ε` at every sample.
    Constant(R::Errors),
    /// `ε(sample) = expand(ε*(θ, sample))` of a parametrisation at its unknowns `θ`.
    PerSample {
        /// The map `θ → ε*`.
        params: &'a dyn Parametrisation<R>,
        /// Its unknowns.
        theta: &'a [f64],
        /// The observation whose `ε*` the map gives.
        observation: Measurement,
    },
}

impl<R: ErrorModel> ModelErrors<'_, R> {
    /// The nominal model (every error zero).
    pub fn nominal() -> Self {
        ModelErrors::Constant(<R::Errors as ta40_model::FixedVector>::zeros())
    }

    /// The full error vector at `sample`.
    pub fn at(&self, sample: &Sample<R>) -> Result<R::Errors, Error> {
        match self {
            ModelErrors::Constant(e) => Ok(*e),
            ModelErrors::PerSample {
                params,
                theta,
                observation,
            } => {
                let mut red = vec![0.0; R::independent_count(*observation)];
                params.reduced(theta, Some(sample), &mut red);
                R::expand_dyn(*observation, &red).ok_or_else(|| {
                    Error::invalid(
                        "parametrisation",
                        format!("gave {} independent errors for {observation}", red.len()),
                    )
                })
            }
        }
    }
}
