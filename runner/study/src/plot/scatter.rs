//! Nonlinearity scatter like the paper's Figs. 6, 7, 8 and 10: the residual x − C̃y against y,
//! with the fitted restoring curve. Full and reduced records are drawn in separate colours; a
//! long record's points are thinned ([`super::thin::strided`], the legend says how many are
//! drawn), its axes spanning every point.

use std::path::Path;

use plotters::prelude::*;

use super::thin::{SCATTER_POINTS, label, strided};
use super::{PALETTE, finite_range, plot_error};
use crate::error::{Error, Result};

/// A set of (y, x − C̃y) points.
pub struct ScatterSet<'a> {
    pub label: &'a str,
    pub y: &'a [f64],
    pub residual: &'a [f64],
}

/// `fitted` maps y to the fitted q(y); it is drawn over the span of the data. `axes` label the
/// response (horizontal) and the residual (vertical), with units where known.
pub fn write_svg(
    path: &Path,
    title: &str,
    sets: &[ScatterSet],
    fitted: Option<(&str, &dyn Fn(f64) -> f64)>,
    axes: (&str, &str),
) -> Result<()> {
    if sets.iter().all(|s| s.y.is_empty()) {
        return Err(Error::invalid("nonlinearity plot: no points"));
    }
    if let Some(s) = sets.iter().find(|s| s.y.len() != s.residual.len()) {
        return Err(Error::invalid(format!(
            "nonlinearity plot: set '{}' has {} y values and {} residuals",
            s.label,
            s.y.len(),
            s.residual.len()
        )));
    }
    let (x0, x1) = finite_range(sets.iter().flat_map(|s| s.y.iter().copied())).expect("non-empty");
    let curve: Option<Vec<(f64, f64)>> =
        fitted.map(|(_, q)| (0..=200).map(|i| x0 + (x1 - x0) * i as f64 / 200.0).map(|y| (y, q(y))).collect());
    let ys = sets.iter().flat_map(|s| s.residual.iter().copied()).chain(curve.iter().flatten().map(|p| p.1));
    let (y0, y1) = finite_range(ys).ok_or_else(|| Error::invalid("nonlinearity plot: no finite residual"))?;
    let root = SVGBackend::new(path, (800, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| plot_error(path, e))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| plot_error(path, e))?;
    chart.configure_mesh().x_desc(axes.0).y_desc(axes.1).draw().map_err(|e| plot_error(path, e))?;
    for (i, s) in sets.iter().enumerate() {
        let color = PALETTE[(i + 1) % PALETTE.len()];
        let keep = strided(s.y.len(), SCATTER_POINTS, &[s.y, s.residual]);
        chart
            .draw_series(
                keep.iter()
                    .map(|&k| (s.y[k], s.residual[k]))
                    .filter(|(a, b)| a.is_finite() && b.is_finite())
                    .map(|p| Circle::new(p, 2, color.mix(0.6).filled())),
            )
            .map_err(|e| plot_error(path, e))?
            .label(label(s.label, keep.len(), s.y.len(), "points"))
            .legend(move |(x, y)| Circle::new((x + 10, y), 3, color.filled()));
    }
    if let (Some(points), Some((label, _))) = (curve, fitted) {
        chart
            .draw_series(LineSeries::new(points, BLACK.stroke_width(2)))
            .map_err(|e| plot_error(path, e))?
            .label(label)
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(|e| plot_error(path, e))?;
    root.present().map_err(|e| plot_error(path, e))
}
