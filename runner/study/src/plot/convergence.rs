//! Convergence figure like the paper's Figs. 3, 4, 9 and 11: fractional error (%) against run
//! number, one line per strategy, on a log axis so runs near the noise floor stay visible.

use std::path::Path;

use plotters::prelude::*;

use super::{PALETTE, legend, plot_error};
use crate::error::{Error, Result};

/// One strategy's curve: errors in percent for runs 0, 1, 2, ...
pub struct ConvergenceSeries<'a> {
    pub label: &'a str,
    pub error_percent: &'a [f64],
}

pub fn write_svg(path: &Path, title: &str, series: &[ConvergenceSeries]) -> Result<()> {
    let finite = series.iter().flat_map(|s| s.error_percent.iter().copied()).filter(|v| v.is_finite() && *v > 0.0);
    let (lo, hi) = finite.fold((f64::MAX, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    if hi <= 0.0 {
        return Err(Error::invalid("convergence plot: no positive, finite error to plot"));
    }
    let runs = series.iter().map(|s| s.error_percent.len()).max().unwrap_or(1).max(2) - 1;
    let root = SVGBackend::new(path, (800, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..runs as f64, (lo / 2.0..hi * 2.0).log_scale())
        .map_err(|e| plot_error(path, e))?;
    chart
        .configure_mesh()
        .x_desc("run")
        .y_desc("error |y_D - y| / |y_D| [%]")
        .x_labels(runs + 1)
        // Runs are counted: 0, 1, 2, never 0.0 or 1.5.
        .x_label_formatter(&|x| {
            if (x - x.round()).abs() < 1e-6 { format!("{}", x.round() as i64) } else { String::new() }
        })
        .draw()
        .map_err(|e| plot_error(path, e))?;
    for (i, s) in series.iter().enumerate() {
        let color = PALETTE[i % PALETTE.len()];
        let points: Vec<(f64, f64)> = s
            .error_percent
            .iter()
            .enumerate()
            .filter(|(_, e)| e.is_finite() && **e > 0.0)
            .map(|(r, e)| (r as f64, *e))
            .collect();
        chart
            .draw_series(LineSeries::new(points.clone(), color.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?
            .label(s.label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
        chart
            .draw_series(points.into_iter().map(|p| Circle::new(p, 3, color.filled())))
            .map_err(|e| plot_error(path, e))?;
    }
    // Lower left stays clear: every iteration starts at 100% at run 0.
    legend(path, &mut chart, SeriesLabelPosition::LowerLeft)?;
    root.present().map_err(|e| plot_error(path, e))
}
