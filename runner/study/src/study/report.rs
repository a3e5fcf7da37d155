//! The report of one study, on a rig of any channel count: its figures as SVG files and
//! `report.html` in the output directory (configuration, tables, figures, versions).

use std::path::{Path, PathBuf};

use super::duffing::DuffingLinear;
use super::setup::{BuiltStrategy, Identification};
use super::tables::{Rows, coefficient_rows, convergence_rows, frf_fit_rows};
use crate::error::{Error, Result};
use crate::plot::convergence::{self, ConvergenceSeries};
use crate::plot::frf::{self as frf_plot, ChannelLabel, FrfPlot};
use crate::plot::scatter::{self, ScatterSet};
use crate::plot::time_history::{self, Trace};
use crate::report::{Block, Report};
use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::frf::{FrfMatrix, RationalMatrix};
use runner_core::iterate::{GainPolicy, IterationOutcome};

/// Figure files written next to `report.html`.
pub const CONVERGENCE_SVG: &str = "convergence.svg";
pub const FRF_SVG: &str = "frf.svg";
pub const NONLINEARITY_SVG: &str = "nonlinearity.svg";
pub const DRIVES_SVG: &str = "time_history_drives.svg";

/// A channel of the rig as the report names it.
pub struct ReportChannel<'a> {
    pub name: &'a str,
    pub unit: Option<&'a str>,
}

impl ReportChannel<'_> {
    fn label(&self) -> String {
        self.unit.map_or(self.name.to_owned(), |u| format!("{} [{u}]", self.name))
    }
}

/// What the report shows.
pub struct StudyReport<'a> {
    pub title: &'a str,
    /// Settings in reading order: rig, FMU, hold, seeds, method, gain, ...
    pub configuration: Vec<(String, String)>,
    pub outcome: &'a IterationOutcome,
    pub drives: &'a [ReportChannel<'a>],
    pub responses: &'a [ReportChannel<'a>],
    pub target: &'a [Vec<f64>],
    pub sample_rate: f64,
    /// Time-history window in seconds (clipped to the record).
    pub window_s: (f64, f64),
    /// The FRF, fit and identification the strategy was built from.
    pub built: &'a BuiltStrategy,
    /// What the FRF was measured at, for the figure's caption.
    pub frf_description: &'a str,
    /// The rig's linear part when known (bundled Duffing): analytic |H_lin| and the mass for k, c.
    pub linear: Option<DuffingLinear>,
    /// The moving mass for k and c of a one-channel FRF fit, when known.
    pub mass: Option<f64>,
    pub fmu_name: &'a str,
    pub fmu_guid: &'a str,
}

/// The time histories' label of the best run; one worse than the zero drive is no result.
fn achieved_label(best_run: usize, improved: bool) -> String {
    if improved { format!("achieved (run {best_run})") } else { format!("run {best_run}, worse than the zero drive") }
}

/// The gain policy in words.
pub fn gain_policy_text(policy: GainPolicy) -> String {
    match policy {
        GainPolicy::Fixed => "fixed gain".to_owned(),
        GainPolicy::Backtracking { min_gain } => format!("backtracking line search down to λ = {min_gain}"),
        GainPolicy::PerBand { bands, min_gain, max_gain } => {
            format!("adaptive gain in {bands} bands, λ in [{min_gain}, {max_gain}]")
        }
    }
}

fn table(caption: &str, (header, rows): Rows) -> Block {
    Block::Table { caption: caption.into(), header, rows }
}

/// A file name for a figure of named channels: `<prefix>_<index>_<name>...svg`, each name
/// reduced to letters, digits, `-` and `_`.
fn channel_file(prefix: &str, parts: &[(usize, &str)]) -> String {
    let clean = |name: &str| -> String {
        name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect()
    };
    let parts: Vec<String> = parts.iter().map(|(i, n)| format!("{i}_{}", clean(n))).collect();
    format!("{prefix}_{}.svg", parts.join("_"))
}

/// The FRF figure (`runner frf`, `plot_frf` and the study report), with `reference` when the
/// rig's linear part is known (the bundled Duffing: its sampled analytic FRF).
pub fn write_frf_svg(
    path: &Path,
    frf: &FrfMatrix,
    fit: Option<&RationalMatrix>,
    reference: Option<DuffingLinear>,
    channels: (&[ReportChannel], &[ReportChannel]),
    marked_bins: &[usize],
) -> Result<()> {
    let (drives, responses) = channels;
    let inputs: Vec<ChannelLabel> = drives.iter().map(|c| ChannelLabel { name: c.name, unit: c.unit }).collect();
    let outputs: Vec<ChannelLabel> = responses.iter().map(|c| ChannelLabel { name: c.name, unit: c.unit }).collect();
    let title = match (outputs.len(), inputs.len()) {
        (1, 1) => format!("FRF: H1 of {} frames", frf.frames),
        (o, i) => format!("FRF matrix: {o} outputs × {i} inputs, H1 of {} frames", frf.frames),
    };
    let analytic = reference.map(|lin| lin.sampled_frf(frf.fs));
    let one_by_one = analytic.as_ref().map(|h| move |f: f64| DMatrix::from_element(1, 1, h(f)));
    let reference = one_by_one.as_ref().filter(|_| frf.n_inputs() == 1 && frf.n_outputs() == 1);
    let plot = FrfPlot {
        title: &title,
        inputs: &inputs,
        outputs: &outputs,
        fit,
        reference: reference.map(|h| h as &dyn Fn(f64) -> DMatrix<Complex64>),
        marked_bins,
    };
    frf_plot::write_svg(path, frf, &plot)
}

/// Writes `convergence.svg`, `frf.svg`, the nonlinearity figures (sysid with static
/// polynomials), one `time_history_<c>_<name>.svg` per response channel (target against the
/// best run's response), `time_history_drives.svg` and `report.html` into `dir` (created if
/// missing); returns the report's path.
pub fn write_study_report(dir: &Path, r: &StudyReport) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let mut report = Report::new(r.title);
    report.push(Block::Heading("Configuration".into())).push(Block::KeyValues(r.configuration.clone()));
    convergence_section(&mut report, dir, r)?;
    frf_section(&mut report, dir, r)?;
    if let Some(ident) = &r.built.identification {
        nonlinearity_section(&mut report, dir, r, ident)?;
    }
    time_history_section(&mut report, dir, r)?;
    report.versions(r.fmu_name, r.fmu_guid);
    report.write(dir)
}

fn names(channels: &[ReportChannel]) -> Vec<String> {
    channels.iter().map(|c| c.name.to_owned()).collect()
}

fn convergence_section(report: &mut Report, dir: &Path, r: &StudyReport) -> Result<()> {
    let out = r.outcome;
    let several = r.responses.len() > 1;
    report.push(Block::Heading("Convergence".into()));
    report.push(Block::Paragraph(format!(
        "{} ({}): {}{}",
        out.strategy,
        gain_policy_text(out.gain_policy),
        out.summary(),
        if several { " Errors are rms over the response channels of their fractional errors." } else { "" }
    )));
    report.push(table(
        "fractional error |y_D − y| / |y_D| per run (paper Tables 2, 4)",
        convergence_rows(out, &names(r.responses)),
    ));
    let total = out.error_percent();
    let true_errors = out.true_error_percent();
    let per: Vec<Vec<f64>> =
        if several { (0..r.responses.len()).map(|c| out.channel_error_percent(c)).collect() } else { Vec::new() };
    let mut series = vec![ConvergenceSeries { label: out.strategy, error_percent: &total }];
    if let Some(t) = &true_errors {
        series.push(ConvergenceSeries { label: "true error (noise-free response)", error_percent: t });
    }
    series.extend(r.responses.iter().zip(&per).map(|(c, p)| ConvergenceSeries { label: c.name, error_percent: p }));
    let path = dir.join(CONVERGENCE_SVG);
    convergence::write_svg(&path, "convergence", &series)?;
    report.figure_from_file("Fractional error against run (paper Figs. 3, 4, 9, 11).", &path)?;
    Ok(())
}

fn frf_section(report: &mut Report, dir: &Path, r: &StudyReport) -> Result<()> {
    let built = r.built;
    let fit = built.fit.as_ref();
    let path = dir.join(FRF_SVG);
    report.push(Block::Heading("Frequency response".into()));
    let one_entry = built.frf.n_inputs() == 1 && built.frf.n_outputs() == 1;
    if let Some(model) = fit.filter(|_| one_entry).map(|f| f.entry(0, 0)) {
        let (num, den) = (model.numerator_order(), model.denominator_order());
        report.push(table(
            &format!("rational {num}/{den} fit of H1, {}", r.frf_description),
            frf_fit_rows(model, r.mass.or(r.linear.map(|l| l.m))),
        ));
    }
    // The strategy's bins are the record's; the figure's are the FRF frame's (shorter with
    // --frf-frame-len): each marked at the nearest frame bin.
    let (n, frame) = (r.target[0].len().max(1), built.frf.frame_len);
    let mut marked: Vec<usize> = built.ill_conditioned.iter().map(|w| (w.bin * frame + n / 2) / n).collect();
    marked.dedup();
    write_frf_svg(&path, &built.frf, fit, r.linear, (r.drives, r.responses), &marked)?;
    let fitted = if fit.is_some() { " and the rational fit the strategy inverts" } else { "" };
    let caption = if one_entry {
        format!(
            "Raw H1{fitted}, magnitude and phase, with the (bundled Duffing) analytic FRF and the coherence, {} \
             (paper Figs. 2, 5).",
            r.frf_description
        )
    } else {
        format!(
            "|H_ij| and phase of every output/input entry, raw H1{fitted} ({}); multiple coherence per output and \
             the condition number per bin; the pseudo-inverse regularised or warned about {} bins, the {} in the \
             band marked in red.",
            r.frf_description,
            marked.len(),
            marked.iter().filter(|l| built.frf.band_bins().contains(l)).count()
        )
    };
    report.figure_from_file(caption, &path)?;
    Ok(())
}

fn nonlinearity_section(report: &mut Report, dir: &Path, r: &StudyReport, ident: &Identification) -> Result<()> {
    report.push(Block::Heading("Identified nonlinearity".into()));
    let held = if ident.hold.is_some() { "S·x" } else { "x" };
    report.push(Block::Paragraph(format!(
        "q fitted to {held} − C̃y (eq. 18, per drive channel) from a {}; record selection {}; low-pass {}.",
        ident.excitation.describe(ident.frequency_hz, r.drives.len()),
        ident.options.selection.describe(),
        ident.options.lowpass_hz.map_or("none".to_owned(), |f| format!("{f} Hz"))
    )));
    let Some(q) = &ident.nonlinearity else {
        report.push(Block::Paragraph(
            "The nonlinearity is a function of transformed coordinates; its curves are not tabulated.".into(),
        ));
        return Ok(());
    };
    report.push(table(
        "coefficients of q_ij(y_j) = a0 + a1 y_j + a2 y_j² + a3 y_j³ + ... (paper Tables 1, 3)",
        coefficient_rows(q, &names(r.drives), &names(r.responses)),
    ));
    if let Some((refitted, runs)) = r.built.strategy.refitted_nonlinearity().filter(|(_, runs)| *runs > 0) {
        report.push(table(
            &format!(
                "the hybrid method's q after its last refit, to these points and those of its first {runs} run(s): \
                 the model of its last step (model.json: nonlinearity_refitted)"
            ),
            coefficient_rows(refitted, &names(r.drives), &names(r.responses)),
        ));
    }
    let n = ident.residual.first().map_or(0, Vec::len);
    let w = ident.options.selection.weights(n)?;
    let single = q.n_inputs() == 1 && q.n_outputs() == 1;
    for (i, row) in q.terms.iter().enumerate() {
        for (j, p) in row.iter().enumerate() {
            let Some(p) = p else { continue };
            // The partial residual: r_i less the other responses' terms, against y_j.
            let partial: Vec<f64> = (0..n)
                .map(|s| {
                    let others: f64 = row
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| *k != j)
                        .filter_map(|(k, q)| q.as_ref().map(|q| q.eval(ident.fit_response[k][s])))
                        .sum();
                    ident.residual[i][s] - others
                })
                .collect();
            let y = &ident.fit_response[j];
            let pick = |keep: bool| -> (Vec<f64>, Vec<f64>) {
                y.iter()
                    .zip(&partial)
                    .zip(&w)
                    .filter(|(_, wi)| (**wi > 0.0) == keep)
                    .map(|((a, b), _)| (*a, *b))
                    .unzip()
            };
            let (y_in, r_in) = pick(true);
            let (y_out, r_out) = pick(false);
            let mut sets = vec![ScatterSet { label: "fitted samples", y: &y_in, residual: &r_in }];
            if !y_out.is_empty() {
                sets.insert(0, ScatterSet { label: "record ends, not fitted", y: &y_out, residual: &r_out });
            }
            let (drive, response) = (&r.drives[i], &r.responses[j]);
            let (file, title) = if single {
                (NONLINEARITY_SVG.to_owned(), "x - C~ y against y".to_owned())
            } else {
                (
                    channel_file("nonlinearity", &[(i, drive.name), (j, response.name)]),
                    format!("{}: partial residual against {}", drive.name, response.label()),
                )
            };
            let path = dir.join(file);
            let residual_axis = match drive.unit {
                Some(u) => format!("x - C~ y [{u}]"),
                None => "x - C~ y".to_owned(),
            };
            let axes = (response.label(), residual_axis);
            scatter::write_svg(&path, &title, &sets, Some(("fitted q(y)", &|v| p.eval(v))), (&axes.0, &axes.1))?;
            report.figure_from_file(
                if single {
                    "Nonlinearity: x − C̃y against y with the fitted curve (paper Figs. 6–8, 10).".to_owned()
                } else {
                    format!(
                        "q of drive {} in response {}: {held} − C̃y less the other responses' terms, against {}, \
                         with the fitted curve.",
                        drive.name,
                        response.name,
                        response.label()
                    )
                },
                &path,
            )?;
        }
    }
    Ok(())
}

fn time_history_section(report: &mut Report, dir: &Path, r: &StudyReport) -> Result<()> {
    let out = r.outcome;
    report.push(Block::Heading("Time histories".into()));
    let duration = r.target[0].len() as f64 / r.sample_rate;
    let window = (r.window_s.0.min(duration), r.window_s.1.min(duration));
    let achieved = achieved_label(out.best_run, out.improved());
    for (c, channel) in r.responses.iter().enumerate() {
        let path = dir.join(channel_file("time_history", &[(c, channel.name)]));
        time_history::write_svg(
            &path,
            &format!("{}: target against achieved", channel.label()),
            r.sample_rate,
            window,
            &[
                Trace { label: "target", data: &r.target[c], dashed: false },
                Trace { label: &achieved, data: &out.best_response[c], dashed: true },
            ],
            &[],
        )?;
        report.figure_from_file(
            format!(
                "Response {}: target and the best run's (run {}) response, {:.1}–{:.1} s of the {:.1} s record \
                 (paper Figs. 1, 12).",
                channel.label(),
                out.best_run,
                window.0,
                window.1,
                duration
            ),
            &path,
        )?;
    }
    let labels: Vec<String> = r.drives.iter().map(ReportChannel::label).collect();
    let drives: Vec<Trace> =
        labels.iter().zip(&out.best_drive).map(|(label, data)| Trace { label, data, dashed: false }).collect();
    let path = dir.join(DRIVES_SVG);
    time_history::write_svg(&path, &format!("best drive (run {})", out.best_run), r.sample_rate, window, &[], &drives)?;
    report.figure_from_file(
        format!(
            "The best drive (run {}) of every drive channel, {:.1}–{:.1} s of the {:.1} s record.",
            out.best_run, window.0, window.1, duration
        ),
        &path,
    )?;
    Ok(())
}
