//! Executing a [`StudyPlan`]: the one procedure behind `runner iterate` and rhai's `study`.
//! Manifest first, then the measurements the method needs, the iteration (from x⁽⁰⁾ or resumed
//! from the records), the best drive as RPC III, the report and `summary.json`.
//!
//! The whole procedure is a stoppable section (`runner_core::stop`): SIGINT or SIGTERM abandons a
//! measurement or the run in flight, and an iteration with completed runs then ends as
//! `StopReason::Interrupted` with its best drive, report and summary written as for any outcome.

use std::path::{Path, PathBuf};

use super::duffing::DuffingLinear;
use super::kept::{
    FRF_SPECTRA, IDENT_RESPONSE, check_kept_ident, periodic_measurement, provenance, read_kept, rewrite_refitted_model,
    write_kept,
};
use super::manifest::{Settings, StudyInputs, study_manifest};
use super::method::Method;
use super::plan::{StudyPlan, pooled_rms};
use super::report::{ReportChannel, StudyReport, gain_policy_text, write_study_report};
use super::settings::{Shown, label};
use super::setup::{BuiltStrategy, build_from, measure};
use super::summary::{Files, Summary};
use super::target_checks::band_text;
use crate::error::{Error, Result};
use crate::record_io::{self, WriteOptions, channel_record};
use crate::records::iterate_recorded;
use crate::rpc3::WriteReport;
use runner_core::frf::{FrfMatrix, unphysical};
use runner_core::ident::DegreeChoice;
use runner_core::ident::SysidStructure;
use runner_core::iterate::{Channels, IterationConfig, IterationOutcome, RunRecord};
use runner_core::system::RunMode;
use runner_rig::rig::RigUnits;
use runner_rig::rig::StartValue;
use runner_rig::rig::rig_mass;
use runner_rig::simulate::FmuSystem;

/// The best drive's file name in the output directory.
pub const BEST_DRIVE_DRV: &str = "best_drive.drv";

/// Where and how a plan runs.
pub struct StudyRun<'a> {
    pub plan: &'a StudyPlan,
    /// The target, channel-major in the rig's response order.
    pub target: &'a [Vec<f64>],
    /// Where the target came from (a path, or "a script's record").
    pub target_source: String,
    pub out_dir: &'a Path,
    /// Continue from the last completed run recorded in `out_dir`.
    pub resume: bool,
    /// How the caller spells the resume option, for errors.
    pub resume_option: &'a str,
    /// Replace another study's files in `out_dir` (given, and how the caller spells it).
    pub force: (bool, &'a str),
    /// Time-history window in seconds for the report.
    pub window_s: (f64, f64),
}

/// What a caller shows while a study runs.
pub trait StudyProgress {
    /// Measuring (FRF, identification) starts; `what` says what.
    fn measuring(&mut self, what: &str);
    /// Measuring is done (not called when it failed or was stopped).
    fn measured(&mut self);
    /// A run completed (replayed runs on resume included).
    fn run(&mut self, record: &RunRecord);
    /// Something the user must know that does not stop the study (the plan's and the fit's
    /// warnings, in the order found).
    fn warn(&mut self, message: &str);
}

/// A study that shows nothing.
pub struct Silent;

impl StudyProgress for Silent {
    fn measuring(&mut self, _: &str) {}
    fn measured(&mut self) {}
    fn run(&mut self, _: &RunRecord) {}
    fn warn(&mut self, _: &str) {}
}

/// What a study produced.
pub struct StudyResult {
    pub built: BuiltStrategy,
    pub outcome: IterationOutcome,
    /// The best drive as RPC III with its quantisation, when a run beat the zero drive.
    pub best_drive: Option<(PathBuf, WriteReport)>,
    pub report: PathBuf,
    /// Every warning the study gave (also in the report).
    pub warnings: Vec<String>,
    /// What `summary.json` says.
    pub summary: Summary,
}

/// A resume needs the records of a study in `out_dir` (callers check before reading inputs).
pub fn check_resume(out_dir: &Path, resume: bool, option: &str) -> Result<()> {
    if resume && !out_dir.join("convergence.csv").exists() {
        return Err(Error::invalid(format!(
            "{option}: {} holds no iteration records (no convergence.csv)",
            out_dir.display()
        )));
    }
    Ok(())
}

/// Runs the plan on `system`: see the module documentation. Once the manifest is written, an
/// error still leaves a `summary.json` that says so.
pub fn execute(system: &mut FmuSystem, run: &StudyRun, progress: &mut dyn StudyProgress) -> Result<StudyResult> {
    let _stoppable = runner_core::stop::stoppable();
    let plan = run.plan;
    check_resume(run.out_dir, run.resume, run.resume_option)?;
    let setup = &plan.setup;
    let config = plan.config.clone();
    let units = RigUnits::new(system.rig(), system.fmu().description())?;
    let kept = if run.resume { read_kept(run.out_dir, system, &units, setup)? } else { (None, None) };
    let mut manifest = study_manifest(StudyInputs {
        system,
        target: run.target,
        target_source: run.target_source.clone(),
        method: setup.method.name(),
        config: &config,
        records: plan.recording.format,
        settings: Settings::of_setup(setup, &plan.options),
    })?;
    if kept.0.is_some() {
        manifest.reused.push(format!("the FRF kept in {FRF_SPECTRA}"));
    }
    if kept.1.is_some() {
        manifest.reused.push(format!("the identification response kept in {IDENT_RESPONSE}"));
    }
    manifest.begin(run.out_dir, run.resume, run.resume_option, run.force)?;
    study(system, run, &config, &units, kept, progress).inspect_err(|e| {
        if let Err(w) = Summary::of_error(e, run.out_dir, config.max_runs).write() {
            eprintln!("warning: {w}");
        }
    })
}

/// What follows the manifest: measurements (reusing those `kept`), iteration, best drive,
/// report, summary.
fn study(
    system: &mut FmuSystem,
    run: &StudyRun,
    config: &IterationConfig,
    units: &RigUnits,
    kept: (Option<FrfMatrix>, Option<Channels>),
    progress: &mut dyn StudyProgress,
) -> Result<StudyResult> {
    let plan = run.plan;
    let setup = &plan.setup;
    let n = run.target.first().map_or(0, Vec::len);
    check_kept_ident(run.out_dir, kept.1.as_ref(), setup.ident_len(n))?;
    let mut warnings = plan.warnings.clone();
    warnings.iter().for_each(|w| progress.warn(w));

    let (n_in, n_out) = (system.rig().config.drive.len(), system.rig().config.response.len());
    let given_frf = setup.frf_file.as_ref().map(|k| (*k.frf).clone()).or(kept.0);
    let frames = match setup.frf_frame_len {
        Some(len) => format!("{} frames of {len} samples", setup.frf_frames),
        None => format!("{} frames", setup.frf_frames),
    };
    let frf_what = match (&given_frf, setup.method, n_in * n_out) {
        (Some(_), ..) => None,
        (None, Method::Sysid | Method::Hybrid, 1) => Some(format!("the low-amplitude FRF ({frames})")),
        (None, Method::Sysid | Method::Hybrid, _) => {
            Some(format!("the low-amplitude {n_out} × {n_in} FRF matrix ({frames})"))
        }
        (None, _, 1) => Some(format!("the FRF ({frames})")),
        (None, ..) => Some(format!("the {n_out} × {n_in} FRF matrix ({frames})")),
    };
    let ident_what = (setup.method.identifies() && kept.1.is_none()).then(|| match setup.ident_frame_len {
        Some(len) => format!("identifying the nonlinearity ({} runs of {len} samples)", setup.ident_repeats),
        None => "identifying the nonlinearity".to_owned(),
    });
    let what = match (frf_what, ident_what) {
        (Some(f), Some(i)) => format!("measuring {f} and {i}"),
        (Some(f), None) => format!("measuring {f}"),
        (None, Some(i)) => i,
        (None, None) => "fitting the kept measurements".to_owned(),
    };
    progress.measuring(&what);
    let measured = measure(system, n, setup, (given_frf, kept.1))?;
    let mut built = build_from(measured, n, system.rig().config.sample_rate, setup)?;
    progress.measured();
    let own_frf = setup.frf_file.is_none().then(|| {
        let measurement = periodic_measurement(
            setup.frf_frames,
            setup.frf_frame_len.unwrap_or(n),
            setup.frf_seed,
            setup.noise.map(|z| (z.level, z.seed)),
        );
        provenance(system, units, setup.frf_rms, measurement)
    });
    write_kept(run.out_dir, system.rig(), units, &built, own_frf.as_ref())?;
    let rig = system.rig().clone();
    if let Some(fit) = &built.fit {
        for (i, response) in rig.config.response.iter().enumerate() {
            for (j, drive) in rig.config.drive.iter().enumerate() {
                for w in unphysical(fit.entry(i, j), setup.band, &format!("{}/{}", response.name, drive.name)) {
                    progress.warn(&w);
                    warnings.push(w);
                }
            }
        }
    }

    let mut on_run = |r: &RunRecord| progress.run(r);
    let records = (run.out_dir, &run.plan.recording);
    let outcome =
        iterate_recorded(system, run.target, built.strategy.as_mut(), config, records, run.resume, Some(&mut on_run))?;
    rewrite_refitted_model(run.out_dir, &rig, &built)?;

    let drv = run.out_dir.join(BEST_DRIVE_DRV);
    let best_drive = if outcome.improved() {
        let names: Vec<&str> = rig.config.drive.iter().map(|c| c.name.as_str()).collect();
        let record = channel_record(&names, units, rig.config.sample_rate, outcome.best_drive.clone());
        let written = record_io::write(&drv, &record, &WriteOptions::default())?;
        let report =
            written.rpc3.ok_or_else(|| Error::Numeric(format!("{} was not written as RPC III", drv.display())))?;
        Some((drv, report))
    } else {
        remove_stale(&drv)?;
        None
    };

    let md = system.fmu().description();
    let drives: Vec<ReportChannel> =
        rig.config.drive.iter().map(|c| ReportChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let responses: Vec<ReportChannel> =
        rig.config.response.iter().map(|c| ReportChannel { name: &c.name, unit: c.unit.as_deref() }).collect();
    let frf_description = frf_text(plan, n_in);
    let report = write_study_report(
        run.out_dir,
        &StudyReport {
            title: &format!("Drive iteration: {} on {}", setup.method.name(), rig.path.display()),
            configuration: configuration(system, run, &built, &warnings),
            outcome: &outcome,
            drives: &drives,
            responses: &responses,
            target: run.target,
            sample_rate: rig.config.sample_rate,
            window_s: run.window_s,
            built: &built,
            frf_description: &frf_description,
            linear: DuffingLinear::of_rig(&rig, md),
            mass: rig_mass(&rig, md),
            fmu_name: &md.model_name,
            fmu_guid: &md.guid,
        },
    )?;
    let files = Files {
        best_drive: best_drive.as_ref().map(|(drv, _)| drv.display().to_string()),
        report: Some(report.display().to_string()),
        ..Files::present(run.out_dir)
    };
    let summary = Summary::of_outcome(&outcome, config.max_runs, files);
    summary.write()?;
    Ok(StudyResult { built, outcome, best_drive, report, warnings, summary })
}

/// How the FRF was measured, in words: by this study, or the file it came from.
fn frf_text(plan: &StudyPlan, n_in: usize) -> String {
    let setup = &plan.setup;
    match &setup.frf_file {
        Some(kept) => format!(
            "from {} ({}, drive rms {:.4e}{})",
            kept.path.display(),
            kept.provenance.measurement,
            kept.provenance.drive_rms,
            if n_in > 1 { " per channel" } else { "" }
        ),
        None => format!(
            "{} periodic frames{} at drive rms {:.4e}{} ({}), seed {}",
            setup.frf_frames,
            setup.frf_frame_len.map_or(String::new(), |len| format!(
                " of {len} samples (not the record's: the fit is evaluated at the record's bins)"
            )),
            setup.frf_rms,
            if n_in > 1 { " per channel" } else { "" },
            if setup.method.identifies() { "the low level".to_owned() } else { plan.full_level.1.clone() },
            setup.frf_seed
        ),
    }
}

/// Removes a best drive an earlier run of this study left: this one has none.
fn remove_stale(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(path, e)),
        _ => Ok(()),
    }
}

fn mode_text(mode: RunMode, settling_time: Option<f64>) -> String {
    match (mode, settling_time) {
        (RunMode::Periodic { lead_in }, None) => format!("periodic steady state ({lead_in} lead-in periods)"),
        (RunMode::Periodic { lead_in }, Some(s)) => {
            format!("periodic steady state ({lead_in} lead-in periods, at most the rig's settling time {s} s)")
        }
        (RunMode::Transient, _) => "transient from rest".to_owned(),
    }
}

/// The report's configuration table, in words and units.
fn configuration(
    system: &FmuSystem,
    run: &StudyRun,
    built: &BuiltStrategy,
    warnings: &[String],
) -> Vec<(String, String)> {
    let rig = system.rig();
    let md = system.fmu().description();
    let plan = run.plan;
    let setup = &plan.setup;
    let o = &plan.options;
    let fs = rig.config.sample_rate;
    let n = run.target.first().map_or(0, Vec::len);
    let parameters: Vec<String> = rig
        .config
        .parameters
        .iter()
        .map(|(k, v)| match v {
            StartValue::Number(x) => format!("{k} = {x}"),
            StartValue::Boolean(b) => format!("{k} = {b}"),
        })
        .collect();
    let mut c = vec![
        ("rig".to_owned(), rig.path.display().to_string()),
        ("FMU".to_owned(), format!("{} ({})", rig.fmu_path.display(), md.model_name)),
        ("hold".to_owned(), system.hold().describe().to_owned()),
        ("sample rate".to_owned(), format!("{fs} Hz")),
        (
            "parameters".to_owned(),
            if parameters.is_empty() { "FMU start values".into() } else { parameters.join(", ") },
        ),
        ("drive channels".to_owned(), rig.config.drive.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", ")),
        (
            "response channels".to_owned(),
            rig.config.response.iter().map(|c| c.name.as_str()).collect::<Vec<_>>().join(", "),
        ),
        ("target".to_owned(), format!("{} ({n} samples, rms {:.4e})", run.target_source, pooled_rms(run.target))),
        (label("mode"), mode_text(setup.mode, rig.config.settling_time)),
        (label("band"), format!("{}, {}", band_text(setup.band), plan.band_source)),
        ("method".to_owned(), format!("{} ({})", setup.method.name(), gain_policy_text(plan.config.gain_policy))),
    ];
    // The settings shown as `label: value`, in the table's order.
    c.extend(o.values().into_iter().filter_map(|(s, text, ..)| match s.shown {
        Shown::Value(label) => Some((label.to_owned(), text)),
        _ => None,
    }));
    c.extend([
        (label("runs"), format!("{}, {}, {} growing runs", o.runs, o.tol, o.divergence_runs)),
        ("resumed".to_owned(), if run.resume { "yes" } else { "no" }.to_owned()),
        (
            label("frf_frames"),
            format!(
                "{}; {}; {} ill-conditioned bins",
                frf_text(plan, rig.config.drive.len()),
                match built.fit {
                    Some(_) => format!("rational {}/{} fit per entry", setup.fit_orders.0, setup.fit_orders.1),
                    None => "the inverse estimated directly, G = Sxy Syy⁺".to_owned(),
                },
                built.ill_conditioned.len()
            ),
        ),
        (
            label("noise"),
            setup.noise.map_or("none".to_owned(), |z| match z.reference_rms {
                Some(r) => format!("{} of the target rms ({r:.4e}), seed {}", z.level, z.seed),
                None => format!("{} of each measured response's rms, seed {}", z.level, z.seed),
            }),
        ),
    ]);
    if let Some(id) = &built.identification {
        c.push((
            label("ident"),
            format!(
                "{}, {} runs{} averaged, {}, polynomial degree {}, {}{}",
                id.excitation.describe(id.frequency_hz, rig.config.drive.len()),
                setup.ident_repeats,
                setup.ident_frame_len.map_or(String::new(), |len| format!(
                    " of {len} samples (not the record's: q fitted with C̃ at their bins)"
                )),
                setup.selection.describe(),
                match setup.degree {
                    DegreeChoice::Fixed(d) => d.to_string(),
                    DegreeChoice::Bic { max } => format!("chosen by BIC up to {max}"),
                },
                match (&setup.structure, &o.sysid_rate_of) {
                    (SysidStructure::Transformed(_), Some(ch)) => {
                        format!("polynomials of {ch} and d/dt {ch}, shaped by identity and double integral")
                    }
                    (SysidStructure::Transformed(_), None) => "polynomials of transformed coordinates".to_owned(),
                    (SysidStructure::Static(coupling), _) =>
                        format!("static polynomials of the responses ({coupling:?} coupling)").to_lowercase(),
                },
                match id.hold {
                    Some(h) => format!("; the hold ({}) modelled", h.describe()),
                    None => String::new(),
                }
            ),
        ));
    }
    if setup.uses_settling_tail() {
        c.push((
            label("settling_tail"),
            "the model sees each record from rest extended by a smooth decay to rest over one period of the \
             band's low edge, at twice its length (its circulant C̃ then does not wrap the end onto the start)"
                .to_owned(),
        ));
    }
    c.extend(warnings.iter().map(|w| ("warning".to_owned(), w.clone())));
    c
}
