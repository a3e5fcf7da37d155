//! Loading a rig (YAML, optional parameter overrides) and running drives through it.

use std::path::Path;
use std::sync::{Arc, Mutex};

use rhai::{Dynamic, Engine, Map};

use super::call;
use crate::error::{Error, Result};
use crate::rig::{Rig, StartValue, nearest};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, Options, number};
use crate::script::types::{RigHandle, Signal};
use crate::simulate::FmuSystem;
use crate::system::System;

fn load(ctx: &Context, path: &str, overrides: Map) -> Result<RigHandle> {
    let mut rig = Rig::load(Path::new(path))?;
    for (name, value) in overrides {
        let v = if let Ok(b) = value.as_bool() {
            StartValue::Boolean(b)
        } else {
            let x = number(&value).filter(|v| v.is_finite()).ok_or_else(|| {
                Error::invalid(format!(
                    "rig {path}: parameter '{name}' must be a number or a boolean, got {} ({value})",
                    value.type_name()
                ))
            })?;
            StartValue::Number(x)
        };
        rig.config.parameters.insert(name.to_string(), v);
    }
    let system = FmuSystem::new(rig)?;
    let cfg = &system.rig().config;
    let handle = RigHandle {
        path: path.to_owned(),
        fs: cfg.sample_rate,
        n: cfg.record_length,
        drives: cfg.drive.iter().map(|c| c.name.clone()).collect(),
        responses: cfg.response.iter().map(|c| c.name.clone()).collect(),
        units: cfg.response.iter().map(|c| c.unit.clone()).collect(),
        system: Arc::new(Mutex::new(system)),
    };
    let mut fmu = ctx.fmu.lock().expect("not poisoned");
    if fmu.is_none() {
        let sys = handle.system.lock().expect("not poisoned");
        *fmu = Some((sys.fmu().name(), sys.fmu().description().guid.clone()));
    }
    Ok(handle)
}

/// The drive records in the rig's channel order: one signal for a one-channel rig, or a map
/// from drive channel names to signals (channels left out are held at zero).
fn drive_records(rig: &RigHandle, drive: &Dynamic) -> Result<(Vec<Vec<f64>>, Signal)> {
    if let Some(s) = drive.clone().try_cast::<Signal>() {
        if rig.drives.len() != 1 {
            return Err(Error::invalid(format!(
                "simulate: rig {} has {} drive channels ({}); pass a map #{{ channel: signal }}",
                rig.path,
                rig.drives.len(),
                rig.drives.join(", ")
            )));
        }
        return Ok((vec![s.data.to_vec()], s));
    }
    let map = drive.clone().try_cast::<Map>().ok_or_else(|| {
        Error::invalid(format!("simulate: the drive must be a Signal or a map of Signals, got {}", drive.type_name()))
    })?;
    let mut first: Option<Signal> = None;
    for (name, value) in &map {
        if !rig.drives.iter().any(|d| d == name.as_str()) {
            let hint = nearest(name, rig.drives.iter().map(String::as_str))
                .map(|n| format!("; did you mean '{n}'?"))
                .unwrap_or_default();
            return Err(Error::invalid(format!(
                "simulate: '{name}' is not a drive channel of rig {} ({}){hint}",
                rig.path,
                rig.drives.join(", ")
            )));
        }
        let s = value.clone().try_cast::<Signal>().ok_or_else(|| {
            Error::invalid(format!("simulate: drive channel '{name}' must be a Signal, got {}", value.type_name()))
        })?;
        if let Some(f) = &first
            && f.data.len() != s.data.len()
        {
            return Err(Error::invalid(format!(
                "simulate: drive channels have different lengths ({} and {})",
                f.data.len(),
                s.data.len()
            )));
        }
        first.get_or_insert(s);
    }
    let first = first.ok_or_else(|| Error::invalid("simulate: no drive channel given"))?;
    let n = first.data.len();
    let records = rig
        .drives
        .iter()
        .map(|d| {
            map.get(d.as_str())
                .and_then(|v| v.clone().try_cast::<Signal>())
                .map_or_else(|| vec![0.0; n], |s| s.data.to_vec())
        })
        .collect();
    Ok((records, first))
}

fn simulate(rig: &RigHandle, drive: Dynamic, options: Map) -> Result<Dynamic> {
    let o = Options::new("simulate", options, &MODE_KEYS)?;
    let mode = o.mode()?;
    let (records, first) = drive_records(rig, &drive)?;
    if first.fs != rig.fs {
        return Err(Error::invalid(format!(
            "simulate: the drive is sampled at {} Hz, rig {} at {} Hz",
            first.fs, rig.path, rig.fs
        )));
    }
    // One run is quick: no progress bar.
    let responses = rig.system.lock().expect("not poisoned").run(&records, mode)?;
    let signals: Vec<Signal> = responses.into_iter().map(|y| Signal::new(y, rig.fs, first.band)).collect();
    if signals.len() == 1 {
        return Ok(Dynamic::from(signals.into_iter().next().expect("one")));
    }
    Ok(Dynamic::from_map(
        rig.responses.iter().zip(signals).map(|(n, s)| (n.as_str().into(), Dynamic::from(s))).collect(),
    ))
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<RigHandle>("Rig");
    let c = ctx.clone();
    engine.register_fn("rig", move |path: &str| call(&c, || load(&c, path, Map::new())));
    let c = ctx.clone();
    engine.register_fn("rig", move |path: &str, overrides: Map| call(&c, || load(&c, path, overrides)));
    let c = ctx.clone();
    engine
        .register_fn("simulate", move |r: &mut RigHandle, drive: Dynamic| call(&c, || simulate(r, drive, Map::new())));
    let c = ctx.clone();
    engine.register_fn("simulate", move |r: &mut RigHandle, drive: Dynamic, o: Map| call(&c, || simulate(r, drive, o)));
    engine.register_get("fs", |r: &mut RigHandle| r.fs);
    engine.register_get("n", |r: &mut RigHandle| r.n as i64);
    engine.register_get("path", |r: &mut RigHandle| r.path.clone());
    engine.register_get("drives", |r: &mut RigHandle| {
        r.drives.iter().map(|d| Dynamic::from(d.clone())).collect::<rhai::Array>()
    });
    engine.register_get("responses", |r: &mut RigHandle| {
        r.responses.iter().map(|d| Dynamic::from(d.clone())).collect::<rhai::Array>()
    });
    engine.register_fn("to_string", |r: &mut RigHandle| format!("Rig({}, {} Hz, {} samples)", r.path, r.fs, r.n));
    engine.register_fn("to_debug", |r: &mut RigHandle| format!("Rig({}, {} Hz, {} samples)", r.path, r.fs, r.n));
}
