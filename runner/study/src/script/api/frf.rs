//! Measuring a rig's FRF and the `Frf` type: every output against every input at once
//! (uncorrelated periodic noise per input), every entry smoothed by a rational fit; a
//! one-channel rig's FRF is the 1 × 1 case, whose values read as plain numbers.

use std::sync::Arc;

use nalgebra::DMatrix;
use num_complex::Complex64;
use rhai::{Array, Dynamic, Engine, Map};

use super::iterate::floats;
use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::frf_files::write_csv;
use crate::script::context::Context;
use crate::script::options::{NOISE_KEYS, Options, keys};
use crate::script::types::{FrfHandle, RigHandle};
use crate::study::fit_orders;
use runner_core::frf::{FitConfig, FrfMatrixConfig, measure_matrix};
use runner_core::signal::{Band, RandomSpec, Spectrum};
use runner_rig::rig::nearest;

fn names(v: &[String]) -> Dynamic {
    v.iter().map(|s| Dynamic::from(s.clone())).collect::<Array>().into()
}

fn measure(ctx: &Context, rig: &RigHandle, options: Map) -> Result<Map> {
    let allowed = keys(
        &["rms", "lo", "hi", "pink", "frames", "n", "lead_in", "seed", "num_order", "den_order", "mass"],
        &[&NOISE_KEYS],
    );
    let o = Options::new("measure_frf", options, &allowed)?;
    let one_entry = rig.drives.len() == 1 && rig.responses.len() == 1;
    if o.has("mass") && !one_entry {
        return Err(o.invalid(format!(
            "option 'mass' applies to one-channel rigs; rig {} has drives {} and responses {}",
            rig.path,
            rig.drives.join(", "),
            rig.responses.join(", ")
        )));
    }
    let band = Band::new(o.f64("lo", 0.1)?, o.f64("hi", 5.0)?).map_err(|e| o.invalid(e))?;
    band.check_nyquist(rig.fs).map_err(|e| o.invalid(e))?;
    let spectrum = if o.bool("pink", false)? { Spectrum::Pink } else { Spectrum::White };
    let cfg = FrfMatrixConfig {
        excitation: RandomSpec { band, rms: o.f64("rms", 0.1)?, spectrum },
        frame_len: o.usize("n", rig.n)?,
        frames: o.usize("frames", 10)?,
        lead_in: o.usize("lead_in", 2)?,
        seed: o.usize("seed", 1)? as u64,
        noise: o.noise()?,
    };
    if cfg.frames == 0 {
        return Err(o.invalid("FRF frames must be at least 1, got 0"));
    }
    ctx.records.check_samples("measure_frf", cfg.frame_len)?;
    let given = |key| o.has(key).then(|| o.usize(key, 0)).transpose();
    let (num_order, den_order) = fit_orders(rig.responses.len(), given("num_order")?, given("den_order")?);
    let fit = FitConfig { num_order, den_order, ..FitConfig::default() };
    let mass = o.opt_f64("mass")?;
    let mut system = rig.system.lock().expect("not poisoned");
    let hold = system.hold();
    let raw = {
        let mut counted = Counted { inner: &mut *system, bar: progress(ctx, cfg.frames, "measure_frf") };
        measure_matrix(&mut counted, &cfg).map_err(|e| o.invalid(e))?
    };
    let model = raw.fit_rational(&fit).map_err(|e| o.invalid(e))?;
    let unheld = raw.fit_rational_divided(&fit, |f| hold.transfer(f, rig.fs)).map_err(|e| o.invalid(e))?;
    let (mut condition_max, mut coherence) = (0.0_f64, vec![1.0_f64; rig.responses.len()]);
    for l in raw.band_bins() {
        condition_max = condition_max.max(raw.condition(l));
        for (i, c) in coherence.iter_mut().enumerate() {
            *c = c.min(raw.multiple_coherence(i, l));
        }
    }
    let mut residuals = Map::new();
    for (i, out) in rig.responses.iter().enumerate() {
        let row: Map = rig
            .drives
            .iter()
            .enumerate()
            .map(|(j, d)| (d.as_str().into(), Dynamic::from_float(model.entry(i, j).residual())))
            .collect();
        residuals.insert(out.as_str().into(), row.into());
    }
    let mut m = Map::new();
    m.insert("inputs".into(), names(&rig.drives));
    m.insert("outputs".into(), names(&rig.responses));
    m.insert("condition_max".into(), condition_max.into());
    m.insert("coherence_min".into(), coherence.iter().copied().fold(1.0, f64::min).into());
    m.insert(
        "coherence".into(),
        rig.responses
            .iter()
            .zip(&coherence)
            .map(|(n, c)| (n.as_str().into(), Dynamic::from_float(*c)))
            .collect::<Map>()
            .into(),
    );
    m.insert("residuals".into(), residuals.into());
    m.insert("residual".into(), model.models.iter().map(|e| e.residual()).fold(0.0, f64::max).into());
    m.insert("converged".into(), model.models.iter().all(|e| e.converged()).into());
    if one_entry {
        // The one entry's fit in physical terms.
        let entry = model.entry(0, 0);
        if let Some(s) = entry.second_order() {
            m.insert("f_n".into(), s.natural_frequency_hz.into());
            m.insert("zeta".into(), s.damping_ratio.into());
        }
        m.insert("static_gain".into(), entry.static_gain().into());
        m.insert("numerator".into(), floats(&entry.numerator()));
        m.insert("denominator".into(), floats(&entry.denominator()));
        if let Some(mass) = mass {
            let p = entry.mass_spring_damper(mass).map_err(|e| o.invalid(e))?;
            m.insert("m".into(), p.m.into());
            m.insert("c".into(), p.c.into());
            m.insert("k".into(), p.k.into());
        }
    }
    let handle = FrfHandle {
        raw: Arc::new(raw),
        model: Arc::new(model),
        hold,
        unheld: Arc::new(unheld),
        inputs: rig.drives.clone(),
        outputs: rig.responses.clone(),
    };
    m.insert("frf".into(), Dynamic::from(handle));
    Ok(m)
}

/// `#{ re, im, abs, phase_deg }` of one FRF value.
fn complex_map(h: Complex64) -> Map {
    let mut m = Map::new();
    m.insert("re".into(), h.re.into());
    m.insert("im".into(), h.im.into());
    m.insert("abs".into(), h.norm().into());
    m.insert("phase_deg".into(), h.arg().to_degrees().into());
    m
}

/// The one entry's value on a 1 × 1 FRF, else `#{ output: #{ input: value } }`.
fn entries(f: &FrfHandle, h: &DMatrix<Complex64>) -> Dynamic {
    if h.shape() == (1, 1) {
        return complex_map(h[(0, 0)]).into();
    }
    let rows: Map = f
        .outputs
        .iter()
        .enumerate()
        .map(|(i, out)| {
            let row: Map = f
                .inputs
                .iter()
                .enumerate()
                .map(|(j, inp)| (inp.as_str().into(), complex_map(h[(i, j)]).into()))
                .collect();
            (out.as_str().into(), row.into())
        })
        .collect();
    rows.into()
}

/// The index of a channel given by name or by index among `names` (the FRF's outputs or inputs).
fn channel(function: &str, word: &str, names: &[String], which: &Dynamic) -> Result<usize> {
    if let Ok(i) = which.as_int() {
        return usize::try_from(i).ok().filter(|&i| i < names.len()).ok_or_else(|| {
            Error::invalid(format!(
                "{function}: {word} index {i} is out of range: 0..{} ({})",
                names.len(),
                names.join(", ")
            ))
        });
    }
    let name = which
        .clone()
        .into_string()
        .map_err(|t| Error::invalid(format!("{function}: the {word} must be a channel name or index, got {t}")))?;
    names.iter().position(|n| *n == name).ok_or_else(|| {
        let hint = nearest(&name, names.iter().map(String::as_str))
            .map(|n| format!("; did you mean '{n}'?"))
            .unwrap_or_default();
        Error::invalid(format!("{function}: '{name}' is not an {word} ({}){hint}", names.join(", ")))
    })
}

/// The one output of an FRF, for the functions that leave it out.
fn only_output(function: &str, f: &FrfHandle) -> Result<usize> {
    if f.outputs.len() == 1 {
        return Ok(0);
    }
    Err(Error::invalid(format!(
        "{function}: the FRF has outputs {}: name one, {function}(output, f_hz)",
        f.outputs.join(", ")
    )))
}

/// The measured bin nearest `f_hz`, which must be inside the excitation band.
fn bin(function: &str, f: &FrfHandle, f_hz: f64) -> Result<usize> {
    let raw = &f.raw;
    let l = (f_hz * raw.frame_len as f64 / raw.fs).round();
    let bins = raw.band_bins();
    if !(f_hz.is_finite() && l >= *bins.start() as f64 && l <= *bins.end() as f64) {
        return Err(Error::invalid(format!(
            "{function}: {f_hz} Hz is outside the measured band {}–{} Hz",
            raw.frequency(*bins.start()),
            raw.frequency(*bins.end())
        )));
    }
    Ok(l as usize)
}

fn h1(f: &FrfHandle, f_hz: f64) -> Result<DMatrix<Complex64>> {
    let l = bin("h1", f, f_hz)?;
    f.raw.h1_at(l).ok_or_else(|| Error::Numeric(format!("h1: Sxx is singular at {} Hz", f.raw.frequency(l))))
}

/// One entry of `h`, its output and input named or indexed.
fn entry(function: &str, f: &FrfHandle, h: &DMatrix<Complex64>, output: &Dynamic, input: &Dynamic) -> Result<Map> {
    let (i, j) = (channel(function, "output", &f.outputs, output)?, channel(function, "input", &f.inputs, input)?);
    Ok(complex_map(h[(i, j)]))
}

fn coherence(f: &FrfHandle, output: usize, f_hz: f64) -> Result<f64> {
    Ok(f.raw.multiple_coherence(output, bin("coherence", f, f_hz)?))
}

fn describe(f: &mut FrfHandle) -> String {
    format!(
        "Frf({} × {}: {} / {}, {} frames of {} samples)",
        f.outputs.len(),
        f.inputs.len(),
        f.outputs.join(", "),
        f.inputs.join(", "),
        f.raw.frames,
        f.raw.frame_len
    )
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<FrfHandle>("Frf");
    let c = ctx.clone();
    engine.register_fn("measure_frf", move |r: &mut RigHandle, o: Map| call(&c, || measure(&c, r, o)));
    engine.register_fn("at", |f: &mut FrfHandle, hz: f64| {
        let h = f.model.eval(hz);
        entries(f, &h)
    });
    let c = ctx.clone();
    engine.register_fn("at", move |f: &mut FrfHandle, hz: f64, output: Dynamic, input: Dynamic| {
        call(&c, || entry("at", f, &f.model.eval(hz), &output, &input))
    });
    let c = ctx.clone();
    engine.register_fn("h1", move |f: &mut FrfHandle, hz: f64| call(&c, || Ok(entries(f, &h1(f, hz)?))));
    let c = ctx.clone();
    engine.register_fn("h1", move |f: &mut FrfHandle, hz: f64, output: Dynamic, input: Dynamic| {
        call(&c, || entry("h1", f, &h1(f, hz)?, &output, &input))
    });
    let c = ctx.clone();
    engine.register_fn("condition", move |f: &mut FrfHandle, hz: f64| {
        call(&c, || Ok(f.raw.condition(bin("condition", f, hz)?)))
    });
    let c = ctx.clone();
    engine.register_fn("coherence", move |f: &mut FrfHandle, hz: f64| {
        call(&c, || coherence(f, only_output("coherence", f)?, hz))
    });
    let c = ctx.clone();
    engine.register_fn("coherence", move |f: &mut FrfHandle, output: Dynamic, hz: f64| {
        call(&c, || coherence(f, channel("coherence", "output", &f.outputs, &output)?, hz))
    });
    engine.register_get("inputs", |f: &mut FrfHandle| names(&f.inputs).cast::<Array>());
    engine.register_get("outputs", |f: &mut FrfHandle| names(&f.outputs).cast::<Array>());
    engine.register_get("frames", |f: &mut FrfHandle| f.raw.frames as i64);
    engine.register_get("band", |f: &mut FrfHandle| vec![Dynamic::from(f.raw.band.lo), f.raw.band.hi.into()]);
    let c = ctx.clone();
    engine.register_fn("write_frf", move |file: &str, f: FrfHandle| {
        call(&c, || {
            let path = c.out_path(file)?;
            write_csv(&path, &f.raw, Some(&f.model), &f.inputs, &f.outputs)?;
            Ok(path.display().to_string())
        })
    });
    engine.register_fn("to_string", describe);
    engine.register_fn("to_debug", describe);
}
