//! Drive, target and response files, read and written by [`crate::record_io`] as every command
//! does: CSV (`time` + one column per channel) or RPC III (`.drv`, `.rsp`, `.tim`, `.rpc`),
//! chosen by extension. Writes go only into the output directory (`Context::out_path`); reads
//! are relative to the working directory.

use std::path::Path;
use std::sync::Arc;

use rhai::{Dynamic, Engine, Map};

use super::call;
use crate::csv_io::Record;
use crate::error::{Error, Result};
use crate::record_io::{self, WriteOptions};
use crate::script::context::Context;
use crate::script::types::Signal;
use runner_rig::rig::nearest;

/// Channels of a map `#{ name: signal }` in the map's (alphabetical) order, all of one length and rate.
fn channels(function: &str, map: &Map) -> Result<(f64, Vec<(String, Signal)>)> {
    let mut out = Vec::new();
    for (name, value) in map {
        let s = value.clone().try_cast::<Signal>().ok_or_else(|| {
            Error::invalid(format!("{function}: channel '{name}' must be a Signal, got {}", value.type_name()))
        })?;
        out.push((name.to_string(), s));
    }
    let Some((_, first)) = out.first() else { return Err(Error::invalid(format!("{function}: no channels given"))) };
    let (n, fs) = (first.data.len(), first.fs);
    if let Some((name, s)) = out.iter().find(|(_, s)| s.data.len() != n || s.fs != fs) {
        return Err(Error::invalid(format!(
            "{function}: channel '{name}' has {} samples at {} Hz, the first {n} at {fs} Hz",
            s.data.len(),
            s.fs
        )));
    }
    Ok((fs, out))
}

fn write_record(ctx: &Context, file: &str, map: Map) -> Result<String> {
    let path = ctx.out_path(file)?;
    let (fs, chans) = channels("write_record", &map)?;
    let n = chans[0].1.data.len();
    let record = Record {
        names: chans.iter().map(|(n, _)| n.clone()).collect(),
        units: vec![None; chans.len()],
        time: (0..n).map(|i| i as f64 / fs).collect(),
        data: chans.iter().map(|(_, s)| s.data.to_vec()).collect(),
    };
    record_io::write(&path, &record, &WriteOptions::default())?;
    Ok(path.display().to_string())
}

/// A file's channels by name, as read, before they become Signals.
type Named = Vec<(String, Vec<f64>)>;

/// The channels of `file` and its sample rate.
fn read_all(file: &str) -> Result<(f64, Named)> {
    let loaded = record_io::read(Path::new(file))?;
    Ok((1.0 / loaded.dt, loaded.record.names.into_iter().zip(loaded.record.data).collect()))
}

fn read_record(ctx: &Context, file: &str) -> Result<Map> {
    let (fs, all) = read_all(file)?;
    let n = all.first().map_or(0, |(_, d)| d.len());
    ctx.records.check("read_record", all.len(), n)?;
    Ok(all.into_iter().map(|(name, d)| (name.into(), Dynamic::from(ctx.records.signal(d, fs, None)))).collect())
}

fn read_channel(ctx: &Context, file: &str, channel: &str) -> Result<Signal> {
    let (fs, mut all) = read_all(file)?;
    let names: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
    match names.iter().position(|n| *n == channel) {
        Some(i) => {
            let (_, data) = all.swap_remove(i);
            ctx.records.check("read_channel", 1, data.len())?;
            Ok(ctx.records.signal(data, fs, None))
        }
        None => {
            let hint =
                nearest(channel, names.iter().copied()).map(|n| format!("; did you mean '{n}'?")).unwrap_or_default();
            Err(Error::invalid(format!(
                "read_channel: {file} has no channel '{channel}' (channels: {}){hint}",
                names.join(", ")
            )))
        }
    }
}

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    let c = ctx.clone();
    engine.register_fn("write_record", move |file: &str, map: Map| call(&c, || write_record(&c, file, map)));
    let c = ctx.clone();
    engine.register_fn("read_record", move |file: &str| call(&c, || read_record(&c, file)));
    let c = ctx.clone();
    engine.register_fn("read_channel", move |file: &str, channel: &str| call(&c, || read_channel(&c, file, channel)));
    let c = ctx.clone();
    engine.register_fn("out_path", move |file: &str| call(&c, || c.out_path(file).map(|p| p.display().to_string())));
}
