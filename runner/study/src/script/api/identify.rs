//! Identifying the nonlinearity q from a drive and its averaged response (paper section 5):
//! a polynomial of chosen degree, or any model script from `scripts/nonlinearity/`.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::nonlinearity::FittedModel;
use crate::nonlinearity::{self, FitMethod, Model};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, NOISE_KEYS, Options, keys};
use crate::script::types::{FrfHandle, NonlinearityHandle, RigHandle, Signal};
use runner_core::ident::{
    DegreeChoice, IdentOptions, RecordSelection, averaged_response, held_drive, identify_nonlinearity,
    linear_inverse_residual,
};

/// Where model names without a path are looked up (relative to the working directory).
pub const MODEL_DIR: &str = "scripts/nonlinearity";

pub(super) fn model_path(name: &str) -> PathBuf {
    if name.ends_with(".rhai") || name.contains('/') {
        PathBuf::from(name)
    } else {
        Path::new(MODEL_DIR).join(format!("{name}.rhai"))
    }
}

fn floats(v: &[f64]) -> Dynamic {
    v.iter().map(|&x| Dynamic::from_float(x)).collect::<Array>().into()
}

pub(super) fn selection(o: &Options) -> Result<RecordSelection> {
    let fraction = o.f64("trim", 0.1)?;
    match o.string("record", "full")?.as_str() {
        "full" => Ok(RecordSelection::Full),
        "reduced" => Ok(RecordSelection::Trim { fraction }),
        "window" => Ok(RecordSelection::Window { taper: fraction }),
        other => {
            Err(o.invalid(format!("option 'record' must be \"full\", \"reduced\" or \"window\", got \"{other}\"")))
        }
    }
}

fn identify(ctx: &Context, rig: &RigHandle, linear: &FrfHandle, x: &Signal, options: Map) -> Result<Map> {
    let allowed = keys(&["degree", "bic", "model", "repeats", "record", "trim", "lowpass"], &[&MODE_KEYS, &NOISE_KEYS]);
    let o = Options::new("identify", options, &allowed)?;
    if rig.is_multichannel() {
        return Err(o.invalid(format!(
            "rig {} has several channels: pass the FrfMatrix from measure_frf on it and a map of drive signals",
            rig.path
        )));
    }
    let mode = o.mode()?;
    let repeats = o.usize("repeats", 5)?;
    let select = selection(&o)?;
    let lowpass = o.opt_f64("lowpass")?;
    if let Some(l) = lowpass
        && !(l > 0.0 && l <= rig.fs / 2.0)
    {
        return Err(o.invalid(format!("option 'lowpass' must be in (0, {}] Hz (Nyquist), got {l}", rig.fs / 2.0)));
    }
    let degree = o.usize("degree", 3)?;
    let model_name = o.opt_string("model")?;
    if x.fs != rig.fs {
        return Err(o.invalid(format!("the drive is sampled at {} Hz, the rig at {} Hz", x.fs, rig.fs)));
    }
    let n = x.data.len();
    // The points (y, x − C̃y) returned: two records of at most n samples.
    ctx.records.check("identify", 2, n)?;
    // The plant without the rig's hold, against the held drive S·x (x − C̃y would be biased by it).
    let bins = linear.unheld.eval_bins(n, rig.fs);
    let held = held_drive(&x.data, linear.hold, rig.fs)?;
    let y = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted = Counted { inner: &mut *system, bar: progress(ctx, repeats, "identify") };
        averaged_response(&mut counted, &x.data, mode, repeats, o.noise()?).map_err(|e| o.invalid(e))?
    };
    let (ys, rs) = linear_inverse_residual(&held, &y, &bins, lowpass, rig.fs)?;
    let weights = select.weights(n).map_err(|e| o.invalid(e))?;
    let kept: Vec<usize> = (0..n).filter(|&i| weights[i] > 0.0).collect();
    let mut out = Map::new();
    let handle = match model_name {
        None => {
            let choice = match o.usize("bic", 0)? {
                0 => DegreeChoice::Fixed(degree),
                max => DegreeChoice::Bic { max },
            };
            let opts = IdentOptions { degree: choice, selection: select, lowpass_hz: lowpass, sample_rate: rig.fs };
            let nl = identify_nonlinearity(&held, &y, &bins, &opts).map_err(|e| o.invalid(e))?;
            let names: Array = (0..nl.polynomial.coefficients.len()).map(|k| Dynamic::from(format!("a{k}"))).collect();
            out.insert("names".into(), names.into());
            out.insert("coefficients".into(), floats(&nl.polynomial.coefficients));
            out.insert("residual".into(), nl.residual_rms.into());
            out.insert("method".into(), "weighted linear least squares".into());
            out.insert("numerical_derivative".into(), false.into());
            NonlinearityHandle::Polynomial(nl.polynomial)
        }
        Some(name) => {
            if matches!(select, RecordSelection::Window { .. }) {
                return Err(o.invalid("a model script is fitted to the full or the reduced record, not a window"));
            }
            let path = model_path(&name);
            let constants: Vec<(&str, Dynamic)> =
                if o.has("degree") { vec![("degree", (degree as i64).into())] } else { Vec::new() };
            let model = Arc::new(Model::load(&path, &constants)?);
            let (yk, rk): (Vec<f64>, Vec<f64>) = kept.iter().map(|&i| (ys[i], rs[i])).unzip();
            let fit = nonlinearity::fit(&model, &yk, &rk)?;
            out.insert("names".into(), fit.names.iter().map(|s| Dynamic::from(s.clone())).collect::<Array>().into());
            out.insert("coefficients".into(), floats(&fit.theta));
            out.insert("residual".into(), fit.residual_rms.into());
            let method = match fit.method {
                FitMethod::LinearLeastSquares => "linear least squares",
                FitMethod::LevenbergMarquardt => "Levenberg-Marquardt",
            };
            out.insert("method".into(), format!("{method}: {}", fit.status).into());
            out.insert("numerical_derivative".into(), (!model.has_derivative()).into());
            NonlinearityHandle::Model(FittedModel::new(model, fit.theta)?)
        }
    };
    out.insert("samples".into(), (kept.len() as i64).into());
    out.insert("y".into(), Dynamic::from(ctx.records.signal(kept.iter().map(|&i| ys[i]).collect(), rig.fs, None)));
    out.insert("r".into(), Dynamic::from(ctx.records.signal(kept.iter().map(|&i| rs[i]).collect(), rig.fs, None)));
    out.insert("nonlinearity".into(), Dynamic::from(handle));
    Ok(out)
}

fn q_at(nl: &NonlinearityHandle, y: f64) -> Result<f64> {
    nl.eval(&[y])?.first().copied().ok_or_else(|| Error::Numeric("q returned no value".into()))
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<NonlinearityHandle>("Nonlinearity");
    let c = ctx.clone();
    engine.register_fn("identify", move |r: &mut RigHandle, linear: FrfHandle, x: Signal, o: Map| {
        call(&c, || identify(&c, r, &linear, &x, o))
    });
    let c = ctx.clone();
    engine.register_fn("q", move |nl: &mut NonlinearityHandle, y: f64| call(&c, || q_at(nl, y)));
    engine.register_fn("to_string", |nl: &mut NonlinearityHandle| match nl {
        NonlinearityHandle::Polynomial(p) => format!("Polynomial({:?})", p.coefficients),
        NonlinearityHandle::Model(m) => format!("Model({}, {:?})", m.model.origin().display(), m.theta),
    });
}
