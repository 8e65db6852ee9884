//! Choosing the parametrisation from the data: nested candidates judged by cross-validation
//! over postures.
//!
//! The candidates, simplest first (each contains the one before it):
//! 1. **joint offsets** — the joints' zero offsets only;
//! 2. **DH lengths and angles** — the kept errors of the DH table's own kinds (`εx`, `εz`,
//!    `εr`, `εp`: `a`, `d`, `θ`, `α` of each frame), the `εy`/`εs` errors held at 0;
//! 3. **all identifiable** — every independent error `ε*` (the source's method);
//! 4. with a stated manufacturing tolerance ([`SelectionOptions::tolerance`]): **all with the
//!    tolerance prior** — every kept error `0 ± σ` (σ the tolerance of its kind, length or
//!    angle), a MAP fit that shrinks the poorly determined directions instead of fitting the
//!    non-geometric floor into them.
//!
//! Each candidate is fitted `k` times with one fold of postures held out (k-fold, the folds a
//! fixed interleaving of the rows) and once per joint with the postures at that joint's extremes
//! held out (the lowest and highest [`EXTREME_FRACTION`] of its values: a stratified estimate of
//! the error *outside* the training range). The score is the RMS of the two held-out position
//! RMS figures; the simplest candidate within [`SIMPLER_WITHIN`] of the best score is chosen
//! (a richer model must earn its parameters). With the registration (`--register`) the frame is
//! fitted inside each fit ([`crate::solve::frame`]).

use crate::error::Setting;
use crate::io::data::MeasurementSet;
use crate::model::param::{LinearSpec, ParamSet};
use crate::workflow::calibrate::{calibrate, Calibration, CalibrationOptions};
use crate::workflow::prepare::ParamSpec;
use crate::Error;
use std::fmt::Write as _;
use ta40_model::{ErrorComponent, ErrorModel};

/// Folds of the k-fold estimate.
pub const FOLDS: usize = 5;

/// Fraction of the postures at each end of a joint's range held out by its extrapolation fold.
pub const EXTREME_FRACTION: f64 = 0.1;

/// A richer candidate is chosen only when its score is below the simplest one within this
/// relative margin of the best.
pub const SIMPLER_WITHIN: f64 = 0.02;

/// Fewest postures the selection runs on (below: the full model, as `--params all`).
pub const MIN_POSES: usize = 20;

/// Options of the selection.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SelectionOptions {
    /// Manufacturing tolerance `(length m, angle rad)`: the σ of a prior on every geometric
    /// error, offered as one more candidate.
    pub tolerance: Option<(f64, f64)>,
}

/// One candidate parametrisation and its cross-validated errors.
#[derive(Debug, Clone, PartialEq)]
pub struct CandidateScore {
    /// Its name in the table.
    pub name: String,
    /// The parametrisation.
    pub spec: LinearSpec,
    /// Unknowns identified on the whole set.
    pub unknowns: usize,
    /// k-fold held-out position RMS (m).
    pub kfold: f64,
    /// Held-out position RMS of the joint-extreme folds (m): postures outside the training
    /// range.
    pub outside: f64,
    /// The score (RMS of the two).
    pub score: f64,
}

/// The selection's table and choice.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// Every candidate, simplest first.
    pub candidates: Vec<CandidateScore>,
    /// Index of the chosen one.
    pub chosen: usize,
}

impl Selection {
    /// The chosen parametrisation.
    pub fn spec(&self) -> &LinearSpec {
        &self.candidates[self.chosen].spec
    }

    /// The held-out position RMS the cross-validation predicts for the chosen candidate (m):
    /// `(inside, outside)` the training range — the k-fold and the joint-extreme estimates.
    /// They include whatever the model cannot represent (compliance, backlash), which the
    /// noise-model σ̂ does not.
    pub fn predicted(&self) -> (f64, f64) {
        let c = &self.candidates[self.chosen];
        (c.kfold, c.outside)
    }

    /// The variance components of the in-range prediction, per position coordinate (m): the
    /// instrument's `instrument` σ as declared and the unmodelled floor
    /// `sqrt(max(0, kfold²/3 − σ²))` that the geometric model cannot represent (compliance,
    /// backlash, gear errors): independent, their variances add.
    pub fn floor(&self, instrument: f64) -> f64 {
        let (inside, _) = self.predicted();
        (inside * inside / 3.0 - instrument * instrument)
            .max(0.0)
            .sqrt()
    }

    /// `predicted held-out RMS …` and, with a held-out set, the measured one.
    pub fn prediction_line(&self, measured: Option<f64>) -> String {
        let (inside, outside) = self.predicted();
        let mut s = format!(
            "predicted held-out position RMS (cross-validated): {:.1} µm inside the training \
             range, {:.1} µm at its extremes",
            inside * 1e6,
            outside * 1e6
        );
        if let Some(m) = measured {
            let _ = write!(s, "; measured on the held-out set: {:.1} µm", m * 1e6);
        }
        s
    }

    /// The table of candidates with their cross-validated errors (µm) and the choice.
    pub fn table(&self) -> String {
        let mut t = format!(
            "parametrisation chosen by cross-validation over postures ({FOLDS}-fold; outside: \
             each joint's extreme {:.0} % held out):\n{:<38} {:>8} {:>12} {:>12} {:>12}\n",
            EXTREME_FRACTION * 200.0,
            "candidate",
            "unknowns",
            "k-fold µm",
            "outside µm",
            "score µm"
        );
        for (i, c) in self.candidates.iter().enumerate() {
            let _ = writeln!(
                t,
                "{:<38} {:>8} {:>12.1} {:>12.1} {:>12.1}{}",
                c.name,
                c.unknowns,
                c.kfold * 1e6,
                c.outside * 1e6,
                c.score * 1e6,
                if i == self.chosen { "  ← chosen" } else { "" }
            );
        }
        t
    }
}

/// The candidates for `R` (see the module documentation).
pub fn candidates<R: ErrorModel>(
    options: &CalibrationOptions,
    selection: &SelectionOptions,
) -> Vec<(String, LinearSpec)> {
    let kind = options.identify.kind;
    let kept = R::kept(kind);
    let mut out = vec![(
        "joint offsets".to_string(),
        LinearSpec {
            set: ParamSet::JointOffsets,
            ..LinearSpec::default()
        },
    )];
    let off_dh: Vec<(String, f64)> = kept
        .iter()
        .filter(|id| matches!(id.component, ErrorComponent::Y | ErrorComponent::S))
        .map(|id| (id.to_string(), 0.0))
        .collect();
    if !off_dh.is_empty() {
        out.push((
            "DH lengths and angles".into(),
            LinearSpec {
                set: ParamSet::All,
                fixed: off_dh,
                ..LinearSpec::default()
            },
        ));
    }
    out.push(("all identifiable".into(), LinearSpec::default()));
    if let Some((length, angle)) = selection.tolerance {
        let priors = kept
            .iter()
            .map(|id| {
                let sigma = if id.component.is_rotation() {
                    angle
                } else {
                    length
                };
                (id.to_string(), 0.0, sigma)
            })
            .collect();
        out.push((
            format!(
                "all, tolerance {:.2} mm / {:.2} mrad",
                length * 1e3,
                angle * 1e3
            ),
            LinearSpec {
                priors,
                ..LinearSpec::default()
            },
        ));
    }
    out
}

/// The held-out folds: `FOLDS` interleaved ones, then per joint the postures at its extremes.
fn folds<R: ErrorModel>(data: &MeasurementSet<R>) -> (Vec<Vec<usize>>, Vec<Vec<usize>>) {
    let n = data.len();
    let kfold = (0..FOLDS)
        .map(|f| (0..n).filter(|i| i % FOLDS == f).collect())
        .collect();
    let tail = ((n as f64 * EXTREME_FRACTION).ceil() as usize).max(1);
    let mut outside = Vec::new();
    for j in 0..R::DOF {
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| {
            let qa = data.samples()[a].q.as_ref()[j];
            let qb = data.samples()[b].q.as_ref()[j];
            qa.total_cmp(&qb)
        });
        let mut held: Vec<usize> = order[..tail]
            .iter()
            .chain(&order[n - tail..])
            .copied()
            .collect();
        held.sort_unstable();
        held.dedup();
        outside.push(held);
    }
    (kfold, outside)
}

/// RMS over `folds` of the held-out position RMS of `spec` fitted without each fold (pooled
/// over the held-out postures).
fn cross_validate<R: ErrorModel>(
    data: &MeasurementSet<R>,
    folds: &[Vec<usize>],
    options: &CalibrationOptions,
) -> Result<f64, Error> {
    let (mut ss, mut count) = (0.0, 0usize);
    for held in folds {
        let train: Vec<usize> = (0..data.len())
            .filter(|i| held.binary_search(i).is_err())
            .collect();
        let c = calibrate(
            &data.subset(&train),
            Some(&data.subset(held)),
            options,
            &mut |_| {},
        )?;
        let h = c.holdout.as_ref().expect("a held-out set was given");
        let p = h.after.stats.position;
        ss += p.rms * p.rms * h.after.stats.poses as f64;
        count += h.after.stats.poses;
    }
    Ok((ss / count.max(1) as f64).sqrt())
}

/// `spec` with the unknowns `data` does not determine (the rank test's null-space names, e.g.
/// the last joint's offset seen through a point on its axis) held at 0 and named in the
/// candidate's name; `None` when it still cannot be fitted.
fn identifiable<R: ErrorModel>(
    data: &MeasurementSet<R>,
    options: &CalibrationOptions,
    name: String,
    mut spec: LinearSpec,
) -> Option<(String, LinearSpec)> {
    let o = CalibrationOptions {
        params: ParamSpec::Linear(spec.clone()),
        ..options.clone()
    };
    match calibrate(data, None, &o, &mut |_| {}) {
        Ok(_) => Some((name, spec)),
        Err(Error::RankDeficient(r)) => {
            let names: Vec<String> = r
                .unidentifiable
                .iter()
                .filter(|u| u.weight > 0.5)
                .map(|u| u.name.clone())
                .collect();
            if names.is_empty() {
                return None;
            }
            spec.fixed.extend(names.iter().map(|n| (n.clone(), 0.0)));
            let o = CalibrationOptions {
                params: ParamSpec::Linear(spec.clone()),
                ..options.clone()
            };
            calibrate(data, None, &o, &mut |_| {}).ok()?;
            Some((format!("{name} ({} held)", names.join(", ")), spec))
        }
        Err(_) => None,
    }
}

/// Scores every candidate on `data` and chooses one (see the module documentation).
pub fn select<R: ErrorModel>(
    data: &MeasurementSet<R>,
    options: &CalibrationOptions,
    selection: &SelectionOptions,
) -> Result<Selection, Error> {
    let (kfold, outside) = folds(data);
    let quiet = CalibrationOptions {
        plausibility: false,
        lines: Vec::new(),
        holdout_lines: Vec::new(),
        ..options.clone()
    };
    let mut scored = Vec::new();
    for (name, spec) in candidates::<R>(options, selection) {
        let Some((name, spec)) = identifiable::<R>(data, &quiet, name, spec) else {
            continue;
        };
        let o = CalibrationOptions {
            params: ParamSpec::Linear(spec.clone()),
            ..quiet.clone()
        };
        // A candidate the data cannot fit (too few postures per fold) is left out.
        let (k, x) = match (
            cross_validate(data, &kfold, &o),
            cross_validate(data, &outside, &o),
        ) {
            (Ok(k), Ok(x)) => (k, x),
            _ => continue,
        };
        let unknowns = calibrate(data, None, &o, &mut |_| {})
            .map(|c| c.identification.unknowns.len())
            .unwrap_or(0);
        scored.push(CandidateScore {
            name,
            spec,
            unknowns,
            kfold: k,
            outside: x,
            score: ((k * k + x * x) / 2.0).sqrt(),
        });
    }
    if scored.is_empty() {
        return Err(Error::setting(
            Setting::Parametrisation,
            "automatic parametrisation: no candidate could be cross-validated on this data \
             (too few poses?)",
        ));
    }
    let best = scored.iter().map(|c| c.score).fold(f64::INFINITY, f64::min);
    let chosen = scored
        .iter()
        .position(|c| c.score <= best * (1.0 + SIMPLER_WITHIN))
        .unwrap_or(0);
    Ok(Selection {
        candidates: scored,
        chosen,
    })
}

/// [`select`], then the calibration with the chosen parametrisation (on all of `data`); fewer
/// than [`MIN_POSES`] postures: the full model, no table.
pub fn calibrate_selected<R: ErrorModel>(
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
    options: &CalibrationOptions,
    selection: &SelectionOptions,
    progress: &mut dyn FnMut(&crate::solve::identify::IterationRecord),
) -> Result<(Calibration<R>, Option<Selection>), Error> {
    if data.len() < MIN_POSES {
        return Ok((calibrate(data, holdout, options, progress)?, None));
    }
    let s = select(data, options, selection)?;
    let chosen = CalibrationOptions {
        params: ParamSpec::Linear(s.spec().clone()),
        ..options.clone()
    };
    Ok((calibrate(data, holdout, &chosen, progress)?, Some(s)))
}

/// Parses a manufacturing tolerance `LENGTH,ANGLE` (m, rad; both finite and > 0).
pub fn parse_tolerance(text: &str) -> Result<(f64, f64), Error> {
    let bad = || {
        Error::setting(
            Setting::Tolerance,
            format!(
                "invalid tolerance: `{text}`: expected LENGTH,ANGLE in m and rad, both > 0, \
                 e.g. 0.001,0.001"
            ),
        )
    };
    let (l, a) = text.split_once(',').ok_or_else(bad)?;
    let l: f64 = l.trim().parse().map_err(|_| bad())?;
    let a: f64 = a.trim().parse().map_err(|_| bad())?;
    if !(l.is_finite() && a.is_finite() && l > 0.0 && a > 0.0) {
        return Err(bad());
    }
    Ok((l, a))
}
