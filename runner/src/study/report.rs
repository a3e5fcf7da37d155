//! The report of one iteration: its figures as SVG files and `report.html` in the output
//! directory (issue 7: configuration, tables, figures, versions).

use std::path::{Path, PathBuf};

use super::duffing::DuffingLinear;
use super::setup::{Identification, MeasuredFrf};
use super::tables::{Rows, coefficient_rows, convergence_rows, frf_fit_rows};
use crate::error::Result;
use crate::iterate::IterationOutcome;
use crate::plot::convergence::ConvergenceSeries;
use crate::plot::scatter::ScatterSet;
use crate::plot::time_history::Trace;
use crate::plot::{convergence, frf as frf_plot, scatter, time_history};
use crate::report::{Block, Report};

/// Figure files written next to `report.html`.
pub const CONVERGENCE_SVG: &str = "convergence.svg";
pub const FRF_SVG: &str = "frf.svg";
pub const NONLINEARITY_SVG: &str = "nonlinearity.svg";
pub const TIME_HISTORY_SVG: &str = "time_history.svg";

/// What the report shows.
pub struct IterationReport<'a> {
    pub title: &'a str,
    /// Settings in reading order: rig, FMU, hold, seeds, method, gain, ...
    pub configuration: Vec<(String, String)>,
    pub outcome: &'a IterationOutcome,
    pub target: &'a [f64],
    pub sample_rate: f64,
    /// The FRF the strategy was built from.
    pub frf: &'a MeasuredFrf,
    pub identification: Option<&'a Identification>,
    /// The rig's linear part when known (bundled Duffing): analytic |H_lin| and the mass for k, c.
    pub linear: Option<DuffingLinear>,
    /// The moving mass for k and c of the FRF fit, when known.
    pub mass: Option<f64>,
    pub fmu_name: &'a str,
    pub fmu_guid: &'a str,
    /// Time-history window in seconds.
    pub window_s: (f64, f64),
}

/// The time histories' label of the best run; one worse than the zero drive is no result.
pub(super) fn achieved_label(best_run: usize, improved: bool) -> String {
    if improved { format!("achieved (run {best_run})") } else { format!("run {best_run}, worse than the zero drive") }
}

fn table(caption: &str, (header, rows): Rows) -> Block {
    Block::Table { caption: caption.into(), header, rows }
}

/// Writes the figures and `report.html` into `dir` (created if missing) and returns the
/// report's path.
pub fn write_iteration_report(dir: &Path, r: &IterationReport) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| crate::Error::io(dir, e))?;
    let mut report = Report::new(r.title);
    report.push(Block::Heading("Configuration".into())).push(Block::KeyValues(r.configuration.clone()));

    let out = r.outcome;
    report.push(Block::Heading("Convergence".into()));
    report.push(Block::Paragraph(format!("{} ({:?} gain): {}", out.strategy, out.gain_policy, out.summary())));
    report.push(table("fractional error |y_D − y| / |y_D| per run", convergence_rows(out)));
    let errors = out.error_percent();
    let true_errors = out.true_error_percent();
    let mut series = vec![ConvergenceSeries { label: out.strategy, error_percent: &errors }];
    if let Some(t) = &true_errors {
        series.push(ConvergenceSeries { label: "true error (noise-free response)", error_percent: t });
    }
    let path = dir.join(CONVERGENCE_SVG);
    convergence::write_svg(&path, "convergence", &series)?;
    report.figure_from_file("Fractional error against run (paper Figs. 3, 4, 9, 11).", &path)?;

    report.push(Block::Heading("Frequency response".into()));
    report.push(table(
        &format!("rational 1/2 fit of H1, {} frames at drive rms {}", r.frf.frf.frames, r.frf.rms),
        frf_fit_rows(&r.frf.model, r.mass.or(r.linear.map(|l| l.m))),
    ));
    let path = dir.join(FRF_SVG);
    match r.linear {
        Some(lin) => {
            let h = lin.sampled_frf(r.sample_rate);
            frf_plot::write_svg(&path, &r.frf.frf, Some(&r.frf.model), Some(&h))?
        }
        None => frf_plot::write_svg(&path, &r.frf.frf, Some(&r.frf.model), None)?,
    }
    report.figure_from_file(
        "Raw H1, smoothed and (bundled Duffing) analytic FRF with coherence (paper Figs. 2, 5).",
        &path,
    )?;

    if let Some(ident) = r.identification {
        report.push(Block::Heading("Identified nonlinearity".into()));
        let source = match (ident.excitation, ident.frequency_hz) {
            (super::IdentExcitation::Sine { amplitude, frequency_hz }, Some(f)) => {
                format!("sine {amplitude} at {f} Hz (asked {frequency_hz} Hz, moved to whole periods in the record)")
            }
            (super::IdentExcitation::Random { rms, seed }, _) => {
                format!("band-limited periodic noise rms {rms}, seed {seed}")
            }
            (e, _) => format!("{e:?}"),
        };
        report.push(Block::Paragraph(format!(
            "q(y) fitted to x − C̃y against y (eq. 18) from {source}; record selection {:?}; low-pass {}.",
            ident.options.selection,
            ident.options.lowpass_hz.map_or("none".to_owned(), |f| format!("{f} Hz"))
        )));
        report.push(table(
            "coefficients of q(y) = a0 + a1 y + a2 y² + a3 y³ + ... (paper Tables 1, 3)",
            coefficient_rows(&ident.nonlinearity),
        ));
        let (y, residual) = crate::ident::linear_inverse_residual(
            &ident.fitted_drive()?,
            &ident.response,
            &r.frf.bins,
            ident.options.lowpass_hz,
            r.sample_rate,
        )?;
        let w = ident.options.selection.weights(y.len())?;
        let pick = |keep: bool| -> (Vec<f64>, Vec<f64>) {
            y.iter().zip(&residual).zip(&w).filter(|(_, wi)| (**wi > 0.0) == keep).map(|((a, b), _)| (*a, *b)).unzip()
        };
        let (y_in, r_in) = pick(true);
        let (y_out, r_out) = pick(false);
        let mut sets = vec![ScatterSet { label: "fitted samples", y: &y_in, residual: &r_in }];
        if !y_out.is_empty() {
            sets.insert(0, ScatterSet { label: "record ends (not fitted)", y: &y_out, residual: &r_out });
        }
        let q = &ident.nonlinearity.polynomial;
        let path = dir.join(NONLINEARITY_SVG);
        scatter::write_svg(&path, "x - C~ y against y", &sets, Some(("fitted q(y)", &|v| q.eval(v))))?;
        report
            .figure_from_file("Nonlinearity: x − C̃y against y with the fitted curve (paper Figs. 6–8, 10).", &path)?;
    }

    report.push(Block::Heading("Time histories".into()));
    let path = dir.join(TIME_HISTORY_SVG);
    let duration = r.target.len() as f64 / r.sample_rate;
    let window = (r.window_s.0.min(duration), r.window_s.1.min(duration));
    let achieved = achieved_label(out.best_run, out.improved());
    time_history::write_svg(
        &path,
        "target against achieved response, and drive",
        r.sample_rate,
        window,
        &[
            Trace { label: "target", data: r.target, dashed: false },
            Trace { label: &achieved, data: &out.best_response, dashed: true },
        ],
        &[Trace { label: "drive", data: &out.best_drive, dashed: false }],
    )?;
    report.figure_from_file(
        format!(
            "Target and best achieved response, and the best drive, {:.1}–{:.1} s (paper Figs. 1, 12).",
            window.0, window.1
        ),
        &path,
    )?;

    report.versions(r.fmu_name, r.fmu_guid);
    report.write(dir)
}
