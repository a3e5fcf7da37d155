//! Loading a rig (YAML, optional parameter overrides) and running drives through it.

use std::path::Path;
use std::sync::{Arc, Mutex};

use rhai::{Dynamic, Engine, Map};

use super::call;
use super::channels::{Side, channel_records, record_value};
use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::options::{MODE_KEYS, Options, number};
use crate::script::types::RigHandle;
use runner_core::system::System;
use runner_rig::rig::{Rig, StartValue};
use runner_rig::simulate::FmuSystem;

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
        drive_units: cfg.drive.iter().map(|c| c.unit.clone()).collect(),
        response_units: cfg.response.iter().map(|c| c.unit.clone()).collect(),
        system: Arc::new(Mutex::new(system)),
    };
    let mut fmu = ctx.fmu.lock().expect("not poisoned");
    if fmu.is_none() {
        let sys = handle.system.lock().expect("not poisoned");
        *fmu = Some((sys.fmu().name(), sys.fmu().description().guid.clone()));
    }
    Ok(handle)
}

fn simulate(ctx: &Context, rig: &RigHandle, drive: Dynamic, options: Map) -> Result<Dynamic> {
    let o = Options::new("simulate", options, &MODE_KEYS)?;
    let mode = o.mode()?;
    // Channels left out of a drive map are held at zero.
    let drive = channel_records("simulate", rig, Side::Drive, &drive, false)?;
    ctx.records.check("simulate", rig.responses.len(), drive.n)?;
    // One run is quick: no progress bar.
    let responses = rig.system.lock().expect("not poisoned").run(&drive.records, mode)?;
    Ok(record_value(ctx, &rig.responses, responses, rig.fs, drive.band))
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    engine.register_type_with_name::<RigHandle>("Rig");
    let c = ctx.clone();
    engine.register_fn("rig", move |path: &str| call(&c, || load(&c, path, Map::new())));
    let c = ctx.clone();
    engine.register_fn("rig", move |path: &str, overrides: Map| call(&c, || load(&c, path, overrides)));
    let c = ctx.clone();
    engine.register_fn("simulate", move |r: &mut RigHandle, drive: Dynamic| {
        call(&c, || simulate(&c, r, drive, Map::new()))
    });
    let c = ctx.clone();
    engine.register_fn("simulate", move |r: &mut RigHandle, drive: Dynamic, o: Map| {
        call(&c, || simulate(&c, r, drive, o))
    });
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
