//! `runner iterate` on a rig with several drive or response channels: the FRF matrix, a MIMO
//! strategy, the iteration (records, resume, line search as on one channel), best_drive.drv
//! and report.html.

use super::super::Mode;
use super::super::args::{beside, positive, read_record};
use super::super::progress::{RunProgress, spinner};
use super::{IdentArg, IterateArgs, RecordArg, parameters_text};
use crate::circulant_block::PseudoInverse;
use crate::error::{Error, Result};
use crate::ident::{DegreeChoice, RecordSelection};
use crate::iterate::MimoRunRecord;
use crate::iterate::mimo::{SysidStructure, displacement_and_rate};
use crate::iterate::{ChannelNames, Column, Executor, GainPolicy, IterationConfig, RunRecord};
use crate::rpc3::{self, WriteOptions};
use crate::signal::{Band, MeasurementNoise, rms};
use crate::simulate::FmuSystem;
use crate::study::{
    IdentExcitation, Method, MimoChannel, MimoReport, MimoSetup, build_mimo_strategy, mimo_coefficient_rows,
    mimo_convergence_rows, text_table, write_mimo_report,
};
use crate::system::RunMode;
use crate::time_history::{Channel, TimeHistory};

/// Rms over every sample of every channel.
fn pooled_rms(channels: &[Vec<f64>]) -> f64 {
    let (sum, count) = channels.iter().flatten().fold((0.0, 0usize), |(s, c), v| (s + v * v, c + 1));
    if count == 0 { 0.0 } else { (sum / count as f64).sqrt() }
}

/// The identification drive from the `--ident*` options: random by default (per-channel noise
/// at the full level), a sine (amplitude √2 × the full level, so its rms is the target drive's)
/// with `--ident sine` (options that do not apply were refused by `options::check_applicable`).
fn ident_excitation(args: &IterateArgs, full_rms: f64) -> Result<IdentExcitation> {
    match super::options::ident_arg(args, false) {
        IdentArg::Random => Ok(IdentExcitation::Random {
            rms: positive("--ident-rms", args.ident_rms.unwrap_or(full_rms))?,
            seed: args.ident_seed.unwrap_or(99),
        }),
        IdentArg::Sine => Ok(IdentExcitation::Sine {
            amplitude: positive("--ident-amplitude", args.ident_amplitude.unwrap_or(2f64.sqrt() * full_rms))?,
            frequency_hz: positive("--ident-frequency", args.ident_frequency.unwrap_or(1.4))?,
        }),
    }
}

pub(super) fn run(args: &IterateArgs, mut system: FmuSystem, band: Band, quiet: bool) -> Result<()> {
    let rig = system.rig().clone();
    let method = args.method;
    let response_names: Vec<String> = rig.config.response.iter().map(|c| c.name.clone()).collect();
    let drive_names: Vec<String> = rig.config.drive.iter().map(|c| c.name.clone()).collect();
    let record = read_record(&args.target, "target", &rig)?;
    let names: Vec<&str> = response_names.iter().map(String::as_str).collect();
    let target = record.columns(&args.target, &names)?;
    let n = target[0].len();
    let fs = rig.config.sample_rate;
    let mode = match args.mode {
        Mode::Periodic => RunMode::Periodic { lead_in: 2 },
        Mode::Transient => RunMode::Transient,
    };
    let (full_rms, full_rms_source) = match args.frf_rms {
        Some(r) => (positive("--frf-rms", r)?, "--frf-rms".to_owned()),
        None => {
            let drive_path = beside(&args.target, ".drive.csv");
            if !drive_path.exists() {
                return Err(Error::invalid(format!(
                    "no drive file {} beside the target: give --frf-rms (the drive rms per channel)",
                    drive_path.display()
                )));
            }
            let drive = read_record(&drive_path, "target drive", &rig)?;
            let names: Vec<&str> = drive_names.iter().map(String::as_str).collect();
            (pooled_rms(&drive.columns(&drive_path, &names)?), format!("rms of {}", drive_path.display()))
        }
    };
    let frf_rms = match method {
        Method::Sysid => positive("--sysid-frf-rms", args.sysid_frf_rms.unwrap_or(0.1 * full_rms))?,
        _ => full_rms,
    };
    let degree = args.degree.unwrap_or(DegreeChoice::Fixed(3));
    let ident = ident_excitation(args, full_rms)?;
    let noise = args.noise.map(|level| MeasurementNoise { level, seed: args.noise_seed, reference_rms: None });
    let sysid_structure = match &args.sysid_rate_of {
        None => SysidStructure::default(),
        Some(name) => {
            let channel = response_names.iter().position(|r| r == name).ok_or_else(|| {
                Error::invalid(format!("--sysid-rate-of: no response channel '{name}' (rig has {response_names:?})"))
            })?;
            let DegreeChoice::Fixed(degree) = degree else {
                return Err(Error::invalid("--degree auto does not apply to --sysid-rate-of; give a degree"));
            };
            SysidStructure::Transformed(displacement_and_rate(channel, response_names.len(), degree, band, fs)?)
        }
    };
    let setup = MimoSetup {
        method,
        band,
        mode,
        frf_rms,
        frf_frames: args.frf_frames,
        frf_seed: args.frf_seed,
        fit_orders: (args.fit_num.unwrap_or(3), args.fit_den.unwrap_or(4)),
        noise,
        ident,
        ident_repeats: args.ident_repeats.unwrap_or(5),
        ident_selection: match args.ident_record.unwrap_or(RecordArg::Full) {
            RecordArg::Full => RecordSelection::Full,
            RecordArg::Reduced => RecordSelection::Trim { fraction: 0.1 },
        },
        degree,
        sysid_structure,
        pseudo_inverse: PseudoInverse::default(),
    };
    let progress = spinner(format!("measuring the {} × {} FRF matrix", response_names.len(), drive_names.len()), quiet);
    let built = build_mimo_strategy(&mut system, n, &setup);
    progress.finish_and_clear();
    let mut built = built?;

    let mut config = IterationConfig::new(band, mode);
    config.gain = args.gain;
    config.max_runs = args.runs;
    config.tolerance = args.tol;
    config.divergence_runs = args.divergence_runs;
    config.noise = noise;
    config.gain_policy =
        if args.line_search { GainPolicy::Backtracking { min_gain: args.gain / 16.0 } } else { GainPolicy::Fixed };
    config.drive_limit = rig.config.drive.iter().map(|c| c.limits.peak).reduce(f64::min);
    config.out_dir = Some(args.out.clone());
    config.channel_names = Some(ChannelNames {
        drives: rig.config.drive.iter().map(|c| Column::new(&c.name, c.unit.as_deref())).collect(),
        responses: rig.config.response.iter().map(|c| Column::new(&c.name, c.unit.as_deref())).collect(),
    });
    let bar = RunProgress::new(args.runs, quiet);
    let mut on_run = |r: &MimoRunRecord| bar.update(&RunRecord::from(r));
    let executor = Executor::new(&mut system, &target, built.strategy.as_mut(), &config)?.with_progress(&mut on_run);
    let outcome = if args.resume { executor.resume() } else { executor.run() };
    bar.finish();
    let outcome = outcome?;

    // The engine wrote convergence.csv, the run records and best_drive.csv (with units).
    let drive_csv = args.out.join("best_drive.csv");
    let drv = args.out.join("best_drive.drv");
    let channels = rig
        .config
        .drive
        .iter()
        .zip(&outcome.best_drive)
        .map(|(c, data)| Channel::new(&c.name, c.unit.clone().unwrap_or_default(), data.clone()))
        .collect();
    rpc3::write(&drv, &TimeHistory::new(1.0 / fs, channels)?, &WriteOptions::default())?;

    let md = system.fmu().description();
    let configuration = vec![
        ("rig".to_owned(), rig.path.display().to_string()),
        ("FMU".to_owned(), format!("{} ({})", rig.fmu_path.display(), md.model_name)),
        ("hold".to_owned(), format!("{:?}", system.hold())),
        ("sample rate".to_owned(), format!("{fs} Hz")),
        ("parameters".to_owned(), parameters_text(&rig)),
        ("drive channels".to_owned(), drive_names.join(", ")),
        ("response channels".to_owned(), response_names.join(", ")),
        ("target".to_owned(), format!("{} ({n} samples, rms {:.4e})", args.target.display(), pooled_rms(&target))),
        ("mode".to_owned(), format!("{mode:?}")),
        ("band".to_owned(), format!("{}–{} Hz", band.lo, band.hi)),
        (
            "method".to_owned(),
            format!("MIMO {}{}", method.name(), if args.line_search { " with backtracking line search" } else { "" }),
        ),
        ("resumed".to_owned(), args.resume.to_string()),
        ("gain λ".to_owned(), args.gain.to_string()),
        (
            "runs, tolerance, divergence guard".to_owned(),
            format!("{}, {}, {} growing runs", args.runs, args.tol, args.divergence_runs),
        ),
        (
            "FRF matrix".to_owned(),
            format!(
                "{} periodic frames at drive rms {frf_rms:.4e} per channel ({}), seed {} (input c: stream c); \
                 rational {}/{} fit per entry; pseudo-inverse cutoff 1e-3 σ_max (G = Sxy Syy⁺: 1e-6); {} ill-conditioned bins",
                setup.frf_frames,
                if method == Method::Sysid { "low level" } else { full_rms_source.as_str() },
                setup.frf_seed,
                setup.fit_orders.0,
                setup.fit_orders.1,
                built.ill_conditioned.len()
            ),
        ),
        (
            "measurement noise".to_owned(),
            noise.map_or("none".to_owned(), |z| format!("{} of each target channel's rms, seed {}", z.level, z.seed)),
        ),
    ];
    let mut configuration = configuration;
    if let Some(id) = &built.identification {
        let excitation = match (id.excitation, id.frequency_hz) {
            (IdentExcitation::Sine { amplitude, frequency_hz }, Some(f)) => format!(
                "sine amplitude {amplitude:.4e} at {f} Hz (asked {frequency_hz} Hz) on every drive, drive c at phase \
                 c·180°/{}",
                drive_names.len()
            ),
            (IdentExcitation::Random { rms, seed }, _) => {
                format!("periodic noise rms {rms:.4e} per drive (seed {seed} + channel)")
            }
            (e, _) => format!("{e:?}"),
        };
        configuration.push((
            "identification".to_owned(),
            format!(
                "{excitation}, {} runs averaged, {:?}, polynomial degree {}, {}",
                setup.ident_repeats,
                id.selection,
                match degree {
                    DegreeChoice::Fixed(d) => d.to_string(),
                    DegreeChoice::Bic { max } => format!("chosen by BIC up to {max}"),
                },
                match &args.sysid_rate_of {
                    None => "static polynomials of every response (full coupling)".to_owned(),
                    Some(c) => format!("polynomials of {c} and d/dt {c}, shaped by identity and double integral"),
                }
            ),
        ));
    }
    let drives: Vec<MimoChannel> =
        rig.config.drive.iter().map(|c| MimoChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let responses: Vec<MimoChannel> =
        rig.config.response.iter().map(|c| MimoChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let frf_description = format!(
        "{} periodic frames at drive rms {frf_rms:.4e} per channel{}",
        setup.frf_frames,
        if method == Method::Sysid { ", the low level" } else { "" }
    );
    let report = write_mimo_report(
        &args.out,
        &MimoReport {
            title: &format!("MIMO drive iteration: {} on {}", method.name(), rig.path.display()),
            configuration,
            outcome: &outcome,
            drives: &drives,
            responses: &responses,
            target: &target,
            sample_rate: fs,
            window_s: args.window,
            frf: &built.frf,
            frf_description: &frf_description,
            fit: built.fit.as_ref(),
            ill_conditioned: &built.ill_conditioned,
            identification: built.identification.as_ref(),
            fmu_name: &md.model_name,
            fmu_guid: &md.guid,
        },
    )?;
    if quiet {
        return Ok(());
    }
    if !built.ill_conditioned.is_empty() {
        eprintln!("warning: the pseudo-inverse regularised {} ill-conditioned bins", built.ill_conditioned.len());
    }
    if let Some(id) = &built.identification {
        if let Some(f) = id.frequency_hz {
            println!("identification sine at {f} Hz (whole periods in {n} samples)");
        }
        if let Some(q) = &id.nonlinearity {
            println!("identified nonlinearity q_ij(y_j):");
            let (h, rows) = mimo_coefficient_rows(q, &drive_names, &response_names);
            print!("{}", text_table(&h, &rows));
        }
    }
    println!(
        "convergence (MIMO {}, {} × {}, λ = {}, {:?}):",
        outcome.strategy,
        response_names.len(),
        drive_names.len(),
        args.gain,
        mode
    );
    let (h, rows) = mimo_convergence_rows(&outcome, &response_names);
    print!("{}", text_table(&h, &rows));
    println!(
        "stopped: {:?}; best run {} at {:.4}%",
        outcome.stop,
        outcome.best_run,
        100.0 * outcome.runs[outcome.best_run - 1].error
    );
    let drive_rms: Vec<String> =
        drive_names.iter().zip(&outcome.best_drive).map(|(n, d)| format!("{n} {:.4e}", rms(d))).collect();
    println!("best drive rms: {} -> {} and {}", drive_rms.join(", "), drive_csv.display(), drv.display());
    println!("records -> {}; report -> {}", args.out.display(), report.display());
    Ok(())
}
