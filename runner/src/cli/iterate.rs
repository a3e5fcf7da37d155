//! `runner iterate`: measure what the method needs, iterate, write records, plots and a report.
//! Rigs with one drive and one response take the SISO path here; others the MIMO path in
//! [`mimo`].

mod mimo;
mod options;

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};

use super::Mode;
use super::args::{beside, channel, checked_band, parse_band, parse_degree, parse_window, positive, read_record};
use super::progress::{RunProgress, spinner};
use crate::error::{Error, Result};
use crate::ident::{DegreeChoice, RecordSelection};
use crate::iterate::{GainPolicy, IterationConfig, iterate_with_progress, resume_with_progress};
use crate::rig::StartValue;
use crate::rpc3::{self, WriteOptions};
use crate::signal::{Band, MeasurementNoise, rms};
use crate::simulate::FmuSystem;
use crate::study::{
    DuffingLinear, IdentExcitation, IterationReport, Method, StudySetup, build_strategy, coefficient_rows,
    convergence_rows, rig_mass, text_table, write_iteration_report,
};
use crate::system::RunMode;
use crate::time_history::{Channel, TimeHistory};

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum IdentArg {
    /// A sine (--ident-amplitude, --ident-frequency moved to whole periods in the record).
    Sine,
    /// Band-limited periodic noise over the band (--ident-rms, --ident-seed).
    Random,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum RecordArg {
    /// Every sample.
    Full,
    /// 10% trimmed at each end (the paper's reduced record).
    Reduced,
}

#[derive(Debug, Args)]
pub struct IterateArgs {
    /// Rig YAML (one drive and one response channel: SISO; several: MIMO).
    #[arg(long)]
    rig: PathBuf,
    /// Target CSV (time + the rig's response channels), e.g. from `runner target`.
    #[arg(long)]
    target: PathBuf,
    #[arg(long, value_enum)]
    method: Method,
    /// Gain λ (eq. 4); with --line-search the largest gain tried.
    #[arg(long, default_value_t = 0.5)]
    gain: f64,
    /// Most runs.
    #[arg(long, default_value_t = 9)]
    runs: usize,
    /// Stop when the fractional error falls below this (1e-3 is 0.1%).
    #[arg(long, default_value_t = 1e-3)]
    tol: f64,
    /// Measurement noise: noise rms / target rms (the paper's definition), on every measured
    /// response (FRF, identification, iteration).
    #[arg(long)]
    noise: Option<f64>,
    #[arg(long, default_value_t = 5)]
    noise_seed: u64,
    /// Backtracking line search on the gain (a separate method from fixed λ).
    #[arg(long)]
    line_search: bool,
    /// Stop once the error has grown this many runs in a row (near the noise floor growth does
    /// not count).
    #[arg(long, default_value_t = 3)]
    divergence_runs: usize,
    /// Periodic steady state (two lead-in periods) or transient from rest.
    #[arg(long, value_enum, default_value_t = Mode::Periodic)]
    mode: Mode,
    /// Continue from the last completed run recorded in --out.
    #[arg(long)]
    resume: bool,
    /// The target's band LO:HI in Hz: FRF excitation and fit, drive band.
    #[arg(long, default_value = "0.1:5", value_parser = parse_band)]
    band: Band,
    /// FRF drive rms for conventional and Broyden [default: the rms of the drive beside the
    /// target (<stem>.drive.csv), else the target's rms]; sysid always uses --sysid-frf-rms.
    #[arg(long)]
    frf_rms: Option<f64>,
    /// The low-amplitude FRF level of sysid [default: 0.1; MIMO: 0.1 × the full level].
    #[arg(long)]
    sysid_frf_rms: Option<f64>,
    #[arg(long, default_value_t = 10)]
    frf_frames: usize,
    /// Numerator order of the rational fit smoothing the FRF (every entry of an FRF matrix)
    /// [default: 1 on a one-channel rig (the paper's), 3 on others].
    #[arg(long)]
    fit_num: Option<usize>,
    /// Denominator order of that fit [default: 2 on a one-channel rig, 4 on others].
    #[arg(long)]
    fit_den: Option<usize>,
    #[arg(long, default_value_t = 1000)]
    frf_seed: u64,
    /// Identification excitation for sysid [default: sine; MIMO: random]. On a rig with several
    /// drives, sine drives every channel at the same frequency, channel c at phase c·180°/drives.
    #[arg(long, value_enum)]
    ident: Option<IdentArg>,
    /// Sine amplitude [default: 2.0; MIMO: √2 × the full level, so the sine's rms is the target
    /// drive's].
    #[arg(long)]
    ident_amplitude: Option<f64>,
    /// Sine frequency in Hz, moved to whole periods in the record [default: 1.4].
    #[arg(long)]
    ident_frequency: Option<f64>,
    /// Identification noise rms [default: 1.0; MIMO (per drive channel): the full level].
    #[arg(long)]
    ident_rms: Option<f64>,
    /// Seed of the identification noise [default: 99] (MIMO: drive c uses seed + c).
    #[arg(long)]
    ident_seed: Option<u64>,
    /// Identification runs averaged [default: 5].
    #[arg(long)]
    ident_repeats: Option<usize>,
    /// Samples the nonlinearity is fitted on [default: reduced; MIMO: full].
    #[arg(long, value_enum)]
    ident_record: Option<RecordArg>,
    /// Polynomial degree of q, or `auto` (lowest BIC up to 7) [default: 3].
    #[arg(long, value_parser = parse_degree)]
    degree: Option<DegreeChoice>,
    /// MIMO sysid: fit q in the coordinates of this response channel and its rate (d/dt), each
    /// shaped by the identity and a double integral, instead of static polynomials of every
    /// response (e.g. `travel` on the quarter car, whose damper is a function of travel rate).
    #[arg(long, value_name = "CHANNEL")]
    sysid_rate_of: Option<String>,
    /// Time-history window T0:T1 in seconds for the report.
    #[arg(long, default_value = "0:8", value_parser = parse_window)]
    window: (f64, f64),
    /// Output directory: run records, convergence.csv, best_drive.drv, figures, report.html.
    #[arg(long)]
    out: PathBuf,
}

/// The full-level FRF rms: given, else the drive's beside the target, else the target's.
fn full_level_rms(
    args: &IterateArgs,
    target: &[f64],
    drive_name: &str,
    rig: &crate::rig::Rig,
) -> Result<(f64, String)> {
    if let Some(r) = args.frf_rms {
        return Ok((positive("--frf-rms", r)?, "--frf-rms".into()));
    }
    let drive_path = beside(&args.target, ".drive.csv");
    if drive_path.exists() {
        let record = read_record(&drive_path, "target drive", rig)?;
        return Ok((rms(channel(&record, &drive_path, drive_name)?), format!("rms of {}", drive_path.display())));
    }
    Ok((rms(target), "rms of the target (no drive file beside it)".into()))
}

fn parameters_text(rig: &crate::rig::Rig) -> String {
    let text: Vec<String> = rig
        .config
        .parameters
        .iter()
        .map(|(k, v)| match v {
            StartValue::Number(x) => format!("{k} = {x}"),
            StartValue::Boolean(b) => format!("{k} = {b}"),
        })
        .collect();
    if text.is_empty() { "FMU start values".into() } else { text.join(", ") }
}

fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

pub fn run(args: &IterateArgs, quiet: bool) -> Result<()> {
    let mut system = FmuSystem::from_rig_file(&args.rig)?;
    let rig = system.rig().clone();
    let band = checked_band(args.band, &rig)?;
    positive("--gain", args.gain)?;
    if args.runs == 0 {
        return Err(Error::invalid("--runs must be at least 1"));
    }
    if same_file(&args.target, &args.out.join("target.csv")) {
        return Err(Error::invalid(format!(
            "--target {} is the record {} writes into --out; copy it elsewhere first",
            args.target.display(),
            "target.csv"
        )));
    }
    if args.resume && !args.out.join("convergence.csv").exists() {
        return Err(Error::invalid(format!(
            "--resume: {} holds no iteration records (no convergence.csv)",
            args.out.display()
        )));
    }
    let one_channel = rig.config.drive.len() == 1 && rig.config.response.len() == 1;
    options::check_applicable(args, one_channel)?;
    if !one_channel {
        return mimo::run(args, system, band, quiet);
    }
    let (drive_ch, response_ch) = (&rig.config.drive[0], &rig.config.response[0]);
    let record = read_record(&args.target, "target", &rig)?;
    let target = channel(&record, &args.target, &response_ch.name)?.to_vec();
    let n = target.len();
    let fs = rig.config.sample_rate;
    let mode = match args.mode {
        Mode::Periodic => RunMode::Periodic { lead_in: 2 },
        Mode::Transient => RunMode::Transient,
    };
    let method = args.method;
    let (full_rms, full_rms_source) = full_level_rms(args, &target, &drive_ch.name, &rig)?;
    let noise =
        args.noise.map(|level| MeasurementNoise { level, seed: args.noise_seed, reference_rms: Some(rms(&target)) });
    let mut setup = StudySetup::paper(method, band, mode, full_rms);
    if method == Method::Sysid {
        setup.frf_rms = positive("--sysid-frf-rms", args.sysid_frf_rms.unwrap_or(0.1))?;
    }
    setup.frf_frames = args.frf_frames;
    setup.frf_seed = args.frf_seed;
    setup.noise = noise;
    setup.fit_orders = (args.fit_num.unwrap_or(1), args.fit_den.unwrap_or(2));
    setup.ident = match options::ident_arg(args, true) {
        IdentArg::Sine => IdentExcitation::Sine {
            amplitude: args.ident_amplitude.unwrap_or(2.0),
            frequency_hz: args.ident_frequency.unwrap_or(1.4),
        },
        IdentArg::Random => {
            IdentExcitation::Random { rms: args.ident_rms.unwrap_or(1.0), seed: args.ident_seed.unwrap_or(99) }
        }
    };
    setup.ident_repeats = args.ident_repeats.unwrap_or(5);
    setup.hold = Some(system.hold());
    setup.degree = args.degree.unwrap_or(DegreeChoice::Fixed(3));
    setup.selection = match args.ident_record.unwrap_or(RecordArg::Reduced) {
        RecordArg::Full => RecordSelection::Full,
        RecordArg::Reduced => RecordSelection::Trim { fraction: 0.1 },
    };

    let what = if method == Method::Sysid {
        "measuring the low-amplitude FRF and identifying the nonlinearity"
    } else {
        "measuring the FRF"
    };
    let progress = spinner(what, quiet);
    let built = build_strategy(&mut system, n, &setup);
    progress.finish_and_clear();
    let mut built = built?;

    let mut config = IterationConfig::new(band, mode);
    config.gain = args.gain;
    config.gain_policy =
        if args.line_search { GainPolicy::Backtracking { min_gain: args.gain / 16.0 } } else { GainPolicy::Fixed };
    config.max_runs = args.runs;
    config.tolerance = args.tol;
    config.divergence_runs = args.divergence_runs;
    config.noise = noise;
    config.drive_limit = Some(drive_ch.limits.peak);
    config.out_dir = Some(args.out.clone());
    let bar = RunProgress::new(args.runs, quiet);
    let mut on_run = |r: &crate::iterate::RunRecord| bar.update(r);
    let outcome = if args.resume {
        resume_with_progress(&mut system, &target, built.strategy.as_mut(), &config, &mut on_run)
    } else {
        iterate_with_progress(&mut system, &target, built.strategy.as_mut(), &config, &mut on_run)
    };
    bar.finish();
    let outcome = outcome?;

    let drv = args.out.join("best_drive.drv");
    let history = TimeHistory::new(
        1.0 / fs,
        vec![Channel::new(&drive_ch.name, drive_ch.unit.clone().unwrap_or_default(), outcome.best_drive.clone())],
    )?;
    let written = rpc3::write(&drv, &history, &WriteOptions::default())?;

    let md = system.fmu().description();
    let linear = DuffingLinear::of_rig(&rig, md);
    let ident = built.identification.as_ref();
    let mut configuration = vec![
        ("rig".to_owned(), rig.path.display().to_string()),
        ("FMU".to_owned(), format!("{} ({})", rig.fmu_path.display(), md.model_name)),
        ("hold".to_owned(), format!("{:?}", system.hold())),
        ("sample rate".to_owned(), format!("{fs} Hz")),
        ("parameters".to_owned(), parameters_text(&rig)),
        ("target".to_owned(), format!("{} ({n} samples, rms {:.4})", args.target.display(), rms(&target))),
        ("mode".to_owned(), format!("{mode:?}")),
        ("band".to_owned(), format!("{}–{} Hz", band.lo, band.hi)),
        (
            "method".to_owned(),
            format!("{}{}", method.name(), if args.line_search { " with backtracking line search" } else { "" }),
        ),
        ("gain λ".to_owned(), args.gain.to_string()),
        (
            "runs, tolerance, divergence guard".to_owned(),
            format!("{}, {}, {} growing runs", args.runs, args.tol, args.divergence_runs),
        ),
        ("resumed".to_owned(), args.resume.to_string()),
        (
            "FRF".to_owned(),
            format!(
                "{} periodic frames at drive rms {} ({}), seed {}",
                setup.frf_frames,
                setup.frf_rms,
                if method == Method::Sysid { "low level" } else { full_rms_source.as_str() },
                setup.frf_seed
            ),
        ),
        (
            "measurement noise".to_owned(),
            noise.map_or("none".to_owned(), |z| format!("{} of the target rms, seed {}", z.level, z.seed)),
        ),
    ];
    if let Some(id) = ident {
        configuration.push((
            "identification".to_owned(),
            format!(
                "{:?}, {} runs averaged, {:?}, degree {:?}",
                id.excitation, setup.ident_repeats, id.options.selection, setup.degree
            ),
        ));
        if let Some(f) = id.frequency_hz {
            configuration
                .push(("identification sine frequency".to_owned(), format!("{f} Hz (whole periods in {n} samples)")));
        }
    }
    let report = write_iteration_report(
        &args.out,
        &IterationReport {
            title: &format!("Drive iteration: {} on {}", method.name(), rig.path.display()),
            configuration,
            outcome: &outcome,
            target: &target,
            sample_rate: fs,
            frf: &built.frf,
            identification: ident,
            linear,
            mass: rig_mass(&rig, md),
            fmu_name: &md.model_name,
            fmu_guid: &md.guid,
            window_s: args.window,
        },
    )?;
    if quiet {
        return Ok(());
    }
    if let Some(id) = ident {
        if let Some(f) = id.frequency_hz {
            println!(
                "identification sine: {} Hz asked, {f} Hz used (whole periods in {n} samples)",
                args.ident_frequency.unwrap_or(1.4)
            );
        }
        println!("identified nonlinearity q(y) (paper Tables 1, 3):");
        let (h, rows) = coefficient_rows(&id.nonlinearity);
        print!("{}", text_table(&h, &rows));
    }
    println!("convergence ({}, λ = {}, {:?}):", outcome.strategy, args.gain, mode);
    let (h, rows) = convergence_rows(&outcome);
    print!("{}", text_table(&h, &rows));
    println!(
        "stopped: {:?}; best run {} at {:.4}%",
        outcome.stop,
        outcome.best_run,
        100.0 * outcome.runs[outcome.best_run - 1].error
    );
    let ch = &written.channels[0];
    println!(
        "best drive -> {} (16-bit, scale {:.4e}, quantisation max {:.3e}, rms {:.3e} {})",
        drv.display(),
        ch.scale,
        ch.max_abs_error,
        ch.rms_error,
        drive_ch.unit.as_deref().unwrap_or("")
    );
    println!("records -> {}; report -> {}", args.out.display(), report.display());
    Ok(())
}
