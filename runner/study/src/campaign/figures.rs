//! The campaign report's figures: convergence fraction against drive level with Wilson 95%
//! intervals (the paper's Figs. 3 and 4 as populations), the runs-to-tolerance distribution of
//! every group (the fraction that has reached the tolerance by each run), and the error per run
//! of a group as its median with the band between the quartiles.

use std::path::Path;

use plotters::prelude::*;

use super::stats::GroupStats;
use crate::error::{Error, Result};
use crate::plot::{PALETTE, legend, plot_error};

/// One line of the fraction figure: (drive rms, fraction, interval) points.
pub struct FractionSeries {
    pub label: String,
    pub points: Vec<(f64, f64, (f64, f64))>,
}

pub fn fraction_svg(path: &Path, title: &str, series: &[FractionSeries]) -> Result<()> {
    let levels = series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
    let (lo, hi) = levels.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    if lo > hi {
        return Err(Error::invalid("fraction figure: no points".to_owned()));
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.1 * lo.abs().max(0.1) };
    // Series at one level are drawn side by side so their intervals stay apart.
    let spread = if hi > lo { (hi - lo) * 0.012 } else { pad * 0.1 };
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(lo - pad..hi + pad, -0.02f64..1.02)
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("target drive rms")
        .y_desc("fraction converged (Wilson 95%)")
        .draw()
        .map_err(|e| plot_error(path, e))?;
    let mid = (series.len() as f64 - 1.0) / 2.0;
    for (i, s) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let dx = (i as f64 - mid) * spread;
        let points: Vec<(f64, f64)> = s.points.iter().map(|p| (p.0 + dx, p.1)).collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?
            .label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        // The interval as a vertical bar with caps (plotters' ErrorBar needs a feature we do
        // not build).
        let cap = spread * 0.6;
        chart
            .draw_series(s.points.iter().flat_map(|p| {
                let x = p.0 + dx;
                let (lo, hi) = p.2;
                [
                    PathElement::new(vec![(x, lo), (x, hi)], color.stroke_width(1)),
                    PathElement::new(vec![(x - cap, lo), (x + cap, lo)], color.stroke_width(1)),
                    PathElement::new(vec![(x - cap, hi), (x + cap, hi)], color.stroke_width(1)),
                ]
            }))
            .map_err(|e| plot_error(path, e))?;
        chart
            .draw_series(points.into_iter().map(|p| Circle::new(p, 3, color.filled())))
            .map_err(|e| plot_error(path, e))?;
    }
    legend(path, &mut chart, SeriesLabelPosition::MiddleRight)?;
    root.present().map_err(|e| plot_error(path, e))
}

/// The runs-to-tolerance distribution: per group, the fraction of its studies that reached the
/// tolerance by run r (a step line from run 1 to the last run), labelled with the group's size.
pub fn runs_to_tolerance_svg(path: &Path, groups: &[GroupStats]) -> Result<()> {
    let runs = groups.iter().map(|g| g.runs_to_tolerance.len()).max().unwrap_or(1).saturating_sub(1).max(1);
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption("Runs to tolerance: fraction of each group reached by run r", ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.5f64..runs as f64 + 0.5, -0.02f64..1.02)
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("run")
        .y_desc("fraction reached")
        .x_labels(runs)
        .x_label_formatter(&|x| {
            if (x - x.round()).abs() < 1e-6 { format!("{}", x.round() as i64) } else { String::new() }
        })
        .draw()
        .map_err(|e| plot_error(path, e))?;
    for (i, g) in groups.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let mut reached = 0;
        let mut steps = vec![(0.5, 0.0)];
        for run in 1..=runs {
            reached += g.runs_to_tolerance.get(run).copied().unwrap_or(0);
            let f = reached as f64 / g.studies.max(1) as f64;
            let last = steps.last().expect("started").1;
            steps.push((run as f64 - 0.5, last));
            steps.push((run as f64 - 0.5, f));
            steps.push((run as f64 + 0.5, f));
        }
        chart
            .draw_series(LineSeries::new(steps, color.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?
            .label(format!("{} (n = {})", g.key.label(), g.studies))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    }
    legend(path, &mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present().map_err(|e| plot_error(path, e))
}

/// The error per run of one group: median line, quartile band, log axis.
pub fn error_band_svg(path: &Path, group: &GroupStats) -> Result<()> {
    let bands = &group.error_bands;
    let positive = bands.iter().flat_map(|b| [b.0, b.1, b.2]).filter(|v| v.is_finite() && *v > 0.0);
    let (lo, hi) = positive.fold((f64::MAX, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if hi <= 0.0 {
        return Err(Error::invalid(format!("error band figure of {}: no positive error", group.key.label())));
    }
    let runs = bands.len().max(2) - 1;
    let root = SVGBackend::new(path, (800, 400)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let title = format!("{} ({} studies)", group.key.label(), group.studies);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..runs as f64, (lo / 2.0..hi * 2.0).log_scale())
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("run")
        .y_desc("error [%]")
        .x_labels(runs + 1)
        .x_label_formatter(&|x| {
            if (x - x.round()).abs() < 1e-6 { format!("{}", x.round() as i64) } else { String::new() }
        })
        .draw()
        .map_err(|e| plot_error(path, e))?;
    let color = PALETTE[0];
    let finite = |v: f64| v.is_finite() && v > 0.0;
    let upper: Vec<(f64, f64)> =
        bands.iter().enumerate().filter(|(_, b)| finite(b.0) && finite(b.2)).map(|(r, b)| (r as f64, b.2)).collect();
    let lower: Vec<(f64, f64)> = bands
        .iter()
        .enumerate()
        .filter(|(_, b)| finite(b.0) && finite(b.2))
        .map(|(r, b)| (r as f64, b.0))
        .rev()
        .collect();
    let band: Vec<(f64, f64)> = upper.into_iter().chain(lower).collect();
    chart
        .draw_series(std::iter::once(Polygon::new(band, color.mix(0.25).filled())))
        .map_err(|e| plot_error(path, e))?
        .label("first to third quartile")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], color.mix(0.25).filled()));
    let median: Vec<(f64, f64)> =
        bands.iter().enumerate().filter(|(_, b)| finite(b.1)).map(|(r, b)| (r as f64, b.1)).collect();
    chart
        .draw_series(LineSeries::new(median, color.stroke_width(2)))
        .map_err(|e| plot_error(path, e))?
        .label("median")
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    legend(path, &mut chart, SeriesLabelPosition::LowerLeft)?;
    root.present().map_err(|e| plot_error(path, e))
}
