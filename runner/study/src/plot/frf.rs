//! FRF plot in the style of the paper's Figs. 2 and 5: raw and smoothed |H| with the analytic
//! |H_lin| on log axes, with phase and coherence panels below. A long record's raw bins are
//! thinned to log-spaced ones ([`super::thin::log_spaced`]; the legend says how many are
//! drawn), the axes spanning every bin.

use std::path::Path;

use num_complex::Complex64;
use plotters::prelude::*;

use super::ratio_unit;
use super::thin::{FRF_BINS, label, log_spaced};
use crate::error::{Error, Result};
use runner_core::frf::{Frf, RationalModel};

/// Legend names of the series, as they appear in the SVG.
pub const RAW_LABEL: &str = "raw H1";
pub const SMOOTHED_LABEL: &str = "smoothed (rational fit)";
pub const ANALYTIC_LABEL: &str = "analytic |H_lin|";

const SMOOTH_POINTS: usize = 400;

/// Writes the plot over the FRF's excitation band (all bins above DC when it has none).
/// `analytic` is the reference FRF, e.g. [`runner_core::frf::sampled_mass_spring_damper`] for the
/// bundled Duffing rig.
/// `units` are the response's and the drive's, for the magnitude axis (`|H| [m/m]`).
pub fn write_svg(
    path: &Path,
    frf: &Frf,
    model: Option<&RationalModel>,
    analytic: Option<&dyn Fn(f64) -> Complex64>,
    units: (Option<&str>, Option<&str>),
) -> Result<()> {
    let plot_err = |e: &dyn std::fmt::Display| Error::io(path, std::io::Error::other(format!("SVG plot: {e}")));
    let bins = match frf.band {
        Some(b) => b.bins(frf.frame_len, frf.fs),
        None => 1..=frf.n_bins() - 1,
    };
    if bins.is_empty() {
        return Err(Error::invalid("FRF plot: the band holds no frequency bin"));
    }
    let (h1, coherence) = (frf.h1(), frf.coherence());
    let raw: Vec<(f64, Complex64)> = bins.clone().map(|l| (frf.frequency(l), h1[l])).collect();
    let f_range = raw[0].0..raw[raw.len() - 1].0;
    let grid: Vec<f64> = (0..SMOOTH_POINTS)
        .map(|i| f_range.start * (f_range.end / f_range.start).powf(i as f64 / (SMOOTH_POINTS - 1) as f64))
        .collect();
    let curve = |h: &dyn Fn(f64) -> Complex64| grid.iter().map(|&f| (f, h(f))).collect::<Vec<_>>();
    let smoothed = model.map(|m| curve(&|f| m.eval(f)));
    let reference = analytic.map(curve);
    let all: Vec<&[(f64, Complex64)]> =
        [Some(raw.as_slice()), smoothed.as_deref(), reference.as_deref()].into_iter().flatten().collect();

    let root = SVGBackend::new(path, (900, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_err(&e))?;
    let (top, bottom) = root.split_vertically(500);
    let (middle, lower) = bottom.split_vertically(250);

    // Magnitude, log-log.
    let magnitudes = all.iter().flat_map(|s| s.iter().map(|p| p.1.norm())).filter(|v| v.is_finite() && *v > 0.0);
    let (lo, hi) = magnitudes.fold((f64::MAX, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let mut chart = ChartBuilder::on(&top)
        .caption("FRF magnitude", ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(
            f_range.clone().log_scale().with_key_points(decade_ticks(&f_range)),
            (lo / 1.5..hi * 1.5).log_scale().with_key_points(decade_ticks(&(lo / 1.5..hi * 1.5))),
        )
        .map_err(|e| plot_err(&e))?;
    chart
        .configure_mesh()
        .x_desc("frequency [Hz]")
        .y_desc(format!("|H|{}", ratio_unit(units.0, units.1)))
        .draw()
        .map_err(|e| plot_err(&e))?;
    let frequencies: Vec<f64> = raw.iter().map(|p| p.0).collect();
    let keep = log_spaced(&frequencies, FRF_BINS);
    // The raw series drawn at the kept bins only; the fitted curves are already a 400-point grid.
    let drawn = |i: usize, n: usize| -> Vec<usize> { if i == 0 { keep.clone() } else { (0..n).collect() } };
    let mut styles = series_styles(smoothed.is_some(), reference.is_some());
    let raw_label = label(RAW_LABEL, keep.len(), raw.len(), "bins");
    styles[0].0 = &raw_label;
    for (i, (series, (label, color, dashed))) in all.iter().zip(&styles).enumerate() {
        let points = drawn(i, series.len()).into_iter().map(|k| (series[k].0, series[k].1.norm()));
        draw_line(&mut chart, points, *color, *dashed, label).map_err(|e| plot_err(&e))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_err(&e))?;

    // Phase, unwrapped, log frequency.
    let phases: Vec<Vec<(f64, f64)>> = all.iter().map(|s| unwrapped_phase_deg(s)).collect();
    let (plo, phi) = phases
        .iter()
        .flatten()
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let mut chart = ChartBuilder::on(&middle)
        .caption("FRF phase", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(
            f_range.clone().log_scale().with_key_points(decade_ticks(&f_range)),
            (plo - 10.0)..(phi + 10.0),
        )
        .map_err(|e| plot_err(&e))?;
    chart.configure_mesh().x_desc("frequency [Hz]").y_desc("phase [deg]").draw().map_err(|e| plot_err(&e))?;
    for (i, (series, (label, color, dashed))) in phases.iter().zip(&styles).enumerate() {
        let points = drawn(i, series.len()).into_iter().map(|k| series[k]);
        draw_line(&mut chart, points, *color, *dashed, label).map_err(|e| plot_err(&e))?;
    }

    // Coherence.
    let mut chart = ChartBuilder::on(&lower)
        .caption("coherence", ("sans-serif", 16))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(60)
        .build_cartesian_2d(f_range.clone().log_scale().with_key_points(decade_ticks(&f_range)), 0.0..1.05)
        .map_err(|e| plot_err(&e))?;
    chart.configure_mesh().x_desc("frequency [Hz]").y_desc("coherence γ²").draw().map_err(|e| plot_err(&e))?;
    let bins: Vec<usize> = bins.collect();
    draw_line(&mut chart, keep.iter().map(|&k| (frf.frequency(bins[k]), coherence[bins[k]])), BLUE, false, "coherence")
        .map_err(|e| plot_err(&e))?;

    root.present().map_err(|e| plot_err(&e))
}

/// 1-2-5 ticks per decade inside the range: log axes label a few readable values.
pub(super) fn decade_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    (first..=last)
        .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
        .filter(|v| range.contains(v) || *v == range.end)
        .collect()
}

/// (label, colour, dashed) for raw, then smoothed and analytic when present.
fn series_styles<'a>(smoothed: bool, analytic: bool) -> Vec<(&'a str, RGBColor, bool)> {
    let mut s = vec![(RAW_LABEL, BLUE, false)];
    if smoothed {
        s.push((SMOOTHED_LABEL, RED, true));
    }
    if analytic {
        s.push((ANALYTIC_LABEL, BLACK, true));
    }
    s
}

/// Draws a labelled line, dashed or solid; non-finite points are dropped.
pub(super) fn draw_line<'a, CT>(
    chart: &mut ChartContext<'a, SVGBackend<'a>, CT>,
    points: impl Iterator<Item = (f64, f64)>,
    color: RGBColor,
    dashed: bool,
    label: &str,
) -> Result<(), String>
where
    CT: CoordTranslate<From = (f64, f64)>,
{
    let points: Vec<(f64, f64)> = points.filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
    let style = color.stroke_width(if dashed { 2 } else { 1 });
    let anno = if dashed {
        chart.draw_series(DashedLineSeries::new(points, 8, 5, style))
    } else {
        chart.draw_series(LineSeries::new(points, style))
    }
    .map_err(|e| e.to_string())?;
    anno.label(label.to_string())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}

/// Phase in degrees, unwrapped along frequency so the curve has no ±360° jumps.
fn unwrapped_phase_deg(series: &[(f64, Complex64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(series.len());
    let mut offset = 0.0;
    let mut previous: Option<f64> = None;
    for &(f, h) in series {
        let wrapped = h.arg().to_degrees();
        if let Some(p) = previous {
            let jump = wrapped + offset - p;
            offset -= 360.0 * (jump / 360.0).round();
        }
        let phase = wrapped + offset;
        previous = Some(phase);
        out.push((f, phase));
    }
    out
}
