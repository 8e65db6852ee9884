//! A calibration report as one self-contained HTML file (inline CSS and SVG, no scripts, no
//! external resources), and the terminal summary.
//!
//! Sections: the before/after summary (RMS, mean, max of the position and orientation errors on
//! the identification set and the held-out set), per-pose errors before and after, error
//! histograms, the parameter estimates `ε*` with ±σ bars (and the ground truth, for a
//! simulation), the singular values of the scaled stacked Jacobian (log scale), the diagnostics
//! (condition number, observability indices O1–O4), the iteration history and a table of every
//! parameter.
//!
//! ```
//! use ta40_calib::calibrate::{calibrate, CalibrationOptions};
//! use ta40_calib::report::{render, ReportContext};
//! use ta40_calib::{SimConfig, Simulator};
//! use ta40_model::Ta40;
//! let sim = Simulator::<Ta40>::new(SimConfig::default())?;
//! let (train, test) = (sim.sample(60, 0)?.data, sim.sample(20, 1)?.data);
//! let c = calibrate(&train, Some(&test), &CalibrationOptions::default(), &mut |_| {})?;
//! let html = render(&c, &ReportContext::default());
//! assert!(html.contains("<svg") && html.contains("εx0"));
//! # Ok::<(), ta40_calib::Error>(())
//! ```

pub mod generalized;
mod plots;

use crate::io::output::{self, Overwrite};
use crate::workflow::calibrate::Calibration;
use crate::workflow::validate::{Comparison, ErrorStats, Stat};
use crate::Error;
use plots::ParameterPoint;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use ta40_model::ErrorModel;

/// What the report says besides the calibration itself.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReportContext {
    /// The page title (default: `"<robot> calibration"`).
    pub title: Option<String>,
    /// Provenance lines shown at the top: ("data", "m.csv"), ("seed", "1"), …
    pub facts: Vec<(String, String)>,
    /// The true `ε*` of a simulation, in the order of the identified parameters (drawn as
    /// crosses, and the deviations estimate − truth get their own chart and table column).
    pub truth: Option<Vec<f64>>,
}

/// HTML-escapes text.
pub(crate) fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            c => o.push(c),
        }
    }
    o
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1250px;margin:2em auto;padding:0 1em;\
color:#222}h1{font-size:1.6em}h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:0.2em 0.6em;\
text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}pre{background:#f7f7f7;\
padding:0.8em;overflow-x:auto}.note{color:#666;font-size:0.9em}svg{display:block;margin:0.6em 0}\
.bad{color:#b00;font-weight:bold}";

/// Numbers (and the "–" of a missing value) are right-aligned, text left-aligned.
fn is_numeric(s: &str) -> bool {
    s == "–"
        || (!s.contains(' ')
            && s.trim_start_matches(['+', '-'])
                .starts_with(|c: char| c.is_ascii_digit()))
}

/// An HTML table; no header row when `head` is empty.
fn table(out: &mut String, head: &[&str], rows: &[Vec<String>]) {
    out.push_str("<table>");
    if !head.is_empty() {
        out.push_str("<tr>");
        for (i, h) in head.iter().enumerate() {
            let class = if i == 0 { " class=\"l\"" } else { "" };
            let _ = write!(out, "<th{class}>{}</th>", escape(h));
        }
        out.push_str("</tr>");
    }
    out.push('\n');
    for r in rows {
        out.push_str("<tr>");
        for (i, c) in r.iter().enumerate() {
            let class = if i == 0 || !is_numeric(c) {
                " class=\"l\""
            } else {
                ""
            };
            let _ = write!(out, "<td{class}>{}</td>", escape(c));
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</table>\n");
}

fn stat_cells(s: Option<Stat>, scale: f64) -> [String; 3] {
    match s {
        Some(s) => [s.rms, s.mean, s.max].map(|v| format!("{:.2}", v * scale)),
        None => ["–".into(), "–".into(), "–".into()],
    }
}

fn summary_rows(c: &[(&str, &Comparison)]) -> Vec<Vec<String>> {
    let mut rows = Vec::new();
    for (name, cmp) in c {
        for (when, s) in [("before", &cmp.before.stats), ("after", &cmp.after.stats)] {
            let s: &ErrorStats = s;
            let mut r = vec![format!("{name} {when}"), s.poses.to_string()];
            r.extend(stat_cells(Some(s.position), 1e6));
            r.extend(stat_cells(s.orientation, 1e6));
            rows.push(r);
        }
    }
    rows
}

/// Per-pose position (µm) and orientation (µrad) errors of a comparison.
fn per_pose_values(c: &Comparison) -> [(Vec<f64>, Vec<f64>); 2] {
    let p = |e: &crate::workflow::validate::Evaluation| {
        e.residuals
            .iter()
            .map(|r| r.position_error() * 1e6)
            .collect::<Vec<_>>()
    };
    let o = |e: &crate::workflow::validate::Evaluation| {
        e.residuals
            .iter()
            .filter_map(|r| r.orientation_error().map(|v| v * 1e6))
            .collect::<Vec<_>>()
    };
    [(p(&c.before), p(&c.after)), (o(&c.before), o(&c.after))]
}

/// The report as HTML text.
pub fn render<R: ErrorModel>(c: &Calibration<R>, ctx: &ReportContext) -> String {
    let title = ctx
        .title
        .clone()
        .unwrap_or_else(|| format!("{} calibration", R::NAME));
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
        t = escape(&title)
    );

    facts(&mut h, c, ctx);
    before_after(&mut h, c);
    outliers(&mut h, c);
    per_pose(&mut h, c);
    parameter_charts(&mut h, c, ctx);
    setup(&mut h, c);
    h.push_str(&generalized::sections(c));
    identifiability(&mut h, c);
    iterations(&mut h, c);
    parameter_table(&mut h, c, ctx);
    h
}

/// The identification and the held-out set, when there is one, with their names.
fn sets_of<R: ErrorModel>(c: &Calibration<R>) -> Vec<(&'static str, &Comparison)> {
    let mut sets = vec![("identification set", &c.training)];
    if let Some(ho) = &c.holdout {
        sets.push(("held-out set", ho));
    }
    sets
}

/// The true `ε*` of a simulation, when it has the parameters' length.
fn truth_of<'a>(
    ctx: &'a ReportContext,
    params: &[crate::identify::Parameter],
) -> Option<&'a [f64]> {
    ctx.truth
        .as_ref()
        .filter(|t| t.len() == params.len())
        .map(|t| t.as_slice())
}

/// Provenance and outcome: robot, description, identification, registration, the context's facts.
fn facts<R: ErrorModel>(h: &mut String, c: &Calibration<R>, ctx: &ReportContext) {
    let id = &c.identification;
    let mut facts: Vec<Vec<String>> = vec![
        vec!["robot".into(), R::NAME.into()],
        vec!["description".into(), R::DESCRIPTION_FILE.into()],
        vec![
            "identification".into(),
            format!(
                "{} ({} parameters), {:?}, {} iterations, {:?}{}",
                crate::io::kind::kind_name(id.kind),
                id.estimate.len(),
                id.method,
                id.iterations,
                id.termination,
                if id.converged {
                    ""
                } else {
                    " — NOT converged"
                }
            ),
        ],
    ];
    if let Some(r) = &c.registration {
        facts.push(vec![
            "registration".into(),
            format!(
                "tracker frame registered to the nominal model: {} points, RMS {:.1} µm, max {:.1} µm",
                r.fit.points,
                r.fit.rms * 1e6,
                r.fit.max * 1e6
            ),
        ]);
    }
    facts.extend(ctx.facts.iter().map(|(k, v)| vec![k.clone(), v.clone()]));
    table(h, &[], &facts);
}

/// The before/after table of both sets and the summary text.
fn before_after<R: ErrorModel>(h: &mut String, c: &Calibration<R>) {
    h.push_str("<h2>Before / after</h2>\n");
    let sets = sets_of(c);
    table(
        h,
        &[
            "set",
            "poses",
            "position RMS µm",
            "mean µm",
            "max µm",
            "orientation RMS µrad",
            "mean µrad",
            "max µrad",
        ],
        &summary_rows(&sets),
    );
    if let Some(ho) = &c.holdout {
        let _ = writeln!(
            h,
            "<p>Held-out RMS position error {:.1} µm → {:.2} µm: {:.0}× smaller.</p>",
            ho.before.stats.position.rms * 1e6,
            ho.after.stats.position.rms * 1e6,
            ho.improvement()
        );
    }
    let _ = writeln!(h, "<pre>{}</pre>", escape(&c.summary_table()));
}

/// The flagged poses of both sets.
fn outliers<R: ErrorModel>(h: &mut String, c: &Calibration<R>) {
    let o = &c.outliers;
    h.push_str("<h2>Outliers</h2>\n");
    let _ = writeln!(
        h,
        "<p>{} of {} identification poses flagged: RMS standardised residual above {} robust σ \
         (robust σ = {:.3} × the declared σ, from the median per-pose residual); loss {}{}. \
         All flagged poses are in outliers.csv.</p>",
        o.identification.len(),
        o.identification_poses,
        o.threshold,
        o.scale,
        escape(&o.loss_text()),
        if o.excluded {
            "; the flagged poses were excluded and the parameters identified again"
        } else {
            ""
        }
    );
    let rows: Vec<Vec<String>> = [
        ("identification", &o.identification),
        ("held-out", &o.holdout),
    ]
    .iter()
    .flat_map(|(set, flags)| {
        flags.iter().take(200).map(move |f| {
            vec![
                (*set).to_string(),
                f.place(),
                format!("{:.1}", f.standardised),
                format!("{:.3}", f.weight),
                format!("{:.1}", f.position * 1e6),
                f.orientation
                    .map(|v| format!("{:.1}", v * 1e6))
                    .unwrap_or_else(|| "–".into()),
            ]
        })
    })
    .collect();
    if !rows.is_empty() {
        table(
            h,
            &[
                "set",
                "where",
                "residual / robust σ",
                "weight",
                "position error µm",
                "orientation error µrad",
            ],
            &rows,
        );
    }
}

/// Per-pose errors and histograms (not for data streamed from a file).
fn per_pose<R: ErrorModel>(h: &mut String, c: &Calibration<R>) {
    let sets = sets_of(c);
    if c.training.after.residuals.is_empty() {
        h.push_str("<p class=\"note\">The data was streamed from its file: no per-pose charts (the statistics above cover every pose).</p>\n");
    } else {
        h.push_str("<h2>Per-pose errors</h2>\n");
        for (name, cmp) in &sets {
            let [(pb, pa), (ob, oa)] = per_pose_values(cmp);
            h.push_str(&plots::per_pose(
                &format!("{name}: position error per pose, before (red) and after (blue)"),
                "µm",
                &pb,
                &pa,
            ));
            if !ob.is_empty() && !oa.is_empty() {
                h.push_str(&plots::per_pose(
                    &format!("{name}: orientation error per pose, before (red) and after (blue)"),
                    "µrad",
                    &ob,
                    &oa,
                ));
            }
        }
        h.push_str("<h2>Error histograms</h2>\n");
        let (hname, hcmp) = sets.last().expect("the identification set is always there");
        let [(pb, pa), (ob, oa)] = per_pose_values(hcmp);
        h.push_str(&plots::histograms(
            &format!("{hname}, position"),
            "µm",
            &pb,
            &pa,
        ));
        if !ob.is_empty() && !oa.is_empty() {
            h.push_str(&plots::histograms(
                &format!("{hname}, orientation"),
                "µrad",
                &ob,
                &oa,
            ));
        }
    }
}

/// The estimates `ε*` with ±σ bars (and the truth, for a simulation).
fn parameter_charts<R: ErrorModel>(h: &mut String, c: &Calibration<R>, ctx: &ReportContext) {
    let id = &c.identification;
    h.push_str("<h2>Parameter estimates ε*</h2>\n");
    let params = id.parameters();
    let truth = truth_of(ctx, &params);
    for (rot, unit, scale) in [(false, "mm", 1e3), (true, "mrad", 1e3)] {
        let pts: Vec<ParameterPoint> = params
            .iter()
            .enumerate()
            .filter(|(_, p)| p.id.component.is_rotation() == rot)
            .map(|(i, p)| ParameterPoint {
                name: p.id.name(),
                value: p.value * scale,
                sigma: p.sigma * scale,
                truth: truth.map(|t| t[i] * scale),
            })
            .collect();
        if pts.is_empty() {
            continue;
        }
        let what = if rot { "rotations" } else { "translations" };
        let legend = if truth.is_some() {
            ", ground truth ×"
        } else {
            ""
        };
        h.push_str(&plots::parameters(
            &format!("{what}: estimate ± σ{legend} ({unit})"),
            unit,
            &pts,
        ));
        if truth.is_some() {
            let dev: Vec<ParameterPoint> = pts
                .iter()
                .map(|p| ParameterPoint {
                    name: p.name.clone(),
                    value: (p.value - p.truth.unwrap_or(0.0)) * 1e3,
                    sigma: p.sigma * 1e3,
                    truth: None,
                })
                .collect();
            let u = if rot { "µrad" } else { "µm" };
            h.push_str(&plots::parameters(
                &format!("{what}: estimate − truth ± σ ({u})"),
                u,
                &dev,
            ));
        }
    }
}

/// The run-time setup: the kind, what the data determined, the identified setup unknowns.
fn setup<R: ErrorModel>(h: &mut String, c: &Calibration<R>) {
    let id = &c.identification;
    if let Some(setup) = &c.setup {
        h.push_str("<h2>Measurement setup</h2>\n<pre>");
        h.push_str(&escape(&setup.summary()));
        h.push_str("</pre>\n<table><tr><th>setup unknown</th><th>estimate</th><th>σ</th></tr>\n");
        for u in &id.setup {
            h.push_str(&format!(
                "<tr><td>{}</td><td>{:.6e}</td><td>{:.2e}</td></tr>\n",
                escape(&u.name),
                u.value,
                u.sigma
            ));
        }
        h.push_str("</table>\n");
    }
}

/// Singular values, rank, condition number, observability indices, σ̂.
fn identifiability<R: ErrorModel>(h: &mut String, c: &Calibration<R>) {
    let id = &c.identification;
    let d = &id.diagnostics;
    h.push_str("<h2>Identifiability</h2>\n");
    h.push_str(&plots::singular_values(
        "singular values of the weighted, column-scaled stacked G",
        &d.singular_values,
    ));
    let o = &d.observability;
    table(
        h,
        &["diagnostic", "value", "meaning"],
        &[
            vec![
                "poses / rows / parameters".into(),
                format!("{} / {} / {}", d.poses, d.rows, d.names.len()),
                "measured configurations, equations, unknowns".into(),
            ],
            vec![
                "rank".into(),
                d.rank.to_string(),
                "numerical rank of the scaled G (full: every parameter identifiable)".into(),
            ],
            vec![
                "condition number".into(),
                format!("{:.4e}", d.condition_number),
                "σ_max/σ_min".into(),
            ],
            vec![
                "O1 (Borm–Menq)".into(),
                format!("{:.4e}", o.o1),
                "(σ_1⋯σ_m)^(1/m)/√N, larger is better".into(),
            ],
            vec![
                "O2".into(),
                format!("{:.4e}", o.o2),
                "condition number, smaller is better".into(),
            ],
            vec![
                "O3".into(),
                format!("{:.4e}", o.o3),
                "smallest singular value, larger is better".into(),
            ],
            vec![
                "O4 (noise amplification)".into(),
                format!("{:.4e}", o.o4),
                "σ_min²/σ_max, larger is better".into(),
            ],
            vec![
                "σ̂ (unit weight)".into(),
                format!("{:.4}", id.sigma0),
                "≈ 1 when the declared measurement σ are right".into(),
            ],
        ],
    );
}

/// The iteration history.
fn iterations<R: ErrorModel>(h: &mut String, c: &Calibration<R>) {
    h.push_str("<h2>Iterations</h2>\n");
    let rows: Vec<Vec<String>> = c
        .identification
        .history
        .iter()
        .map(|r| {
            vec![
                r.iteration.to_string(),
                format!("{:.6e}", r.cost),
                format!("{:.3}", r.rms_position * 1e6),
                r.rms_orientation
                    .map(|v| format!("{:.3}", v * 1e6))
                    .unwrap_or_else(|| "–".into()),
                format!("{:.3e}", r.step),
                format!("{:.1e}", r.damping),
                if r.robust { "yes" } else { "no" }.into(),
            ]
        })
        .collect();
    table(
        h,
        &[
            "iteration",
            "cost",
            "RMS position µm",
            "RMS orientation µrad",
            "max |step|/σ",
            "damping",
            "robust",
        ],
        &rows,
    );
}

/// Every parameter with its σ (and the truth).
fn parameter_table<R: ErrorModel>(h: &mut String, c: &Calibration<R>, ctx: &ReportContext) {
    let id = &c.identification;
    let params = id.parameters();
    let truth = truth_of(ctx, &params);
    h.push_str("<h2>Parameters</h2>\n");
    let mut head = vec!["parameter", "value", "σ", "unit"];
    if truth.is_some() {
        head.extend(["truth", "(value − truth)/σ"]);
    }
    let rows: Vec<Vec<String>> = params
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (unit, scale) = if p.id.component.is_rotation() {
                ("µrad", 1e6)
            } else {
                ("µm", 1e6)
            };
            let mut r = vec![
                p.id.name(),
                format!("{:+.3}", p.value * scale),
                format!("{:.3}", p.sigma * scale),
                unit.into(),
            ];
            if let Some(t) = truth {
                r.push(format!("{:+.3}", t[i] * scale));
                r.push(format!("{:+.2}", (p.value - t[i]) / p.sigma));
            }
            r
        })
        .collect();
    table(h, &head, &rows);
    let _ = writeln!(
        h,
        "<p class=\"note\">Written by ta40-calib {}. Errors are measured − model in the world \
         frame: Δp (position), δφ with R_measured = exp([δφ]×)·R_model (orientation).</p>",
        env!("CARGO_PKG_VERSION")
    );
    h.push_str("</body>\n</html>\n");
}

/// Writes [`render`]'s HTML to a new file (see [`Overwrite`]).
pub fn write_html<R: ErrorModel>(
    path: impl AsRef<Path>,
    c: &Calibration<R>,
    ctx: &ReportContext,
    overwrite: Overwrite,
) -> Result<(), Error> {
    let html = render(c, ctx);
    output::write_with(path.as_ref(), overwrite, |w| w.write_all(html.as_bytes()))
}
