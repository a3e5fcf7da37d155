//! The strategies on FRF matrices and `iterate` on rigs with several channels, through
//! [`crate::iterate::mimo::iterate_mimo`]: the same options and result as the one-channel
//! iteration, with maps of channels for the target, the drive and the response.

use std::sync::Arc;

use rhai::{Dynamic, Engine, Map};

use super::channels::{Side, channel_records, signal_map};
use super::identify_mimo::{check_channels, cutoff, pseudo_inverse};
use super::iterate::{ITERATE_KEYS, Setup, floats, setup, stop_text};
use super::{Counted, call, progress};
use crate::circulant_block::{BlockCirculant, PseudoInverse};
use crate::error::{Error, Result};
use crate::iterate::{Broyden, Conventional, Strategy, SystemIdentification, iterate_mimo, resume_mimo};
use crate::iterate::{ChannelNames, Column};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, NOISE_KEYS, Options, keys};
use crate::script::types::{
    FrfHandle, FrfMatrixHandle, MimoNonlinearityHandle, MimoQ, MimoStrategyHandle, NonlinearityHandle, RigHandle,
    StrategyHandle,
};
use crate::study::INVERSE_ESTIMATE_CUTOFF;

/// The strategy for `n`-sample records and the number of bins its pseudo-inverse regularised.
fn build(handle: &MimoStrategyHandle, n: usize, fs: f64) -> Result<(Box<dyn Strategy>, usize)> {
    Ok(match handle {
        MimoStrategyHandle::Conventional(f, p) => {
            let s = Conventional::new(&f.model.eval_bins(n, fs), n, *p)?;
            let w = s.warnings().len();
            (Box::new(s), w)
        }
        MimoStrategyHandle::Broyden(f, p) => {
            let s = Broyden::new(&f.model.eval_bins(n, fs), n, *p)?;
            let w = s.warnings().len();
            (Box::new(s), w)
        }
        MimoStrategyHandle::Sysid(f, nl) => {
            let inverted = BlockCirculant::new(&f.model.eval_bins(n, fs), n)?.pseudo_inverse(nl.pseudo_inverse)?;
            let w = inverted.warnings.len();
            let strategy: Box<dyn Strategy> = match &nl.q {
                MimoQ::Static(q) => Box::new(SystemIdentification::new(inverted.operator, (**q).clone())?),
                MimoQ::Transformed(q) => Box::new(SystemIdentification::new(inverted.operator, (**q).clone())?),
            };
            (strategy, w)
        }
        MimoStrategyHandle::Inverse(f, cutoff) => {
            if f.raw.frame_len != n {
                return Err(Error::invalid(format!(
                    "the inverse strategy uses the measured bins: the FRF matrix has frames of {} samples, the \
                     target {n} (measure it with n: {n})",
                    f.raw.frame_len
                )));
            }
            (Box::new(Conventional::from_inverse_bins(&f.raw.inverse_estimate_bins(*cutoff), n)?), 0)
        }
    })
}

fn run(ctx: &Context, rig: &RigHandle, target: Map, strategy: &StrategyHandle, options: Map) -> Result<Map> {
    let o = Options::new("iterate", options, &keys(&ITERATE_KEYS, &[&MODE_KEYS, &NOISE_KEYS]))?;
    let StrategyHandle::Mimo(handle) = strategy else {
        return Err(o.invalid(format!(
            "the {} strategy was built from a one-channel Frf; for the target map on rig {} build it from \
             measure_frf(rig, ...).frf (an FrfMatrix)",
            strategy.name(),
            rig.path
        )));
    };
    check_channels("iterate", rig, handle.frf())?;
    if let MimoStrategyHandle::Sysid(_, nl) = handle
        && (nl.inputs != rig.drives || nl.outputs != rig.responses)
    {
        return Err(o.invalid(format!("the nonlinearity was identified on another rig than {}", rig.path)));
    }
    let target = channel_records("iterate", rig, Side::Response, &Dynamic::from_map(target), true)?;
    let Setup { config: mut cfg, out_dir, label, resume: resuming } = setup(ctx, &o, target.band, strategy.name())?;
    // The run records name their columns by the rig's channels, as `runner iterate` does.
    let columns = |names: &[String], units: &[Option<String>]| {
        names.iter().zip(units).map(|(n, u)| Column::new(n, u.as_deref())).collect()
    };
    cfg.channel_names = Some(ChannelNames {
        drives: columns(&rig.drives, &rig.drive_units),
        responses: columns(&rig.responses, &rig.response_units),
    });
    let band = cfg.band;
    let (mut built, ill_conditioned) = build(handle, target.n, rig.fs).map_err(|e| o.invalid(e))?;
    let outcome = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted =
            Counted { inner: &mut *system, bar: progress(ctx, cfg.max_runs, &format!("iterate {label}")) };
        let outcome = if resuming {
            resume_mimo(&mut counted, &target.records, built.as_mut(), &cfg)
        } else {
            iterate_mimo(&mut counted, &target.records, built.as_mut(), &cfg)
        };
        outcome.map_err(|e| o.invalid(e))?
    };
    let errors = outcome.error_percent();
    let true_errors = outcome
        .runs
        .iter()
        .map(|r| r.true_error.map(|e| 100.0 * e))
        .collect::<Option<Vec<f64>>>()
        .map(|t| std::iter::once(100.0).chain(t).collect::<Vec<_>>());
    let channel_errors: Map = rig
        .responses
        .iter()
        .enumerate()
        .map(|(c, name)| (name.as_str().into(), floats(&outcome.channel_error_percent(c))))
        .collect();
    let mut out = Map::new();
    // The handle's name: G = Sxy Syy⁺ runs as the engine's conventional strategy.
    out.insert("strategy".into(), strategy.name().into());
    out.insert("label".into(), label.into());
    out.insert("errors".into(), floats(&errors));
    out.insert("true_errors".into(), true_errors.map_or(Dynamic::UNIT, |t| floats(&t)));
    out.insert("channel_errors".into(), channel_errors.into());
    out.insert("gains".into(), floats(&outcome.runs.iter().map(|r| r.gain).collect::<Vec<_>>()));
    out.insert("stop".into(), stop_text(&outcome.stop).into());
    out.insert("runs".into(), (outcome.runs.len() as i64).into());
    out.insert("best_run".into(), (outcome.best_run as i64).into());
    out.insert("best_error".into(), errors[outcome.best_run].into());
    out.insert("best_drive".into(), signal_map(&rig.drives, outcome.best_drive, rig.fs, Some(band)).into());
    out.insert("best_response".into(), signal_map(&rig.responses, outcome.best_response, rig.fs, Some(band)).into());
    out.insert("ill_conditioned_bins".into(), (ill_conditioned as i64).into());
    out.insert("dir".into(), out_dir.display().to_string().into());
    Ok(out)
}

/// `conventional` or `broyden` on an FRF matrix; the option is the pseudo-inverse's cutoff.
fn inverted(
    function: &'static str,
    f: FrfMatrixHandle,
    options: Map,
    make: fn(FrfMatrixHandle, PseudoInverse) -> MimoStrategyHandle,
) -> Result<StrategyHandle> {
    let o = Options::new(function, options, &["cutoff"])?;
    Ok(StrategyHandle::Mimo(make(f, pseudo_inverse(&o)?)))
}

fn inverse(f: FrfMatrixHandle, options: Map) -> Result<StrategyHandle> {
    let o = Options::new("inverse", options, &["cutoff"])?;
    Ok(StrategyHandle::Mimo(MimoStrategyHandle::Inverse(f, cutoff(&o, INVERSE_ESTIMATE_CUTOFF)?)))
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    let c = ctx.clone();
    engine.register_fn("conventional", move |f: FrfMatrixHandle| {
        call(&c, || inverted("conventional", f, Map::new(), MimoStrategyHandle::Conventional))
    });
    let c = ctx.clone();
    engine.register_fn("conventional", move |f: FrfMatrixHandle, o: Map| {
        call(&c, || inverted("conventional", f, o, MimoStrategyHandle::Conventional))
    });
    let c = ctx.clone();
    engine.register_fn("broyden", move |f: FrfMatrixHandle| {
        call(&c, || inverted("broyden", f, Map::new(), MimoStrategyHandle::Broyden))
    });
    let c = ctx.clone();
    engine.register_fn("broyden", move |f: FrfMatrixHandle, o: Map| {
        call(&c, || inverted("broyden", f, o, MimoStrategyHandle::Broyden))
    });
    let c = ctx.clone();
    engine.register_fn("inverse", move |f: FrfMatrixHandle| call(&c, || inverse(f, Map::new())));
    let c = ctx.clone();
    engine.register_fn("inverse", move |f: FrfMatrixHandle, o: Map| call(&c, || inverse(f, o)));
    engine.register_fn("sysid", |f: FrfMatrixHandle, nl: MimoNonlinearityHandle| {
        StrategyHandle::Mimo(MimoStrategyHandle::Sysid(f, nl))
    });
    // Mixed one-channel and matrix arguments: errors that say which is which.
    let c = ctx.clone();
    engine.register_fn("inverse", move |_: FrfHandle| {
        call(&c, || -> Result<StrategyHandle> {
            Err(Error::invalid(
                "inverse: G = Sxy Syy⁺ needs an FrfMatrix (measure_frf on a rig with several channels); on a \
                 one-channel rig use conventional(frf)",
            ))
        })
    });
    let c = ctx.clone();
    engine.register_fn("sysid", move |_: FrfHandle, _: MimoNonlinearityHandle| {
        call(&c, || -> Result<StrategyHandle> {
            Err(Error::invalid(
                "sysid: a MimoNonlinearity goes with the FrfMatrix it was identified against, not an Frf",
            ))
        })
    });
    let c = ctx.clone();
    engine.register_fn("sysid", move |_: FrfMatrixHandle, _: NonlinearityHandle| {
        call(&c, || -> Result<StrategyHandle> {
            Err(Error::invalid(
                "sysid: an FrfMatrix needs the MimoNonlinearity from identify(rig, frf_matrix, drive_map, options)",
            ))
        })
    });
    let c = ctx.clone();
    engine.register_fn("iterate", move |r: &mut RigHandle, target: Map, s: StrategyHandle, o: Map| {
        call(&c, || run(&c, r, target, &s, o))
    });
    let c = ctx.clone();
    engine.register_fn("iterate", move |r: &mut RigHandle, target: Map, s: StrategyHandle| {
        call(&c, || run(&c, r, target, &s, Map::new()))
    });
}
