//! `runner iterate`: the study's options become one plan (`study::plan`), executed by
//! `study::execute` on a rig of any channel count; this prints its tables, or with `--json` its
//! `summary.json`, and says so on stderr when a signal stopped it.

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use clap::Args;

use super::Mode;
use super::args::{parse_band, parse_degree, parse_window};
use super::progress::StudyBar;
use runner_core::ident::DegreeChoice;
use runner_core::iterate::{Channels, IterationOutcome, StopReason};
use runner_core::signal::Band;
use runner_core::system::RunMode;
use runner_rig::rig::{Rig, RigUnits};
use runner_rig::simulate::FmuSystem;
use runner_study::error::{Error, Result};
use runner_study::fs_util::resolve;
use runner_study::records::RecordFormat;
use runner_study::rig_records::{find_drive_beside, read_record_with};
use runner_study::rpc3::WriteReport;
use runner_study::study::{
    BuiltStrategy, IdentExcitation, IdentKind, Method, PlanInputs, RecordKind, Spelling, StudyOptions, StudyResult,
    StudyRun, band_text, check_options, check_resume, coefficient_rows, convergence_rows, execute, gain_policy_text,
    interrupted_message, plan, read_kept_frf, text_table, written_by_a_study,
};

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
    #[arg(long, conflicts_with = "adaptive_gain")]
    line_search: bool,
    /// A gain per frequency band, starting at --gain and set from each band's run-to-run error
    /// reduction (halved when it grows, doubled up to 1 when it falls as the model predicts); a
    /// separate method from fixed λ. No run is rejected; the divergence guard stays.
    #[arg(long)]
    adaptive_gain: bool,
    /// Each update sees the error limited to the drive band and the response to its harmonics
    /// (3 × the band's upper edge): measurement noise outside them stays out of the drive.
    #[arg(long)]
    band_limited_update: bool,
    /// Level continuation: run r aims at min(1, r/N) × the target, the full target from run N
    /// (for strong nonlinearity); errors are always against the full target [default: 1, none].
    #[arg(long, value_name = "N", default_value_t = 1)]
    continuation: usize,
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
    /// Run records as CSV, or CSV and RPC III 32-bit float copies (target.rsp, drive_NNN.drv,
    /// response_NNN.rsp) for other tools; a resume reads the CSV ones, which are exact.
    #[arg(long, value_enum, default_value_t = RecordFormat::Csv)]
    records: RecordFormat,
    /// Start afresh in an --out holding another study: its files (records, figures, report,
    /// best drive, kept measurements, manifest) are removed first; files no study writes stay,
    /// and a directory without a study manifest is still refused.
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// The drive band LO:HI in Hz: FRF excitation and fit, drive band [default: the band
    /// holding 99.9% of the target's power, rounded outwards to one significant digit].
    #[arg(long, value_parser = parse_band)]
    band: Option<Band>,
    /// FRF drive rms for conventional and Broyden [default: the rms of the drive beside the
    /// target (<stem>.drive.csv), else the target's rms]; sysid always uses --sysid-frf-rms.
    #[arg(long)]
    frf_rms: Option<f64>,
    /// The low-amplitude FRF level of sysid [default: 0.1; MIMO: 0.1 × the full level].
    #[arg(long)]
    sysid_frf_rms: Option<f64>,
    /// FRF frames averaged [default: 10].
    #[arg(long)]
    frf_frames: Option<usize>,
    /// Samples per FRF frame [default: the target's length]. Shorter frames measure the FRF of
    /// a long record in a fraction of the rig time: conventional, Broyden and sysid evaluate the
    /// rational fit at the record's bins; refused with --method inverse, which inverts the raw
    /// bins.
    #[arg(long, value_name = "N")]
    frf_frame_len: Option<usize>,
    /// Numerator order of the rational fit smoothing every FRF entry [default: the
    /// denominator's less one: 1 on a one-channel rig (the paper's), 3 on two responses].
    #[arg(long)]
    fit_num: Option<usize>,
    /// Denominator order of that fit [default: 2 × the response channels].
    #[arg(long)]
    fit_den: Option<usize>,
    /// Seed of the FRF excitation (drive c: stream c) [default: 1000].
    #[arg(long)]
    frf_seed: Option<u64>,
    /// An FRF spectra file written by `runner frf` (`<stem>.frf.json`) or kept by a study
    /// (`frf_spectra.json`), reused instead of measuring: it must come from this rig's FMU, channels
    /// and sample rate and cover the drive band (for sysid, measure it at the low level).
    #[arg(long, value_name = "FILE")]
    frf: Option<PathBuf>,
    /// Identification excitation for sysid [default: sine; MIMO: random]. On a rig with several
    /// drives, sine drives every channel at the same frequency, channel c at phase c·180°/drives.
    #[arg(long, value_enum)]
    ident: Option<IdentKind>,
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
    /// Samples per identification run (sysid, hybrid) [default: the FRF frame when shorter
    /// than the target, else the target's length]. q is fitted with C̃ evaluated at these
    /// samples' bins, so a long record's identification runs need not be long; refused with
    /// --sysid-rate-of, whose fit refines the record's C̃ itself.
    #[arg(long, value_name = "N")]
    ident_frame_len: Option<usize>,
    /// With --mode transient (conventional, broyden, sysid): the model acts on each record
    /// extended by a smooth decay to rest (over one period of the band's low edge) at twice its
    /// length, so its circulant inverse no longer wraps the record's end onto its start (the
    /// hybrid method always does this).
    #[arg(long)]
    settling_tail: bool,
    /// Samples the nonlinearity is fitted on [default: reduced; MIMO: full].
    #[arg(long, value_enum)]
    ident_record: Option<RecordKind>,
    /// Polynomial degree of q, or `auto` (lowest BIC up to 7) [default: 3].
    #[arg(long, value_parser = parse_degree)]
    degree: Option<DegreeChoice>,
    /// Sysid: fit q in the coordinates of this response channel and its rate (d/dt), each
    /// shaped by the identity and a double integral, instead of static polynomials of every
    /// response (e.g. `travel` on the quarter car, whose damper is a function of travel rate;
    /// `y` on a one-channel rig whose restoring force depends on velocity).
    #[arg(long, value_name = "CHANNEL")]
    sysid_rate_of: Option<String>,
    /// Time-history window T0:T1 in seconds for the report.
    #[arg(long, default_value = "0:8", value_parser = parse_window)]
    window: (f64, f64),
    /// Output directory: run records, convergence.csv, best_drive.drv, figures, report.html,
    /// summary.json.
    #[arg(long)]
    out: PathBuf,
    /// Print summary.json (outcome, errors per run, best run, files, exit code) on stdout
    /// instead of the tables.
    #[arg(long)]
    json: bool,
}

impl IterateArgs {
    /// The study's options as given.
    fn options(&self) -> StudyOptions {
        StudyOptions {
            method: self.method,
            gain: self.gain,
            runs: self.runs,
            tol: self.tol,
            noise: self.noise,
            noise_seed: self.noise_seed,
            line_search: self.line_search,
            adaptive_gain: self.adaptive_gain,
            band_limited_update: self.band_limited_update,
            continuation: self.continuation,
            divergence_runs: self.divergence_runs,
            records: self.records,
            mode: match self.mode {
                Mode::Periodic => RunMode::Periodic { lead_in: 2 },
                Mode::Transient => RunMode::Transient,
            },
            band: self.band,
            frf_rms: self.frf_rms,
            sysid_frf_rms: self.sysid_frf_rms,
            frf_frames: self.frf_frames,
            frf_frame_len: self.frf_frame_len,
            ident_frame_len: self.ident_frame_len,
            settling_tail: self.settling_tail,
            frf_seed: self.frf_seed,
            fit_num: self.fit_num,
            fit_den: self.fit_den,
            ident: self.ident,
            ident_amplitude: self.ident_amplitude,
            ident_frequency: self.ident_frequency,
            ident_rms: self.ident_rms,
            ident_seed: self.ident_seed,
            ident_repeats: self.ident_repeats,
            ident_record: self.ident_record,
            degree: self.degree,
            sysid_rate_of: self.sysid_rate_of.clone(),
            frf_file: self.frf.clone(),
        }
    }
}

/// An input inside `--out` under a name the study writes there (`target.csv`,
/// `response_003.csv`) would be overwritten or removed: refused before anything is read or
/// written. Where the paths lead is compared (through symlinks, also to a directory not made
/// yet), not their text, and so is the file itself (a hard link in `--out` under such a name is
/// the same file by another path).
fn refuse_inputs_in_out(inputs: &[(&str, &Path)], out: &Path) -> Result<()> {
    let Ok(dir) = resolve(out) else { return Ok(()) };
    let written: Vec<(String, std::fs::Metadata)> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), e.path()))
        .filter(|(name, _)| written_by_a_study(name))
        .filter_map(|(name, path)| std::fs::metadata(path).ok().map(|m| (name, m)))
        .collect();
    for &(option, input) in inputs {
        let Ok(file) = resolve(input) else { continue };
        let name = file.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let by_path = (file.parent() == Some(dir.as_path()) && written_by_a_study(&name)).then_some(name);
        let by_identity = std::fs::metadata(&file).ok().and_then(|m| {
            written.iter().find(|(_, w)| w.dev() == m.dev() && w.ino() == m.ino()).map(|(n, _)| n.clone())
        });
        if let Some(name) = by_path.or(by_identity) {
            return Err(Error::invalid(format!(
                "{option} {} is a file the study writes into --out {} ({name}); copy it elsewhere first",
                input.display(),
                out.display()
            )));
        }
    }
    Ok(())
}

/// The record's columns of `channels`, in their order and the rig's units.
fn read_channels(path: &Path, what: &str, rig: &Rig, units: &RigUnits, channels: &[&str]) -> Result<Channels> {
    read_record_with(path, what, rig, units)?.columns(path, channels)
}

/// Plans the study, executes it, prints its tables (or its summary as JSON); returns the exit
/// code of its outcome (`exit::outcome_code`; 130 / 143 when a signal stopped it).
pub fn run(args: &IterateArgs, quiet: bool) -> Result<i32> {
    let mut system = FmuSystem::from_rig_file(&args.rig)?;
    let rig = system.rig().clone();
    let drive_beside = find_drive_beside(&args.target);
    let mut inputs = vec![("--target", args.target.as_path())];
    inputs.extend(drive_beside.as_deref().map(|d| ("the target's drive", d)));
    inputs.extend(args.frf.as_deref().map(|f| ("--frf", f)));
    refuse_inputs_in_out(&inputs, &args.out)?;
    let options = args.options();
    check_options(&options, &rig, Spelling::Cli)?;
    check_resume(&args.out, args.resume, "--resume")?;
    let responses: Vec<&str> = rig.config.response.iter().map(|c| c.name.as_str()).collect();
    let drives: Vec<&str> = rig.config.drive.iter().map(|c| c.name.as_str()).collect();
    let units = RigUnits::new(&rig, system.fmu().description())?;
    let target = read_channels(&args.target, "target", &rig, &units, &responses)?;
    let kept_frf = args.frf.as_deref().map(|p| read_kept_frf(p, "--frf", &system, &units)).transpose()?;
    let drive_path = find_drive_beside(&args.target);
    let target_drive = match (args.frf_rms, &drive_path) {
        (None, Some(path)) => Some(read_channels(path, "target drive", &rig, &units, &drives)?),
        _ => None,
    };
    let plan = plan(
        &options,
        &PlanInputs {
            rig: &rig,
            hold: system.hold(),
            target: &target,
            target_drive: target_drive.as_deref().zip(drive_path.map(|p| p.display().to_string())),
            kept_frf,
        },
        Spelling::Cli,
    )?;
    let mut bar = StudyBar::new(args.runs, quiet);
    let result = execute(
        &mut system,
        &StudyRun {
            plan: &plan,
            target: &target,
            target_source: args.target.display().to_string(),
            out_dir: &args.out,
            resume: args.resume,
            resume_option: "--resume",
            force: (args.force, "--force"),
            window_s: args.window,
        },
        &mut bar,
    );
    bar.finish();
    let StudyResult { built, outcome, best_drive, report, summary, .. } = match result {
        Err(Error::Interrupted(signal)) => {
            eprintln!("{}", interrupted_message(signal, None, &args.out, "--resume", args.resume, &[]));
            return Ok(signal.exit_code());
        }
        result => result?,
    };
    let code = summary.exit_code;
    let interrupted = match outcome.stop {
        StopReason::Interrupted { signal, run } => {
            Some(interrupted_message(signal, Some(run), &args.out, "--resume", args.resume, &summary.files.written()))
        }
        _ => None,
    };
    if !quiet && !args.json {
        println!("drive band {}, {}", band_text(plan.setup.band), plan.band_source);
    }
    if !quiet && !built.ill_conditioned.is_empty() {
        eprintln!("warning: the pseudo-inverse regularised {} ill-conditioned bins", built.ill_conditioned.len());
    }
    if args.json {
        println!("{}", summary.to_json());
    } else if !quiet {
        print_tables(&built, &outcome, best_drive.as_ref(), &report, args, &rig, code);
    }
    if let Some(message) = interrupted {
        eprintln!("{message}");
    }
    Ok(code)
}

/// The identification, convergence and best-drive tables and the closing line.
fn print_tables(
    built: &BuiltStrategy,
    outcome: &IterationOutcome,
    best_drive: Option<&(PathBuf, WriteReport)>,
    report: &Path,
    args: &IterateArgs,
    rig: &Rig,
    code: i32,
) {
    let responses: Vec<&str> = rig.config.response.iter().map(|c| c.name.as_str()).collect();
    let drives: Vec<&str> = rig.config.drive.iter().map(|c| c.name.as_str()).collect();
    let drive_names: Vec<String> = drives.iter().map(|&d| d.to_owned()).collect();
    let response_names: Vec<String> = responses.iter().map(|&r| r.to_owned()).collect();
    let n = outcome.best_drive[0].len();
    if let Some(id) = &built.identification {
        if let (Some(f), IdentExcitation::Sine { frequency_hz, .. }) = (id.frequency_hz, id.excitation) {
            let len = id.drive.first().map_or(n, Vec::len);
            println!("identification sine: {frequency_hz} Hz asked, {f} Hz used (whole periods in {len} samples)");
        }
        if let Some(q) = &id.nonlinearity {
            println!("identified nonlinearity q_ij(y_j) (paper Tables 1, 3):");
            let (h, rows) = coefficient_rows(q, &drive_names, &response_names);
            print!("{}", text_table(&h, &rows));
        }
    }
    println!(
        "convergence ({}, {} × {}, λ = {}, {}):",
        outcome.strategy,
        responses.len(),
        drives.len(),
        args.gain,
        gain_policy_text(outcome.gain_policy)
    );
    let (h, rows) = convergence_rows(outcome, &response_names);
    print!("{}", text_table(&h, &rows));
    println!("{}", outcome.summary());
    if let Some((drv, written)) = best_drive {
        for (ch, channel) in written.channels.iter().zip(&rig.config.drive) {
            println!(
                "best drive, channel {} -> {} (16-bit, scale {:.4e}, quantisation max {:.3e}, rms {:.3e} {})",
                channel.name,
                drv.display(),
                ch.scale,
                ch.max_abs_error,
                ch.rms_error,
                channel.unit.as_deref().unwrap_or("")
            );
        }
    }
    println!("records -> {}; report -> {}; exit code {code}", args.out.display(), report.display());
}

/// The clap flags are written out here (typed parsers, value names and help text are clap's);
/// these tests hold them to the settings table, so neither can drift from the other.
#[cfg(test)]
mod tests {
    use clap::{CommandFactory, FromArgMatches, Parser};

    use super::*;
    use runner_study::study::{SETTINGS, Setting};

    #[derive(Parser)]
    struct Wrapper {
        #[command(flatten)]
        args: IterateArgs,
    }

    /// Flags of `runner iterate` that are no study setting: its inputs and outputs, the
    /// required method (given to `StudyOptions::new`), how it runs and prints.
    const CLI_ONLY: [&str; 9] = ["rig", "target", "method", "resume", "force", "window", "out", "json", "help"];

    /// A value other than the default, for each setting that takes one.
    fn example(key: &str) -> Option<&'static str> {
        Some(match key {
            "mode" => "transient",
            "records" => "rpc3",
            "band" => "0.2:4",
            "ident" => "random",
            "ident_record" => "full",
            "degree" => "auto",
            "sysid_rate_of" => "y",
            "frf" => "kept.frf.json",
            "line_search" | "adaptive_gain" | "band_limited_update" | "settling_tail" => return None,
            _ => "7",
        })
    }

    #[test]
    fn every_setting_has_its_flag_and_default_and_every_flag_is_a_setting() {
        let mut command = Wrapper::command();
        command.build();
        for s in SETTINGS {
            let long = &s.flag[2..];
            let arg = command.get_arguments().find(|a| a.get_long() == Some(long));
            let arg = arg.unwrap_or_else(|| panic!("no {} in runner iterate for setting '{}'", s.flag, s.key));
            let defaults: Vec<String> =
                arg.get_default_values().iter().map(|v| v.to_string_lossy().into_owned()).collect();
            let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
            if s.default.is_empty() {
                // An option given or not (`None`) has no default for clap.
                let text = Some(s.default_text()).filter(|t| t != "none");
                assert_eq!(defaults, Vec::from_iter(text), "{}: clap's default is not the table's", s.flag);
            } else {
                assert!(defaults.is_empty(), "{}: the plan's rule is its default, clap has {defaults:?}", s.flag);
                let said = format!("[default: {}", s.default);
                assert!(help.contains(&said), "{}: its help does not say {said:?}: {help}", s.flag);
            }
        }
        for arg in command.get_arguments() {
            let long = arg.get_long().unwrap_or_default();
            let setting = SETTINGS.iter().any(|s| &s.flag[2..] == long);
            assert!(setting || CLI_ONLY.contains(&long), "--{long} is neither a study setting nor in CLI_ONLY");
        }
    }

    #[test]
    fn every_flag_reaches_its_setting() {
        let parse = |extra: &[&str]| {
            let base = ["iterate", "--rig", "r.yaml", "--target", "t.csv", "--method", "sysid", "--out", "o"];
            let matches = Wrapper::command().try_get_matches_from(base.iter().chain(extra)).unwrap();
            Wrapper::from_arg_matches(&matches).unwrap().args.options()
        };
        let defaults = parse(&[]);
        assert_eq!(defaults, StudyOptions::new(Method::Sysid), "the CLI's defaults are the table's");
        for s in SETTINGS {
            let given = parse(&[Some(s.flag), example(s.key)].into_iter().flatten().collect::<Vec<_>>());
            let changed: Vec<&str> = SETTINGS
                .iter()
                .filter(|t| given.text(t.key) != defaults.text(t.key))
                .map(|t: &Setting| t.key)
                .collect();
            assert_eq!(changed, [s.key], "{} sets other settings than its own", s.flag);
        }
    }
}
