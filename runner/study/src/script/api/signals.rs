//! Excitation signals and record arithmetic: band noise, pink noise, sine, sweep.

use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::call;
use super::channels::{signal_map, signals};
use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::options::{Options, number};
use crate::script::sandbox::MAX_ARRAY_SIZE;
use crate::script::types::{RigHandle, Signal};
use runner_core::signal::{self, Band, PeriodicNoise, RandomSpec, Spectrum, Sweep};
use runner_rig::rig::nearest;

/// One Signal, or with `per_channel` (default: the rig has several drives) a map with one
/// realisation per drive channel, channel c seeded `seed + c` as `runner target` and
/// [`crate::study::make_target_per_channel`] do.
fn random(ctx: &Context, rig: &RigHandle, options: Map, function: &'static str, spectrum: Spectrum) -> Result<Dynamic> {
    let o = Options::new(function, options, &["lo", "hi", "rms", "seed", "n", "per_channel"])?;
    let (lo, hi) = (o.f64("lo", 0.1)?, o.f64("hi", 5.0)?);
    let band = Band::new(lo, hi).map_err(|e| o.invalid(e))?;
    let spec = RandomSpec { band, rms: o.f64("rms", 1.0)?, spectrum };
    let n = o.usize("n", rig.n)?;
    let seed = o.usize("seed", 1)? as u64;
    let per_channel = o.bool("per_channel", rig.drives.len() > 1)?;
    ctx.records.check(function, if per_channel { rig.drives.len() } else { 1 }, n)?;
    let mut generator = PeriodicNoise::new(n, rig.fs, &spec).map_err(|e| o.invalid(e))?;
    if !per_channel {
        let data = generator.generate(&mut signal::signal_rng(seed));
        return Ok(Dynamic::from(ctx.records.signal(data, rig.fs, Some(band))));
    }
    let records = (0..rig.drives.len()).map(|c| generator.generate(&mut signal::signal_rng(seed + c as u64))).collect();
    Ok(Dynamic::from_map(signal_map(ctx, &rig.drives, records, rig.fs, Some(band))))
}

fn sine(ctx: &Context, rig: &RigHandle, options: Map) -> Result<Signal> {
    let o = Options::new("sine", options, &["amplitude", "freq", "phase", "n"])?;
    let n = o.usize("n", rig.n)?;
    let freq = o.opt_f64("freq")?.ok_or_else(|| o.invalid("option 'freq' (Hz) is required"))?;
    ctx.records.check("sine", 1, n)?;
    let data =
        signal::sine(n, rig.fs, o.f64("amplitude", 1.0)?, freq, o.f64("phase", 0.0)?).map_err(|e| o.invalid(e))?;
    Ok(ctx.records.signal(data, rig.fs, None))
}

fn sweep(ctx: &Context, rig: &RigHandle, options: Map) -> Result<Signal> {
    let o = Options::new("sweep", options, &["amplitude", "f0", "f1", "log", "n"])?;
    let n = o.usize("n", rig.n)?;
    let (f0, f1) = (o.f64("f0", 0.1)?, o.f64("f1", 5.0)?);
    let kind = if o.bool("log", false)? { Sweep::Logarithmic } else { Sweep::Linear };
    ctx.records.check("sweep", 1, n)?;
    let data = signal::swept_sine(n, rig.fs, o.f64("amplitude", 1.0)?, f0, f1, kind).map_err(|e| o.invalid(e))?;
    let band = Band::new(f0.min(f1), f0.max(f1)).ok();
    Ok(ctx.records.signal(data, rig.fs, band))
}

fn from_array(ctx: &Context, values: Array, fs: f64) -> Result<Signal> {
    if !(fs > 0.0 && fs.is_finite()) {
        return Err(Error::invalid(format!("signal: sample rate must be positive, got {fs}")));
    }
    ctx.records.check("signal", 1, values.len())?;
    let data = values
        .iter()
        .enumerate()
        .map(|(i, d)| {
            number(d)
                .filter(|v| v.is_finite())
                .ok_or_else(|| Error::invalid(format!("signal: element {i} is not a finite number ({d})")))
        })
        .collect::<Result<Vec<f64>>>()?;
    if data.is_empty() {
        return Err(Error::invalid("signal: no samples"));
    }
    Ok(ctx.records.signal(data, fs, None))
}

/// Two records of one length and rate, or an error naming the operation.
fn same_shape(a: &Signal, b: &Signal, op: &str) -> Result<()> {
    if a.data.len() != b.data.len() || a.fs != b.fs {
        return Err(Error::invalid(format!(
            "signal {op}: records differ ({} samples at {} Hz vs {} at {} Hz)",
            a.data.len(),
            a.fs,
            b.data.len(),
            b.fs
        )));
    }
    Ok(())
}

fn combine(ctx: &Context, a: &Signal, b: &Signal, op: &str, f: impl Fn(f64, f64) -> f64) -> Result<Signal> {
    same_shape(a, b, op)?;
    ctx.records.check(&format!("signal {op}"), 1, a.data.len())?;
    let data = a.data.iter().zip(b.data.iter()).map(|(x, y)| f(*x, *y)).collect();
    Ok(ctx.records.signal(data, a.fs, a.band.or(b.band)))
}

fn scaled(ctx: &Context, a: &Signal, k: f64) -> Result<Signal> {
    ctx.records.check("signal *", 1, a.data.len())?;
    Ok(ctx.records.signal(a.data.iter().map(|x| x * k).collect(), a.fs, a.band))
}

/// The samples as a rhai array, refused beyond rhai's array limit before it is built.
fn to_array(s: &Signal) -> Result<Array> {
    if s.data.len() > MAX_ARRAY_SIZE {
        return Err(Error::invalid(format!(
            "to_array: {} samples is beyond the limit of {MAX_ARRAY_SIZE} elements per array; index the signal \
             instead (s[i])",
            s.data.len()
        )));
    }
    Ok(s.data.iter().map(|&v| Dynamic::from_float(v)).collect())
}

/// 100 |y^D − y| / |y^D|: the paper's fractional error in percent.
fn error_percent(target: &Signal, y: &Signal) -> Result<f64> {
    fraction("error_percent", target, y).map(|e| 100.0 * e)
}

/// |target − y| / |target|, without making the difference record.
fn fraction(function: &str, target: &Signal, y: &Signal) -> Result<f64> {
    same_shape(target, y, function)?;
    let t = target.data.iter().map(|x| x * x).sum::<f64>().sqrt();
    if t == 0.0 {
        return Err(Error::invalid(format!("{function}: the target is identically zero")));
    }
    let d = target.data.iter().zip(y.data.iter()).map(|(a, b)| (a - b) * (a - b)).sum::<f64>().sqrt();
    Ok(d / t)
}

/// Channel fractional errors of two maps over the same channels (each channel's record pair
/// compared as `error_percent` does).
fn channel_fractions(function: &str, target: &Map, y: &Map) -> Result<Vec<(String, f64)>> {
    let t = signals(function, "target", target)?;
    let names: Vec<&str> = t.iter().map(|(n, _)| n.as_str()).collect();
    if let Some(extra) = y.keys().find(|k| !target.contains_key(k.as_str())) {
        let hint = nearest(extra, names.iter().copied()).map(|n| format!("; did you mean '{n}'?")).unwrap_or_default();
        return Err(Error::invalid(format!(
            "{function}: channel '{extra}' is not in the target (channels: {}){hint}",
            names.join(", ")
        )));
    }
    if t.is_empty() {
        return Err(Error::invalid(format!("{function}: the target has no channels")));
    }
    let ys = signals(function, "response", y)?;
    t.iter()
        .map(|(name, ts)| {
            let (_, ys) = ys
                .iter()
                .find(|(n, _)| n == name)
                .ok_or_else(|| Error::invalid(format!("{function}: the response lacks target channel '{name}'")))?;
            let e = fraction(&format!("{function}: channel '{name}'"), ts, ys)?;
            Ok((name.clone(), e))
        })
        .collect()
}

/// 100 √(mean_c e_c²) with e_c the channel fractional errors: the MIMO engine's error.
fn error_percent_map(target: &Map, y: &Map) -> Result<f64> {
    let e = channel_fractions("error_percent", target, y)?;
    Ok(100.0 * (e.iter().map(|(_, e)| e * e).sum::<f64>() / e.len() as f64).sqrt())
}

fn channel_errors(target: &Map, y: &Map) -> Result<Map> {
    let e = channel_fractions("channel_errors", target, y)?;
    Ok(e.into_iter().map(|(n, e)| (n.into(), Dynamic::from_float(100.0 * e))).collect())
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<Signal>("Signal");
    let c = ctx.clone();
    engine.register_fn("band_noise", move |r: &mut RigHandle, o: Map| {
        call(&c, || random(&c, r, o, "band_noise", Spectrum::White))
    });
    let c = ctx.clone();
    engine.register_fn("pink_noise", move |r: &mut RigHandle, o: Map| {
        call(&c, || random(&c, r, o, "pink_noise", Spectrum::Pink))
    });
    let c = ctx.clone();
    engine.register_fn("sine", move |r: &mut RigHandle, o: Map| call(&c, || sine(&c, r, o)));
    let c = ctx.clone();
    engine.register_fn("sweep", move |r: &mut RigHandle, o: Map| call(&c, || sweep(&c, r, o)));
    let c = ctx.clone();
    engine.register_fn("signal", move |a: Array, fs: f64| call(&c, || from_array(&c, a, fs)));
    let c = ctx.clone();
    engine.register_fn("error_percent", move |t: &mut Signal, y: Signal| call(&c, || error_percent(t, &y)));
    let c = ctx.clone();
    engine.register_fn("error_percent", move |t: &mut Map, y: Map| call(&c, || error_percent_map(t, &y)));
    let c = ctx.clone();
    engine.register_fn("channel_errors", move |t: &mut Map, y: Map| call(&c, || channel_errors(t, &y)));
    let c = ctx.clone();
    engine.register_fn("+", move |a: Signal, b: Signal| call(&c, || combine(&c, &a, &b, "+", |x, y| x + y)));
    let c = ctx.clone();
    engine.register_fn("-", move |a: Signal, b: Signal| call(&c, || combine(&c, &a, &b, "-", |x, y| x - y)));
    let c = ctx.clone();
    engine.register_fn("*", move |a: Signal, k: f64| call(&c, || scaled(&c, &a, k)));
    let c = ctx.clone();
    engine.register_fn("*", move |k: f64, a: Signal| call(&c, || scaled(&c, &a, k)));
    engine.register_get("len", |s: &mut Signal| s.data.len() as i64);
    engine.register_get("fs", |s: &mut Signal| s.fs);
    engine.register_get("rms", |s: &mut Signal| signal::rms(&s.data));
    engine.register_get("max_abs", |s: &mut Signal| s.data.iter().fold(0.0_f64, |m, v| m.max(v.abs())));
    engine.register_get("band", |s: &mut Signal| match s.band {
        Some(b) => Dynamic::from_array(vec![b.lo.into(), b.hi.into()]),
        None => Dynamic::UNIT,
    });
    let c = ctx.clone();
    engine.register_fn("to_array", move |s: &mut Signal| call(&c, || to_array(s)));
    let c = ctx.clone();
    engine.register_indexer_get(move |s: &mut Signal, i: i64| {
        call(&c, || {
            let n = s.data.len() as i64;
            let k = if i < 0 { n + i } else { i };
            s.data
                .get(usize::try_from(k).unwrap_or(usize::MAX))
                .copied()
                .ok_or_else(|| Error::invalid(format!("signal index {i} out of range (the record has {n} samples)")))
        })
    });
    engine.register_fn("to_string", |s: &mut Signal| {
        format!("Signal({} samples at {} Hz, rms {:.4})", s.data.len(), s.fs, signal::rms(&s.data))
    });
    engine.register_fn("to_debug", |s: &mut Signal| {
        format!("Signal({} samples at {} Hz, rms {:.4})", s.data.len(), s.fs, signal::rms(&s.data))
    });
}
