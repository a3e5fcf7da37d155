//! `iterate(rig, target, strategy[, options])`: the drive-file iteration of a strategy handle on
//! a rig of any channel count, through the one channel-major executor, with its records in an
//! output subdirectory, ending with its `summary.json` as a study does. The target is a Signal on
//! a one-channel rig, else a map of channels. SIGINT or SIGTERM stops it as it stops a study
//! (`runner_core::stop`): the script then ends with an error saying where.

use std::path::PathBuf;
use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::channels::{Side, channel_records, record_value};
use super::identify::check_channels;
use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::records::{ChannelNames, Column, Recording, iterate_recorded};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, NOISE_KEYS, Options, keys};
use crate::script::types::{Q, RigHandle, StrategyHandle};
use crate::study::{ADAPTIVE_BANDS, Files, Summary, interrupted_message};
use runner_core::circulant_block::BlockCirculant;
use runner_core::iterate::{
    Broyden, Conventional, GainPolicy, IterationConfig, IterationOutcome, StopReason, Strategy, SystemIdentification,
};
use runner_core::signal::Band;

/// The strategy of `handle` for `n`-sample records and the number of bins its pseudo-inverse
/// regularised or warned about.
fn build(handle: &StrategyHandle, n: usize, fs: f64) -> Result<(Box<dyn Strategy>, usize)> {
    Ok(match handle {
        StrategyHandle::Conventional(f, p) => {
            let s = Conventional::new(&f.model.eval_bins(n, fs), n, *p)?;
            let w = s.warnings().len();
            (Box::new(s), w)
        }
        StrategyHandle::Broyden(f, p) => {
            let s = Broyden::new(&f.model.eval_bins(n, fs), n, *p)?;
            let w = s.warnings().len();
            (Box::new(s), w)
        }
        // Sysid models the plant without the hold, x = S⁻¹(C̃y + q(y)), as `identify` fitted q.
        StrategyHandle::Sysid(f, nl) => {
            let inverted = BlockCirculant::new(&f.unheld.eval_bins(n, fs), n)?.pseudo_inverse(nl.pseudo_inverse)?;
            let w = inverted.warnings.len();
            let c_tilde = inverted.operator;
            let strategy: Box<dyn Strategy> = match &nl.q {
                Q::Static(q) => Box::new(SystemIdentification::new(c_tilde, (**q).clone())?.with_hold(f.hold, fs)?),
                Q::Transformed(q) => {
                    Box::new(SystemIdentification::new(c_tilde, (**q).clone())?.with_hold(f.hold, fs)?)
                }
                Q::PerChannel(q) => Box::new(SystemIdentification::new(c_tilde, (**q).clone())?.with_hold(f.hold, fs)?),
            };
            (strategy, w)
        }
        StrategyHandle::Inverse(f, cutoff) => {
            if f.raw.frame_len != n {
                return Err(Error::invalid(format!(
                    "the inverse strategy uses the measured bins: the FRF has frames of {} samples, the target {n} \
                     (measure it with n: {n})",
                    f.raw.frame_len
                )));
            }
            (Box::new(Conventional::from_inverse_bins(&f.raw.inverse_estimate_bins(*cutoff), n)?), 0)
        }
    })
}

/// Refuses a strategy built for another rig than `rig`.
fn check_strategy(o: &Options, rig: &RigHandle, strategy: &StrategyHandle) -> Result<()> {
    check_channels("iterate", rig, strategy.frf())?;
    if let StrategyHandle::Sysid(_, nl) = strategy
        && (nl.inputs != rig.drives || nl.outputs != rig.responses)
    {
        return Err(o.invalid(format!("the nonlinearity was identified on another rig than {}", rig.path)));
    }
    Ok(())
}

/// The iteration options `iterate` reads beside the run mode and noise.
pub(super) const ITERATE_KEYS: [&str; 14] = [
    "gain",
    "runs",
    "tol",
    "band",
    "line_search",
    "min_gain",
    "adaptive_gain",
    "band_limited_update",
    "continuation",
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
/// The directory a script's iteration or study writes its records into, made: option `dir`
/// inside the output directory, else the next `iterations/NN-<name>`; with `resume: true` it
/// must be given and hold records.
pub(super) fn records_dir(ctx: &Context, o: &Options, name: &str) -> Result<(PathBuf, bool)> {
    let resume = o.bool("resume", false)?;
    let dir = match o.opt_string("dir")? {
        Some(d) => d,
        None if resume => return Err(o.invalid("option 'resume' needs the 'dir' of the records to continue")),
        None => ctx.next_iteration_dir(name),
    };
    let out_dir = ctx.out_path(&dir)?;
    if resume && !out_dir.join("convergence.csv").exists() {
        return Err(o.invalid(format!("option 'resume': {} holds no iteration records", out_dir.display())));
    }
    std::fs::create_dir_all(&out_dir).map_err(|e| Error::io(&out_dir, e))?;
    Ok((out_dir, resume))
}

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
    let (line_search, adaptive) = (o.bool("line_search", false)?, o.bool("adaptive_gain", false)?);
    if line_search && adaptive {
        return Err(
            o.invalid("options 'line_search' and 'adaptive_gain' are two methods of setting the gain; give one")
        );
    }
    let min_gain = o.positive("min_gain", cfg.gain / 16.0)?;
    if line_search {
        cfg.gain_policy = GainPolicy::Backtracking { min_gain };
    } else if adaptive {
        cfg.gain_policy = GainPolicy::PerBand { bands: ADAPTIVE_BANDS, min_gain, max_gain: cfg.gain.max(1.0) };
    } else if o.has("min_gain") {
        return Err(o.invalid("option 'min_gain' needs line_search: true or adaptive_gain: true"));
    }
    cfg.band_limited_update = o.bool("band_limited_update", false)?;
    cfg.continuation = o.usize("continuation", 1)?;
    if cfg.continuation == 0 {
        return Err(o.invalid("option 'continuation' must be at least 1 (1: no continuation)"));
    }
    cfg.noise = o.noise()?;
    let (out_dir, resume) = records_dir(ctx, o, strategy)?;
    let label = o.string("label", &format!("{strategy} λ={}", cfg.gain))?;
    Ok(Setup { config: cfg, out_dir, label, resume })
}

/// The outcome both `iterate` functions return beside the errors: `stop`, the words the CLI
/// prints; `outcome`, their first words; `improved`, whether a run beat the zero drive.
pub(super) fn insert_outcome(out: &mut Map, stop: &StopReason, improved: bool) {
    out.insert("stop".into(), stop.text().into());
    out.insert("outcome".into(), stop.kind().into());
    out.insert("improved".into(), improved.into());
}

pub(super) fn floats(v: &[f64]) -> Dynamic {
    v.iter().map(|&x| Dynamic::from_float(x)).collect::<Array>().into()
}

/// Refuses an iteration of `n`-sample records whose best drive and response (what
/// [`outcome_map`] returns) the limits would refuse, before any run.
pub(super) fn check_outcome(ctx: &Context, function: &str, rig: &RigHandle, n: usize) -> Result<()> {
    ctx.records.check(function, rig.drives.len() + rig.responses.len(), n)
}

/// What `iterate` and `study` return about an iteration.
pub(super) fn outcome_map(
    ctx: &Context,
    rig: &RigHandle,
    outcome: &IterationOutcome,
    band: Band,
    ill_conditioned: usize,
) -> Map {
    let errors = outcome.error_percent();
    let channel_errors: Map = rig
        .responses
        .iter()
        .enumerate()
        .map(|(c, name)| (name.as_str().into(), floats(&outcome.channel_error_percent(c))))
        .collect();
    let mut out = Map::new();
    out.insert("errors".into(), floats(&errors));
    out.insert("true_errors".into(), outcome.true_error_percent().map_or(Dynamic::UNIT, |t| floats(&t)));
    out.insert("channel_errors".into(), channel_errors.into());
    out.insert("gains".into(), floats(&outcome.runs.iter().map(|r| r.gain).collect::<Vec<_>>()));
    insert_outcome(&mut out, &outcome.stop, outcome.improved());
    out.insert("runs".into(), (outcome.runs.len() as i64).into());
    out.insert("best_run".into(), (outcome.best_run as i64).into());
    out.insert("best_error".into(), errors[outcome.best_run].into());
    out.insert("best_drive".into(), record_value(ctx, &rig.drives, outcome.best_drive.clone(), rig.fs, Some(band)));
    out.insert(
        "best_response".into(),
        record_value(ctx, &rig.responses, outcome.best_response.clone(), rig.fs, Some(band)),
    );
    out.insert("ill_conditioned_bins".into(), (ill_conditioned as i64).into());
    out
}

fn run(ctx: &Context, rig: &RigHandle, target: Dynamic, strategy: &StrategyHandle, options: Map) -> Result<Map> {
    let _stoppable = runner_core::stop::stoppable();
    let o = Options::new("iterate", options, &keys(&ITERATE_KEYS, &[&MODE_KEYS, &NOISE_KEYS]))?;
    check_strategy(&o, rig, strategy)?;
    let target = channel_records("iterate", rig, Side::Response, &target, true)?;
    check_outcome(ctx, "iterate", rig, target.n)?;
    let study = setup(ctx, &o, target.band, strategy.name())?;
    // The run records name their columns by the rig's channels, as `runner iterate` does.
    let columns = |names: &[String], units: &[Option<String>]| {
        names.iter().zip(units).map(|(n, u)| Column::new(n, u.as_deref())).collect()
    };
    let recording = Recording {
        channel_names: Some(ChannelNames {
            drives: columns(&rig.drives, &rig.drive_units),
            responses: columns(&rig.responses, &rig.response_units),
        }),
        ..Recording::default()
    };
    super::manifest::begin(&o, rig, &target.records, strategy, &study)?;
    let Setup { config: cfg, out_dir, label, resume: resuming } = study;
    let (mut built, ill_conditioned) = build(strategy, target.n, rig.fs).map_err(|e| o.invalid(e))?;
    let (outcome, summary) = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted =
            Counted { inner: &mut *system, bar: progress(ctx, cfg.max_runs, &format!("iterate {label}")) };
        let records = (out_dir.as_path(), &recording);
        let outcome = iterate_recorded(&mut counted, &target.records, built.as_mut(), &cfg, records, resuming, None);
        let summary = match &outcome {
            Ok(outcome) => Summary::of_outcome(outcome, cfg.max_runs, Files::present(&out_dir)),
            Err(e) => Summary::of_error(e, &out_dir, cfg.max_runs),
        };
        summary.write().map_err(|e| o.invalid(e))?;
        let outcome = outcome.map_err(|e| match e {
            Error::Interrupted(signal) => {
                o.invalid(interrupted_message(signal, None, &out_dir, "option 'resume'", resuming, &[]))
            }
            e => o.invalid(e),
        })?;
        (outcome, summary)
    };
    if let StopReason::Interrupted { signal, run } = outcome.stop {
        let written = summary.files.written();
        return Err(o.invalid(interrupted_message(signal, Some(run), &out_dir, "option 'resume'", resuming, &written)));
    }
    let mut out = outcome_map(ctx, rig, &outcome, cfg.band, ill_conditioned);
    // The handle's name: G = Sxy Syy⁺ runs as the engine's conventional strategy.
    out.insert("strategy".into(), strategy.name().into());
    out.insert("label".into(), label.into());
    out.insert("dir".into(), out_dir.display().to_string().into());
    Ok(out)
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    let c = ctx.clone();
    engine.register_fn("iterate", move |r: &mut RigHandle, target: Dynamic, s: StrategyHandle, o: Map| {
        call(&c, || run(&c, r, target, &s, o))
    });
    let c = ctx.clone();
    engine.register_fn("iterate", move |r: &mut RigHandle, target: Dynamic, s: StrategyHandle| {
        call(&c, || run(&c, r, target, &s, Map::new()))
    });
}
