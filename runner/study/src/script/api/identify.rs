//! Identifying the nonlinearity from a drive and its averaged response (paper section 5, eq. 18
//! per drive channel): x = S⁻¹(C̃y + q(y)), C̃ the per-bin pseudo-inverse of the smoothed FRF
//! without the rig's hold S, q fitted to S·x − C̃y. q_i(y) = Σ_j q_ij(y_j) static polynomials of
//! the responses ([`runner_core::ident::ResponseNonlinearity`]), or with `rate_of` polynomials
//! of one response and its rate ([`runner_core::ident::displacement_and_rate`]), or with `model`
//! one rhai restoring law per channel of a square rig. A one-channel rig is the 1 × 1 case.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::channels::{Side, channel_records, record_value};
use super::iterate::floats;
use super::{Counted, call, progress};
use crate::error::{Error, Result};
use crate::nonlinearity::FittedModel;
use crate::nonlinearity::{self, FitMethod, Model};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, NOISE_KEYS, Options, keys, number};
use crate::script::types::{FrfHandle, NonlinearityHandle, Q, RigHandle};
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::ident::Restoring;
use runner_core::ident::{
    Coupling, averaged_response_mimo, displacement_and_rate, fit_points, fit_response_nonlinearity, held_drive,
    identify_transformed_nonlinearity,
};
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::PerChannel;

/// Where model names without a path are looked up (relative to the working directory).
pub const MODEL_DIR: &str = "scripts/nonlinearity";

pub(super) fn model_path(name: &str) -> PathBuf {
    if name.ends_with(".rhai") || name.contains('/') {
        PathBuf::from(name)
    } else {
        Path::new(MODEL_DIR).join(format!("{name}.rhai"))
    }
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

/// An FRF measured on another rig (other channel names) is an error naming both.
pub fn check_channels(function: &str, rig: &RigHandle, f: &FrfHandle) -> Result<()> {
    if f.inputs != rig.drives || f.outputs != rig.responses {
        return Err(Error::invalid(format!(
            "{function}: the FRF is of outputs {} against inputs {}, rig {} has responses {} and drives {}",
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

fn identify(ctx: &Context, rig: &RigHandle, linear: &FrfHandle, drive: &Dynamic, options: Map) -> Result<Map> {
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
    // The points (y, S·x − C̃y) returned: one record per response and per drive.
    ctx.records.check("identify", rig.drives.len() + rig.responses.len(), x.n)?;
    // The plant without the rig's hold, against the held drive S·x (x − C̃y would be biased by it).
    let mut c_tilde = BlockCirculant::new(&linear.unheld.eval_bins(x.n, rig.fs), x.n)?
        .pseudo_inverse(pinv)
        .map_err(|e| o.invalid(e))?
        .operator;
    let held = x.records.iter().map(|c| held_drive(c, linear.hold, rig.fs)).collect::<runner_core::Result<Vec<_>>>()?;
    let y = {
        let mut system = rig.system.lock().expect("not poisoned");
        let mut counted = Counted { inner: &mut *system, bar: progress(ctx, repeats, "identify") };
        averaged_response_mimo(&mut counted, &x.records, mode, repeats, o.noise()?).map_err(|e| o.invalid(e))?
    };
    let (fit_y, fit_r) = fit_points(&held, &y, &mut c_tilde, &options, x.n)?;
    let weights = options.selection.weights(x.n).map_err(|e| o.invalid(e))?;
    let kept: Vec<usize> = (0..x.n).filter(|&i| weights[i] > 0.0).collect();
    let mut out = Map::new();
    let q = match (model_name, rate_of) {
        (Some(name), _) => {
            if matches!(options.selection, RecordSelection::Window { .. }) {
                return Err(o.invalid("a model script is fitted to the full or the reduced record, not a window"));
            }
            Q::PerChannel(Arc::new(fit_models(&o, rig, &name, (&fit_y, &fit_r), &kept, &mut out)?))
        }
        (None, Some(name)) => {
            let channel = rig.responses.iter().position(|r| *r == name).ok_or_else(|| {
                o.invalid(format!(
                    "option 'rate_of': '{name}' is not a response channel ({})",
                    rig.responses.join(", ")
                ))
            })?;
            let DegreeChoice::Fixed(degree) = choice else { unreachable!("bic refused with rate_of above") };
            let band = x.band.unwrap_or(linear.raw.band);
            let structure = displacement_and_rate(channel, rig.responses.len(), degree, band, rig.fs)?;
            let q = identify_transformed_nonlinearity(&held, &y, &mut c_tilde, &options, &structure)
                .map_err(|e| o.invalid(e))?;
            out.insert("residuals".into(), per_drive(rig, &q.residual_rms));
            out.insert("residual".into(), q.residual_rms.iter().copied().fold(0.0, f64::max).into());
            out.insert("degree".into(), (degree as i64).into());
            out.insert(
                "structure".into(),
                format!("polynomials of {name} and d/dt {name}, shaped by identity and ∬").into(),
            );
            Q::Transformed(Arc::new(q))
        }
        (None, None) => {
            let q = fit_response_nonlinearity(&fit_y, &fit_r, &weights, options.degree, coupling)
                .map_err(|e| o.invalid(e))?;
            insert_polynomials(rig, &q, coupling, &mut out);
            Q::Static(Arc::new(q))
        }
    };
    out.insert("samples".into(), (kept.len() as i64).into());
    let points = |names: &[String], records: &[Vec<f64>]| {
        let kept: Vec<Vec<f64>> = records.iter().map(|c| kept.iter().map(|&i| c[i]).collect()).collect();
        record_value(ctx, names, kept, rig.fs, None)
    };
    out.insert("y".into(), points(&rig.responses, &fit_y));
    out.insert("r".into(), points(&rig.drives, &fit_r));
    let handle =
        NonlinearityHandle { q, pseudo_inverse: pinv, inputs: rig.drives.clone(), outputs: rig.responses.clone() };
    out.insert("nonlinearity".into(), Dynamic::from(handle));
    Ok(out)
}

/// The coefficients of static polynomials: `[a0, a1, ...]` on a one-channel rig, else
/// `#{ drive: #{ response: [a0, a1, ...] } }`; with their names, residuals, degree and coupling.
fn insert_polynomials(
    rig: &RigHandle,
    q: &runner_core::ident::ResponseNonlinearity,
    coupling: Coupling,
    out: &mut Map,
) {
    let list = |c: &[f64]| c.iter().map(|&a| Dynamic::from_float(a)).collect::<Array>();
    let degree = q.degree();
    let coefficients: Dynamic = match q.terms.as_slice() {
        [row] if row.len() == 1 => list(&row[0].as_ref().map(|p| p.coefficients.clone()).unwrap_or_default()).into(),
        terms => rig
            .drives
            .iter()
            .zip(terms)
            .map(|(drive, row)| {
                let terms: Map = rig
                    .responses
                    .iter()
                    .zip(row)
                    .filter_map(|(resp, p)| Some((resp.as_str().into(), list(&p.as_ref()?.coefficients).into())))
                    .collect();
                (drive.as_str().into(), Dynamic::from(terms))
            })
            .collect::<Map>()
            .into(),
    };
    out.insert("coefficients".into(), coefficients);
    out.insert("names".into(), (0..=degree).map(|k| Dynamic::from(format!("a{k}"))).collect::<Array>().into());
    out.insert("residuals".into(), per_drive(rig, &q.residual_rms));
    out.insert("residual".into(), q.residual_rms.iter().copied().fold(0.0, f64::max).into());
    out.insert("degree".into(), (degree as i64).into());
    out.insert("coupling".into(), if coupling == Coupling::Full { "full" } else { "diagonal" }.into());
    out.insert("structure".into(), "static polynomials of the responses".into());
    out.insert("method".into(), "weighted linear least squares".into());
}

/// One rhai restoring model per channel fitted to the points (y_i, (S·x)_i − [C̃y]_i) at the
/// `kept` samples; its coefficients (`[θ...]` on one channel, else `#{ drive: [θ...] }`), names,
/// residuals and fit method go into `out`.
fn fit_models(
    o: &Options,
    rig: &RigHandle,
    name: &str,
    (y, r): (&[Vec<f64>], &[Vec<f64>]),
    kept: &[usize],
    out: &mut Map,
) -> Result<PerChannel<FittedModel>> {
    let constants: Vec<(&str, Dynamic)> =
        if o.has("degree") { vec![("degree", (o.usize("degree", 3)? as i64).into())] } else { Vec::new() };
    let model = Arc::new(Model::load(model_path(name), &constants)?);
    let (mut laws, mut coefficients, mut residuals, mut methods) = (Vec::new(), Map::new(), Vec::new(), Vec::new());
    for (c, drive) in rig.drives.iter().enumerate() {
        let yk: Vec<f64> = kept.iter().map(|&i| y[c][i]).collect();
        let rk: Vec<f64> = kept.iter().map(|&i| r[c][i]).collect();
        let fit = nonlinearity::fit(&model, &yk, &rk).map_err(|e| o.invalid(format!("drive {drive}: {e}")))?;
        coefficients.insert(drive.as_str().into(), floats(&fit.theta));
        residuals.push(fit.residual_rms);
        let method = match fit.method {
            FitMethod::LinearLeastSquares => "linear least squares",
            FitMethod::LevenbergMarquardt => "Levenberg-Marquardt",
        };
        methods.push(if rig.drives.len() == 1 {
            format!("{method}: {}", fit.status)
        } else {
            format!("{drive}: {method}: {}", fit.status)
        });
        laws.push(FittedModel::new(model.clone(), fit.theta)?);
    }
    let coefficients = match coefficients.len() {
        1 => coefficients.into_iter().next().map(|(_, v)| v).unwrap_or_default(),
        _ => coefficients.into(),
    };
    out.insert("coefficients".into(), coefficients);
    out.insert(
        "names".into(),
        model.parameter_names().iter().map(|s| Dynamic::from(s.clone())).collect::<Array>().into(),
    );
    out.insert("residuals".into(), per_drive(rig, &residuals));
    out.insert("residual".into(), residuals.iter().copied().fold(0.0, f64::max).into());
    out.insert("structure".into(), format!("the model {} per channel, q_i(y_i)", model.origin().display()).into());
    out.insert("method".into(), methods.join("; ").into());
    out.insert("numerical_derivative".into(), (!model.has_derivative()).into());
    Ok(PerChannel::new(laws)?)
}

/// `#{ drive: value }` of one number per drive channel.
fn per_drive(rig: &RigHandle, values: &[f64]) -> Dynamic {
    rig.drives.iter().zip(values).map(|(d, r)| (d.as_str().into(), Dynamic::from_float(*r))).collect::<Map>().into()
}

/// q at one response point `#{ response: value }` (every response): `#{ drive: q_i }`.
fn q_at(nl: &NonlinearityHandle, y: &Map) -> Result<Map> {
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
                .ok_or_else(|| Error::invalid(format!("q: response '{o}' must be a finite number, got {v}")))
        })
        .collect::<Result<Vec<_>>>()?;
    let values = q_values(nl, &point)?;
    Ok(nl.inputs.iter().zip(values).map(|(d, q)| (d.as_str().into(), Dynamic::from_float(q))).collect())
}

/// q at one response value on a one-response rig: a number for one drive, else `#{ drive: q_i }`.
fn q_at_value(nl: &NonlinearityHandle, y: f64) -> Result<Dynamic> {
    if nl.outputs.len() != 1 {
        return Err(Error::invalid(format!(
            "q: the rig has responses {}: give the point as a map #{{ response: value }}",
            nl.outputs.join(", ")
        )));
    }
    let values = q_values(nl, &[y])?;
    Ok(match values.as_slice() {
        [q] => Dynamic::from_float(*q),
        _ => nl
            .inputs
            .iter()
            .zip(values)
            .map(|(d, q)| (d.as_str().into(), Dynamic::from_float(q)))
            .collect::<Map>()
            .into(),
    })
}

/// q_i at one point, a value per response channel.
pub(super) fn q_values(nl: &NonlinearityHandle, point: &[f64]) -> Result<Vec<f64>> {
    let point: Vec<Vec<f64>> = point.iter().map(|&v| vec![v]).collect();
    match &nl.q {
        Q::Static(q) => Ok(q.eval(&point).into_iter().map(|q| q[0]).collect()),
        Q::PerChannel(q) => q.laws.iter().zip(&point).map(|(law, y)| Ok(law.q(y)?[0])).collect(),
        Q::Transformed(_) => Err(Error::invalid(
            "q: a nonlinearity in a response and its rate acts on records (its rate needs the whole record), not on \
             one point",
        )),
    }
}

fn describe(nl: &mut NonlinearityHandle) -> String {
    let kind = match &nl.q {
        Q::Static(q) => format!("polynomials of degree {}", q.degree()),
        Q::Transformed(_) => "curves of a response and its rate".to_owned(),
        Q::PerChannel(q) => {
            format!("model {}", q.laws.first().map(|m| m.model.origin().display().to_string()).unwrap_or_default())
        }
    };
    format!("Nonlinearity({} drives × {} responses, {kind})", nl.inputs.len(), nl.outputs.len())
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<NonlinearityHandle>("Nonlinearity");
    let c = ctx.clone();
    engine.register_fn("identify", move |r: &mut RigHandle, linear: FrfHandle, x: Dynamic, o: Map| {
        call(&c, || identify(&c, r, &linear, &x, o))
    });
    let c = ctx.clone();
    engine.register_fn("q", move |nl: &mut NonlinearityHandle, y: Map| call(&c, || q_at(nl, &y)));
    let c = ctx.clone();
    engine.register_fn("q", move |nl: &mut NonlinearityHandle, y: f64| call(&c, || q_at_value(nl, y)));
    engine.register_fn("to_string", describe);
    engine.register_fn("to_debug", describe);
}
