//! Measuring an FRF on a rig and smoothing it by the rational fit.

use std::sync::Arc;

use num_complex::Complex64;
use rhai::{Dynamic, Engine, Map};

use super::{Counted, call, progress};
use crate::error::Result;
use crate::script::context::Context;
use crate::script::options::{NOISE_KEYS, Options, keys};
use crate::script::types::{FrfHandle, RigHandle};
use runner_core::frf::{FitConfig, FrfConfig, FrfMode, fit_rational, fit_rational_divided, measure};
use runner_core::signal::{Band, RandomSpec, Spectrum};

fn measure_frf(ctx: &Context, rig: &RigHandle, options: Map) -> Result<Map> {
    let allowed = keys(
        &["rms", "lo", "hi", "pink", "frames", "n", "lead_in", "seed", "num_order", "den_order", "mass"],
        &[&NOISE_KEYS],
    );
    if rig.is_multichannel() {
        return super::frf_matrix::measure(ctx, rig, options);
    }
    let o = Options::new("measure_frf", options, &allowed)?;
    let defaults = FrfConfig::default();
    let band = Band::new(o.f64("lo", defaults.excitation.band.lo)?, o.f64("hi", defaults.excitation.band.hi)?)
        .map_err(|e| o.invalid(e))?;
    band.check_nyquist(rig.fs).map_err(|e| o.invalid(e))?;
    let spectrum = if o.bool("pink", false)? { Spectrum::Pink } else { Spectrum::White };
    let cfg = FrfConfig {
        excitation: RandomSpec { band, rms: o.f64("rms", defaults.excitation.rms)?, spectrum },
        frame_len: o.usize("n", rig.n)?,
        frames: o.usize("frames", defaults.frames)?,
        mode: FrfMode::PeriodicRandom { lead_in: o.usize("lead_in", 2)? },
        seed: o.usize("seed", defaults.seed as usize)? as u64,
        noise: o.noise()?,
        input: 0,
        output: 0,
    };
    ctx.records.check_samples("measure_frf", cfg.frame_len)?;
    let fit =
        FitConfig { num_order: o.usize("num_order", 1)?, den_order: o.usize("den_order", 2)?, ..FitConfig::default() };
    let mass = o.opt_f64("mass")?;
    let mut system = rig.system.lock().expect("not poisoned");
    let hold = system.hold();
    let raw = {
        let mut counted = Counted { inner: &mut *system, bar: progress(ctx, cfg.frames, "measure_frf") };
        measure(&mut counted, &cfg).map_err(|e| o.invalid(e))?
    };
    let model = fit_rational(&raw, &fit).map_err(|e| o.invalid(e))?;
    let unheld = fit_rational_divided(&raw, &fit, |f| hold.transfer(f, rig.fs)).map_err(|e| o.invalid(e))?;
    let coherence = raw.coherence();
    let bins = band.bins(raw.frame_len, raw.fs);
    let coherence_min = bins.map(|l| coherence[l]).fold(1.0_f64, f64::min);
    let mut out = Map::new();
    if let Some(s) = model.second_order() {
        out.insert("f_n".into(), s.natural_frequency_hz.into());
        out.insert("zeta".into(), s.damping_ratio.into());
    }
    out.insert("static_gain".into(), model.static_gain().into());
    out.insert("residual".into(), model.residual().into());
    out.insert("converged".into(), model.converged().into());
    out.insert("coherence_min".into(), coherence_min.into());
    out.insert(
        "numerator".into(),
        model.numerator().into_iter().map(Dynamic::from_float).collect::<rhai::Array>().into(),
    );
    out.insert(
        "denominator".into(),
        model.denominator().into_iter().map(Dynamic::from_float).collect::<rhai::Array>().into(),
    );
    if let Some(m) = mass {
        let p = model.mass_spring_damper(m).map_err(|e| o.invalid(e))?;
        out.insert("m".into(), p.m.into());
        out.insert("c".into(), p.c.into());
        out.insert("k".into(), p.k.into());
    }
    let handle = FrfHandle { raw: Arc::new(raw), model: Arc::new(model), hold, unheld: Arc::new(unheld) };
    out.insert("frf".into(), Dynamic::from(handle));
    Ok(out)
}

/// `#{ re, im, abs, phase_deg }` of one FRF value.
pub fn complex_map(h: Complex64) -> Map {
    let mut m = Map::new();
    m.insert("re".into(), h.re.into());
    m.insert("im".into(), h.im.into());
    m.insert("abs".into(), h.norm().into());
    m.insert("phase_deg".into(), h.arg().to_degrees().into());
    m
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<FrfHandle>("Frf");
    let c = ctx.clone();
    engine.register_fn("measure_frf", move |r: &mut RigHandle, o: Map| call(&c, || measure_frf(&c, r, o)));
    engine.register_fn("at", |f: &mut FrfHandle, hz: f64| complex_map(f.model.eval(hz)));
    engine.register_fn("to_string", |f: &mut FrfHandle| {
        format!(
            "Frf({} frames of {} samples, smoothed {}/{})",
            f.raw.frames,
            f.raw.frame_len,
            f.model.numerator_order(),
            f.model.denominator_order()
        )
    });
    engine.register_fn("to_debug", |f: &mut FrfHandle| {
        format!(
            "Frf({} frames of {} samples, smoothed {}/{})",
            f.raw.frames,
            f.raw.frame_len,
            f.model.numerator_order(),
            f.model.denominator_order()
        )
    });
}
