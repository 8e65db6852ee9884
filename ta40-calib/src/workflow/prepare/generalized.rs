//! The generalized parametrisation as a [`ParametrisationSpec`]: the geometric identification
//! and the selection of the terms the data supports ([`crate::workflow::generalized::fit::select_terms`])
//! prepare it; the calibration then identifies the geometric errors and the selected terms
//! together, like any other parametrisation.

use super::{ParametrisationSpec, Prepared, Section};
use crate::io::data::{MeasurementSet, Sample, Samples};
use crate::model::measure::MeasurementKind;
use crate::model::param::Parametrisation;
use crate::solve::identify::{Identification, IdentifyOptions};
use crate::workflow::generalized::fit::{select_terms, start};
use crate::workflow::generalized::model::payload_group;
use crate::workflow::generalized::{
    Family, FitOptions, GeneralizedModel, SelectOptions, Selection,
};
use crate::workflow::model_io::CalibratedModel;
use crate::workflow::validate::GroupKey;
use crate::Error;
use ta40_model::ErrorModel;

/// The generalized model asked for: the candidate families and the selection's options.
#[derive(Debug, Clone, PartialEq)]
pub struct GeneralizedSpec {
    /// The basis families of the candidates.
    pub families: Vec<Family>,
    /// Redundancy and selection.
    pub select: SelectOptions,
}

impl Default for GeneralizedSpec {
    /// Families gravity and load, the default selection.
    fn default() -> Self {
        GeneralizedSpec {
            families: vec![Family::Gravity, Family::Load],
            select: SelectOptions::default(),
        }
    }
}

impl ParametrisationSpec for GeneralizedSpec {
    fn prepare<R: ErrorModel>(
        &self,
        data: &dyn Samples<R>,
        kind: &dyn MeasurementKind<R>,
        run_time_setup: bool,
        options: &IdentifyOptions,
    ) -> Result<Box<dyn Prepared<R>>, Error> {
        if run_time_setup {
            return Err(Error::invalid(
                "generalized model",
                format!(
                    "the generalized terms are selected on the tool's own rows, not on {} \
                     readings of a run-time setup",
                    kind.name()
                ),
            ));
        }
        // The selection stacks every sample's columns: the data is read into memory once.
        let mut set = MeasurementSet::<R>::empty_of(data.reading());
        data.for_each(&mut |_, _, s| Ok(set.push(*s)?))?;
        let fit = FitOptions {
            identify: IdentifyOptions {
                kind: kind.observation(),
                ..options.clone()
            },
            families: self.families.clone(),
            select: self.select,
        };
        let (geometric, selection) = select_terms(&set, &fit)?;
        Ok(Box::new(PreparedGeneralized {
            start: start(&geometric, &selection),
            geometric: geometric.errors()?.as_ref().to_vec(),
            _robot: std::marker::PhantomData,
            geometric_sigma0: geometric.sigma0,
            selection,
            families: self.families.clone(),
        }))
    }
}

/// The selected generalized model before its identification.
struct PreparedGeneralized<R: ErrorModel> {
    /// The geometric-only fit's errors (the comparison; a plain vector, so that a prepared
    /// model is `Send + Sync` for every arm) and σ̂.
    geometric: Vec<f64>,
    geometric_sigma0: f64,
    selection: Selection,
    families: Vec<Family>,
    /// `θ` at the start: the geometric estimate, zero coefficients.
    start: Vec<f64>,
    _robot: std::marker::PhantomData<fn() -> R>,
}

impl<R: ErrorModel> PreparedGeneralized<R> {
    fn model(&self, id: &Identification<R>) -> GeneralizedModel {
        GeneralizedModel::from_identification(id, &self.selection.parametrisation, &self.families)
    }
}

impl<R: ErrorModel> Prepared<R> for PreparedGeneralized<R> {
    fn parametrisation(&self) -> &dyn Parametrisation<R> {
        &self.selection.parametrisation
    }
    fn name(&self) -> &str {
        "generalized"
    }
    fn initial(&self) -> Option<Vec<f64>> {
        Some(self.start.clone())
    }
    fn lists_unknowns(&self) -> bool {
        false
    }
    fn headline(&self, _: &Identification<R>) -> Option<String> {
        let s = &self.selection;
        Some(format!(
            "generalized model: {} geometric errors + {} terms selected of {} candidates ({} \
             redundant), threshold t ≥ {}; σ̂ of the geometric errors alone: {:.3}",
            s.parametrisation.geometric_len(),
            s.selected.len(),
            s.candidates,
            s.redundant.len(),
            s.threshold,
            self.geometric_sigma0
        ))
    }
    fn references(&self) -> Vec<(String, R::Errors)> {
        <R::Errors as ta40_model::FixedVector>::from_slice(&self.geometric)
            .map(|e| ("geometric".into(), e))
            .into_iter()
            .collect()
    }
    fn group(&self, sample: &Sample<R>) -> Option<GroupKey> {
        Some(payload_group(sample))
    }
    fn covariate_names(&self) -> Vec<(String, String)> {
        let mut names = vec![(
            "position error against payload".to_string(),
            "payload kg".to_string(),
        )];
        names.extend(R::joints().iter().enumerate().map(|(j, joint)| {
            (
                format!("against q{} ({})", j + 1, joint.name),
                format!("q{}", j + 1),
            )
        }));
        names
    }
    fn covariates(&self, sample: &Sample<R>, out: &mut Vec<f64>) {
        out.push(sample.load.and_then(|l| l.payload_kg).unwrap_or(0.0));
        out.extend(sample.q.as_ref().iter().copied());
    }
    fn sections(&self, id: &Identification<R>) -> Vec<Section> {
        let s = &self.selection;
        let model = self.model(id);
        let mut selected = Section {
            title: "selected terms (coefficient ± σ; t when added)".into(),
            head: ["term", "coefficient", "σ", "|c|/σ", "t added"]
                .map(String::from)
                .to_vec(),
            ..Section::default()
        };
        for (rec, sel) in model.terms.iter().zip(&s.selected) {
            selected.lines.push(format!(
                "  {:<18} {:+.6e} ± {:.2e}  (t = {:.1})",
                rec.term.to_string(),
                rec.value,
                rec.sigma,
                sel.t
            ));
            selected.rows.push(vec![
                rec.term.to_string(),
                format!("{:+.4e}", rec.value),
                format!("{:.2e}", rec.sigma),
                format!("{:.1}", (rec.value / rec.sigma).abs()),
                format!("{:.1}", sel.t),
            ]);
        }
        if s.selected.is_empty() {
            selected.lines.push(format!(
                "  none (largest t of a candidate {:.2})",
                s.best_rejected
            ));
        }
        let mut redundant = Section {
            title: "redundant terms removed by the rank test".into(),
            head: ["term", "≡ combination of kept columns"]
                .map(String::from)
                .to_vec(),
            ..Section::default()
        };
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
            redundant
                .lines
                .push(format!("  {:<18} ≡ {with}", r.term.to_string()));
            redundant.rows.push(vec![r.term.to_string(), with]);
        }
        let note = Section {
            lines: vec![
                "calibrated.urdf holds the geometric part only (a URDF cannot hold \
                 configuration-dependent errors); calibrated.yaml holds the terms (formula: \
                 docs/formats.md)"
                    .into(),
            ],
            ..Section::default()
        };
        vec![selected, redundant, note]
    }
    fn store(&self, id: &Identification<R>, model: &mut CalibratedModel) -> Result<(), Error> {
        model.generalized = Some(self.model(id));
        Ok(())
    }
}
