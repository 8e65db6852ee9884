//! Validation: position and orientation error statistics before (nominal model) and after
//! calibration, per-pose residual tables, and k-fold cross-validation.
//!
//! Evaluate on poses that were not used for identification: the identification set's own
//! residuals shrink with every added parameter, held-out residuals do not.

use crate::io::data::{MeasurementSet, Samples};
use crate::io::output::{self, Overwrite};
use crate::model::measure::MeasurementKind;
use crate::model::residual::Residual;
use crate::solve::identify::{check_kind, identify, IdentifyOptions};
use crate::Error;
use rand::seq::SliceRandom;
use rand::SeedableRng;
use std::io::{self, Write};
use std::path::Path;
use ta40_model::{ErrorModel, FixedVector, Measurement};

/// RMS, mean and maximum of a list of non-negative errors.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Stat {
    /// Root mean square.
    pub rms: f64,
    /// Mean.
    pub mean: f64,
    /// Maximum.
    pub max: f64,
}

impl Stat {
    /// Of `values` (zeros for an empty list).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Stat {
        let (mut n, mut s, mut s2, mut m) = (0usize, 0.0, 0.0, 0.0f64);
        for v in values {
            n += 1;
            s += v;
            s2 += v * v;
            m = m.max(v);
        }
        let d = n.max(1) as f64;
        Stat {
            rms: (s2 / d).sqrt(),
            mean: s / d,
            max: m,
        }
    }
}

/// Error statistics of a set against one model.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ErrorStats {
    /// Number of poses.
    pub poses: usize,
    /// `‖Δp‖` (m).
    pub position: Stat,
    /// `‖δφ‖` (rad), for full-pose evaluation.
    pub orientation: Option<Stat>,
}

impl ErrorStats {
    /// The statistics of a list of residuals.
    pub fn of(residuals: &[Residual]) -> ErrorStats {
        let has_o = !residuals.is_empty() && residuals.iter().all(|r| r.orientation.is_some());
        ErrorStats {
            poses: residuals.len(),
            position: Stat::of(residuals.iter().map(Residual::position_error)),
            orientation: has_o
                .then(|| Stat::of(residuals.iter().filter_map(Residual::orientation_error))),
        }
    }
}

/// The residual of every pose and their statistics, for one model.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The residual of every pose.
    pub residuals: Vec<Residual>,
    /// Their statistics.
    pub stats: ErrorStats,
}

/// Evaluates `set` against the arm with full errors `eps` (zeros: the nominal model).
pub fn evaluate<R: ErrorModel>(
    set: &MeasurementSet<R>,
    kind: Measurement,
    eps: &R::Errors,
) -> Result<Evaluation, Error> {
    check_kind(set, kind)?;
    let residuals: Vec<Residual> = set
        .iter()
        .map(|s| Residual::of(s, kind, &R::fk_with_errors(&s.q, eps)))
        .collect();
    let stats = ErrorStats::of(&residuals);
    Ok(Evaluation { residuals, stats })
}

/// A set evaluated before (nominal) and after calibration (with `eps`).
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The rows compared.
    pub kind: Measurement,
    /// At the nominal model.
    pub before: Evaluation,
    /// At the calibrated model.
    pub after: Evaluation,
}

/// [`evaluate`] at the nominal model and at `eps`.
pub fn compare<R: ErrorModel>(
    set: &MeasurementSet<R>,
    kind: Measurement,
    eps: &R::Errors,
) -> Result<Comparison, Error> {
    Ok(Comparison {
        kind,
        before: evaluate(set, kind, &R::Errors::zeros())?,
        after: evaluate(set, kind, eps)?,
    })
}

/// Running RMS / mean / max of non-negative values.
#[derive(Default, Clone, Copy)]
struct Accumulator {
    n: usize,
    sum: f64,
    sum2: f64,
    max: f64,
}

impl Accumulator {
    fn add(&mut self, v: f64) {
        self.n += 1;
        self.sum += v;
        self.sum2 += v * v;
        self.max = self.max.max(v);
    }
    fn stat(&self) -> Stat {
        let d = self.n.max(1) as f64;
        Stat {
            rms: (self.sum2 / d).sqrt(),
            mean: self.sum / d,
            max: self.max,
        }
    }
}

/// [`compare`] over any [`Samples`] in one pass; with `per_pose` false the residual tables stay
/// empty (only the statistics: memory independent of the number of poses).
pub fn compare_source<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: Measurement,
    eps: &R::Errors,
    per_pose: bool,
) -> Result<Comparison, Error> {
    check_kind(&MeasurementSet::<R>::empty(set.kind()), kind)?;
    let mut c = compare_kind(set, &kind, (&R::Errors::zeros(), &[]), (eps, &[]), per_pose)?;
    c.kind = kind;
    Ok(c)
}

/// [`compare_source`] for any [`MeasurementKind`]: the residuals
/// ([`MeasurementKind::residual`]) at `before` and at `after`, each a full error vector with
/// the kind's setup unknowns (the nominal setup and the identified one, for a kind with setup
/// unknowns such as targets on the tool: [`crate::model::setup`]).
pub fn compare_kind<R: ErrorModel>(
    set: &dyn Samples<R>,
    kind: &dyn MeasurementKind<R>,
    before: (&R::Errors, &[f64]),
    after: (&R::Errors, &[f64]),
    per_pose: bool,
) -> Result<Comparison, Error> {
    kind.accepts(set)?;
    let mut acc = [[Accumulator::default(); 2]; 2];
    let mut has_o = [true; 2];
    let mut tables = [Vec::new(), Vec::new()];
    let mut n = 0;
    set.for_each(&mut |i, line, s| {
        kind.check(s).map_err(|m| {
            let place = line.map_or(format!("sample {i}"), |l| format!("line {l}"));
            Error::invalid("measurements", format!("{place}: {m}"))
        })?;
        n += 1;
        for (k, (e, setup)) in [before, after].into_iter().enumerate() {
            let r = kind.residual(s, &R::fk_with_errors(&s.q, e), setup);
            acc[k][0].add(r.position_error());
            match r.orientation_error() {
                Some(o) => acc[k][1].add(o),
                None => has_o[k] = false,
            }
            if per_pose {
                tables[k].push(r);
            }
        }
        Ok(())
    })?;
    let [before, after] = tables;
    let eval = |k: usize, residuals: Vec<Residual>| Evaluation {
        residuals,
        stats: ErrorStats {
            poses: n,
            position: acc[k][0].stat(),
            orientation: (has_o[k] && n > 0).then(|| acc[k][1].stat()),
        },
    };
    let with_orientation = has_o[0] && has_o[1] && n > 0;
    Ok(Comparison {
        kind: if with_orientation {
            Measurement::Pose
        } else {
            Measurement::Position
        },
        before: eval(0, before),
        after: eval(1, after),
    })
}

impl Comparison {
    /// RMS position error before / after.
    pub fn improvement(&self) -> f64 {
        self.before.stats.position.rms / self.after.stats.position.rms
    }

    /// The per-pose table as CSV: `pose` (0-based row of the set), then for `before` and
    /// `after`: `dx, dy, dz` (m, measured − model, world frame), `position` (‖Δp‖) and, for
    /// full-pose data, `drx, dry, drz` (rad, world-frame rotation vector) and `orientation`.
    /// Values are written exactly (shortest round-trip form).
    pub fn write_to(&self, mut w: impl Write) -> io::Result<()> {
        let pose = self.kind == Measurement::Pose
            && self.before.stats.orientation.is_some()
            && self.after.stats.orientation.is_some();
        let mut head = vec!["pose".to_string()];
        for when in ["before", "after"] {
            for c in ["dx", "dy", "dz", "position"] {
                head.push(format!("{when}_{c}"));
            }
            if pose {
                for c in ["drx", "dry", "drz", "orientation"] {
                    head.push(format!("{when}_{c}"));
                }
            }
        }
        writeln!(w, "{}", head.join(","))?;
        for (i, (b, a)) in self
            .before
            .residuals
            .iter()
            .zip(&self.after.residuals)
            .enumerate()
        {
            let mut f = vec![i.to_string()];
            for r in [b, a] {
                let p = r.position;
                f.extend([p.x, p.y, p.z, p.norm()].map(|v| format!("{v:?}")));
                if pose {
                    let o = r.orientation.unwrap_or_default();
                    f.extend([o.x, o.y, o.z, o.norm()].map(|v| format!("{v:?}")));
                }
            }
            writeln!(w, "{}", f.join(","))?;
        }
        Ok(())
    }

    /// Writes [`Self::write_to`]'s table to a new file.
    pub fn write_csv(&self, path: impl AsRef<Path>, overwrite: Overwrite) -> Result<(), Error> {
        output::write_with(path.as_ref(), overwrite, |w| self.write_to(w))
    }
}

/// `k` disjoint folds of `0..n` (sizes differ by at most one), shuffled with `seed`.
pub fn folds(n: usize, k: usize, seed: u64) -> Result<Vec<Vec<usize>>, Error> {
    if k < 2 || k > n {
        return Err(Error::invalid(
            "k-fold",
            format!("k = {k} must be between 2 and the number of poses ({n})"),
        ));
    }
    let mut idx: Vec<usize> = (0..n).collect();
    idx.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
    let mut out = vec![Vec::new(); k];
    for (j, i) in idx.into_iter().enumerate() {
        out[j % k].push(i);
    }
    out.iter_mut().for_each(|f| f.sort_unstable());
    Ok(out)
}

/// One fold of a cross-validation: identified on the other folds, evaluated on this one.
#[derive(Debug, Clone, PartialEq)]
pub struct Fold {
    /// Rows of the set held out.
    pub held_out: Vec<usize>,
    /// Held-out statistics at the nominal model and at the fold's estimate.
    pub before: ErrorStats,
    /// At the fold's estimate.
    pub after: ErrorStats,
    /// The fold's estimate `ε*`.
    pub estimate: Vec<f64>,
    /// Steps the fold's identification took.
    pub iterations: usize,
    /// Whether it converged.
    pub converged: bool,
}

/// The result of [`k_fold`].
#[derive(Debug, Clone, PartialEq)]
pub struct CrossValidation {
    /// Every fold.
    pub folds: Vec<Fold>,
    /// All held-out residuals pooled (every pose once), before and after.
    pub before: ErrorStats,
    /// At the folds' estimates.
    pub after: ErrorStats,
}

/// k-fold cross-validation of [`identify`] with `options` on `set`.
pub fn k_fold<R: ErrorModel>(
    set: &MeasurementSet<R>,
    k: usize,
    seed: u64,
    options: &IdentifyOptions,
) -> Result<CrossValidation, Error> {
    let parts = folds(set.len(), k, seed)?;
    let mut out = Vec::with_capacity(k);
    let (mut all_b, mut all_a) = (Vec::new(), Vec::new());
    for (f, test) in parts.iter().enumerate() {
        let train: Vec<usize> = parts
            .iter()
            .enumerate()
            .filter(|(g, _)| *g != f)
            .flat_map(|(_, p)| p.iter().copied())
            .collect();
        let id = identify(&set.subset(&train), options)?;
        let c = compare(&set.subset(test), options.kind, &id.errors()?)?;
        all_b.extend(c.before.residuals.iter().copied());
        all_a.extend(c.after.residuals.iter().copied());
        out.push(Fold {
            held_out: test.clone(),
            before: c.before.stats,
            after: c.after.stats,
            estimate: id.estimate,
            iterations: id.iterations,
            converged: id.converged,
        });
    }
    Ok(CrossValidation {
        folds: out,
        before: ErrorStats::of(&all_b),
        after: ErrorStats::of(&all_a),
    })
}
