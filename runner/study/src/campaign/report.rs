//! The campaign report (`report.html` beside the results table, figures in `figures/`): per
//! group the convergence fraction with its Wilson 95% interval, the outcomes, the runs to
//! tolerance (table and distribution figure), the fraction against drive level and the error
//! bands per run.

use std::path::{Path, PathBuf};

use super::cells::Campaign;
use super::figures::{FractionSeries, error_band_svg, fraction_svg, runs_to_tolerance_svg};
use super::stats::{GroupStats, groups};
use super::table::Row;
use crate::error::{Error, Result};
use crate::report::{Block, Report};

pub const FIGURES_DIR: &str = "figures";

fn percent(x: f64) -> String {
    format!("{:.1}%", 100.0 * x)
}

/// The convergence table's rows: group, studies, converged, fraction, interval, outcomes,
/// median runs to tolerance (also printed by `runner campaign`).
pub fn convergence_rows(stats: &[GroupStats]) -> (Vec<String>, Vec<Vec<String>>) {
    let header = ["group", "studies", "converged", "fraction", "Wilson 95%", "outcomes", "median runs to tolerance"];
    let rows = stats
        .iter()
        .map(|g| {
            let reached: Vec<usize> =
                g.runs_to_tolerance.iter().enumerate().flat_map(|(r, &n)| std::iter::repeat_n(r, n)).collect();
            let median = match reached.len() {
                0 => "—".to_owned(),
                n if n % 2 == 1 => reached[n / 2].to_string(),
                n => format!("{}", (reached[n / 2 - 1] + reached[n / 2]) as f64 / 2.0),
            };
            vec![
                g.key.label(),
                g.studies.to_string(),
                g.converged.to_string(),
                percent(g.fraction),
                format!("{}–{}", percent(g.interval.0), percent(g.interval.1)),
                g.outcomes.iter().map(|(o, n)| format!("{o} {n}")).collect::<Vec<_>>().join(", "),
                median,
            ]
        })
        .collect();
    (header.iter().map(|s| (*s).to_owned()).collect(), rows)
}

/// Writes the report of `rows` (the campaign's table, complete or not) into `out`.
pub fn write_report(campaign: &Campaign, rows: &[Row], out: &Path) -> Result<PathBuf> {
    let stats = groups(rows)?;
    let figures = out.join(FIGURES_DIR);
    std::fs::create_dir_all(&figures).map_err(|e| Error::io(&figures, e))?;
    let mut report = Report::new(format!("Campaign {}", campaign.name));
    if let Some(d) = &campaign.file.description {
        report.push(Block::Paragraph(d.clone()));
    }
    let population: Vec<String> = {
        let mut sizes: Vec<usize> = stats.iter().map(|g| g.studies).collect();
        sizes.sort_unstable();
        sizes.dedup();
        sizes.iter().map(usize::to_string).collect()
    };
    report.push(Block::KeyValues(vec![
        ("campaign file".into(), campaign.path.display().to_string()),
        ("studies".into(), format!("{} of {} in the table", rows.len(), campaign.cells.len())),
        ("groups".into(), stats.len().to_string()),
        ("studies per group".into(), population.join(", ")),
        ("runs, tolerance".into(), format!("{}, {}", campaign.file.runs.0, campaign.file.tol.0)),
        ("runner".into(), env!("CARGO_PKG_VERSION").into()),
    ]));
    report.push(Block::Paragraph(
        "A group is every study sharing its inputs but for the target realisation (seed or file) and the FRF seed, \
         which together are the population. The fraction converged carries its Wilson 95% score interval. \
         The error bands give the median and quartiles over the group at each run; a study that stopped early \
         (converged or diverged) keeps its last error for the later runs."
            .into(),
    ));
    let (header, table) = convergence_rows(&stats);
    report.push(Block::Table { caption: "Convergence per group".into(), header, rows: table });

    // One line per group of groups differing only in level; the legend gives the studies per
    // point, so the figure carries its population's size.
    let mut series: Vec<(String, Vec<usize>, FractionSeries)> = Vec::new();
    for g in stats.iter().filter(|g| !g.key.target_rms.is_empty()) {
        let level: f64 = g.key.target_rms.parse().unwrap_or(f64::NAN);
        let name = g.key.series();
        let point = (level, g.fraction, g.interval);
        match series.iter_mut().find(|s| s.0 == name) {
            Some(s) => {
                s.1.push(g.studies);
                s.2.points.push(point);
            }
            None => series.push((name, vec![g.studies], FractionSeries { label: String::new(), points: vec![point] })),
        }
    }
    let series: Vec<FractionSeries> = series
        .into_iter()
        .map(|(name, sizes, mut s)| {
            let (lo, hi) = (sizes.iter().min().copied().unwrap_or(0), sizes.iter().max().copied().unwrap_or(0));
            let n = if lo == hi { lo.to_string() } else { format!("{lo}–{hi}") };
            s.label = format!("{name} (n = {n} per point)");
            s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
            s
        })
        .collect();
    if !series.is_empty() {
        let svg = figures.join("fraction.svg");
        fraction_svg(&svg, "Fraction of studies converged against drive level", &series)?;
        report.figure_from_file(
            "Fraction converged against the target's drive rms, per method and rig parameters, with Wilson 95% intervals",
            &svg,
        )?;
    }

    let max_runs = stats.iter().map(|g| g.runs_to_tolerance.len()).max().unwrap_or(1).saturating_sub(1);
    let mut header = vec!["group".to_owned()];
    header.extend((1..=max_runs).map(|r| format!("run {r}")));
    header.push("not reached".into());
    let rows_to_tol = stats
        .iter()
        .map(|g| {
            let mut r = vec![g.key.label()];
            r.extend((1..=max_runs).map(|run| g.runs_to_tolerance.get(run).copied().unwrap_or(0).to_string()));
            r.push((g.studies - g.converged).to_string());
            r
        })
        .collect();
    report.push(Block::Table {
        caption: "Runs to tolerance: studies reaching it at each run".into(),
        header,
        rows: rows_to_tol,
    });
    if stats.iter().any(|g| g.converged > 0) {
        let svg = figures.join("runs_to_tolerance.svg");
        runs_to_tolerance_svg(&svg, &stats)?;
        report
            .figure_from_file("Runs to tolerance: the fraction of each group that has reached it by each run", &svg)?;
    }

    report.push(Block::Heading("Error per run".into()));
    for (i, g) in stats.iter().enumerate() {
        let svg = figures.join(format!("errors_{i:03}.svg"));
        match error_band_svg(&svg, g) {
            Ok(()) => {
                report
                    .figure_from_file(format!("{}: median and quartiles of the error per run", g.key.label()), &svg)?;
            }
            Err(Error::InvalidArgument(m)) => {
                report.push(Block::Paragraph(m));
            }
            Err(e) => return Err(e),
        }
    }
    report.write(out)
}
