//! The study on rigs with several drive or response channels: target, FRF matrix, MIMO strategy
//! and report, the counterparts of [`super::make_target`], [`super::build_strategy`] and
//! [`super::write_iteration_report`] for [`crate::iterate::mimo`].

use std::path::{Path, PathBuf};

use super::method::Method;
use super::setup::{IdentExcitation, whole_period_frequency};
use super::tables::Rows;
use crate::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse, truncated_pseudo_inverse};
use crate::error::{Error, Result};
use crate::frf::{FitConfig, FrfMatrix, FrfMatrixConfig, RationalMatrix, measure_matrix};
use crate::ident::{DegreeChoice, IdentOptions, RecordSelection};
use crate::iterate::mimo::{
    ResponseNonlinearity, SysidStructure, averaged_response_mimo, identify_response_nonlinearity,
    identify_transformed_nonlinearity,
};
use crate::iterate::{MimoOutcome, Strategy, SystemIdentification};
use crate::plot::convergence::{self, ConvergenceSeries};
use crate::plot::frf_matrix::{self, ChannelLabel, FrfMatrixPlot};
use crate::plot::time_history::{self, Trace};
use crate::report::{Block, Report};
use crate::signal::{Band, MeasurementNoise, PeriodicNoise, RandomSpec, signal_rng, sine};
use crate::system::{RunMode, System};

/// Relative singular-value cutoff of the Syy pseudo-inverse in G = Sxy Syy⁺: far below the
/// C_h⁺ cutoff, because with fewer inputs than outputs Syy is nearly rank-deficient and its small
/// singular values carry the nonlinear part G must see (the MIMO tests' value).
pub const INVERSE_ESTIMATE_CUTOFF: f64 = 1e-6;

/// Everything [`build_mimo_strategy`] needs beyond the rig and the record length.
#[derive(Clone, Debug, PartialEq)]
pub struct MimoSetup {
    pub method: Method,
    pub band: Band,
    pub mode: RunMode,
    /// Drive rms per input of the FRF measurement (the low level for sysid).
    pub frf_rms: f64,
    pub frf_frames: usize,
    pub frf_seed: u64,
    /// Orders of the rational fit smoothing every FRF entry.
    pub fit_orders: (usize, usize),
    pub noise: Option<MeasurementNoise>,
    /// Sysid: the identification drive of every input ([`mimo_ident_drive`]), runs averaged,
    /// the samples fitted, degree.
    pub ident: IdentExcitation,
    pub ident_repeats: usize,
    pub ident_selection: RecordSelection,
    pub degree: DegreeChoice,
    /// Sysid: static polynomials of the responses (default; `degree` applies) or polynomials of
    /// transformed coordinates (each term has its own degree).
    pub sysid_structure: SysidStructure,
    pub pseudo_inverse: PseudoInverse,
}

/// A MIMO strategy with the FRF matrix it was built from.
pub struct BuiltMimoStrategy {
    pub strategy: Box<dyn Strategy>,
    pub frf: FrfMatrix,
    /// The rational fit of every entry (all methods but the direct inverse estimate).
    pub fit: Option<RationalMatrix>,
    /// Bins the pseudo-inverse regularised or warned about.
    pub ill_conditioned: Vec<IllConditionedBin>,
    /// Sysid: what the nonlinearity was identified from, and q.
    pub identification: Option<MimoIdentification>,
}

/// The identification behind a MIMO sysid strategy.
#[derive(Clone, Debug)]
pub struct MimoIdentification {
    pub excitation: IdentExcitation,
    /// For a sine: the frequency used (whole periods in the record).
    pub frequency_hz: Option<f64>,
    pub selection: RecordSelection,
    /// The static polynomials q_ij(y_j); None for the transformed-coordinate structure, whose
    /// curves are not tabulated.
    pub nonlinearity: Option<ResponseNonlinearity>,
}

/// The identification drive of every input channel, with the sine frequency used. Random:
/// channel c is the periodic noise of `seed + c`. Sine: every channel at the same frequency
/// (moved to whole periods in the record, so a static q sees y'' = −ω² y), channel c at phase
/// c·π/n_inputs (two drives: in quadrature), so the responses are not proportional and the
/// additive fit can tell the channels apart.
pub fn mimo_ident_drive(
    excitation: IdentExcitation,
    n_inputs: usize,
    n: usize,
    fs: f64,
    band: Band,
) -> Result<(Vec<Vec<f64>>, Option<f64>)> {
    match excitation {
        IdentExcitation::Random { rms, seed } => {
            let mut generator = PeriodicNoise::new(n, fs, &RandomSpec::white(band.lo, band.hi, rms))?;
            Ok(((0..n_inputs).map(|c| generator.generate(&mut signal_rng(seed + c as u64))).collect(), None))
        }
        IdentExcitation::Sine { amplitude, frequency_hz } => {
            let f = whole_period_frequency(frequency_hz, n, fs);
            let phase = |c: usize| c as f64 * std::f64::consts::PI / n_inputs as f64;
            let x = (0..n_inputs).map(|c| sine(n, fs, amplitude, f, phase(c))).collect::<Result<_>>()?;
            Ok((x, Some(f)))
        }
    }
}

/// Excited bins whose raw H1 the truncated-SVD pseudo-inverse of `cfg` would regularise (a
/// singular value cut) or warn about: what `runner frf` marks without building a strategy.
pub fn ill_conditioned_raw_bins(frf: &FrfMatrix, cfg: PseudoInverse) -> Vec<usize> {
    frf.band_bins()
        .filter(|&l| {
            frf.h1_at(l).is_some_and(|h| {
                let (_, condition, rank) = truncated_pseudo_inverse(&h, cfg.relative_cutoff);
                rank < h.nrows().min(h.ncols()) || condition > cfg.warn_condition
            })
        })
        .collect()
}

/// The FRF matrix from `frames` periodic frames, every input driven at once with its own stream.
pub fn measure_frf_matrix(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    frames: usize,
    seed: u64,
    noise: Option<MeasurementNoise>,
) -> Result<FrfMatrix> {
    let cfg = FrfMatrixConfig {
        excitation: RandomSpec::white(band.lo, band.hi, rms),
        frame_len: n,
        frames,
        lead_in: 2,
        seed,
        noise,
    };
    measure_matrix(system, &cfg)
}

/// Measures what `setup.method` needs on the rig and builds the strategy for `n`-sample records.
pub fn build_mimo_strategy(system: &mut dyn System, n: usize, setup: &MimoSetup) -> Result<BuiltMimoStrategy> {
    let frf = measure_frf_matrix(system, n, setup.band, setup.frf_rms, setup.frf_frames, setup.frf_seed, setup.noise)?;
    let fs = system.sample_rate();
    let fit_config = FitConfig { num_order: setup.fit_orders.0, den_order: setup.fit_orders.1, ..FitConfig::default() };
    let fit = match setup.method {
        Method::Inverse => None,
        _ => Some(frf.fit_rational(&fit_config)?),
    };
    let smoothed: Vec<_> = fit.as_ref().map_or_else(Vec::new, |f| f.eval_bins(n, fs));
    let mut identification = None;
    let (strategy, warnings): (Box<dyn Strategy>, Vec<IllConditionedBin>) = match setup.method {
        Method::Sysid => {
            let inverted = BlockCirculant::new(&smoothed, n)?.pseudo_inverse(setup.pseudo_inverse)?;
            let mut c_tilde = inverted.operator;
            let (x, frequency_hz) = mimo_ident_drive(setup.ident, system.n_inputs(), n, fs, setup.band)?;
            let y = averaged_response_mimo(system, &x, setup.mode, setup.ident_repeats, setup.noise)?;
            let options = IdentOptions {
                degree: setup.degree,
                selection: setup.ident_selection,
                lowpass_hz: setup.noise.map(|_| (3.0 * setup.band.hi).min(0.49 * fs)),
                sample_rate: fs,
            };
            let mut static_q = None;
            let strategy: Box<dyn Strategy> = match &setup.sysid_structure {
                SysidStructure::Static(coupling) => {
                    let q = identify_response_nonlinearity(&x, &y, &mut c_tilde, &options, *coupling)?;
                    static_q = Some(q.clone());
                    Box::new(SystemIdentification::new(c_tilde, q)?)
                }
                SysidStructure::Transformed(structure) => {
                    let q = identify_transformed_nonlinearity(&x, &y, &mut c_tilde, &options, structure)?;
                    Box::new(SystemIdentification::new(c_tilde, q)?)
                }
            };
            identification = Some(MimoIdentification {
                excitation: setup.ident,
                frequency_hz,
                selection: setup.ident_selection,
                nonlinearity: static_q,
            });
            (strategy, inverted.warnings)
        }
        method if method.uses_inverse_estimate() => {
            method.frf_strategy(&frf.inverse_estimate_bins(INVERSE_ESTIMATE_CUTOFF), n, setup.pseudo_inverse)?
        }
        method => method.frf_strategy(&smoothed, n, setup.pseudo_inverse)?,
    };
    Ok(BuiltMimoStrategy { strategy, frf, fit, ill_conditioned: warnings, identification })
}

/// `drive, response, a0, a1, ..., residual rms`: the coefficients of every q_ij, the residual
/// once per drive channel.
pub fn mimo_coefficient_rows(q: &ResponseNonlinearity, drive_names: &[String], response_names: &[String]) -> Rows {
    let degree = q.terms.iter().flatten().flatten().map(|p| p.coefficients.len()).max().unwrap_or(1);
    let mut header = vec!["drive".to_owned(), "response".to_owned()];
    header.extend((0..degree).map(|k| format!("a{k}")));
    header.push("residual rms".to_owned());
    let mut rows = Vec::new();
    for (i, row) in q.terms.iter().enumerate() {
        for (j, p) in row.iter().enumerate() {
            let Some(p) = p else { continue };
            let mut cells = vec![drive_names[i].clone(), response_names[j].clone()];
            cells.extend((0..degree).map(|k| p.coefficients.get(k).map_or(String::new(), |a| format!("{a:.4e}"))));
            cells.push(if j == 0 { format!("{:.3e}", q.residual_rms[i]) } else { String::new() });
            rows.push(cells);
        }
    }
    (header, rows)
}

/// `run, error %, <channel> error %...`, run 0 being the zero drive at 100%.
pub fn mimo_convergence_rows(outcome: &MimoOutcome, response_names: &[String]) -> Rows {
    let mut header = vec!["run".to_owned(), "error %".to_owned()];
    header.extend(response_names.iter().map(|n| format!("{n} %")));
    let total = outcome.error_percent();
    let per: Vec<Vec<f64>> = (0..response_names.len()).map(|c| outcome.channel_error_percent(c)).collect();
    let rows = (0..total.len())
        .map(|run| {
            let mut row = vec![run.to_string(), format!("{:.4}", total[run])];
            row.extend(per.iter().map(|p| format!("{:.4}", p[run])));
            row
        })
        .collect();
    (header, rows)
}

/// A channel of the rig as the report names it.
pub struct MimoChannel<'a> {
    pub name: &'a str,
    pub unit: Option<&'a str>,
}

/// What the MIMO report shows.
pub struct MimoReport<'a> {
    pub title: &'a str,
    pub configuration: Vec<(String, String)>,
    pub outcome: &'a MimoOutcome,
    pub drives: &'a [MimoChannel<'a>],
    pub responses: &'a [MimoChannel<'a>],
    pub target: &'a [Vec<f64>],
    pub sample_rate: f64,
    /// Time-history window in seconds (clipped to the record).
    pub window_s: (f64, f64),
    pub frf: &'a FrfMatrix,
    /// What the FRF matrix was measured at, for the figure's caption.
    pub frf_description: &'a str,
    pub fit: Option<&'a RationalMatrix>,
    pub ill_conditioned: &'a [IllConditionedBin],
    pub identification: Option<&'a MimoIdentification>,
    pub fmu_name: &'a str,
    pub fmu_guid: &'a str,
}

/// The figure of the FRF matrix (`runner frf` and the MIMO report).
pub fn write_frf_matrix_svg(
    path: &Path,
    frf: &FrfMatrix,
    fit: Option<&RationalMatrix>,
    drives: &[MimoChannel],
    responses: &[MimoChannel],
    marked_bins: &[usize],
) -> Result<()> {
    let inputs: Vec<ChannelLabel> = drives.iter().map(|c| ChannelLabel { name: c.name, unit: c.unit }).collect();
    let outputs: Vec<ChannelLabel> = responses.iter().map(|c| ChannelLabel { name: c.name, unit: c.unit }).collect();
    let title = format!("FRF matrix: {} outputs × {} inputs, H1 of {} frames", outputs.len(), inputs.len(), frf.frames);
    frf_matrix::write_svg(
        path,
        frf,
        &FrfMatrixPlot { title: &title, inputs: &inputs, outputs: &outputs, fit, marked_bins },
    )
}

/// A file name for a channel's figure: `<prefix><index>_<name>.svg`, the name reduced to
/// letters, digits, `-` and `_`.
fn channel_file(prefix: &str, index: usize, name: &str) -> String {
    let clean: String = name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' { c } else { '_' }).collect();
    format!("{prefix}{index}_{clean}.svg")
}

fn with_unit(name: &str, unit: Option<&str>) -> String {
    unit.map_or(name.to_owned(), |u| format!("{name} [{u}]"))
}

/// Writes `convergence.svg` (total and per-channel error), `frf.svg` (the FRF matrix), one
/// `time_history_<c>_<name>.svg` per response channel (target against the best run's
/// response), `time_history_drives.svg` (the best drive of every channel) and `report.html`
/// into `dir`.
pub fn write_mimo_report(dir: &Path, r: &MimoReport) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let out = r.outcome;
    let response_names: Vec<String> = r.responses.iter().map(|c| c.name.to_owned()).collect();
    let drive_names: Vec<String> = r.drives.iter().map(|c| c.name.to_owned()).collect();
    let mut report = Report::new(r.title);
    report.push(Block::Heading("Configuration".into())).push(Block::KeyValues(r.configuration.clone()));
    report.push(Block::Heading("Convergence".into()));
    report.push(Block::Paragraph(format!(
        "{}: stopped by {:?} after {} runs; best run {} at {:.4}% error (rms over the response channels of \
         their fractional errors).",
        out.strategy,
        out.stop,
        out.runs.len(),
        out.best_run,
        100.0 * out.runs[out.best_run - 1].error
    )));
    let (header, rows) = mimo_convergence_rows(out, &response_names);
    report.push(Block::Table { caption: "fractional error per run, total and per channel".into(), header, rows });
    let total = out.error_percent();
    let per: Vec<Vec<f64>> = (0..response_names.len()).map(|c| out.channel_error_percent(c)).collect();
    let mut series = vec![ConvergenceSeries { label: out.strategy, error_percent: &total }];
    series.extend(response_names.iter().zip(&per).map(|(n, p)| ConvergenceSeries { label: n, error_percent: p }));
    let path = dir.join(super::report::CONVERGENCE_SVG);
    convergence::write_svg(&path, "convergence", &series)?;
    report.figure_from_file("Fractional error against run: total and per response channel.", &path)?;

    report.push(Block::Heading("FRF matrix".into()));
    let marked: Vec<usize> = r.ill_conditioned.iter().map(|w| w.bin).collect();
    let path = dir.join(super::report::FRF_SVG);
    write_frf_matrix_svg(&path, r.frf, r.fit, r.drives, r.responses, &marked)?;
    report.figure_from_file(
        format!(
            "|H_ij| of every output/input entry, raw H1{} ({}); multiple coherence per output and the \
             condition number per bin; the pseudo-inverse regularised or warned about {} bins, the {} in the \
             band marked in red.",
            if r.fit.is_some() { " and the rational fit the strategy inverts" } else { "" },
            r.frf_description,
            marked.len(),
            marked.iter().filter(|l| r.frf.band_bins().contains(l)).count()
        ),
        &path,
    )?;

    if let Some(id) = r.identification {
        report.push(Block::Heading("Identified nonlinearity".into()));
        let source = match (id.excitation, id.frequency_hz) {
            (IdentExcitation::Sine { amplitude, frequency_hz }, Some(f)) => format!(
                "a sine of amplitude {amplitude} on every drive at {f} Hz (asked {frequency_hz} Hz, moved to whole \
                 periods in the record), drive c at phase c·180°/{}",
                r.drives.len()
            ),
            (IdentExcitation::Random { rms, seed }, _) => {
                format!("band-limited periodic noise rms {rms} on every drive, seed {seed} + channel")
            }
            (e, _) => format!("{e:?}"),
        };
        report.push(Block::Paragraph(format!(
            "q_i(y) = Σ_j q_ij(y_j) fitted to x_i − [C̃y]_i from {source}; record selection {:?}.",
            id.selection
        )));
        if let Some(q) = &id.nonlinearity {
            let (header, rows) = mimo_coefficient_rows(q, &drive_names, &response_names);
            report.push(Block::Table {
                caption: "coefficients of q_ij(y_j) = a0 + a1 y_j + a2 y_j² + ... per drive i and response j".into(),
                header,
                rows,
            });
        }
    }

    report.push(Block::Heading("Time histories".into()));
    let duration = r.target[0].len() as f64 / r.sample_rate;
    let window = (r.window_s.0.min(duration), r.window_s.1.min(duration));
    let achieved = format!("achieved (run {})", out.best_run);
    for (c, channel) in r.responses.iter().enumerate() {
        let path = dir.join(channel_file("time_history_", c, channel.name));
        time_history::write_svg(
            &path,
            &format!("{}: target against achieved", with_unit(channel.name, channel.unit)),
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
                "Response {}: target and the best run's (run {}) response, {:.1}–{:.1} s of the {:.1} s record.",
                with_unit(channel.name, channel.unit),
                out.best_run,
                window.0,
                window.1,
                duration
            ),
            &path,
        )?;
    }
    let drive_labels: Vec<String> = r.drives.iter().map(|c| with_unit(c.name, c.unit)).collect();
    let drives: Vec<Trace> =
        drive_labels.iter().zip(&out.best_drive).map(|(label, data)| Trace { label, data, dashed: false }).collect();
    let path = dir.join("time_history_drives.svg");
    time_history::write_svg(&path, &format!("best drive (run {})", out.best_run), r.sample_rate, window, &[], &drives)?;
    report.figure_from_file(
        format!(
            "The best drive (run {}) of every drive channel, {:.1}–{:.1} s of the {:.1} s record.",
            out.best_run, window.0, window.1, duration
        ),
        &path,
    )?;
    report.versions(r.fmu_name, r.fmu_guid);
    report.write(dir)
}

/// The FRF matrix table: frequency, |H_ij| and phase (degrees) per entry, multiple coherence per
/// output, condition number, at every excited bin.
pub fn write_frf_matrix_csv(path: &Path, frf: &FrfMatrix, inputs: &[String], outputs: &[String]) -> Result<()> {
    let mut header = vec!["frequency [Hz]".to_owned()];
    for o in outputs {
        for i in inputs {
            header.push(format!("|H {o}/{i}|"));
            header.push(format!("phase {o}/{i} [deg]"));
        }
    }
    header.extend(outputs.iter().map(|o| format!("coherence {o}")));
    header.push("condition".to_owned());
    let mut text = header.join(",");
    text.push('\n');
    for l in frf.band_bins() {
        let Some(h) = frf.h1_at(l) else { continue };
        let mut row = vec![format!("{:e}", frf.frequency(l))];
        for o in 0..outputs.len() {
            for i in 0..inputs.len() {
                row.push(format!("{:e}", h[(o, i)].norm()));
                row.push(format!("{:e}", h[(o, i)].arg().to_degrees()));
            }
        }
        row.extend((0..outputs.len()).map(|o| format!("{:e}", frf.multiple_coherence(o, l))));
        row.push(format!("{:e}", frf.condition(l)));
        text.push_str(&row.join(","));
        text.push('\n');
    }
    crate::fs_util::write_atomic(path, text.as_bytes())
}
