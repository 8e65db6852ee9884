//! The HTML report of a generalized calibration ([`crate::workflow::generalized`]): the before/after
//! tables (geometric vs generalized, per payload), the selected terms with their coefficients
//! ± σ, the terms removed by the rank test, and the held-out residuals against the payload and
//! against each joint (inline SVG).

use super::plots::{svg, tick};
use super::{escape, table, STYLE};
use crate::io::data::MeasurementSet;
use crate::model::residual::Residual;
use crate::workflow::generalized::GeneralizedFit;
use crate::workflow::validate::{compare, ErrorStats};
use crate::Error;
use plotters::prelude::*;
use std::fmt::Write as _;
use ta40_model::{ErrorModel, FixedVector as _};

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

fn stats_row(name: &str, s: &ErrorStats) -> Vec<String> {
    let mut r = vec![
        name.to_string(),
        s.poses.to_string(),
        format!("{:.1}", s.position.rms * 1e6),
        format!("{:.1}", s.position.max * 1e6),
    ];
    r.push(
        s.orientation
            .map_or("–".into(), |o| format!("{:.1}", o.rms * 1e6)),
    );
    r
}

/// The report (a self-contained HTML page).
pub fn render<R: ErrorModel>(
    f: &GeneralizedFit<R>,
    data: &MeasurementSet<R>,
    holdout: Option<&MeasurementSet<R>>,
) -> Result<String, Error> {
    let ev = f.evaluator()?;
    let kind = f.identification.kind;
    let geo = f.geometric.errors()?;
    let title = format!("{} generalized calibration", R::NAME);
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
        t = escape(&title)
    );
    let s = &f.selection;
    let _ = writeln!(
        h,
        "<p>{} geometric errors + {} generalized terms selected of {} candidates ({} removed by the rank test); selection threshold t ≥ {}; σ̂ = {:.3} (geometric only {:.3}).</p>",
        s.parametrisation.geometric_len(),
        s.selected.len(),
        s.candidates,
        s.redundant.len(),
        s.threshold,
        f.identification.sigma0,
        f.geometric.sigma0
    );
    h.push_str("<h2>Before / after</h2>\n");
    let mut rows = vec![
        stats_row(
            "identification, geometric",
            &compare(data, kind, &geo)?.after.stats,
        ),
        stats_row("identification, generalized", &ev.stats(data)),
    ];
    let mut res: Option<(Vec<Residual>, Vec<Residual>)> = None;
    if let Some(ho) = holdout {
        let hk = if ho.kind().has_orientation() {
            kind
        } else {
            ta40_model::Measurement::Position
        };
        let c = compare(ho, hk, &geo)?;
        rows.push(stats_row(
            "held-out, nominal",
            &compare(ho, hk, &R::Errors::zeros())?.before.stats,
        ));
        rows.push(stats_row("held-out, geometric", &c.after.stats));
        rows.push(stats_row("held-out, generalized", &ev.stats(ho)));
        for (p, st) in ev.stats_by_payload(ho) {
            let name = p.map_or("held-out, no payload".into(), |p| {
                format!("held-out, generalized, payload {p} kg")
            });
            rows.push(stats_row(&name, &st));
        }
        res = Some((c.after.residuals, ev.residuals(ho)));
    }
    table(
        &mut h,
        &[
            "set",
            "poses",
            "position RMS µm",
            "max µm",
            "orientation RMS µrad",
        ],
        &rows,
    );

    h.push_str("<h2>Selected terms</h2>\n<p class=\"note\">Coefficient per unit of φ (rad per metre of lever arm for weights w(·), per N·m for the load); t when the term was added.</p>\n");
    let terms: Vec<Vec<String>> = f
        .model
        .terms
        .iter()
        .zip(&s.selected)
        .map(|(t, sel)| {
            vec![
                t.term.to_string(),
                format!("{:+.4e}", t.value),
                format!("{:.2e}", t.sigma),
                format!("{:.1}", (t.value / t.sigma).abs()),
                format!("{:.1}", sel.t),
            ]
        })
        .collect();
    table(
        &mut h,
        &["term", "coefficient", "σ", "|c|/σ", "t added"],
        &terms,
    );
    h.push_str("<h2>Removed by the rank test</h2>\n");
    let red: Vec<Vec<String>> = s
        .redundant
        .iter()
        .map(|r| {
            let with = if r.combination.is_empty() {
                "no effect (zero column)".to_string()
            } else {
                r.combination
                    .iter()
                    .map(|(n, c)| format!("{c:+.3}·{n}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            };
            vec![r.term.to_string(), with]
        })
        .collect();
    table(&mut h, &["term", "≡ combination of kept columns"], &red);

    if let (Some(ho), Some((g, e))) = (holdout, res) {
        h.push_str("<h2>Held-out residuals</h2>\n<p class=\"note\">Red: geometric model; blue: generalized.</p>\n");
        let um = |r: &[Residual]| {
            r.iter()
                .map(|r| r.position.norm() * 1e6)
                .collect::<Vec<f64>>()
        };
        let (g, e) = (um(&g), um(&e));
        let payload: Vec<f64> = ho
            .iter()
            .map(|s| s.load.and_then(|l| l.payload_kg).unwrap_or(0.0))
            .collect();
        h.push_str(&scatter(
            "position error against payload",
            "payload kg",
            &payload,
            [&g, &e],
            (860, 300),
        ));
        for (j, joint) in R::joints().iter().enumerate() {
            let q: Vec<f64> = ho.iter().map(|s| s.q.as_ref()[j]).collect();
            let name = format!("against q{} ({})", j + 1, joint.name);
            h.push_str(&scatter(
                &name,
                &format!("q{}", j + 1),
                &q,
                [&g, &e],
                (860, 220),
            ));
        }
    }
    h.push_str("<p class=\"note\">calibrated.urdf holds the geometric part ε*₀ only; calibrated.yaml holds the terms (formula: docs/formats.md).</p>\n</body>\n</html>\n");
    Ok(h)
}
