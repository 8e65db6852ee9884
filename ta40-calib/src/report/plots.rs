//! The report's charts as inline SVG (plotters, SVG backend only).
//!
//! Every function returns the `<svg>` element as text; a chart that cannot be drawn (it never
//! happens with finite data) becomes a short note instead, so a report is always written.

use plotters::coord::Shift;
use plotters::prelude::*;

pub(super) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
pub(super) type PlotResult = Result<(), Box<dyn std::error::Error>>;

const FONT: &str = "sans-serif";
/// Before calibration.
const BEFORE: RGBColor = RGBColor(214, 39, 40);
/// After calibration.
const AFTER: RGBColor = RGBColor(31, 119, 180);
/// Ground truth.
const TRUTH: RGBColor = RGBColor(44, 160, 44);

/// An axis label: at most three decimals, trailing zeros dropped; scientific notation for very
/// small or very large values.
pub(super) fn tick(v: &f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        return format!("{v:.1e}");
    }
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" {
        "0".into()
    } else {
        s.into()
    }
}

/// Renders `draw` into an SVG string of `size` pixels.
pub(super) fn svg(size: (u32, u32), draw: impl FnOnce(&Area<'_>) -> PlotResult) -> String {
    let mut text = String::new();
    let result = {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(|e| Box::new(e) as Box<dyn std::error::Error>)
            .and_then(|_| draw(&root))
            .and_then(|_| root.present().map_err(|e| Box::new(e) as _))
    };
    match result {
        Ok(()) => text,
        Err(e) => format!(
            "<p class=\"note\">(chart not drawn: {})</p>",
            super::escape(&e.to_string())
        ),
    }
}

/// A positive log-axis range covering `values` (zeros and non-finite values ignored).
fn log_range(values: impl IntoIterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, 0.0f64);
    for v in values {
        if v.is_finite() && v > 0.0 {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if hi <= 0.0 {
        return (0.1, 10.0);
    }
    let lo = if lo < hi { lo } else { hi / 10.0 };
    (lo / 2.0, hi * 2.0)
}

/// At most this many poses per series are drawn in a per-pose chart (every k-th pose beyond).
pub const MAX_POSES_DRAWN: usize = 2000;

/// Per-pose error before (red) and after (blue) calibration, log scale (values already in
/// `unit`). The caption says which colour is which. Large sets are thinned to
/// [`MAX_POSES_DRAWN`] evenly spaced poses (the caption says so).
pub fn per_pose(title: &str, unit: &str, before: &[f64], after: &[f64]) -> String {
    let n = before.len().max(after.len()).max(1);
    let stride = n.div_ceil(MAX_POSES_DRAWN);
    let title = if stride > 1 {
        format!("{title} (one pose in {stride} drawn)")
    } else {
        title.to_string()
    };
    let (lo, hi) = log_range(before.iter().chain(after).copied());
    svg((860, 320), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(&title, (FONT, 17))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(-0.5f64..n as f64 - 0.5, (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("pose")
            .y_desc(unit)
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&tick)
            .draw()?;
        for (values, color) in [(before, BEFORE), (after, AFTER)] {
            chart.draw_series(
                values
                    .iter()
                    .enumerate()
                    .step_by(stride)
                    .filter(|(_, v)| v.is_finite() && **v > 0.0)
                    .map(|(i, &v)| Circle::new((i as f64, v), 2, color.filled())),
            )?;
        }
        Ok(())
    })
}

/// One histogram panel: counts of `values` in `bins` equal bins from 0 to their maximum.
fn histogram_panel(
    area: &Area<'_>,
    title: &str,
    unit: &str,
    values: &[f64],
    color: RGBColor,
) -> PlotResult {
    let bins = 20usize;
    let max = values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(0.0f64, f64::max);
    let width = if max > 0.0 { max / bins as f64 } else { 1.0 };
    let mut counts = vec![0usize; bins];
    for &v in values.iter().filter(|v| v.is_finite()) {
        counts[((v / width) as usize).min(bins - 1)] += 1;
    }
    let top = counts.iter().copied().max().unwrap_or(0).max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FONT, 15))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(44)
        .build_cartesian_2d(0f64..width * bins as f64, 0usize..top + top / 10 + 1)?;
    chart
        .configure_mesh()
        .x_desc(unit)
        .y_desc("poses")
        .x_labels(6)
        .x_label_formatter(&tick)
        .draw()?;
    chart.draw_series(counts.iter().enumerate().map(|(i, &c)| {
        let x0 = i as f64 * width;
        Rectangle::new([(x0, 0), (x0 + width, c)], color.mix(0.8).filled())
    }))?;
    Ok(())
}

/// Histograms of the errors before and after calibration, side by side (each its own scale).
pub fn histograms(title: &str, unit: &str, before: &[f64], after: &[f64]) -> String {
    svg((860, 300), |root| {
        let (l, r) = root.split_horizontally(430);
        histogram_panel(&l, &format!("{title}: before"), unit, before, BEFORE)?;
        histogram_panel(&r, &format!("{title}: after"), unit, after, AFTER)?;
        Ok(())
    })
}

/// One point of a parameter chart: name, value, σ (already in the chart's unit) and an optional
/// reference value (the ground truth).
pub struct ParameterPoint {
    pub name: String,
    pub value: f64,
    pub sigma: f64,
    pub truth: Option<f64>,
}

/// Values (blue dots) with ±σ error bars per parameter (categorical x axis), with the truth as
/// green crosses. The caption says which is which.
pub fn parameters(title: &str, unit: &str, points: &[ParameterPoint]) -> String {
    let m = points.len().max(1);
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for p in points {
        for v in [p.value - p.sigma, p.value + p.sigma]
            .into_iter()
            .chain(p.truth)
            .filter(|v| v.is_finite())
        {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    let pad = ((hi - lo) * 0.08).max(1e-12);
    let (lo, hi) = (lo - pad, hi + pad);
    let width = (120 + 40 * m as u32).clamp(600, 1250);
    svg((width, 330), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 17))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(64)
            .build_cartesian_2d((0..m).into_segmented(), lo..hi)?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(m)
            .y_desc(unit)
            .x_label_style((FONT, 11))
            .x_label_formatter(&|v| match v {
                SegmentValue::CenterOf(i) | SegmentValue::Exact(i) => {
                    points.get(*i).map(|p| p.name.clone()).unwrap_or_default()
                }
                SegmentValue::Last => String::new(),
            })
            .y_label_formatter(&tick)
            .draw()?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(SegmentValue::Exact(0), 0.0), (SegmentValue::Last, 0.0)],
            BLACK.mix(0.4),
        )))?;
        chart.draw_series(points.iter().enumerate().map(|(i, p)| {
            ErrorBar::new_vertical(
                SegmentValue::CenterOf(i),
                p.value - p.sigma,
                p.value,
                p.value + p.sigma,
                AFTER.filled(),
                8,
            )
        }))?;
        chart.draw_series(points.iter().enumerate().filter_map(|(i, p)| {
            p.truth
                .map(|t| Cross::new((SegmentValue::CenterOf(i), t), 5, TRUTH.stroke_width(2)))
        }))?;
        Ok(())
    })
}

/// Singular values, descending, log scale.
pub fn singular_values(title: &str, values: &[f64]) -> String {
    let m = values.len().max(1);
    let (lo, hi) = log_range(values.iter().copied());
    svg((860, 300), |root| {
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 17))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(64)
            .build_cartesian_2d(0.5f64..m as f64 + 0.5, (lo..hi).log_scale())?;
        chart
            .configure_mesh()
            .x_desc("index i")
            .y_desc("σ_i (scaled G)")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&tick)
            .draw()?;
        let pts: Vec<(f64, f64)> = values
            .iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite() && **v > 0.0)
            .map(|(i, &v)| (i as f64 + 1.0, v))
            .collect();
        chart.draw_series(LineSeries::new(pts.iter().copied(), AFTER.mix(0.6)))?;
        chart.draw_series(pts.iter().map(|&p| Circle::new(p, 3, AFTER.filled())))?;
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charts_are_svg_even_for_degenerate_data() {
        for s in [
            per_pose("t", "µm", &[], &[]),
            per_pose("t", "µm", &[1.0, 0.0, f64::NAN], &[0.5]),
            histograms("t", "µm", &[], &[0.0, 0.0]),
            singular_values("s", &[3.0]),
            parameters("p", "mm", &[]),
            parameters(
                "p",
                "mm",
                &[ParameterPoint {
                    name: "εx0".into(),
                    value: 1.0,
                    sigma: 0.1,
                    truth: Some(1.05),
                }],
            ),
        ] {
            assert!(s.starts_with("<svg"), "{s}");
            assert!(s.trim_end().ends_with("</svg>"));
        }
    }

    #[test]
    fn large_sets_are_thinned() {
        let v: Vec<f64> = (0..10 * MAX_POSES_DRAWN).map(|i| 1.0 + i as f64).collect();
        let s = per_pose("t", "µm", &v, &v);
        assert!(s.contains("one pose in 10 drawn"));
        assert!(s.matches("<circle").count() <= 2 * MAX_POSES_DRAWN);
    }
}
