//! The FRF figure of a rig of any channel count (paper Figs. 2 and 5 on one channel): per
//! (output, input) entry a log-log |H_ij| panel over its unwrapped phase, with the raw H1, its
//! rational fit and a reference (the bundled Duffing's analytic FRF) when given; a strip below
//! with the multiple coherence per output and, with several entries, the condition number per
//! bin, the bins the pseudo-inverse regularised or warned about marked. A long record's bins are
//! thinned to log-spaced ones for the lines ([`super::thin::log_spaced`]; the legend says how
//! many are drawn); every marked bin is drawn.

use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;
use plotters::prelude::*;

use super::thin::{FRF_BINS, label, log_spaced};
use super::{PALETTE, legend, plot_error, ratio_unit};
use crate::error::{Error, Result};
use runner_core::frf::{FrfMatrix, RationalMatrix};

/// Legend names of the series, as they appear in the SVG.
pub const RAW_LABEL: &str = "raw H1";
pub const FIT_LABEL: &str = "rational fit";
pub const REFERENCE_LABEL: &str = "analytic H_lin";
pub const MARKED_LABEL: &str = "pseudo-inverse regularised / warned";

const PANEL_W: u32 = 440;
const PANEL_H: u32 = 420;
/// The magnitude's share of an entry's panel; the phase gets the rest.
const MAGNITUDE_SHARE: f64 = 0.62;
const STRIP_H: u32 = 320;
const FIT_POINTS: usize = 300;

/// A channel as the axis labels name it.
pub struct ChannelLabel<'a> {
    pub name: &'a str,
    pub unit: Option<&'a str>,
}

/// What the figure shows besides the measured matrix.
pub struct FrfPlot<'a> {
    pub title: &'a str,
    pub inputs: &'a [ChannelLabel<'a>],
    pub outputs: &'a [ChannelLabel<'a>],
    pub fit: Option<&'a RationalMatrix>,
    /// A known FRF matrix to compare with, e.g. the bundled Duffing's sampled analytic FRF.
    pub reference: Option<&'a dyn Fn(f64) -> DMatrix<Complex64>>,
    /// Bins (of the FRF's frame length) the pseudo-inverse regularised or warned about.
    pub marked_bins: &'a [usize],
}

/// Log-axis ticks: 1-2-5 per decade over up to three decades, powers of ten (at most about
/// six) over more, and for a range too narrow for two of those three values spaced evenly in
/// log, rounded to two significant digits.
fn log_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let decades = (range.end / range.start).log10();
    let ticks = if decades > 3.0 {
        let step = (decades / 6.0).ceil() as i32;
        let (first, last) = (range.start.log10().ceil() as i32, range.end.log10().floor() as i32);
        (first..=last).filter(|e| e.rem_euclid(step) == 0).map(|e| 10f64.powi(e)).collect()
    } else {
        decade_ticks(range)
    };
    if ticks.len() >= 2 {
        return ticks;
    }
    (1..=3)
        .map(|k| {
            let v = range.start * (range.end / range.start).powf(k as f64 / 4.0);
            let scale = 10f64.powi(v.log10().floor() as i32 - 1);
            (v / scale).round() * scale
        })
        .collect()
}

/// A tick label of 3 significant digits: plain from 0.01 to 10⁴, else in e-notation.
fn compact(v: f64) -> String {
    if v != 0.0 && !(1e-2..1e4).contains(&v.abs()) {
        return format!("{v:.2e}");
    }
    let decimals = (2 - v.abs().log10().floor() as i32).max(0) as usize;
    let text = format!("{v:.decimals$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_owned() } else { text }
}

/// Positive range of the values with a margin, a fallback decade when there is none.
fn log_range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) =
        values.filter(|v| v.is_finite() && *v > 0.0).fold((f64::MAX, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if hi <= 0.0 { 0.1..1.0 } else { lo / 1.5..hi * 1.5 }
}

/// One series of an entry's panel: (frequency, H_ij) points, thinned for drawing when raw.
struct Series {
    label: String,
    color: RGBColor,
    dashed: bool,
    points: Vec<(f64, Complex64)>,
}

pub fn write_svg(path: &Path, frf: &FrfMatrix, p: &FrfPlot) -> Result<()> {
    let (n_out, n_in) = (frf.n_outputs(), frf.n_inputs());
    if p.inputs.len() != n_in || p.outputs.len() != n_out {
        return Err(Error::invalid(format!(
            "FRF plot: {n_out} × {n_in} matrix but {} output and {} input labels",
            p.outputs.len(),
            p.inputs.len()
        )));
    }
    let bins: Vec<usize> = frf.band_bins().filter(|&l| frf.h1_at(l).is_some()).collect();
    let (Some(&first), Some(&last)) = (bins.first(), bins.last()) else {
        return Err(Error::invalid("FRF plot: no excited bin with an invertible Sxx"));
    };
    let h1: Vec<_> = bins.iter().map(|&l| frf.h1_at(l).expect("filtered above")).collect();
    let keep = log_spaced(&bins.iter().map(|&l| frf.frequency(l)).collect::<Vec<_>>(), FRF_BINS);
    let raw_label = label(RAW_LABEL, keep.len(), bins.len(), "bins");
    let f_range = frf.frequency(first)..frf.frequency(last).max(frf.frequency(first) * 1.01);
    let grid: Vec<f64> = (0..FIT_POINTS)
        .map(|i| f_range.start * (f_range.end / f_range.start).powf(i as f64 / (FIT_POINTS - 1) as f64))
        .collect();
    let curve = |h: &dyn Fn(f64) -> DMatrix<Complex64>| grid.iter().map(|&f| h(f)).collect::<Vec<_>>();
    let fitted = p.fit.map(|m| curve(&|f| m.eval(f)));
    let reference = p.reference.map(curve);
    let x_axis = || f_range.clone().log_scale().with_key_points(decade_ticks(&f_range));

    let width = PANEL_W * n_in.max(2) as u32;
    let root = SVGBackend::new(path, (width, PANEL_H * n_out as u32 + STRIP_H + 40)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let root = root.titled(p.title, ("sans-serif", 20)).map_err(|e| plot_error(path, e))?;
    let (matrix_area, strip) = root.split_vertically(PANEL_H * n_out as u32);
    let panels = matrix_area.split_evenly((n_out, n_in));
    for (k, area) in panels.iter().enumerate() {
        let (o, i) = (k / n_in, k % n_in);
        let entry = |label: &str, color, dashed, h: &[DMatrix<Complex64>]| Series {
            label: label.to_owned(),
            color,
            dashed,
            points: grid.iter().zip(h).map(|(&f, h)| (f, h[(o, i)])).collect(),
        };
        let raw: Vec<(f64, Complex64)> = keep.iter().map(|&k| (frf.frequency(bins[k]), h1[k][(o, i)])).collect();
        let mut series = vec![Series { label: raw_label.clone(), color: BLUE, dashed: false, points: raw }];
        series.extend(fitted.as_deref().map(|h| entry(FIT_LABEL, RED, true, h)));
        series.extend(reference.as_deref().map(|h| entry(REFERENCE_LABEL, BLACK, true, h)));
        let (out, input) = (&p.outputs[o], &p.inputs[i]);
        let caption = format!("{} / {}", out.name, input.name);
        let (magnitude_area, phase_area) = area.split_vertically((PANEL_H as f64 * MAGNITUDE_SHARE) as u32);
        magnitude_panel(path, &magnitude_area, &caption, x_axis(), &series, ratio_unit(out.unit, input.unit), k == 0)?;
        phase_panel(path, &phase_area, x_axis(), &series)?;
    }

    let several = n_out * n_in > 1;
    let (left, right) = if several { strip.split_horizontally(width / 2) } else { (strip.clone(), strip) };
    let coherence_caption = if n_in > 1 { "multiple coherence per output" } else { "coherence per output" };
    let mut chart = ChartBuilder::on(&left)
        .caption(coherence_caption, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(65)
        .build_cartesian_2d(x_axis(), 0.0..1.05)
        .map_err(|e| plot_error(path, e))?;
    chart.configure_mesh().x_desc("frequency [Hz]").y_desc("coherence γ²").draw().map_err(|e| plot_error(path, e))?;
    for (o, out) in p.outputs.iter().enumerate() {
        let points = keep.iter().map(|&k| (frf.frequency(bins[k]), frf.multiple_coherence(o, bins[k])));
        draw_line(&mut chart, points, PALETTE[o % PALETTE.len()], false, out.name).map_err(|e| plot_error(path, e))?;
    }
    legend(path, &mut chart, SeriesLabelPosition::LowerLeft)?;
    // One entry is its own σ_max and σ_min: the condition number is 1 everywhere.
    if several {
        condition_panel(path, frf, &right, x_axis(), &bins, &keep, p.marked_bins)?;
    }
    root.present().map_err(|e| plot_error(path, e))
}

/// The log frequency axis every panel shares.
type LogAxis = plotters::coord::combinators::WithKeyPoints<plotters::coord::combinators::LogCoord<f64>>;

/// |H_ij| of every series on log-log axes, with the legend in the first entry's panel.
fn magnitude_panel<DB: DrawingBackend>(
    path: &Path,
    area: &DrawingArea<DB, plotters::coord::Shift>,
    caption: &str,
    x_axis: LogAxis,
    series: &[Series],
    unit: String,
    with_legend: bool,
) -> Result<()> {
    let y_range = log_range(series.iter().flat_map(|s| s.points.iter().map(|p| p.1.norm())));
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(65)
        .build_cartesian_2d(x_axis, y_range.clone().log_scale().with_key_points(log_ticks(&y_range)))
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("frequency [Hz]")
        .y_desc(format!("|H|{unit}"))
        .y_label_formatter(&|v| compact(*v))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    for s in series {
        let points = s.points.iter().map(|p| (p.0, p.1.norm()));
        draw_line(&mut chart, points, s.color, s.dashed, &s.label).map_err(|e| plot_error(path, e))?;
    }
    if with_legend {
        legend(path, &mut chart, SeriesLabelPosition::LowerLeft)?;
    }
    Ok(())
}

/// The unwrapped phase of every series in degrees.
fn phase_panel<DB: DrawingBackend>(
    path: &Path,
    area: &DrawingArea<DB, plotters::coord::Shift>,
    x_axis: LogAxis,
    series: &[Series],
) -> Result<()> {
    let phases: Vec<Vec<(f64, f64)>> = series.iter().map(|s| unwrapped_phase_deg(&s.points)).collect();
    let (lo, hi) = phases
        .iter()
        .flatten()
        .map(|p| p.1)
        .filter(|v| v.is_finite())
        .fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let (lo, hi) = if lo <= hi { (lo - 10.0, hi + 10.0) } else { (-180.0, 180.0) };
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(65)
        .build_cartesian_2d(x_axis, lo..hi)
        .map_err(|e| plot_error(path, e))?;
    chart.configure_mesh().x_desc("frequency [Hz]").y_desc("phase [deg]").draw().map_err(|e| plot_error(path, e))?;
    for (s, points) in series.iter().zip(phases) {
        draw_line(&mut chart, points.into_iter(), s.color, s.dashed, &s.label).map_err(|e| plot_error(path, e))?;
    }
    Ok(())
}

/// σ_max/σ_min of H1 per bin, the marked bins as red dots.
fn condition_panel<DB: DrawingBackend>(
    path: &Path,
    frf: &FrfMatrix,
    area: &DrawingArea<DB, plotters::coord::Shift>,
    x_axis: LogAxis,
    bins: &[usize],
    keep: &[usize],
    marked_bins: &[usize],
) -> Result<()> {
    let condition: Vec<(f64, f64)> = bins.iter().map(|&l| (frf.frequency(l), frf.condition(l))).collect();
    // Headroom above the curve for the legend, so it never hides a marked bin.
    let c_range = log_range(condition.iter().map(|c| c.1));
    let c_range = c_range.start..c_range.end * 8.0;
    let mut chart = ChartBuilder::on(area)
        .caption("condition number σ_max/σ_min of H1", ("sans-serif", 15))
        .margin(8)
        .x_label_area_size(35)
        .y_label_area_size(65)
        .build_cartesian_2d(x_axis, c_range.clone().log_scale().with_key_points(log_ticks(&c_range)))
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("frequency [Hz]")
        .y_desc("condition")
        .y_label_formatter(&|v| compact(*v))
        .draw()
        .map_err(|e| plot_error(path, e))?;
    draw_line(&mut chart, keep.iter().map(|&k| condition[k]), BLACK, false, "condition")
        .map_err(|e| plot_error(path, e))?;
    let marked: Vec<(f64, f64)> = condition
        .iter()
        .zip(bins)
        .filter(|(c, l)| c.1.is_finite() && marked_bins.contains(l))
        .map(|(c, _)| *c)
        .collect();
    if !marked.is_empty() {
        chart
            .draw_series(marked.into_iter().map(|c| Circle::new(c, 4, RED.filled())))
            .map_err(|e| plot_error(path, e))?
            .label(MARKED_LABEL)
            .legend(|(x, y)| Circle::new((x + 10, y), 4, RED.filled()));
    }
    legend(path, &mut chart, SeriesLabelPosition::UpperLeft)?;
    Ok(())
}

/// 1-2-5 ticks per decade inside the range: log axes label a few readable values.
fn decade_ticks(range: &std::ops::Range<f64>) -> Vec<f64> {
    let first = range.start.log10().floor() as i32;
    let last = range.end.log10().ceil() as i32;
    (first..=last)
        .flat_map(|e| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(e)))
        .filter(|v| range.contains(v) || *v == range.end)
        .collect()
}

/// Draws a labelled line, dashed or solid; non-finite points are dropped.
fn draw_line<'a, DB: DrawingBackend + 'a, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_of_a_ratio_are_parenthesised() {
        assert_eq!(ratio_unit(Some("m"), Some("m")), " [m/m]");
        assert_eq!(ratio_unit(Some("m/s2"), Some("m")), " [(m/s2)/m]");
        assert_eq!(ratio_unit(None, None), "");
    }

    #[test]
    fn tick_labels_are_compact() {
        assert_eq!(compact(2.0), "2");
        assert_eq!(compact(0.05), "0.05");
        assert_eq!(compact(1.25), "1.25");
        assert_eq!(compact(0.001), "1.00e-3");
        assert_eq!(compact(1500.0), "1500");
    }

    #[test]
    fn narrow_log_ranges_still_get_ticks() {
        let t = log_ticks(&(1.02..1.3));
        assert_eq!(t.len(), 3);
        assert!(t.iter().all(|v| (1.02..1.3).contains(v)), "{t:?}");
        assert_eq!(log_ticks(&(0.5..30.0)), vec![0.5, 1.0, 2.0, 5.0, 10.0, 20.0]);
        let wide = log_ticks(&(3e-6..5.0));
        assert_eq!(wide.len(), 3, "{wide:?}");
        assert!(wide.iter().zip([1e-4, 1e-2, 1.0]).all(|(a, b)| (a / b - 1.0).abs() < 1e-12), "{wide:?}");
    }
}
