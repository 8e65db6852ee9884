//! `validate`: before/after statistics of a calibrated model on a measurement CSV, and its
//! per-pose residuals.

use super::commands::{open_source, ratio, read_model, read_set_lines, stats_table};
use super::console::say;
use super::{CliError, UnitArgs};
use crate::io::data::MeasurementSet;
use crate::io::output::Overwrite;
use crate::model::param::ModelErrors;
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::validate::{compare, compare_at, ErrorStats, GroupedStats};
use clap::Args;
use std::path::PathBuf;
use ta40_model::{ErrorModel, Measurement};

/// `validate`.
#[derive(Debug, Clone, Args)]
pub struct ValidateArgs {
    /// Calibrated model YAML (written by calibrate or demo)
    #[arg(long, value_name = "FILE")]
    pub model: PathBuf,
    /// Measurement CSV
    #[arg(long, value_name = "FILE")]
    pub data: PathBuf,
    /// The data is in the world frame even though the model was registered from tracker data
    #[arg(long)]
    pub world_frame: bool,
    /// Write the per-pose residuals to this new CSV
    #[arg(long, value_name = "FILE")]
    pub residuals: Option<PathBuf>,
    /// Units of the data.
    #[command(flatten)]
    pub units: UnitArgs,
    /// Use a model calibrated for another version of the arm's description (warn, not refuse)
    #[arg(long)]
    pub force: bool,
}

/// A model with a run-time setup used on data its campaign gives no kind for.
fn no_setup(setup: &crate::workflow::campaign::SetupRecord) -> CliError {
    CliError::Input(format!(
        "the model was calibrated with {} but the data holds no readings of that kind",
        setup.kind
    ))
}

/// What `validate` says the model is: the setup kind of a campaign's model, the generalized
/// terms, and the number of unknowns identified.
fn model_label(model: &CalibratedModel) -> String {
    let identified = model
        .unknowns
        .as_ref()
        .map_or(model.parameters.len(), Vec::len)
        + model.setup.as_ref().map_or(0, |s| s.unknowns.len());
    let kind = match (&model.setup, &model.generalized) {
        (Some(s), _) => format!("{} model", s.kind),
        (None, Some(g)) => format!(
            "{} model with {} generalized terms",
            crate::io::kind::kind_name(model.kind),
            g.terms.len()
        ),
        (None, None) => format!("{} model", crate::io::kind::kind_name(model.kind)),
    };
    format!("{kind} ({identified} parameters)")
}

/// The comparison of `validate` for a model with a run-time setup: before, the nominal arm
/// with the campaign as given; after, both calibrated.
fn compare_setup<R: ErrorModel>(
    set: &MeasurementSet<R>,
    setup: &crate::workflow::campaign::SetupRecord,
    after: &ModelErrors<'_, R>,
) -> Result<crate::workflow::validate::Comparison, CliError> {
    let kinds = [&setup.nominal, &setup.calibrated]
        .map(|c| c.kind::<R>(set).map(|k| k.ok_or_else(|| no_setup(setup))));
    let [before, calibrated] = kinds;
    let (before, calibrated) = (before??, calibrated??);
    let nominal = ModelErrors::<R>::nominal();
    let b = compare_at(
        set,
        before.as_kind::<R>(),
        (&nominal, &[]),
        (&nominal, &[]),
        true,
        None,
    )?;
    let mut c = compare_at(
        set,
        calibrated.as_kind::<R>(),
        (after, &[]),
        (after, &[]),
        true,
        None,
    )?;
    c.before = b.before;
    Ok(c)
}

/// `validate` of a geometric model without per-pose output: the file is streamed (one pass,
/// memory independent of its length), the output is the in-memory path's.
fn validate_streamed<R: ErrorModel>(
    a: &ValidateArgs,
    model: &CalibratedModel,
) -> Result<(), CliError> {
    use crate::io::data::{Samples, Transformed};
    let src = open_source::<R>(&a.data, &a.units)?;
    let moved;
    let set: &dyn Samples<R> = match (&model.registration, a.world_frame) {
        (Some(reg), false) => {
            moved = Transformed {
                inner: &src,
                transform: reg.to_isometry().inverse(),
            };
            &moved
        }
        _ => &src,
    };
    let kind = match (model.kind, set.kind()) {
        (Measurement::Pose, Measurement::Pose) => Measurement::Pose,
        _ => Measurement::Position,
    };
    let eps = model.full_errors::<R>()?;
    let c = crate::workflow::validate::compare_source(set, kind, &eps, false)?;
    say!(
        "{}: {} on {} ({} poses, {})",
        R::NAME,
        model_label(model),
        a.data.display(),
        set.len(),
        crate::io::kind::kind_name(kind)
    );
    super::console::out(format_args!(
        "{}",
        stats_table(&[("before", &c.before.stats), ("after", &c.after.stats)])
    ));
    say!(
        "RMS position error {} smaller",
        ratio(c.before.stats.position.rms, c.after.stats.position.rms)
    );
    Ok(())
}

pub(super) fn validate<R: ErrorModel>(a: &ValidateArgs) -> Result<(), CliError> {
    let model = read_model::<R>(&a.model, a.force)?;
    if model.generalized.is_none() && model.setup.is_none() && a.residuals.is_none() {
        return validate_streamed::<R>(a, &model);
    }
    let mut set = read_set_lines::<R>(&a.data, &a.units)?.0;
    if let (Some(reg), false) = (&model.registration, a.world_frame) {
        // The model was identified from tracker data registered with this transform.
        set = set.transformed(&reg.to_isometry().inverse());
    }
    let kind = match (model.kind, set.kind(), &model.setup) {
        (Measurement::Pose, Measurement::Pose, None) => Measurement::Pose,
        _ => Measurement::Position,
    };
    let eps = model.full_errors::<R>()?;
    let generalized = model
        .generalized
        .as_ref()
        .map(|g| crate::workflow::generalized::Evaluator::of::<R>(g, model.kind, &model.estimate()))
        .transpose()?;
    let after = match &generalized {
        Some(ev) => ev.model_errors::<R>(),
        None => ModelErrors::Constant(eps),
    };
    // Models with generalized terms: the statistics per payload too.
    let mut groups = GroupedStats::default();
    let c = match &model.setup {
        None => {
            let mut by_payload =
                |s: &crate::io::data::Sample<R>, r: &crate::model::residual::Residual| {
                    groups.add(crate::workflow::generalized::model::payload_group(s), r)
                };
            let nominal = ModelErrors::<R>::nominal();
            let mut c = compare_at(
                &set,
                &kind,
                (&nominal, &[]),
                (&after, &[]),
                true,
                generalized
                    .is_some()
                    .then_some(&mut by_payload as &mut crate::workflow::validate::PoseHook<'_, R>),
            )?;
            c.kind = kind;
            c
        }
        Some(setup) => compare_setup(&set, setup, &after)?,
    };
    if let Some(p) = &a.residuals {
        c.write_csv(p, Overwrite::Never)?;
    }
    say!(
        "{}: {} on {} ({} poses, {})",
        R::NAME,
        model_label(&model),
        a.data.display(),
        set.len(),
        crate::io::kind::kind_name(kind)
    );
    let geometric = match (&generalized, &model.setup) {
        (Some(_), None) => Some(compare(&set, kind, &eps)?.after.stats),
        _ => None,
    };
    let mut rows = vec![("before", &c.before.stats)];
    rows.extend(geometric.as_ref().map(|g| ("geometric part alone", g)));
    rows.push(("after", &c.after.stats));
    let mut table = stats_table(&rows);
    let groups = groups.stats();
    if !groups.is_empty() {
        table.push_str("by payload:\n");
        let rows: Vec<(&str, &ErrorStats)> = groups.iter().map(|(n, s)| (n.as_str(), s)).collect();
        table.push_str(&stats_table(&rows));
    }
    super::console::out(format_args!("{table}"));
    say!(
        "RMS position error {} smaller",
        ratio(c.before.stats.position.rms, c.after.stats.position.rms)
    );
    if let Some(p) = &a.residuals {
        say!("wrote {} (per-pose residuals)", p.display());
    }
    Ok(())
}
