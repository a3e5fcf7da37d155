//! Plots written as SVG (plotters, no system font dependencies).

pub mod convergence;
pub mod frf;
pub mod scatter;
pub mod thin;
pub mod time_history;

use std::path::Path;

use plotters::chart::{ChartContext, SeriesLabelPosition};
use plotters::coord::CoordTranslate;
use plotters::prelude::{BLACK, Color, DrawingBackend, WHITE};

use crate::error::Error;

/// Line colours shared by all figures, so a strategy keeps its colour across figures.
pub const PALETTE: [plotters::style::RGBColor; 6] = [
    plotters::style::RGBColor(31, 119, 180),
    plotters::style::RGBColor(214, 39, 40),
    plotters::style::RGBColor(44, 160, 44),
    plotters::style::RGBColor(148, 103, 189),
    plotters::style::RGBColor(255, 127, 14),
    plotters::style::RGBColor(23, 190, 207),
];

/// A plotting failure as the runner's error, naming the file.
pub(crate) fn plot_error(path: &Path, e: impl std::fmt::Display) -> Error {
    Error::io(path, std::io::Error::other(format!("SVG plot: {e}")))
}

/// The legend of every series drawn on `chart`, boxed on a translucent white ground at `position`.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    path: &Path,
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), Error> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_error(path, e))
}

/// Range covering all finite values, widened when flat so an axis always has extent.
pub(crate) fn finite_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values.filter(|v| v.is_finite()).fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    if lo > hi {
        return None;
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { lo.abs().max(1.0) * 0.1 };
    Some((lo - pad, hi + pad))
}

/// `[out/in]` from the channel units, parenthesised where a unit is itself a ratio.
pub(crate) fn ratio_unit(out: Option<&str>, input: Option<&str>) -> String {
    let wrap = |u: &str| if u.contains('/') { format!("({u})") } else { u.to_owned() };
    match (out, input) {
        (Some(o), Some(i)) => format!(" [{}/{}]", wrap(o), wrap(i)),
        (Some(o), None) => format!(" [{o}]"),
        (None, Some(i)) => format!(" [1/{}]", wrap(i)),
        (None, None) => String::new(),
    }
}
