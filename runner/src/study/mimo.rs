//! The study on rigs with several drive or response channels: target, FRF matrix, MIMO strategy
//! and report, the counterparts of [`super::make_target`], [`super::build_strategy`] and
//! [`super::write_iteration_report`] for [`crate::iterate::mimo`].

use std::path::{Path, PathBuf};
use std::str::FromStr;

use super::tables::Rows;
use super::target::Target;
use crate::circulant_block::{BlockCirculant, PseudoInverse};
use crate::error::{Error, Result};
use crate::frf::{FitConfig, FrfMatrix, FrfMatrixConfig, measure_matrix};
use crate::ident::{DegreeChoice, IdentOptions, RecordSelection};
use crate::iterate::mimo::{
    MimoBroyden, MimoConventional, MimoOutcome, MimoStrategy, MimoSystemIdentification, SysidStructure,
    averaged_response_mimo, identify_response_nonlinearity, identify_transformed_nonlinearity,
};
use crate::plot::convergence::{self, ConvergenceSeries};
use crate::report::{Block, Report};
use crate::signal::{Band, MeasurementNoise, PeriodicNoise, RandomSpec, signal_rng};
use crate::system::{RunMode, System};

/// Drives input channel c with white periodic noise over `band` at rms `rms` seeded
/// `seed + c` (so adding a channel does not change the others) and returns the response.
pub fn make_target_per_channel(
    system: &mut dyn System,
    n: usize,
    band: Band,
    rms: f64,
    seed: u64,
    mode: RunMode,
) -> Result<Target> {
    if !(rms > 0.0 && rms.is_finite()) {
        return Err(Error::invalid(format!("target drive rms must be positive, got {rms}")));
    }
    band.check_nyquist(system.sample_rate())?;
    let mut generator = PeriodicNoise::new(n, system.sample_rate(), &RandomSpec::white(band.lo, band.hi, rms))?;
    let drive: Vec<Vec<f64>> =
        (0..system.n_inputs()).map(|c| generator.generate(&mut signal_rng(seed + c as u64))).collect();
    let response = system.run(&drive, mode)?;
    Ok(Target { drive, response })
}

/// The MIMO Jacobian strategies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MimoMethod {
    /// Block-circulant C_h⁺ of the smoothed full-level FRF matrix.
    Conventional,
    /// C_h⁺ plus rank-one updates on the stacked vector.
    Broyden,
    /// C̃ = pinv of the low-level FRF matrix plus polynomials of the responses
    /// ([`MimoSetup::sysid_structure`]).
    Sysid,
    /// The inverse FRF estimated directly, G = Sxy Syy⁺, at the full level (no smoothing).
    Inverse,
}

impl MimoMethod {
    pub fn name(self) -> &'static str {
        match self {
            MimoMethod::Conventional => "conventional",
            MimoMethod::Broyden => "broyden",
            MimoMethod::Sysid => "sysid",
            MimoMethod::Inverse => "inverse",
        }
    }
}

impl FromStr for MimoMethod {
    type Err = Error;
    fn from_str(s: &str) -> Result<MimoMethod> {
        match s {
            "conventional" => Ok(MimoMethod::Conventional),
            "broyden" => Ok(MimoMethod::Broyden),
            "sysid" => Ok(MimoMethod::Sysid),
            "inverse" => Ok(MimoMethod::Inverse),
            other => Err(Error::invalid(format!(
                "unknown MIMO iteration method '{other}' (conventional, broyden, sysid, inverse)"
            ))),
        }
    }
}

/// Relative singular-value cutoff of the Syy pseudo-inverse in G = Sxy Syy⁺: far below the
/// C_h⁺ cutoff, because with fewer inputs than outputs Syy is nearly rank-deficient and its small
/// singular values carry the nonlinear part G must see (the MIMO tests' value).
pub const INVERSE_ESTIMATE_CUTOFF: f64 = 1e-6;

/// Everything [`build_mimo_strategy`] needs beyond the rig and the record length.
#[derive(Clone, Debug, PartialEq)]
pub struct MimoSetup {
    pub method: MimoMethod,
    pub band: Band,
    pub mode: RunMode,
    /// Drive rms per input of the FRF measurement (the low level for sysid).
    pub frf_rms: f64,
    pub frf_frames: usize,
    pub frf_seed: u64,
    /// Orders of the rational fit smoothing every FRF entry.
    pub fit_orders: (usize, usize),
    pub noise: Option<MeasurementNoise>,
    /// Sysid: per-input rms and seed of the identification noise, runs averaged, degree.
    pub ident_rms: f64,
    pub ident_seed: u64,
    pub ident_repeats: usize,
    pub degree: usize,
    /// Sysid: static polynomials of the responses (default; `degree` applies) or polynomials of
    /// transformed coordinates (each term has its own degree).
    pub sysid_structure: SysidStructure,
    pub pseudo_inverse: PseudoInverse,
}

/// A MIMO strategy with the FRF matrix it was built from.
pub struct BuiltMimoStrategy {
    pub strategy: Box<dyn MimoStrategy>,
    pub frf: FrfMatrix,
    /// Bins the pseudo-inverse regularised or warned about.
    pub ill_conditioned_bins: usize,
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
    let smoothed = || -> Result<Vec<_>> {
        let fit = frf.fit_rational(&FitConfig {
            num_order: setup.fit_orders.0,
            den_order: setup.fit_orders.1,
            ..FitConfig::default()
        })?;
        Ok(fit.eval_bins(n, fs))
    };
    let (strategy, warnings): (Box<dyn MimoStrategy>, usize) = match setup.method {
        MimoMethod::Conventional => {
            let s = MimoConventional::new(&smoothed()?, n, setup.pseudo_inverse)?;
            let w = s.warnings().len();
            (Box::new(s), w)
        }
        MimoMethod::Broyden => {
            let s = MimoBroyden::new(&smoothed()?, n, setup.pseudo_inverse)?;
            let w = s.warnings().len();
            (Box::new(s), w)
        }
        MimoMethod::Inverse => {
            let g = frf.inverse_estimate_bins(INVERSE_ESTIMATE_CUTOFF);
            (Box::new(MimoConventional::from_inverse_bins(&g, n)?), 0)
        }
        MimoMethod::Sysid => {
            let inverted = BlockCirculant::new(&smoothed()?, n)?.pseudo_inverse(setup.pseudo_inverse)?;
            let mut c_tilde = inverted.operator;
            let mut generator =
                PeriodicNoise::new(n, fs, &RandomSpec::white(setup.band.lo, setup.band.hi, setup.ident_rms))?;
            let x: Vec<Vec<f64>> = (0..system.n_inputs())
                .map(|c| generator.generate(&mut signal_rng(setup.ident_seed + c as u64)))
                .collect();
            let y = averaged_response_mimo(system, &x, setup.mode, setup.ident_repeats, setup.noise)?;
            let options = IdentOptions {
                degree: DegreeChoice::Fixed(setup.degree),
                selection: RecordSelection::Full,
                lowpass_hz: setup.noise.map(|_| (3.0 * setup.band.hi).min(0.49 * fs)),
                sample_rate: fs,
            };
            let strategy: Box<dyn MimoStrategy> = match &setup.sysid_structure {
                SysidStructure::Static(coupling) => {
                    let q = identify_response_nonlinearity(&x, &y, &mut c_tilde, &options, *coupling)?;
                    Box::new(MimoSystemIdentification::new(c_tilde, q)?)
                }
                SysidStructure::Transformed(structure) => {
                    let q = identify_transformed_nonlinearity(&x, &y, &mut c_tilde, &options, structure)?;
                    Box::new(MimoSystemIdentification::new(c_tilde, q)?)
                }
            };
            (strategy, inverted.warnings.len())
        }
    };
    Ok(BuiltMimoStrategy { strategy, frf, ill_conditioned_bins: warnings })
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

/// `convergence.csv`: `run,error_percent` (run 0 = 100%), as the SISO iteration writes it.
pub fn write_mimo_convergence_csv(path: &Path, outcome: &MimoOutcome) -> Result<()> {
    let mut text = String::from("run,error_percent\n");
    for (run, e) in outcome.error_percent().iter().enumerate() {
        text.push_str(&format!("{run},{e}\n"));
    }
    crate::fs_util::write_atomic(path, text.as_bytes())
}

/// What the MIMO report shows.
pub struct MimoReport<'a> {
    pub title: &'a str,
    pub configuration: Vec<(String, String)>,
    pub outcome: &'a MimoOutcome,
    pub response_names: &'a [String],
    pub fmu_name: &'a str,
    pub fmu_guid: &'a str,
}

/// Writes `convergence.svg` (total and per-channel error) and `report.html` into `dir`.
pub fn write_mimo_report(dir: &Path, r: &MimoReport) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let out = r.outcome;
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
    let (header, rows) = mimo_convergence_rows(out, r.response_names);
    report.push(Block::Table { caption: "fractional error per run, total and per channel".into(), header, rows });
    let total = out.error_percent();
    let per: Vec<Vec<f64>> = (0..r.response_names.len()).map(|c| out.channel_error_percent(c)).collect();
    let mut series = vec![ConvergenceSeries { label: out.strategy, error_percent: &total }];
    series.extend(r.response_names.iter().zip(&per).map(|(n, p)| ConvergenceSeries { label: n, error_percent: p }));
    let path = dir.join(super::report::CONVERGENCE_SVG);
    convergence::write_svg(&path, "convergence", &series)?;
    report.figure_from_file("Fractional error against run: total and per response channel.", &path)?;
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
