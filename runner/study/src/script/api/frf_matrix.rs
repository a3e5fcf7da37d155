//! FRF matrices on rigs with several channels: `measure_frf` measures every output against every
//! input at once (uncorrelated periodic noise per input) and smooths every entry by a rational
//! fit; the `FrfMatrix` type evaluates it by channel name.

use std::sync::Arc;

use nalgebra::DMatrix;
use num_complex::Complex64;
use rhai::{Array, Dynamic, Engine, Map};

use super::frf::complex_map;
use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::options::{NOISE_KEYS, Options, keys};
use crate::script::types::{FrfMatrixHandle, RigHandle};
use crate::study::write_frf_matrix_csv;
use runner_core::frf::{FitConfig, FrfMatrixConfig, measure_matrix};
use runner_core::signal::{Band, RandomSpec, Spectrum};
use runner_rig::rig::nearest;

fn names(v: &[String]) -> Dynamic {
    v.iter().map(|s| Dynamic::from(s.clone())).collect::<Array>().into()
}

/// `measure_frf` on a rig with several drive or response channels.
pub fn measure(ctx: &Context, rig: &RigHandle, options: Map) -> Result<Map> {
    let allowed = keys(
        &["rms", "lo", "hi", "pink", "frames", "n", "lead_in", "seed", "num_order", "den_order", "mass"],
        &[&NOISE_KEYS],
    );
    let o = Options::new("measure_frf", options, &allowed)?;
    if o.has("mass") {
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
    ctx.records.check_samples("measure_frf", cfg.frame_len)?;
    let fit =
        FitConfig { num_order: o.usize("num_order", 3)?, den_order: o.usize("den_order", 4)?, ..FitConfig::default() };
    let raw = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted = Counted { inner: &mut *system, bar: progress(ctx, cfg.frames, "measure_frf (matrix)") };
        measure_matrix(&mut counted, &cfg).map_err(|e| o.invalid(e))?
    };
    let model = raw.fit_rational(&fit).map_err(|e| o.invalid(e))?;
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
    let handle = FrfMatrixHandle {
        raw: Arc::new(raw),
        model: Arc::new(model),
        inputs: rig.drives.clone(),
        outputs: rig.responses.clone(),
    };
    m.insert("frf".into(), Dynamic::from(handle));
    Ok(m)
}

/// `#{ output: #{ input: #{ re, im, abs, phase_deg } } }`.
fn entries(f: &FrfMatrixHandle, h: &DMatrix<Complex64>) -> Map {
    f.outputs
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
        .collect()
}

/// The measured bin nearest `f_hz`, which must be inside the excitation band.
fn bin(function: &str, f: &FrfMatrixHandle, f_hz: f64) -> Result<usize> {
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

fn h1(f: &FrfMatrixHandle, f_hz: f64) -> Result<Map> {
    let l = bin("h1", f, f_hz)?;
    let h =
        f.raw.h1_at(l).ok_or_else(|| Error::Numeric(format!("h1: Sxx is singular at {} Hz", f.raw.frequency(l))))?;
    Ok(entries(f, &h))
}

fn coherence(f: &FrfMatrixHandle, output: &str, f_hz: f64) -> Result<f64> {
    let i = f.outputs.iter().position(|o| o == output).ok_or_else(|| {
        let hint = nearest(output, f.outputs.iter().map(String::as_str))
            .map(|n| format!("; did you mean '{n}'?"))
            .unwrap_or_default();
        Error::invalid(format!("coherence: '{output}' is not an output ({}){hint}", f.outputs.join(", ")))
    })?;
    Ok(f.raw.multiple_coherence(i, bin("coherence", f, f_hz)?))
}

fn describe(f: &mut FrfMatrixHandle) -> String {
    format!(
        "FrfMatrix({} × {}: {} / {}, {} frames of {} samples)",
        f.outputs.len(),
        f.inputs.len(),
        f.outputs.join(", "),
        f.inputs.join(", "),
        f.raw.frames,
        f.raw.frame_len
    )
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<FrfMatrixHandle>("FrfMatrix");
    engine.register_fn("at", |f: &mut FrfMatrixHandle, hz: f64| {
        let h = f.model.eval(hz);
        entries(f, &h)
    });
    let c = ctx.clone();
    engine.register_fn("h1", move |f: &mut FrfMatrixHandle, hz: f64| call(&c, || h1(f, hz)));
    let c = ctx.clone();
    engine.register_fn("condition", move |f: &mut FrfMatrixHandle, hz: f64| {
        call(&c, || Ok(f.raw.condition(bin("condition", f, hz)?)))
    });
    let c = ctx.clone();
    engine.register_fn("coherence", move |f: &mut FrfMatrixHandle, output: &str, hz: f64| {
        call(&c, || coherence(f, output, hz))
    });
    engine.register_get("inputs", |f: &mut FrfMatrixHandle| names(&f.inputs).cast::<Array>());
    engine.register_get("outputs", |f: &mut FrfMatrixHandle| names(&f.outputs).cast::<Array>());
    engine.register_get("frames", |f: &mut FrfMatrixHandle| f.raw.frames as i64);
    engine.register_get("band", |f: &mut FrfMatrixHandle| vec![Dynamic::from(f.raw.band.lo), f.raw.band.hi.into()]);
    let c = ctx.clone();
    engine.register_fn("write_frf_matrix", move |file: &str, f: FrfMatrixHandle| {
        call(&c, || {
            let path = c.out_path(file)?;
            write_frf_matrix_csv(&path, &f.raw, &f.inputs, &f.outputs)?;
            Ok(path.display().to_string())
        })
    });
    engine.register_fn("to_string", describe);
    engine.register_fn("to_debug", describe);
}
