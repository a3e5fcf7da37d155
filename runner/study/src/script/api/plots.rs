//! SVG figures written into the output directory: convergence, FRF,
//! nonlinearity scatter, time history. Each returns the path written.

use std::sync::Arc;

use rhai::{Array, Dynamic, Engine, Map};

use super::call;
use super::identify::q_values;
use crate::error::{Error, Result};
use crate::plot;
use crate::script::context::Context;
use crate::script::options::{Options, number};
use crate::script::types::{FrfHandle, NonlinearityHandle, Signal};
use crate::study::{ReportChannel, ill_conditioned_raw_bins, write_frf_svg};
use runner_core::circulant_block::PseudoInverse;

fn field<T: Clone + 'static>(function: &str, map: &Map, key: &str, what: &str) -> Result<T> {
    let v = map.get(key).ok_or_else(|| Error::invalid(format!("{function}: entry lacks '{key}' ({what})")))?;
    v.clone()
        .try_cast::<T>()
        .ok_or_else(|| Error::invalid(format!("{function}: '{key}' must be {what}, got {}", v.type_name())))
}

fn numbers(function: &str, a: &Array) -> Result<Vec<f64>> {
    a.iter().map(|d| number(d).ok_or_else(|| Error::invalid(format!("{function}: '{d}' is not a number")))).collect()
}

/// `series`: iterate results, or any maps with `label` and `errors` (percent per run from run 0).
fn convergence(ctx: &Context, file: &str, title: &str, series: Array) -> Result<String> {
    let path = ctx.out_path(file)?;
    let mut data = Vec::new();
    for s in &series {
        let m = s.clone().try_cast::<Map>().ok_or_else(|| {
            Error::invalid(format!(
                "plot_convergence: each series must be a map with label and errors, got {}",
                s.type_name()
            ))
        })?;
        let label: String = field::<rhai::ImmutableString>("plot_convergence", &m, "label", "a string")?.to_string();
        let errors =
            numbers("plot_convergence", &field::<Array>("plot_convergence", &m, "errors", "an array of percentages")?)?;
        data.push((label, errors));
    }
    let views: Vec<plot::convergence::ConvergenceSeries> =
        data.iter().map(|(l, e)| plot::convergence::ConvergenceSeries { label: l, error_percent: e }).collect();
    plot::convergence::write_svg(&path, title, &views)?;
    Ok(path.display().to_string())
}

fn labels(names: &[String]) -> Vec<ReportChannel<'_>> {
    names.iter().map(|n| ReportChannel { name: n, unit: None }).collect()
}

/// Per entry raw H1 and the fit, magnitude and phase; the coherence per output and, with several
/// entries, the condition number, the bins the default pseudo-inverse would regularise marked.
fn frf(ctx: &Context, file: &str, f: &FrfHandle) -> Result<String> {
    let path = ctx.out_path(file)?;
    let marked = ill_conditioned_raw_bins(&f.raw, PseudoInverse::default());
    write_frf_svg(&path, &f.raw, Some(&f.model), None, (&labels(&f.inputs), &labels(&f.outputs)), &marked)?;
    Ok(path.display().to_string())
}

/// The points (y, S·x − C̃y) of an `identify` result on a one-channel rig, with the fitted q
/// drawn through them.
fn scatter(ctx: &Context, file: &str, title: &str, ident: Map) -> Result<String> {
    let path = ctx.out_path(file)?;
    let nl: NonlinearityHandle = field("plot_scatter", &ident, "nonlinearity", "a Nonlinearity (an identify result)")?;
    if nl.inputs.len() != 1 || nl.outputs.len() != 1 {
        return Err(Error::invalid(format!(
            "plot_scatter: draws one drive against one response; the nonlinearity is of drives {} and responses {}",
            nl.inputs.join(", "),
            nl.outputs.join(", ")
        )));
    }
    let y: Signal = field("plot_scatter", &ident, "y", "a Signal (an identify result)")?;
    let r: Signal = field("plot_scatter", &ident, "r", "a Signal (an identify result)")?;
    let q = move |v: f64| q_values(&nl, &[v]).ok().and_then(|q| q.first().copied()).unwrap_or(f64::NAN);
    let sets = [plot::scatter::ScatterSet { label: "x - C~ y", y: &y.data, residual: &r.data }];
    plot::scatter::write_svg(&path, title, &sets, Some(("fitted q(y)", &q)), ("y", "x - C~ y"))?;
    Ok(path.display().to_string())
}

fn traces(function: &str, list: Option<&Dynamic>) -> Result<Vec<(String, Signal, bool)>> {
    let Some(list) = list else { return Ok(Vec::new()) };
    let a = list.clone().into_array().map_err(|t| {
        Error::invalid(format!("{function}: traces must be an array of #{{label, signal, dashed}} maps, got {t}"))
    })?;
    a.iter()
        .map(|d| {
            let m = d.clone().try_cast::<Map>().ok_or_else(|| {
                Error::invalid(format!(
                    "{function}: a trace must be a map #{{label, signal, dashed}}, got {}",
                    d.type_name()
                ))
            })?;
            let label = field::<rhai::ImmutableString>(function, &m, "label", "a string")?.to_string();
            let signal = field::<Signal>(function, &m, "signal", "a Signal")?;
            let dashed = m.get("dashed").map(|v| v.as_bool().unwrap_or(false)).unwrap_or(false);
            Ok((label, signal, dashed))
        })
        .collect()
}

fn time_history(ctx: &Context, file: &str, title: &str, options: Map) -> Result<String> {
    let o = Options::new("plot_time", options, &["window", "responses", "drives"])?;
    let path = ctx.out_path(file)?;
    let responses = traces("plot_time", o.get("responses"))?;
    let drives = traces("plot_time", o.get("drives"))?;
    let fs = responses.iter().chain(&drives).map(|t| t.1.fs).next().ok_or_else(|| o.invalid("nothing to draw"))?;
    let n = responses.iter().chain(&drives).map(|t| t.1.data.len()).max().unwrap_or(0);
    let window = o.opt_band("window")?.map_or((0.0, n as f64 / fs), |b| (b.lo, b.hi));
    fn trace(t: &(String, Signal, bool)) -> plot::time_history::Trace<'_> {
        plot::time_history::Trace { label: &t.0, data: &t.1.data, dashed: t.2 }
    }
    let rt: Vec<plot::time_history::Trace> = responses.iter().map(trace).collect();
    let dt: Vec<plot::time_history::Trace> = drives.iter().map(trace).collect();
    plot::time_history::write_svg(&path, title, fs, window, &rt, &dt)?;
    Ok(path.display().to_string())
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    let c = ctx.clone();
    engine.register_fn("plot_convergence", move |file: &str, title: &str, series: Array| {
        call(&c, || convergence(&c, file, title, series))
    });
    let c = ctx.clone();
    engine.register_fn("plot_frf", move |file: &str, f: FrfHandle| call(&c, || frf(&c, file, &f)));
    let c = ctx.clone();
    engine.register_fn("plot_scatter", move |file: &str, title: &str, ident: Map| {
        call(&c, || scatter(&c, file, title, ident))
    });
    let c = ctx.clone();
    engine
        .register_fn("plot_time", move |file: &str, title: &str, o: Map| call(&c, || time_history(&c, file, title, o)));
}
