//! `runner frf`: measure a rig's FRF (matrix; 1 × 1 on one channel), smooth every entry, write
//! the table, the figure and the spectra.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use super::args::{checked_band, parse_band, positive};
use super::progress::spinner;
use runner_core::circulant_block::PseudoInverse;
use runner_core::frf::{FitConfig, FrfConfig, FrfMatrix, FrfMode, measure};
use runner_core::signal::{Band, MeasurementNoise, RandomSpec};
use runner_rig::rig::RigUnits;
use runner_rig::rig::{mass_hint, rig_mass};
use runner_rig::simulate::FmuSystem;
use runner_study::error::{Error, Result};
use runner_study::frf_files::{write_csv, write_spectra};
use runner_study::study::{
    DuffingLinear, ReportChannel, fit_orders, frf_fit_rows, ill_conditioned_raw_bins, measure_frf_matrix,
    periodic_measurement, provenance, text_table, write_frf_svg,
};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FrfModeArg {
    /// A new periodic realisation per frame, two lead-in periods discarded; no window.
    Periodic,
    /// One long random record from rest, Hann-windowed frames with 50% overlap.
    Continuous,
}

#[derive(Debug, Args)]
pub struct FrfArgs {
    /// Rig YAML.
    #[arg(long)]
    rig: PathBuf,
    /// Drive rms of the band-limited white excitation.
    #[arg(long, default_value_t = 0.1)]
    rms: f64,
    /// Frames averaged.
    #[arg(long, default_value_t = 10)]
    frames: usize,
    /// Samples per frame [default: the rig's record_length].
    #[arg(long)]
    frame_len: Option<usize>,
    /// Excitation and fit band LO:HI in Hz.
    #[arg(long, default_value = "0.1:5", value_parser = parse_band)]
    band: Band,
    /// Excitation seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Measurement noise on the response: noise rms / response rms.
    #[arg(long)]
    noise: Option<f64>,
    /// Seed of the measurement noise (independent of the excitation's).
    #[arg(long, default_value_t = 5)]
    noise_seed: u64,
    #[arg(long, value_enum, default_value_t = FrfModeArg::Periodic)]
    mode: FrfModeArg,
    /// Numerator order of the rational fit of every FRF entry [default: the denominator's less
    /// one: 1 on a one-channel rig (the paper's), 3 on two responses], as `runner iterate`.
    #[arg(long)]
    fit_num: Option<usize>,
    /// Denominator order of that fit [default: 2 × the response channels].
    #[arg(long)]
    fit_den: Option<usize>,
    /// FRF table to write (CSV: |H| and phase of H1 and of the fit per entry, multiple coherence
    /// per output, condition number, at every excited bin); the figure goes beside it with
    /// extension .svg (|H_ij| and phase, raw and fitted, per entry; coherence; with several
    /// entries the condition number, bins the pseudo-inverse would regularise marked), the
    /// spectra as `<stem>.frf.json`, for `runner iterate --frf`.
    #[arg(long)]
    out: PathBuf,
}

/// The spectra file beside the table: `frf.csv` → `frf.frf.json`.
fn spectra_path(out: &Path) -> PathBuf {
    out.with_extension("frf.json")
}

pub fn run(args: &FrfArgs, quiet: bool) -> Result<()> {
    let mut system = FmuSystem::from_rig_file(&args.rig)?;
    let rig = system.rig().clone();
    let band = checked_band(args.band, &rig)?;
    positive("--rms", args.rms)?;
    if args.frames == 0 {
        return Err(Error::invalid("--frames must be at least 1"));
    }
    let frame_len = args.frame_len.unwrap_or(rig.config.record_length);
    let inputs: Vec<String> = rig.config.drive.iter().map(|c| c.name.clone()).collect();
    let outputs: Vec<String> = rig.config.response.iter().map(|c| c.name.clone()).collect();
    let one_entry = inputs.len() == 1 && outputs.len() == 1;
    if args.mode != FrfModeArg::Periodic && !one_entry {
        return Err(Error::invalid(format!(
            "--mode continuous is not supported on rigs with several channels ({} has {} drive and {} response \
             channels); use --mode periodic",
            rig.path.display(),
            inputs.len(),
            outputs.len()
        )));
    }
    if args.frames < inputs.len() {
        return Err(Error::invalid(format!(
            "--frames {}: an FRF matrix of {} drive channels needs at least {} frames",
            args.frames,
            inputs.len(),
            inputs.len()
        )));
    }
    let noise = args.noise.map(|level| MeasurementNoise { level, seed: args.noise_seed, reference_rms: None });
    let progress = spinner(format!("measuring the FRF: {} frames of {frame_len} samples", args.frames), quiet);
    let frf = match args.mode {
        FrfModeArg::Periodic => {
            measure_frf_matrix(&mut system, frame_len, band, args.rms, args.frames, args.seed, noise)
        }
        FrfModeArg::Continuous => continuous(&mut system, frame_len, band, args, noise),
    };
    progress.finish_and_clear();
    let frf = frf?;
    let spectra = spectra_path(&args.out);
    let measurement = match args.mode {
        FrfModeArg::Periodic => {
            periodic_measurement(args.frames, frame_len, args.seed, args.noise.map(|z| (z, args.noise_seed)))
        }
        FrfModeArg::Continuous => format!(
            "{} continuous Hann-windowed frames of {frame_len} samples (50% overlap, one frame settled), seed {}{}",
            args.frames,
            args.seed,
            args.noise.map(|z| format!(", measurement noise {z} seed {}", args.noise_seed)).unwrap_or_default()
        ),
    };
    let md = system.fmu().description();
    let units = RigUnits::new(&rig, md)?;
    write_spectra(&frf, &spectra, &provenance(&system, &units, args.rms, measurement))?;
    let (num_order, den_order) = fit_orders(outputs.len(), args.fit_num, args.fit_den);
    let fit = frf.fit_rational(&FitConfig { num_order, den_order, ..FitConfig::default() })?;
    write_csv(&args.out, &frf, Some(&fit), &inputs, &outputs)?;
    let marked = ill_conditioned_raw_bins(&frf, PseudoInverse::default());
    let drives: Vec<ReportChannel> =
        rig.config.drive.iter().map(|c| ReportChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let responses: Vec<ReportChannel> =
        rig.config.response.iter().map(|c| ReportChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let svg = args.out.with_extension("svg");
    let linear = DuffingLinear::of_rig(&rig, md);
    write_frf_svg(&svg, &frf, Some(&fit), linear, (&drives, &responses), &marked)?;
    if quiet {
        return Ok(());
    }
    let mode = match args.mode {
        FrfModeArg::Periodic => "periodic",
        FrfModeArg::Continuous => "continuous",
    };
    println!(
        "FRF of {} ({}, {} outputs × {} inputs): H1 of {} {mode} frames of {frame_len} samples, drive rms {} per \
         channel, band {}–{} Hz{}",
        rig.path.display(),
        md.model_name,
        outputs.len(),
        inputs.len(),
        args.frames,
        args.rms,
        band.lo,
        band.hi,
        args.noise.map(|n| format!(", noise {n}")).unwrap_or_default()
    );
    let bins: Vec<usize> = frf.band_bins().collect();
    for (o, name) in outputs.iter().enumerate() {
        let worst = bins.iter().map(|&l| frf.multiple_coherence(o, l)).fold(1.0, f64::min);
        println!("lowest coherence of {name}: {worst:.6}");
    }
    if !one_entry {
        let (lo, hi) =
            bins.iter().map(|&l| frf.condition(l)).fold((f64::INFINITY, 0.0f64), |(a, b), c| (a.min(c), b.max(c)));
        println!(
            "condition number over the band: {lo:.3}..{hi:.3}; {} bins the pseudo-inverse (cutoff 1e-3 σ_max, \
             warning from 100) would regularise or warn about",
            marked.len()
        );
    }
    println!("wrote {}, {} and {} (iterate --frf reuses it)", args.out.display(), svg.display(), spectra.display());
    if one_entry {
        let mass = rig_mass(&rig, md);
        let (header, rows) = frf_fit_rows(fit.entry(0, 0), mass);
        print!("{}", text_table(&header, &rows));
        if mass.is_none() {
            println!("({})", mass_hint(&rig, md));
        }
    }
    if let Some(lin) = linear {
        println!(
            "linear Duffing from the rig parameters: f_n = {:.5} Hz, zeta = {:.5}, k = {:.3} N/m, c = {:.3} N s/m",
            lin.natural_frequency_hz(),
            lin.damping_ratio(),
            lin.k,
            lin.c
        );
    }
    Ok(())
}

/// A one-channel FRF from one long random record from rest: Hann-windowed frames with 50%
/// overlap after one frame of settling, as the 1 × 1 matrix.
fn continuous(
    system: &mut FmuSystem,
    frame_len: usize,
    band: Band,
    args: &FrfArgs,
    noise: Option<MeasurementNoise>,
) -> Result<FrfMatrix> {
    let cfg = FrfConfig {
        excitation: RandomSpec::white(band.lo, band.hi, args.rms),
        frame_len,
        frames: args.frames,
        mode: FrfMode::ContinuousRandom { overlap: 0.5, settle: frame_len },
        seed: args.seed,
        noise,
        input: 0,
        output: 0,
    };
    FrfMatrix::from_single(&measure(system, &cfg)?).ok_or_else(|| Error::invalid("the FRF has no band"))
}
