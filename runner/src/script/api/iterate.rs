//! Strategies (conventional, Broyden, system identification) and the iteration itself, with
//! its records in an output subdirectory.

use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::iterate::{
    Broyden, Conventional, GainPolicy, IterationConfig, StopReason, Strategy, SystemIdentification, iterate, resume,
};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, NOISE_KEYS, Options, keys};
use crate::script::types::{FrfHandle, NonlinearityHandle, RigHandle, Signal, StrategyHandle};
use crate::signal::Band;

fn build(handle: &StrategyHandle, n: usize, fs: f64) -> Result<Box<dyn Strategy>> {
    Ok(match handle {
        StrategyHandle::Conventional(f) => Box::new(Conventional::single_channel(&f.model.eval_bins(n, fs), n)?),
        StrategyHandle::Broyden(f) => Box::new(Broyden::single_channel(&f.model.eval_bins(n, fs), n)?),
        // Sysid models the plant without the hold, x = S⁻¹(C̃y + q(y)), as `identify` fitted q.
        StrategyHandle::Sysid(f, NonlinearityHandle::Polynomial(p)) => Box::new(
            SystemIdentification::single_channel(&f.unheld.eval_bins(n, fs), p.clone(), n)?.with_hold(f.hold, fs)?,
        ),
        StrategyHandle::Sysid(f, NonlinearityHandle::Model(m)) => Box::new(
            SystemIdentification::single_channel(&f.unheld.eval_bins(n, fs), m.clone(), n)?.with_hold(f.hold, fs)?,
        ),
        StrategyHandle::Mimo(_) => return Err(Error::invalid("an FrfMatrix strategy iterates a target map")),
    })
}

/// The iteration options both engines read (SISO here, MIMO in `iterate_mimo`).
pub(super) const ITERATE_KEYS: [&str; 11] = [
    "gain",
    "runs",
    "tol",
    "band",
    "line_search",
    "min_gain",
    "drive_limit",
    "divergence_runs",
    "dir",
    "label",
    "resume",
];

/// The configuration, output subdirectory (created) and label of one `iterate` call.
pub(super) struct Setup {
    pub config: IterationConfig,
    pub out_dir: std::path::PathBuf,
    pub label: String,
    /// Continue from the run records in `out_dir` instead of starting from x⁽⁰⁾.
    pub resume: bool,
}

/// Reads the iteration options; `band` is the target's band unless the option gives one.
pub(super) fn setup(ctx: &Context, o: &Options, band: Option<Band>, strategy: &str) -> Result<Setup> {
    let band = match o.opt_band("band")?.or(band) {
        Some(b) => b,
        None => {
            return Err(
                o.invalid("the target carries no band (it was not made from band noise): give option band: [lo, hi]")
            );
        }
    };
    let mut cfg = IterationConfig::new(band, o.mode()?);
    cfg.gain = o.positive("gain", cfg.gain)?;
    cfg.max_runs = o.usize("runs", cfg.max_runs)?;
    cfg.tolerance = o.f64("tol", cfg.tolerance)?;
    cfg.divergence_runs = o.usize("divergence_runs", cfg.divergence_runs)?;
    cfg.drive_limit = o.opt_f64("drive_limit")?;
    if o.bool("line_search", false)? {
        cfg.gain_policy = GainPolicy::Backtracking { min_gain: o.positive("min_gain", cfg.gain / 16.0)? };
    } else if o.has("min_gain") {
        return Err(o.invalid("option 'min_gain' needs line_search: true"));
    }
    cfg.noise = o.noise()?;
    let resume = o.bool("resume", false)?;
    let dir = match o.opt_string("dir")? {
        Some(d) => d,
        None if resume => return Err(o.invalid("option 'resume' needs the 'dir' of the records to continue")),
        None => ctx.next_iteration_dir(strategy),
    };
    let out_dir = ctx.out_path(&dir)?;
    if resume && !out_dir.join("convergence.csv").exists() {
        return Err(o.invalid(format!("option 'resume': {} holds no iteration records", out_dir.display())));
    }
    std::fs::create_dir_all(&out_dir).map_err(|e| Error::io(&out_dir, e))?;
    cfg.out_dir = Some(out_dir.clone());
    let label = o.string("label", &format!("{strategy} λ={}", cfg.gain))?;
    Ok(Setup { config: cfg, out_dir, label, resume })
}

pub(super) fn stop_text(stop: &StopReason) -> String {
    match stop {
        StopReason::Converged => "converged".into(),
        StopReason::MaxRuns => "max runs".into(),
        StopReason::Diverged { growing_runs } => format!("diverged ({growing_runs} growing runs)"),
        StopReason::Failed(why) => format!("failed: {why}"),
    }
}

pub(super) fn floats(v: &[f64]) -> Dynamic {
    v.iter().map(|&x| Dynamic::from_float(x)).collect::<Array>().into()
}

fn run(ctx: &Context, rig: &RigHandle, target: &Signal, strategy: &StrategyHandle, options: Map) -> Result<Map> {
    let o = Options::new("iterate", options, &keys(&ITERATE_KEYS, &[&MODE_KEYS, &NOISE_KEYS]))?;
    if rig.is_multichannel() {
        return Err(o.invalid(format!(
            "rig {} has responses {}: pass the target as a map #{{ channel: Signal }}",
            rig.path,
            rig.responses.join(", ")
        )));
    }
    if let StrategyHandle::Mimo(_) = strategy {
        return Err(o.invalid(format!(
            "the {} strategy was built from an FrfMatrix; rig {} has one channel: build it from measure_frf(rig, ...).frf",
            strategy.name(),
            rig.path
        )));
    }
    if target.fs != rig.fs {
        return Err(o.invalid(format!("the target is sampled at {} Hz, the rig at {} Hz", target.fs, rig.fs)));
    }
    let Setup { config: cfg, out_dir, label, resume: resuming } = setup(ctx, &o, target.band, strategy.name())?;
    let band = cfg.band;
    let n = target.data.len();
    let mut built = build(strategy, n, rig.fs)?;
    let outcome = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted =
            Counted { inner: &mut *system, bar: progress(ctx, cfg.max_runs, &format!("iterate {label}")) };
        let outcome = if resuming {
            resume(&mut counted, &target.data, built.as_mut(), &cfg)
        } else {
            iterate(&mut counted, &target.data, built.as_mut(), &cfg)
        };
        outcome.map_err(|e| o.invalid(e))?
    };
    let mut out = Map::new();
    out.insert("strategy".into(), outcome.strategy.into());
    out.insert("label".into(), label.into());
    out.insert("errors".into(), floats(&outcome.error_percent()));
    out.insert("true_errors".into(), outcome.true_error_percent().map_or(Dynamic::UNIT, |t| floats(&t)));
    out.insert("gains".into(), floats(&outcome.runs.iter().map(|r| r.gain).collect::<Vec<_>>()));
    out.insert("stop".into(), stop_text(&outcome.stop).into());
    out.insert("runs".into(), (outcome.runs.len() as i64).into());
    out.insert("best_run".into(), (outcome.best_run as i64).into());
    out.insert("best_error".into(), outcome.error_percent()[outcome.best_run].into());
    out.insert("best_drive".into(), Dynamic::from(Signal::new(outcome.best_drive, rig.fs, Some(band))));
    out.insert("best_response".into(), Dynamic::from(Signal::new(outcome.best_response, rig.fs, Some(band))));
    out.insert("dir".into(), out_dir.display().to_string().into());
    Ok(out)
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<StrategyHandle>("Strategy");
    engine.register_fn("conventional", |f: FrfHandle| StrategyHandle::Conventional(f));
    engine.register_fn("broyden", |f: FrfHandle| StrategyHandle::Broyden(f));
    engine.register_fn("sysid", |f: FrfHandle, nl: NonlinearityHandle| StrategyHandle::Sysid(f, nl));
    let c = ctx.clone();
    engine.register_fn("iterate", move |r: &mut RigHandle, target: Signal, s: StrategyHandle, o: Map| {
        call(&c, || run(&c, r, &target, &s, o))
    });
    let c = ctx.clone();
    engine.register_fn("iterate", move |r: &mut RigHandle, target: Signal, s: StrategyHandle| {
        call(&c, || run(&c, r, &target, &s, Map::new()))
    });
    engine.register_fn("to_string", |s: &mut StrategyHandle| format!("Strategy({})", s.name()));
}
