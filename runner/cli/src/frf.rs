//! `runner frf`: measure a rig's FRF, smooth it, write the table and the plot.

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use super::args::{checked_band, parse_band, positive};
use super::progress::spinner;
use runner_core::circulant_block::PseudoInverse;
use runner_core::frf::{FitConfig, FrfConfig, FrfMatrix, FrfMode, fit_rational, measure};
use runner_core::signal::{Band, MeasurementNoise, RandomSpec};
use runner_rig::rig::RigUnits;
use runner_rig::rig::{mass_hint, rig_mass};
use runner_rig::simulate::FmuSystem;
use runner_study::error::{Error, Result};
use runner_study::frf_files::{write_csv, write_spectra};
use runner_study::plot::frf::write_svg;
use runner_study::study::{
    DuffingLinear, ReportChannel, frf_fit_rows, ill_conditioned_raw_bins, measure_frf_matrix, periodic_measurement,
    provenance, text_table, write_frf_matrix_csv, write_frf_matrix_svg,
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
    /// Several channels: numerator order of the rational fit of every FRF-matrix entry (plot).
    #[arg(long, default_value_t = 3)]
    fit_num: usize,
    /// Several channels: denominator order of that fit.
    #[arg(long, default_value_t = 4)]
    fit_den: usize,
    /// FRF table to write (CSV); the plot goes beside it with extension .svg. On a rig with
    /// several channels: the FRF matrix table (|H| and phase per entry, multiple coherence per
    /// output, condition number) and the FRF-matrix figure (|H_ij| raw and fitted per entry,
    /// coherence, condition number, bins the pseudo-inverse would regularise marked). The
    /// spectra go beside it as `<stem>.frf.json`, for `runner iterate --frf`.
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
    if rig.config.drive.len() != 1 || rig.config.response.len() != 1 {
        return run_matrix(args, &mut system, band, frame_len, quiet);
    }
    let mode = match args.mode {
        FrfModeArg::Periodic => FrfMode::PeriodicRandom { lead_in: 2 },
        FrfModeArg::Continuous => FrfMode::ContinuousRandom { overlap: 0.5, settle: frame_len },
    };
    let cfg = FrfConfig {
        excitation: RandomSpec::white(band.lo, band.hi, args.rms),
        frame_len,
        frames: args.frames,
        mode,
        seed: args.seed,
        noise: args.noise.map(|level| MeasurementNoise { level, seed: args.noise_seed, reference_rms: None }),
        input: 0,
        output: 0,
    };
    let progress = spinner(format!("measuring the FRF: {} frames of {frame_len} samples", args.frames), quiet);
    let frf = measure(&mut system, &cfg);
    progress.finish_and_clear();
    let frf = frf?;
    let spectra = spectra_path(&args.out);
    let matrix = FrfMatrix::from_single(&frf).ok_or_else(|| Error::invalid("the FRF has no band"))?;
    let measurement = format!(
        "{} {:?} frames of {frame_len} samples, seed {}{}",
        args.frames,
        args.mode,
        args.seed,
        args.noise.map(|z| format!(", measurement noise {z} seed {}", args.noise_seed)).unwrap_or_default()
    );
    let units = RigUnits::new(&rig, system.fmu().description())?;
    write_spectra(&matrix, &spectra, &provenance(&system, &units, args.rms, measurement))?;
    let model = fit_rational(&frf, &FitConfig::default())?;
    write_csv(&args.out, &frf, Some(&model))?;
    let svg = args.out.with_extension("svg");
    let md = system.fmu().description();
    let linear = DuffingLinear::of_rig(&rig, md);
    let units = (rig.config.response[0].unit.as_deref(), rig.config.drive[0].unit.as_deref());
    match linear {
        Some(lin) => write_svg(&svg, &frf, Some(&model), Some(&lin.sampled_frf(rig.config.sample_rate)), units)?,
        None => write_svg(&svg, &frf, Some(&model), None, units)?,
    }
    if quiet {
        return Ok(());
    }
    println!(
        "FRF of {} ({}): H1 of {} {:?} frames of {frame_len} samples, drive rms {}, band {}–{} Hz{}",
        rig.path.display(),
        md.model_name,
        args.frames,
        args.mode,
        args.rms,
        band.lo,
        band.hi,
        args.noise.map(|n| format!(", noise {n}")).unwrap_or_default()
    );
    println!("wrote {}, {} and {} (iterate --frf reuses it)", args.out.display(), svg.display(), spectra.display());
    let mass = rig_mass(&rig, md);
    let (header, rows) = frf_fit_rows(&model, mass);
    print!("{}", text_table(&header, &rows));
    if mass.is_none() {
        println!("({})", mass_hint(&rig, md));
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

/// The FRF matrix of a rig with several channels: every drive excited at once with its own
/// periodic-noise stream, H1 = Syx Sxx⁻¹ per bin.
fn run_matrix(args: &FrfArgs, system: &mut FmuSystem, band: Band, frame_len: usize, quiet: bool) -> Result<()> {
    let rig = system.rig().clone();
    if args.mode != FrfModeArg::Periodic {
        return Err(Error::invalid(format!(
            "--mode continuous is not supported on rigs with several channels ({} has {} drive and {} response \
             channels); use --mode periodic",
            rig.path.display(),
            rig.config.drive.len(),
            rig.config.response.len()
        )));
    }
    let inputs: Vec<String> = rig.config.drive.iter().map(|c| c.name.clone()).collect();
    let outputs: Vec<String> = rig.config.response.iter().map(|c| c.name.clone()).collect();
    if args.frames < inputs.len() {
        return Err(Error::invalid(format!(
            "--frames {}: an FRF matrix of {} drive channels needs at least {} frames",
            args.frames,
            inputs.len(),
            inputs.len()
        )));
    }
    let noise = args.noise.map(|level| MeasurementNoise { level, seed: args.noise_seed, reference_rms: None });
    let progress = spinner(format!("measuring the FRF matrix: {} frames of {frame_len} samples", args.frames), quiet);
    let frf = measure_frf_matrix(system, frame_len, band, args.rms, args.frames, args.seed, noise);
    progress.finish_and_clear();
    let frf = frf?;
    write_frf_matrix_csv(&args.out, &frf, &inputs, &outputs)?;
    let spectra = spectra_path(&args.out);
    let measurement = periodic_measurement(args.frames, frame_len, args.seed, args.noise.map(|z| (z, args.noise_seed)));
    let units = RigUnits::new(&rig, system.fmu().description())?;
    write_spectra(&frf, &spectra, &provenance(system, &units, args.rms, measurement))?;
    let fit =
        frf.fit_rational(&FitConfig { num_order: args.fit_num, den_order: args.fit_den, ..FitConfig::default() })?;
    let marked = ill_conditioned_raw_bins(&frf, PseudoInverse::default());
    let drives: Vec<ReportChannel> =
        rig.config.drive.iter().map(|c| ReportChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let responses: Vec<ReportChannel> =
        rig.config.response.iter().map(|c| ReportChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let svg = args.out.with_extension("svg");
    write_frf_matrix_svg(&svg, &frf, Some(&fit), &drives, &responses, &marked)?;
    if quiet {
        return Ok(());
    }
    let bins: Vec<usize> = frf.band_bins().collect();
    let conditions: Vec<f64> = bins.iter().map(|&l| frf.condition(l)).collect();
    let (lo, hi) = conditions.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &c| (a.min(c), b.max(c)));
    println!(
        "FRF matrix of {} ({} outputs × {} inputs): H1 of {} periodic frames of {frame_len} samples, drive rms {} \
         per channel, band {}–{} Hz{}",
        rig.path.display(),
        outputs.len(),
        inputs.len(),
        args.frames,
        args.rms,
        band.lo,
        band.hi,
        args.noise.map(|n| format!(", noise {n}")).unwrap_or_default()
    );
    for (o, name) in outputs.iter().enumerate() {
        let worst = bins.iter().map(|&l| frf.multiple_coherence(o, l)).fold(1.0, f64::min);
        println!("lowest multiple coherence of {name}: {worst:.6}");
    }
    println!(
        "condition number over the band: {lo:.3}..{hi:.3}; {} bins the pseudo-inverse (cutoff 1e-3 σ_max, warning \
         from 100) would regularise or warn about",
        marked.len()
    );
    println!("wrote {}, {} and {} (iterate --frf reuses it)", args.out.display(), svg.display(), spectra.display());
    Ok(())
}
