//! `study(rig, target, options)`: a whole study from an options map, planned by the same
//! [`crate::study::plan`] and executed by the same [`crate::study::execute`] as `runner
//! iterate`, so a script and the CLI given the same options make the same records, manifest,
//! best drive and report. The option names are the CLI's flags in snake case.

use std::path::PathBuf;
use std::sync::Arc;

use rhai::{Dynamic, Engine, Map};

use super::channels::{Side, channel_records};
use super::iterate::{check_outcome, outcome_map, records_dir};
use super::{call, progress};
use crate::error::Result;
use crate::script::context::Context;
use crate::script::options::{Options, number};
use crate::script::types::RigHandle;
use crate::study::{
    IdentKind, Method, PlanInputs, RecordKind, Spelling, StudyOptions, StudyProgress, StudyRun, execute,
    interrupted_message, plan, read_kept_frf,
};
use runner_core::ident::DegreeChoice;
use runner_core::iterate::{RunRecord, StopReason};
use runner_core::system::RunMode;
use runner_rig::rig::RigUnits;

/// Every option `study` reads.
pub(super) const STUDY_KEYS: [&str; 38] = [
    "method",
    "gain",
    "runs",
    "tol",
    "noise",
    "noise_seed",
    "line_search",
    "adaptive_gain",
    "band_limited_update",
    "continuation",
    "divergence_runs",
    "mode",
    "band",
    "frf_rms",
    "sysid_frf_rms",
    "frf_frames",
    "frf_frame_len",
    "frf_seed",
    "fit_num",
    "fit_den",
    "ident",
    "ident_amplitude",
    "ident_frequency",
    "ident_rms",
    "ident_seed",
    "ident_repeats",
    "ident_record",
    "ident_frame_len",
    "settling_tail",
    "degree",
    "sysid_rate_of",
    "frf",
    "target_drive",
    "dir",
    "resume",
    "force",
    "window",
    "label",
];

fn opt_usize(o: &Options, key: &str) -> Result<Option<usize>> {
    o.has(key).then(|| o.usize(key, 0)).transpose()
}

fn choice<T: Copy>(o: &Options, key: &str, values: &[(&str, T)]) -> Result<Option<T>> {
    let Some(given) = o.opt_string(key)? else { return Ok(None) };
    values.iter().find(|(name, _)| *name == given).map(|(_, v)| Some(*v)).ok_or_else(|| {
        let names: Vec<String> = values.iter().map(|(n, _)| format!("\"{n}\"")).collect();
        o.invalid(format!("option '{key}' must be one of {}, got \"{given}\"", names.join(", ")))
    })
}

/// `degree: 3` or `degree: "auto"` (lowest BIC up to 7, as the CLI's `--degree auto`).
fn degree(o: &Options) -> Result<Option<DegreeChoice>> {
    match o.get("degree") {
        None => Ok(None),
        Some(d) if d.clone().into_string().is_ok_and(|s| s == "auto") => Ok(Some(DegreeChoice::Bic { max: 7 })),
        Some(_) => Ok(Some(DegreeChoice::Fixed(o.usize("degree", 3)?))),
    }
}

/// The options map as [`StudyOptions`], the CLI's defaults for what is not given.
fn study_options(o: &Options) -> Result<StudyOptions> {
    let methods = Method::ALL.map(|m| (m.name(), m));
    let method = choice(o, "method", &methods)?.ok_or_else(|| {
        o.invalid("option 'method' is required: \"conventional\", \"broyden\", \"sysid\", \"hybrid\" or \"inverse\"")
    })?;
    let mut s = StudyOptions::new(method);
    s.gain = o.f64("gain", s.gain)?;
    s.runs = o.usize("runs", s.runs)?;
    s.tol = o.f64("tol", s.tol)?;
    s.noise = o.opt_f64("noise")?;
    s.noise_seed = o.usize("noise_seed", s.noise_seed as usize)? as u64;
    s.line_search = o.bool("line_search", false)?;
    s.adaptive_gain = o.bool("adaptive_gain", false)?;
    s.band_limited_update = o.bool("band_limited_update", false)?;
    s.continuation = o.usize("continuation", s.continuation)?;
    s.divergence_runs = o.usize("divergence_runs", s.divergence_runs)?;
    s.mode = choice(o, "mode", &[("periodic", RunMode::Periodic { lead_in: 2 }), ("transient", RunMode::Transient)])?
        .unwrap_or(s.mode);
    s.band = o.opt_band("band")?;
    s.frf_rms = o.opt_f64("frf_rms")?;
    s.sysid_frf_rms = o.opt_f64("sysid_frf_rms")?;
    s.frf_frames = opt_usize(o, "frf_frames")?;
    s.frf_frame_len = opt_usize(o, "frf_frame_len")?;
    s.frf_seed = opt_usize(o, "frf_seed")?.map(|v| v as u64);
    s.frf_file = o.opt_string("frf")?.map(PathBuf::from);
    s.fit_num = opt_usize(o, "fit_num")?;
    s.fit_den = opt_usize(o, "fit_den")?;
    s.ident = choice(o, "ident", &[("sine", IdentKind::Sine), ("random", IdentKind::Random)])?;
    s.ident_amplitude = o.opt_f64("ident_amplitude")?;
    s.ident_frequency = o.opt_f64("ident_frequency")?;
    s.ident_rms = o.opt_f64("ident_rms")?;
    s.ident_seed = opt_usize(o, "ident_seed")?.map(|v| v as u64);
    s.ident_repeats = opt_usize(o, "ident_repeats")?;
    s.ident_frame_len = opt_usize(o, "ident_frame_len")?;
    s.settling_tail = o.bool("settling_tail", false)?;
    s.ident_record = choice(o, "ident_record", &[("full", RecordKind::Full), ("reduced", RecordKind::Reduced)])?;
    s.degree = degree(o)?;
    s.sysid_rate_of = o.opt_string("sysid_rate_of")?;
    Ok(s)
}

/// `window: [t0, t1]` in seconds (default 0–8 s, as the CLI's).
fn window(o: &Options) -> Result<(f64, f64)> {
    let Some(d) = o.get("window") else { return Ok((0.0, 8.0)) };
    let pair =
        d.clone().into_array().ok().filter(|a| a.len() == 2).and_then(|a| Some((number(&a[0])?, number(&a[1])?)));
    match pair {
        Some((a, b)) if a >= 0.0 && b > a => Ok((a, b)),
        _ => Err(o.invalid(format!("option 'window' must be [t0, t1] seconds with 0 <= t0 < t1, got {d}"))),
    }
}

/// A script's progress: a bar over the iteration's runs.
struct Bar(indicatif::ProgressBar);

impl StudyProgress for Bar {
    fn measuring(&mut self, _: &str) {}
    fn measured(&mut self) {}
    fn run(&mut self, record: &RunRecord) {
        self.0.set_position(record.run as u64);
    }
    fn warn(&mut self, message: &str) {
        self.0.suspend(|| eprintln!("warning: study: {message}"));
    }
}

fn run(ctx: &Context, rig: &RigHandle, target: Dynamic, options: Map) -> Result<Map> {
    let o = Options::new("study", options, &STUDY_KEYS)?;
    let target = channel_records("study", rig, Side::Response, &target, true)?;
    check_outcome(ctx, "study", rig, target.n)?;
    let target_drive = match o.get("target_drive") {
        Some(d) => Some(channel_records("study", rig, Side::Drive, d, true)?.records),
        None => None,
    };
    let options = study_options(&o)?;
    let method = options.method.name();
    let (out_dir, resume) = records_dir(ctx, &o, method)?;
    let label = o.string("label", &format!("{method} λ={}", options.gain))?;
    let mut system = rig.system.lock().expect("not poisoned");
    let rig_config = system.rig().clone();
    let kept_frf = match &options.frf_file {
        Some(path) => {
            let units = RigUnits::new(&rig_config, system.fmu().description()).map_err(|e| o.invalid(e))?;
            Some(read_kept_frf(path, "option 'frf'", &system, &units).map_err(|e| o.invalid(e))?)
        }
        None => None,
    };
    let plan = plan(
        &options,
        &PlanInputs {
            rig: &rig_config,
            hold: system.hold(),
            target: &target.records,
            target_drive: target_drive.as_deref().map(|d| (d, "option 'target_drive'".to_owned())),
            kept_frf,
        },
        Spelling::Script,
    )
    .map_err(|e| o.invalid(e))?;
    let mut bar = Bar(progress(ctx, options.runs, &format!("study {label}")));
    let result = execute(
        &mut system,
        &StudyRun {
            plan: &plan,
            target: &target.records,
            target_source: "a script's record".into(),
            out_dir: &out_dir,
            resume,
            resume_option: "option 'resume'",
            force: (o.bool("force", false)?, "option 'force'"),
            window_s: window(&o)?,
        },
        &mut bar,
    )
    .map_err(|e| match e {
        crate::Error::Interrupted(signal) => {
            o.invalid(interrupted_message(signal, None, &out_dir, "option 'resume'", resume, &[]))
        }
        e => o.invalid(e),
    })?;
    bar.0.finish_and_clear();
    // A stopped study has written what it has; the script ends with where it stopped.
    if let StopReason::Interrupted { signal, run } = result.outcome.stop {
        let written = result.summary.files.written();
        return Err(o.invalid(interrupted_message(signal, Some(run), &out_dir, "option 'resume'", resume, &written)));
    }
    let mut out = outcome_map(ctx, rig, &result.outcome, plan.setup.band, result.built.ill_conditioned.len());
    out.insert("strategy".into(), result.outcome.strategy.into());
    out.insert("method".into(), method.into());
    out.insert("label".into(), label.into());
    out.insert("dir".into(), out_dir.display().to_string().into());
    out.insert("report".into(), result.report.display().to_string().into());
    out.insert("warnings".into(), result.warnings.into_iter().map(Dynamic::from).collect::<rhai::Array>().into());
    Ok(out)
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    let c = ctx.clone();
    engine.register_fn("study", move |r: &mut RigHandle, target: Dynamic, o: Map| call(&c, || run(&c, r, target, o)));
}
