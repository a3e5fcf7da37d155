//! `study(rig, target, options)`: a whole study from an options map, planned by the same
//! [`crate::study::plan`] and executed by the same [`crate::study::execute`] as `runner
//! iterate`, so a script and the CLI given the same options make the same records, manifest,
//! best drive and report. The option names are the CLI's flags in snake case.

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
    Method, PlanInputs, SETTINGS, Spelling, StudyOptions, StudyProgress, StudyRun, execute, interrupted_message, plan,
    read_kept_frf,
};
use runner_core::iterate::{RunRecord, StopReason};
use runner_rig::rig::RigUnits;

/// The options `study` reads besides the study settings (`crate::study::SETTINGS`).
const SCRIPT_KEYS: [&str; 6] = ["target_drive", "dir", "resume", "force", "window", "label"];

/// Every option `study` reads: the method, the study settings, the script's own.
pub(super) fn study_keys() -> Vec<&'static str> {
    let settings = SETTINGS.iter().map(|s| s.key);
    std::iter::once("method").chain(settings).chain(SCRIPT_KEYS).collect()
}

/// The options map as [`StudyOptions`], the CLI's defaults for what is not given.
fn study_options(o: &Options) -> Result<StudyOptions> {
    let methods = Method::ALL.map(|m| (m.name(), m));
    let method = o.choice("method", &methods)?.ok_or_else(|| {
        o.invalid("option 'method' is required: \"conventional\", \"broyden\", \"sysid\", \"hybrid\" or \"inverse\"")
    })?;
    StudyOptions::read_script(method, o)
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
    let o = Options::new("study", options, &study_keys())?;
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
