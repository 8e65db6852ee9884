//! What a parametrisation adds to the report ([`crate::workflow::prepare::Prepared`]): its sections (for
//! the generalized model the selected terms with their coefficients ± σ and the terms removed by
//! the rank test), its reference model beside the calibrated one, and the held-out residuals
//! against the values it depends on (the payload and each joint, inline SVG).

use super::plots::{svg, tick};
use super::{escape, table};
use crate::model::residual::Residual;
use crate::workflow::calibrate::Calibration;
use plotters::prelude::*;
use std::fmt::Write as _;
use ta40_model::ErrorModel;

const GEOMETRIC: RGBColor = RGBColor(214, 39, 40);
const GENERALIZED: RGBColor = RGBColor(31, 119, 180);

/// A scatter of `‖Δp‖` (µm) against `x` for both models.
fn scatter(title: &str, x_desc: &str, x: &[f64], series: [&[f64]; 2], size: (u32, u32)) -> String {
    let finite = |v: &&f64| v.is_finite();
    let (xlo, xhi) = x
        .iter()
        .filter(finite)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let (xlo, xhi) = if xlo < xhi {
        (xlo, xhi)
    } else {
        (xlo.min(0.0) - 1.0, xhi.max(0.0) + 1.0)
    };
    let ys = series
        .iter()
        .flat_map(|s| s.iter())
        .filter(|v| v.is_finite() && **v > 0.0);
    let (ylo, yhi) = ys.fold((f64::INFINITY, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    let (ylo, yhi) = if ylo < yhi {
        (ylo * 0.8, yhi * 1.25)
    } else {
        (1.0, 10.0)
    };
    let pad = 0.03 * (xhi - xlo);
    svg(size, |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(32)
            .y_label_area_size(56)
            .build_cartesian_2d(xlo - pad..xhi + pad, (ylo..yhi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc("‖Δp‖ µm")
            .x_label_formatter(&tick)
            .y_label_formatter(&tick)
            .draw()?;
        for (values, color) in series.iter().zip([GEOMETRIC, GENERALIZED]) {
            chart.draw_series(
                x.iter()
                    .zip(values.iter())
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && **y > 0.0)
                    .map(|(&x, &y)| Circle::new((x, y), 2, color.filled())),
            )?;
        }
        Ok(())
    })
}

/// The sections a parametrisation adds ([`crate::workflow::prepare::Prepared::sections`]) and, for the
/// values it depends on ([`crate::workflow::prepare::Prepared::covariates`]), the held-out residuals of
/// its reference model (red) and of the calibrated one (blue) against each of them.
pub fn sections<R: ErrorModel>(c: &Calibration<R>) -> String {
    let mut h = String::new();
    for s in c.parametrisation.sections(&c.identification) {
        if !s.title.is_empty() {
            let _ = writeln!(h, "<h2>{}</h2>", escape(&capitalised(&s.title)));
        }
        if s.head.is_empty() {
            for l in &s.lines {
                let _ = writeln!(h, "<p class=\"note\">{}</p>", escape(l.trim()));
            }
        } else {
            let head: Vec<&str> = s.head.iter().map(String::as_str).collect();
            table(&mut h, &head, &s.rows);
        }
    }
    h.push_str(&covariate_charts(c));
    h
}

/// `Selected terms` of `selected terms`.
fn capitalised(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().chain(c).collect(),
        None => String::new(),
    }
}

/// The held-out residuals against each covariate (nothing for streamed data).
fn covariate_charts<R: ErrorModel>(c: &Calibration<R>) -> String {
    let names = c.parametrisation.covariate_names();
    let (Some(holdout), Some(reference)) = (
        c.holdout.as_ref(),
        c.references.first().and_then(|r| r.holdout.as_ref()),
    ) else {
        return String::new();
    };
    if names.is_empty()
        || holdout.after.residuals.is_empty()
        || c.holdout_covariates.len() != holdout.after.residuals.len()
    {
        return String::new();
    }
    let um = |r: &[Residual]| {
        r.iter()
            .map(|r| r.position.norm() * 1e6)
            .collect::<Vec<f64>>()
    };
    let (g, e) = (um(&reference.after.residuals), um(&holdout.after.residuals));
    let mut h = format!(
        "<h2>Held-out residuals</h2>\n<p class=\"note\">Red: {} model; blue: {}.</p>\n",
        escape(&c.references[0].name),
        escape(c.parametrisation.name())
    );
    for (k, (title, axis)) in names.iter().enumerate() {
        let x: Vec<f64> = c
            .holdout_covariates
            .iter()
            .map(|v| v.get(k).copied().unwrap_or(f64::NAN))
            .collect();
        let height = if k == 0 { 300 } else { 220 };
        h.push_str(&scatter(title, axis, &x, [&g, &e], (860, height)));
    }
    h
}
