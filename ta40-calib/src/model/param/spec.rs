//! The linear parametrisations a user asks for: `--params all|joint-offsets|angular`,
//! `--fix NAME=VALUE`, `--prior NAME=VALUE±SIGMA` (also `+-`), as a value the calibration builds
//! from (one variant of [`crate::prepare::ParamSpec`]).

use super::{Geometric, Linear, Parametrisation};
use crate::error::Setting;
use crate::Error;
use ta40_model::{ErrorModel, Measurement};

/// Which unknowns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ParamSet {
    /// Every independent error `ε*` (the source's method).
    #[default]
    All,
    /// The joints' zero offsets only (after a motor or encoder change).
    JointOffsets,
    /// The angular errors only (rotations εs, εr, εp of `ε*`; the translations held at 0): an
    /// arm whose DH lengths are right. Rotation errors of URDF joint origins move the DH
    /// lengths too, so this subset does not describe them (the default does).
    Angular,
}

impl ParamSet {
    /// Parses `all`, `joint-offsets` or `angular`.
    pub fn parse(s: &str) -> Result<Self, Error> {
        match s.trim() {
            "all" => Ok(ParamSet::All),
            "joint-offsets" => Ok(ParamSet::JointOffsets),
            "angular" => Ok(ParamSet::Angular),
            other => Err(Error::setting(
                Setting::Parametrisation,
                format!("`{other}`: expected `all`, `joint-offsets` or `angular`"),
            )),
        }
    }
}

/// A linear parametrisation asked for ([`Geometric`] or [`Linear`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LinearSpec {
    /// Which unknowns.
    pub set: ParamSet,
    /// Unknowns held at known values (name, value in m or rad).
    pub fixed: Vec<(String, f64)>,
    /// Gaussian priors (name, value, σ).
    pub priors: Vec<(String, f64, f64)>,
}

impl LinearSpec {
    /// Whether this is the plain geometric `ε*` (no subset, nothing fixed, no prior).
    pub fn is_geometric(&self) -> bool {
        self.set == ParamSet::All && self.fixed.is_empty() && self.priors.is_empty()
    }

    /// The parametrisation for `observation`'s `ε*`.
    pub fn build<R: ErrorModel>(
        &self,
        observation: Measurement,
    ) -> Result<Box<dyn Parametrisation<R>>, Error> {
        if self.is_geometric() {
            return Ok(Box::new(Geometric { observation }));
        }
        let mut p = match self.set {
            ParamSet::All => Linear::with_fixed::<R>(observation, &[])?,
            ParamSet::JointOffsets => Linear::joint_offsets::<R>(observation)?,
            ParamSet::Angular => Linear::angular::<R>(observation)?,
        };
        for (name, value) in &self.fixed {
            p = p.fix(name, *value)?;
        }
        for (name, value, sigma) in &self.priors {
            p = p.with_prior(name, *value, *sigma)?;
        }
        Ok(Box::new(p))
    }

    /// Parses `NAME=VALUE` of a fixed parameter.
    pub fn parse_fixed(text: &str) -> Result<(String, f64), Error> {
        let bad = || {
            Error::setting(
                Setting::FixedParameter,
                format!("`{text}`: expected NAME=VALUE (m or rad), e.g. ey3=0.0002"),
            )
        };
        let (name, value) = text.split_once('=').ok_or_else(bad)?;
        let value: f64 = value.trim().parse().map_err(|_| bad())?;
        Ok((name.trim().to_owned(), value))
    }

    /// Parses `NAME=VALUE±SIGMA` (or `+-`) of a prior.
    pub fn parse_prior(text: &str) -> Result<(String, f64, f64), Error> {
        let bad = || {
            Error::setting(
                Setting::Prior,
                format!("`{text}`: expected NAME=VALUE±SIGMA (or +-), e.g. dq2=0+-0.0001"),
            )
        };
        let (name, rest) = text.split_once('=').ok_or_else(bad)?;
        let (value, sigma) = rest
            .split_once('±')
            .or_else(|| rest.split_once("+-"))
            .ok_or_else(bad)?;
        let value: f64 = value.trim().parse().map_err(|_| bad())?;
        let sigma: f64 = sigma.trim().parse().map_err(|_| bad())?;
        if !(sigma.is_finite() && sigma > 0.0 && value.is_finite()) {
            return Err(bad());
        }
        Ok((name.trim().to_owned(), value, sigma))
    }
}
