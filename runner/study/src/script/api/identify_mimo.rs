//! Identification on rigs with several channels: x = C̃y + q(y), q_i(y) = Σ_j q_ij(y_j) static
//! polynomials of the responses ([`runner_core::ident::ResponseNonlinearity`]), or with
//! `rate_of` polynomials of one response and its rate ([`runner_core::ident::displacement_and_rate`]),
//! or with `model` one rhai restoring law per channel of a square rig (as on one channel);
//! C̃ the per-bin pseudo-inverse of the smoothed linear FRF matrix.

use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::channels::{Side, channel_records};
use super::identify::{model_path, selection};
use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::nonlinearity::FittedModel;
use crate::nonlinearity::{self, Model};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, NOISE_KEYS, Options, keys, number};
use crate::script::types::{FrfMatrixHandle, MimoNonlinearityHandle, MimoQ, RigHandle};
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::ident::Restoring;
use runner_core::ident::{
    Coupling, averaged_response_mimo, displacement_and_rate, fit_points, identify_response_nonlinearity,
    identify_transformed_nonlinearity,
};
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::PerChannel;

/// An FRF matrix measured on another rig (other channel names) is an error naming both.
pub fn check_channels(function: &str, rig: &RigHandle, f: &FrfMatrixHandle) -> Result<()> {
    if f.inputs != rig.drives || f.outputs != rig.responses {
        return Err(Error::invalid(format!(
            "{function}: the FRF matrix is of outputs {} against inputs {}, rig {} has responses {} and drives {}",
            f.outputs.join(", "),
            f.inputs.join(", "),
            rig.path,
            rig.responses.join(", "),
            rig.drives.join(", ")
        )));
    }
    Ok(())
}

/// The `cutoff` option: a relative singular-value cutoff in (0, 1).
pub fn cutoff(o: &Options, default: f64) -> Result<f64> {
    let cutoff = o.f64("cutoff", default)?;
    if !(cutoff > 0.0 && cutoff < 1.0) {
        return Err(o.invalid(format!("option 'cutoff' must be in (0, 1), got {cutoff}")));
    }
    Ok(cutoff)
}

/// The per-bin pseudo-inverse with the `cutoff` option (default 1e-3).
pub fn pseudo_inverse(o: &Options) -> Result<PseudoInverse> {
    let default = PseudoInverse::default();
    Ok(PseudoInverse { relative_cutoff: cutoff(o, default.relative_cutoff)?, ..default })
}

fn identify(ctx: &Context, rig: &RigHandle, linear: &FrfMatrixHandle, drive: &Dynamic, options: Map) -> Result<Map> {
    let allowed = keys(
        &["degree", "coupling", "cutoff", "repeats", "record", "trim", "lowpass", "bic", "model", "rate_of"],
        &[&MODE_KEYS, &NOISE_KEYS],
    );
    let o = Options::new("identify", options, &allowed)?;
    let model_name = o.opt_string("model")?;
    if model_name.is_some() {
        if let Some(key) = ["rate_of", "bic", "coupling"].into_iter().find(|k| o.has(k)) {
            return Err(o.invalid(format!(
                "option '{key}' does not apply with 'model': a model is fitted per channel, q_i(y_i)"
            )));
        }
        if rig.drives.len() != rig.responses.len() {
            return Err(o.invalid(format!(
                "option 'model' fits one restoring law per channel, q_i(y_i), on a square rig; rig {} has {} drives \
                 and {} responses (fit polynomials of every response instead: 'degree')",
                rig.path,
                rig.drives.len(),
                rig.responses.len()
            )));
        }
    }
    check_channels("identify", rig, linear)?;
    let mode = o.mode()?;
    let repeats = o.usize("repeats", 5)?;
    let lowpass = o.opt_f64("lowpass")?;
    if let Some(l) = lowpass
        && !(l > 0.0 && l <= rig.fs / 2.0)
    {
        return Err(o.invalid(format!("option 'lowpass' must be in (0, {}] Hz (Nyquist), got {l}", rig.fs / 2.0)));
    }
    let coupling = match o.string("coupling", "full")?.as_str() {
        "full" => Coupling::Full,
        "diagonal" => Coupling::Diagonal,
        other => return Err(o.invalid(format!("option 'coupling' must be \"full\" or \"diagonal\", got \"{other}\""))),
    };
    let pinv = pseudo_inverse(&o)?;
    let rate_of = o.opt_string("rate_of")?;
    if rate_of.is_some() && (o.has("bic") || o.has("coupling")) {
        return Err(o.invalid("option 'rate_of' fits its own structure at a fixed 'degree'; drop 'bic' and 'coupling'"));
    }
    let choice = match o.usize("bic", 0)? {
        0 => DegreeChoice::Fixed(o.usize("degree", 3)?),
        max => DegreeChoice::Bic { max },
    };
    let options = IdentOptions { degree: choice, selection: selection(&o)?, lowpass_hz: lowpass, sample_rate: rig.fs };
    let x = channel_records("identify", rig, Side::Drive, drive, true)?;
    let mut c_tilde = BlockCirculant::new(&linear.model.eval_bins(x.n, rig.fs), x.n)?
        .pseudo_inverse(pinv)
        .map_err(|e| o.invalid(e))?
        .operator;
    let y = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted = Counted { inner: &mut *system, bar: progress(ctx, repeats, "identify") };
        averaged_response_mimo(&mut counted, &x.records, mode, repeats, o.noise()?).map_err(|e| o.invalid(e))?
    };
    let weights = options.selection.weights(x.n).map_err(|e| o.invalid(e))?;
    let samples = weights.iter().filter(|&&w| w > 0.0).count() as i64;
    let handle = |q: MimoQ| MimoNonlinearityHandle {
        q,
        pseudo_inverse: pinv,
        inputs: rig.drives.clone(),
        outputs: rig.responses.clone(),
    };
    if let Some(name) = model_name {
        return identify_models(&o, rig, &name, &x.records, &y, &mut c_tilde, &options, samples, handle);
    }
    if let Some(name) = rate_of {
        let channel = rig.responses.iter().position(|r| *r == name).ok_or_else(|| {
            o.invalid(format!("option 'rate_of': '{name}' is not a response channel ({})", rig.responses.join(", ")))
        })?;
        let DegreeChoice::Fixed(degree) = choice else { unreachable!("bic refused with rate_of above") };
        let band = x.band.unwrap_or(linear.raw.band);
        let structure = displacement_and_rate(channel, rig.responses.len(), degree, band, rig.fs)?;
        let q = identify_transformed_nonlinearity(&x.records, &y, &mut c_tilde, &options, &structure)
            .map_err(|e| o.invalid(e))?;
        let mut out = Map::new();
        out.insert("residuals".into(), per_drive(rig, &q.residual_rms));
        out.insert("residual".into(), q.residual_rms.iter().copied().fold(0.0, f64::max).into());
        out.insert("degree".into(), (degree as i64).into());
        out.insert(
            "structure".into(),
            format!("polynomials of {name} and d/dt {name}, shaped by identity and ∬").into(),
        );
        out.insert("samples".into(), samples.into());
        out.insert("nonlinearity".into(), Dynamic::from(handle(MimoQ::Transformed(Arc::new(q)))));
        return Ok(out);
    }
    let q =
        identify_response_nonlinearity(&x.records, &y, &mut c_tilde, &options, coupling).map_err(|e| o.invalid(e))?;
    let mut coefficients = Map::new();
    for (drive, row) in rig.drives.iter().zip(&q.terms) {
        let terms: Map = rig
            .responses
            .iter()
            .zip(row)
            .filter_map(|(resp, p)| {
                let p = p.as_ref()?;
                Some((
                    resp.as_str().into(),
                    p.coefficients.iter().map(|&a| Dynamic::from_float(a)).collect::<Array>().into(),
                ))
            })
            .collect();
        coefficients.insert(drive.as_str().into(), terms.into());
    }
    let mut out = Map::new();
    out.insert("coefficients".into(), coefficients.into());
    out.insert("residuals".into(), per_drive(rig, &q.residual_rms));
    out.insert("residual".into(), q.residual_rms.iter().copied().fold(0.0, f64::max).into());
    // The degree used (chosen by BIC or given): every term has it.
    let degree = q.terms.iter().flatten().flatten().map(|p| p.coefficients.len() - 1).max().unwrap_or(0);
    out.insert("degree".into(), (degree as i64).into());
    out.insert("coupling".into(), if coupling == Coupling::Full { "full" } else { "diagonal" }.into());
    out.insert("structure".into(), "static polynomials of the responses".into());
    out.insert("samples".into(), samples.into());
    out.insert("nonlinearity".into(), Dynamic::from(handle(MimoQ::Static(Arc::new(q)))));
    Ok(out)
}

/// One rhai restoring model per channel fitted to (y_i, x_i − [C̃y]_i) on the selected samples,
/// after the low-pass when given.
#[allow(clippy::too_many_arguments)]
fn identify_models(
    o: &Options,
    rig: &RigHandle,
    name: &str,
    x: &[Vec<f64>],
    y: &[Vec<f64>],
    c_tilde: &mut BlockCirculant,
    options: &IdentOptions,
    samples: i64,
    handle: impl Fn(MimoQ) -> MimoNonlinearityHandle,
) -> Result<Map> {
    if matches!(options.selection, RecordSelection::Window { .. }) {
        return Err(o.invalid("a model script is fitted to the full or the reduced record, not a window"));
    }
    let n = x[0].len();
    let (y, r) = fit_points(x, y, c_tilde, options, n)?;
    let weights = options.selection.weights(n)?;
    let kept: Vec<usize> = (0..n).filter(|&i| weights[i] > 0.0).collect();
    let constants: Vec<(&str, Dynamic)> =
        if o.has("degree") { vec![("degree", (o.usize("degree", 3)? as i64).into())] } else { Vec::new() };
    let model = Arc::new(Model::load(model_path(name), &constants)?);
    let (mut laws, mut coefficients, mut residuals) = (Vec::new(), Map::new(), Vec::new());
    for (c, drive) in rig.drives.iter().enumerate() {
        let yk: Vec<f64> = kept.iter().map(|&i| y[c][i]).collect();
        let rk: Vec<f64> = kept.iter().map(|&i| r[c][i]).collect();
        let fit = nonlinearity::fit(&model, &yk, &rk).map_err(|e| o.invalid(format!("drive {drive}: {e}")))?;
        coefficients
            .insert(drive.as_str().into(), fit.theta.iter().map(|&a| Dynamic::from_float(a)).collect::<Array>().into());
        residuals.push(fit.residual_rms);
        laws.push(FittedModel::new(model.clone(), fit.theta)?);
    }
    let mut out = Map::new();
    out.insert(
        "names".into(),
        model.parameter_names().iter().map(|s| Dynamic::from(s.clone())).collect::<Array>().into(),
    );
    out.insert("coefficients".into(), coefficients.into());
    out.insert("residuals".into(), per_drive(rig, &residuals));
    out.insert("residual".into(), residuals.iter().copied().fold(0.0, f64::max).into());
    out.insert("structure".into(), format!("the model {} per channel, q_i(y_i)", model.origin().display()).into());
    out.insert("samples".into(), samples.into());
    out.insert("nonlinearity".into(), Dynamic::from(handle(MimoQ::PerChannel(Arc::new(PerChannel::new(laws)?)))));
    Ok(out)
}

/// `#{ drive: value }` of one number per drive channel.
fn per_drive(rig: &RigHandle, values: &[f64]) -> Dynamic {
    rig.drives.iter().zip(values).map(|(d, r)| (d.as_str().into(), Dynamic::from_float(*r))).collect::<Map>().into()
}

/// q at one response point `#{ response: value }` (every response): `#{ drive: q_i }`.
fn q_at(nl: &MimoNonlinearityHandle, y: &Map) -> Result<Map> {
    if let Some(k) = y.keys().find(|k| !nl.outputs.iter().any(|o| o == k.as_str())) {
        return Err(Error::invalid(format!("q: '{k}' is not a response channel ({})", nl.outputs.join(", "))));
    }
    let point = nl
        .outputs
        .iter()
        .map(|o| {
            let v = y.get(o.as_str()).ok_or_else(|| Error::invalid(format!("q: the point lacks response '{o}'")))?;
            number(v)
                .filter(|x| x.is_finite())
                .map(|x| vec![x])
                .ok_or_else(|| Error::invalid(format!("q: response '{o}' must be a finite number, got {v}")))
        })
        .collect::<Result<Vec<_>>>()?;
    let values: Vec<f64> = match &nl.q {
        MimoQ::Static(q) => q.eval(&point).into_iter().map(|q| q[0]).collect(),
        MimoQ::PerChannel(q) => q.laws.iter().zip(&point).map(|(law, y)| Ok(law.q(y)?[0])).collect::<Result<_>>()?,
        MimoQ::Transformed(_) => {
            return Err(Error::invalid(
                "q: a nonlinearity in a response and its rate acts on records (its rate needs the whole record), not \
                 on one point",
            ));
        }
    };
    Ok(nl.inputs.iter().zip(values).map(|(d, q)| (d.as_str().into(), Dynamic::from_float(q))).collect())
}

fn describe(nl: &mut MimoNonlinearityHandle) -> String {
    format!("MimoNonlinearity({} drives × {} responses)", nl.inputs.len(), nl.outputs.len())
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<MimoNonlinearityHandle>("MimoNonlinearity");
    let c = ctx.clone();
    engine.register_fn("identify", move |r: &mut RigHandle, linear: FrfMatrixHandle, x: Dynamic, o: Map| {
        call(&c, || identify(&c, r, &linear, &x, o))
    });
    let c = ctx.clone();
    engine.register_fn("q", move |nl: &mut MimoNonlinearityHandle, y: Map| call(&c, || q_at(nl, &y)));
    engine.register_fn("to_string", describe);
    engine.register_fn("to_debug", describe);
}
