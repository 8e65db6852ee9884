//! The command line of the generalized (configuration- and load-dependent) errors:
//! `simulate --elastic --payload 0,50,100`, `calibrate --model generalized --basis …`, and the
//! generalized paths of `validate` and `compensate`.

use super::commands::{
    check_out_dir, identify_options, print_files, read_set_lines, relabel, stats_table,
};
use super::{CalibrateArgs, CliError, Progress};
use crate::io::atomic::StagingDir;
use crate::io::data::MeasurementSet;
use crate::io::output::Overwrite;
use crate::solve::identify::IdentifyOptions;
use crate::workflow::export_urdf::write_urdf;
use crate::workflow::generalized::{
    fit, Evaluator, Family, FitOptions, GeneralizedFit, SelectOptions,
};
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::simulate::elastic::ElasticArm;
use crate::workflow::simulate::{Simulation, Simulator};
use crate::workflow::validate::{compare, ErrorStats};
use clap::{Args, ValueEnum};
use std::fmt::Write as _;
use std::path::PathBuf;
use ta40_model::{ErrorModel, FixedVector as _, Measurement};

/// `simulate`: an elastic arm and the payloads of the poses.
#[derive(Debug, Clone, Default, Args)]
pub struct ElasticArgs {
    /// Simulate an elastic arm: link masses, joint torsional stiffness and link bending under
    /// gravity and the payload (the TA-40 defaults: docs/generalized.md)
    #[arg(long)]
    pub elastic: bool,
    /// Payloads of the poses in percent of the rated load, taken in turn, e.g. 0,50,100 (writes
    /// the payload_kg column)
    #[arg(long, value_name = "PERCENTS", value_delimiter = ',')]
    pub payload: Vec<f64>,
}

/// `calibrate`: which model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, ValueEnum)]
pub enum ModelKind {
    /// Constant geometric errors ε* (the source's method)
    #[default]
    Geometric,
    /// Geometric errors plus configuration- and load-dependent terms (selected from --basis)
    Generalized,
}

/// `calibrate`: the model and the generalized basis.
#[derive(Debug, Clone, Args)]
pub struct ModelArgs {
    /// The error model
    #[arg(long, value_enum, default_value_t = ModelKind::Geometric)]
    pub model: ModelKind,
    /// Basis families of the generalized terms (gravity, load, com, trig, poly)
    #[arg(long, default_value = "gravity,load", value_name = "LIST")]
    pub basis: String,
    /// Smallest partial t statistic of a selected generalized term
    #[arg(long, default_value_t = crate::workflow::generalized::select::DEFAULT_THRESHOLD, value_name = "T")]
    pub select_threshold: f64,
    /// Also cross-validate the selection with this many folds (0: no)
    #[arg(long, default_value_t = 0, value_name = "K")]
    pub folds: usize,
}

/// The simulator of `simulate`, elastic when asked, and its payloads in kg.
pub(super) fn simulator<R: ErrorModel>(
    sim: Simulator<R>,
    a: &ElasticArgs,
) -> Result<(Simulator<R>, Vec<f64>), CliError> {
    let arm = ElasticArm::default_for::<R>()?;
    if let Some(p) = a.payload.iter().find(|p| !(p.is_finite() && **p >= 0.0)) {
        return Err(CliError::Usage(format!(
            "--payload: {p} is not a percentage ≥ 0"
        )));
    }
    let kg = a
        .payload
        .iter()
        .map(|p| p / 100.0 * arm.rated_payload)
        .collect();
    let sim = if a.elastic {
        sim.with_elastic(arm)?
    } else {
        sim
    };
    Ok((sim, kg))
}

/// Simulates `poses` poses of data set `stream` under the payloads.
pub(super) fn sample<R: ErrorModel>(
    sim: &Simulator<R>,
    poses: usize,
    stream: u64,
    payloads: &[f64],
) -> Result<Simulation<R>, CliError> {
    Ok(sim.sample_loaded(poses, stream, payloads)?)
}

/// The stats table of a model on `set`, one row per payload.
fn payload_rows<R: ErrorModel>(ev: &Evaluator, set: &MeasurementSet<R>) -> String {
    let groups = ev.stats_by_payload(set);
    let names: Vec<String> = groups
        .iter()
        .map(|(p, _)| match p {
            Some(p) => format!("payload {p} kg"),
            None => "no payload".into(),
        })
        .collect();
    let rows: Vec<(&str, &ErrorStats)> = names
        .iter()
        .map(String::as_str)
        .zip(groups.iter().map(|g| &g.1))
        .collect();
    stats_table(&rows)
}

/// The summary of a generalized calibration.
fn summary<R: ErrorModel>(
    f: &GeneralizedFit<R>,
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
) -> Result<String, CliError> {
    let ev = f.evaluator()?;
    let kind = f.identification.kind;
    let geo = f.geometric.errors()?;
    let mut t = String::new();
    let s = &f.selection;
    let _ = writeln!(
        t,
        "{}: generalized model, {} geometric errors + {} terms selected of {} candidates ({} redundant), threshold t ≥ {}; σ̂ = {:.3} (geometric only: {:.3})",
        R::NAME,
        f.selection.parametrisation.geometric_len(),
        s.selected.len(),
        s.candidates,
        s.redundant.len(),
        s.threshold,
        f.identification.sigma0,
        f.geometric.sigma0
    );
    let train_geo = compare(data, kind, &geo)?.after.stats;
    let mut rows = vec![
        ("train geometric".to_string(), train_geo),
        ("train generalized".into(), ev.stats(data)),
    ];
    if let Some(h) = holdout {
        let hk = if h.kind() == Measurement::Pose {
            kind
        } else {
            Measurement::Position
        };
        rows.push((
            "held-out nominal".into(),
            compare(h, hk, &R::Errors::zeros())?.before.stats,
        ));
        rows.push((
            "held-out geometric".into(),
            compare(h, hk, &geo)?.after.stats,
        ));
        rows.push(("held-out generalized".into(), ev.stats(h)));
    }
    let r: Vec<(&str, &ErrorStats)> = rows.iter().map(|(n, s)| (n.as_str(), s)).collect();
    let _ = write!(t, "{}", stats_table(&r));
    if let Some(h) = holdout.filter(|h| h.iter().all(|s| s.sigma_position.is_some())) {
        let ss: f64 = h
            .iter()
            .map(|s| 3.0 * s.sigma_position.unwrap_or(0.0).powi(2))
            .sum();
        let floor = (ss / h.len().max(1) as f64).sqrt();
        let _ = writeln!(
            t,
            "noise floor of the held-out set (RMS of √3·sigma_p): {:.1} µm; geometric {:.1}×, generalized {:.2}×",
            floor * 1e6,
            rows[rows.len() - 2].1.position.rms / floor,
            rows[rows.len() - 1].1.position.rms / floor
        );
    }
    if let Some(h) = holdout {
        let _ = writeln!(t, "held-out, generalized model, by payload:");
        let _ = write!(t, "{}", payload_rows(&ev, h));
    }
    let _ = writeln!(t, "selected terms (coefficient ± σ; t when added):");
    for (rec, sel) in f.model.terms.iter().zip(&s.selected) {
        let _ = writeln!(
            t,
            "  {:<18} {:+.6e} ± {:.2e}  (t = {:.1})",
            rec.term.to_string(),
            rec.value,
            rec.sigma,
            sel.t
        );
    }
    if s.selected.is_empty() {
        let _ = writeln!(
            t,
            "  none (largest t of a candidate {:.2})",
            s.best_rejected
        );
    }
    let _ = writeln!(t, "redundant terms removed by the rank test:");
    for r in &s.redundant {
        let with = if r.combination.is_empty() {
            "no effect (zero column)".to_string()
        } else {
            r.combination
                .iter()
                .map(|(n, c)| format!("{c:+.3}·{n}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let _ = writeln!(t, "  {:<18} ≡ {with}", r.term.to_string());
    }
    let _ = writeln!(
        t,
        "calibrated.urdf holds the geometric part only (a URDF cannot hold configuration-dependent errors); calibrated.yaml holds the terms (formula: docs/formats.md)"
    );
    Ok(t)
}

/// `calibrate --model generalized`.
pub(super) fn calibrate<R: ErrorModel>(
    a: &CalibrateArgs,
    progress: Progress,
) -> Result<(), CliError> {
    if a.stream {
        return Err(CliError::Usage(
            "--model generalized does not support --stream yet".into(),
        ));
    }
    let t = a.model.select_threshold;
    if !(t.is_finite() && t > 0.0) {
        return Err(CliError::Usage(format!(
            "--select-threshold must be positive, not {t}"
        )));
    }
    let families =
        Family::parse_list(&a.model.basis).map_err(|e| CliError::Usage(e.to_string()))?;
    check_out_dir(&a.out)?;
    let (data, lines) = read_set_lines::<R>(&a.data, &a.units)?;
    let holdout = a
        .holdout
        .as_deref()
        .map(|h| read_set_lines::<R>(h, &a.units).map(|s| s.0))
        .transpose()?;
    if !a.no_plausibility {
        crate::solve::plausibility::check_before_registration(&data, &lines)?;
    }
    // Tracker-frame data: registered to the nominal model (rigid fit of the positions), both
    // sets expressed in the world frame; the base errors absorb what the fit leaves.
    let registration = a
        .register
        .then(|| crate::solve::register::register(&data))
        .transpose()?;
    let (data, holdout) = match &registration {
        Some(r) => (r.to_world(&data), holdout.map(|h| r.to_world(&h))),
        None => (data, holdout),
    };
    let kind = if a.position_only {
        Measurement::Position
    } else {
        data.kind()
    };
    let options = FitOptions {
        identify: IdentifyOptions {
            kind,
            ..identify_options(kind, &a.solver)?
        },
        families,
        select: SelectOptions {
            threshold: t,
            ..SelectOptions::default()
        },
    };
    let pb = progress.spinner("identifying geometric errors and selecting generalized terms");
    let f = fit(&data, &options);
    pb.finish_and_clear();
    let f = f?;
    let mut model = CalibratedModel::from_identification(&f.identification)?;
    if let Some(r) = &registration {
        model = model.with_registration(&r.tracker_from_world);
    }
    model.generalized = Some(f.model.clone());
    let mut text = summary(&f, &data, holdout.as_ref())?;
    if a.model.folds > 0 {
        let pb = progress.spinner(format!(
            "{}-fold cross-validation of the selection",
            a.model.folds
        ));
        let cv = crate::workflow::generalized::cross_validate(&data, &options, a.model.folds, 1);
        pb.finish_and_clear();
        let cv = cv?;
        let _ = writeln!(
            text,
            "{}-fold cross-validation (selection repeated per fold; terms {:?}): RMS position geometric {:.1} µm, generalized {:.1} µm",
            a.model.folds,
            cv.terms,
            cv.geometric.position.rms * 1e6,
            cv.generalized.position.rms * 1e6
        );
    }
    let staging = StagingDir::new(&a.out)?;
    let write = || -> Result<Vec<PathBuf>, CliError> {
        let dir = staging.path();
        model.write_yaml(dir.join("calibrated.yaml"), Overwrite::Never)?;
        write_urdf::<R>(&model, dir.join("calibrated.urdf"), Overwrite::Never)?;
        crate::io::output::write_with(&dir.join("summary.txt"), Overwrite::Never, |w| {
            std::io::Write::write_all(w, text.as_bytes())
        })?;
        let html = crate::report::generalized::render(&f, &data, holdout.as_ref())?;
        crate::io::output::write_with(&dir.join("report.html"), Overwrite::Never, |w| {
            std::io::Write::write_all(w, html.as_bytes())
        })?;
        Ok([
            "calibrated.yaml",
            "calibrated.urdf",
            "summary.txt",
            "report.html",
        ]
        .map(PathBuf::from)
        .to_vec())
    };
    let files = write().map_err(|e| relabel(&staging, e))?;
    let dir = staging.commit()?;
    super::console::out(format_args!("{text}"));
    print_files(&dir, &files);
    Ok(())
}

/// `validate` of a model with generalized terms: before/after, then per payload.
pub(super) fn validate<R: ErrorModel>(
    model: &CalibratedModel,
    set: &MeasurementSet<R>,
) -> Result<String, CliError> {
    let g = model
        .generalized
        .as_ref()
        .ok_or_else(|| CliError::Failed("no generalized terms".into()))?;
    let ev = Evaluator::of::<R>(g, model.kind, &model.estimate())?;
    let kind = match (model.kind, set.kind()) {
        (Measurement::Pose, Measurement::Pose) => Measurement::Pose,
        _ => Measurement::Position,
    };
    let before = compare(set, kind, &R::Errors::zeros())?.before.stats;
    let geo = compare(set, kind, &model.full_errors::<R>()?)?.after.stats;
    let after = ev.stats(set);
    let mut t = stats_table(&[
        ("before", &before),
        ("geometric part alone", &geo),
        ("after", &after),
    ]);
    let _ = writeln!(t, "by payload:");
    t.push_str(&payload_rows(&ev, set));
    Ok(t)
}
