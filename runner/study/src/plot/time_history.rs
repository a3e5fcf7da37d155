//! Time histories like the paper's Figs. 1 and 12: target against achieved response, and the
//! drive, over a chosen window, in two stacked panels. A window of more samples than pixel
//! columns draws each column's minimum and maximum ([`super::thin::min_max`]: peaks stay), and
//! the legend says so.

use std::path::Path;

use plotters::prelude::*;

use super::thin::{TIME_COLUMNS, label, min_max};
use super::{PALETTE, finite_range, plot_error};
use crate::error::{Error, Result};

pub struct Trace<'a> {
    pub label: &'a str,
    pub data: &'a [f64],
    pub dashed: bool,
}

/// `responses` go in the upper panel, `drives` in the lower one; samples at `fs`, drawn over
/// `[t0, t1)` seconds.
pub fn write_svg(
    path: &Path,
    title: &str,
    fs: f64,
    window: (f64, f64),
    responses: &[Trace],
    drives: &[Trace],
) -> Result<()> {
    let (t0, t1) = window;
    if !(fs > 0.0 && t1 > t0 && t0 >= 0.0) {
        return Err(Error::invalid(format!("time-history plot: bad window {t0}..{t1} s at {fs} Hz")));
    }
    let i0 = (t0 * fs).floor() as usize;
    let root = SVGBackend::new(path, (900, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let panels: Vec<(&str, &[Trace])> =
        [("response", responses), ("drive", drives)].into_iter().filter(|(_, t)| !t.is_empty()).collect();
    if panels.is_empty() {
        return Err(Error::invalid("time-history plot: nothing to draw"));
    }
    let areas =
        root.titled(title, ("sans-serif", 20)).map_err(|e| plot_error(path, e))?.split_evenly((panels.len(), 1));
    for ((name, traces), area) in panels.iter().zip(&areas) {
        let i1 = traces.iter().map(|t| t.data.len()).max().unwrap_or(0).min((t1 * fs).ceil() as usize);
        if i1 <= i0 {
            return Err(Error::invalid(format!(
                "time-history plot: the window starts after the end of the {name} records"
            )));
        }
        let (y0, y1) = finite_range(
            traces.iter().flat_map(|t| t.data[i0.min(t.data.len())..i1.min(t.data.len())].iter().copied()),
        )
        .ok_or_else(|| Error::invalid(format!("time-history plot: no finite {name} sample in the window")))?;
        let mut chart = ChartBuilder::on(area)
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(i0 as f64 / fs..i1 as f64 / fs, y0..y1)
            .map_err(|e| plot_error(path, e))?;
        chart.configure_mesh().x_desc("time [s]").y_desc(*name).draw().map_err(|e| plot_error(path, e))?;
        for (k, t) in traces.iter().enumerate() {
            let color = PALETTE[k % PALETTE.len()];
            let style = if t.dashed { color.stroke_width(1) } else { color.stroke_width(2) };
            let keep = min_max(t.data, i0..i1, TIME_COLUMNS);
            let total = i1.min(t.data.len()).saturating_sub(i0);
            let pts: Vec<(f64, f64)> = keep.iter().map(|&i| (i as f64 / fs, t.data[i])).collect();
            let name = label(t.label, keep.len(), total, "samples");
            let series = if t.dashed {
                // Dashes: draw every other short segment.
                let segs: Vec<PathElement<(f64, f64)>> =
                    pts.windows(2).step_by(2).map(|w| PathElement::new(vec![w[0], w[1]], style)).collect();
                chart.draw_series(segs).map_err(|e| plot_error(path, e))?
            } else {
                chart.draw_series(LineSeries::new(pts, style)).map_err(|e| plot_error(path, e))?
            };
            series.label(name).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(|e| plot_error(path, e))?;
    }
    root.present().map_err(|e| plot_error(path, e))
}
