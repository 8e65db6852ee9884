//! The plan's report: criterion values and predictions against as many random poses, as text
//! (printed) and as a small self-contained HTML page.

use super::{Criterion, Plan};
use std::fmt::Write as _;
use ta40_model::ErrorModel;

/// What the report says about how the plan was made.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportInfo {
    /// The measurement kind's name.
    pub kind: String,
    /// The criterion.
    pub criterion: Criterion,
    /// Where the candidates came from (`10000 random configurations (seed 1)`, a file name).
    pub source: String,
    /// Planning time (s).
    pub seconds: f64,
}

fn um(v: f64) -> String {
    format!("{:.2}", v * 1e6)
}

/// The rows of the summary table: `(what, planned, random)`.
fn table<R: ErrorModel>(p: &Plan<R>) -> Vec<(String, String, String)> {
    let (a, b) = (&p.values, &p.random_values);
    let (pa, pb) = (&p.prediction, &p.random_prediction);
    let mut t = vec![
        (
            "log det M (D, O1)".into(),
            format!("{:.3}", a.log_det),
            format!("{:.3}", b.log_det),
        ),
        (
            "λ_min(M) (E, O3²)".into(),
            format!("{:.4e}", a.lambda_min),
            format!("{:.4e}", b.lambda_min),
        ),
        (
            "O4 = σ_min²/σ_max".into(),
            format!("{:.4e}", a.o4),
            format!("{:.4e}", b.o4),
        ),
    ];
    if let (Some(x), Some(y)) = (a.test_pose, b.test_pose) {
        t.push(("test-pose RMS position error (µm)".into(), um(x), um(y)));
    }
    t.push((
        format!(
            "predicted model error over {} random poses (µm RMS)",
            super::PREDICTION_POSES
        ),
        um(pa.random_rms),
        um(pb.random_rms),
    ));
    if let (Some(x), Some(y)) = (pa.working_rms, pb.working_rms) {
        t.push((
            "predicted model error over the working poses (µm RMS)".into(),
            um(x),
            um(y),
        ));
    }
    t.push((
        "predicted held-out RMS ‖Δp‖ (µm)".into(),
        um(pa.holdout_position),
        um(pb.holdout_position),
    ));
    if let (Some(x), Some(y)) = (pa.holdout_orientation, pb.holdout_orientation) {
        t.push(("predicted held-out RMS ‖δφ‖ (µrad)".into(), um(x), um(y)));
    }
    t
}

fn sigma_rows<R: ErrorModel>(p: &Plan<R>) -> Vec<(String, String, String, &'static str)> {
    p.names
        .iter()
        .zip(&p.rotational)
        .zip(p.prediction.sigma.iter().zip(&p.random_prediction.sigma))
        .map(|((n, &rot), (a, b))| (n.clone(), um(*a), um(*b), if rot { "µrad" } else { "µm" }))
        .collect()
}

fn heading<R: ErrorModel>(p: &Plan<R>, info: &ReportInfo) -> String {
    format!(
        "{}: {} {} poses planned (criterion {}) from {} — {} feasible of {} — in {:.2} s",
        R::NAME,
        p.configurations.len(),
        info.kind,
        info.criterion.name(),
        info.source,
        p.candidates.1,
        p.candidates.0,
        info.seconds
    )
}

fn search_line<R: ErrorModel>(p: &Plan<R>) -> String {
    let s = &p.search;
    let starts: Vec<String> = s.start_log_dets.iter().map(|v| format!("{v:.3}")).collect();
    format!(
        "D-optimal search: greedy log det {:.3}; after exchanges, per start (0 = greedy): [{}]; best start {} ({} exchanges){}",
        s.greedy_log_det,
        starts.join(", "),
        s.start,
        s.exchanges,
        if p.refinements > 0 { format!("; {} further exchanges for the criterion", p.refinements) } else { String::new() }
    )
}

/// The text summary (printed by `ta40-calib plan`).
pub fn text<R: ErrorModel>(p: &Plan<R>, info: &ReportInfo) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "{}", heading(p, info));
    let n = p.configurations.len();
    let _ = writeln!(
        s,
        "{:<56} {:>14} {:>14}",
        "",
        "planned",
        format!("{n} random")
    );
    for (what, a, b) in table(p) {
        let _ = writeln!(s, "{what:<56} {a:>14} {b:>14}");
    }
    let _ = writeln!(s, "{}", search_line(p));
    for (rot, unit) in [(false, "µm"), (true, "µrad")] {
        let worst = p
            .names
            .iter()
            .zip(&p.prediction.sigma)
            .zip(&p.rotational)
            .filter(|(_, &r)| r == rot)
            .max_by(|a, b| a.0 .1.total_cmp(b.0 .1));
        if let Some(((name, sigma), _)) = worst {
            let _ = writeln!(
                s,
                "largest predicted σ of a {}: {name} {} {unit}",
                if rot { "rotation" } else { "translation" },
                um(*sigma)
            );
        }
    }
    s
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The HTML report page: the summary table, the search, and the predicted σ of every parameter.
pub fn html<R: ErrorModel>(p: &Plan<R>, info: &ReportInfo) -> String {
    let mut h = String::new();
    let n = p.configurations.len();
    let _ = write!(
        h,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>{} measurement plan</title>\
         <style>body{{font-family:sans-serif;margin:2em}}table{{border-collapse:collapse}}\
         td,th{{border:1px solid #ccc;padding:3px 8px;text-align:right}}td:first-child{{text-align:left}}</style>\
         </head><body><h1>{} measurement plan</h1><p>{}</p>",
        esc(R::NAME),
        esc(R::NAME),
        esc(&heading(p, info))
    );
    let _ = write!(h, "<h2>Criteria and predictions</h2><table><tr><th></th><th>planned</th><th>{n} random</th></tr>");
    for (what, a, b) in table(p) {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{a}</td><td>{b}</td></tr>",
            esc(&what)
        );
    }
    let _ = write!(
        h,
        "</table><p>Predictions from the covariance (GᵀWG)⁻¹ of the planned rows, weighted by the \
         tracker noise model (σ = MPE/2); model error = calibrated model against the true arm, \
         noise free. {}</p>",
        esc(&search_line(p))
    );
    let _ = write!(h, "<h2>Predicted σ per parameter</h2><table><tr><th>parameter</th><th>planned</th><th>{n} random</th><th>unit</th></tr>");
    for (name, a, b, u) in sigma_rows(p) {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{a}</td><td>{b}</td><td>{u}</td></tr>",
            esc(&name)
        );
    }
    let _ = write!(
        h,
        "</table><h2>Planned configurations (rad / m)</h2><table><tr><th>#</th>"
    );
    for k in 1..=R::DOF {
        let _ = write!(h, "<th>q{k}</th>");
    }
    h.push_str("</tr>");
    for (i, q) in p.configurations.iter().enumerate() {
        let _ = write!(h, "<tr><td>{}</td>", i + 1);
        for v in q.as_ref() {
            let _ = write!(h, "<td>{v:.6}</td>");
        }
        h.push_str("</tr>");
    }
    h.push_str("</table></body></html>\n");
    h
}
