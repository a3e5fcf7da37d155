//! Multichannel records as scripts hold them, `#{ channel: Signal }`, and as the engine holds
//! them, channel-major in the rig's channel order; errors name the function and the channel.

use rhai::{Dynamic, Map};

use crate::error::{Error, Result};
use crate::script::context::Context;
use crate::script::types::{RigHandle, Signal};
use runner_core::signal::Band;
use runner_rig::rig::nearest;

/// The rig's drive or response channels.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Drive,
    Response,
}

impl Side {
    fn word(self) -> &'static str {
        match self {
            Side::Drive => "drive",
            Side::Response => "response",
        }
    }
    pub fn names(self, rig: &RigHandle) -> &[String] {
        match self {
            Side::Drive => &rig.drives,
            Side::Response => &rig.responses,
        }
    }
}

/// Records in the rig's channel order with the length, rate and band they share.
pub struct Channels {
    pub records: Vec<Vec<f64>>,
    pub n: usize,
    /// The first channel's band that is known.
    pub band: Option<Band>,
}

/// Reads `value` (a Signal on a one-channel side, else a map of Signals) into the rig's
/// channel order. Every channel must be at the rig's rate and of one length; with `all`,
/// every channel of the side must be given, else absent ones are zero.
pub fn channel_records(function: &str, rig: &RigHandle, side: Side, value: &Dynamic, all: bool) -> Result<Channels> {
    let names = side.names(rig);
    let word = side.word();
    let map = match value.clone().try_cast::<Signal>() {
        Some(s) if names.len() == 1 => Map::from_iter([(names[0].as_str().into(), Dynamic::from(s))]),
        Some(_) => {
            return Err(Error::invalid(format!(
                "{function}: rig {} has {} {word} channels ({}); pass a map #{{ channel: signal }}",
                rig.path,
                names.len(),
                names.join(", ")
            )));
        }
        None => value.clone().try_cast::<Map>().ok_or_else(|| {
            Error::invalid(format!(
                "{function}: the {word} must be a Signal or a map of Signals, got {}",
                value.type_name()
            ))
        })?,
    };
    let (mut n, mut band) = (None, None);
    for (name, v) in &map {
        if !names.iter().any(|d| d == name.as_str()) {
            let hint = nearest(name, names.iter().map(String::as_str))
                .map(|n| format!("; did you mean '{n}'?"))
                .unwrap_or_default();
            return Err(Error::invalid(format!(
                "{function}: '{name}' is not a {word} channel of rig {} ({}){hint}",
                rig.path,
                names.join(", ")
            )));
        }
        let s = v.clone().try_cast::<Signal>().ok_or_else(|| {
            Error::invalid(format!("{function}: {word} channel '{name}' must be a Signal, got {}", v.type_name()))
        })?;
        if s.fs != rig.fs {
            return Err(Error::invalid(format!(
                "{function}: {word} channel '{name}' is sampled at {} Hz, rig {} at {} Hz",
                s.fs, rig.path, rig.fs
            )));
        }
        match n {
            Some(len) if len != s.data.len() => {
                return Err(Error::invalid(format!(
                    "{function}: {word} channels have different lengths ({len} and {})",
                    s.data.len()
                )));
            }
            _ => n = Some(s.data.len()),
        }
        band = band.or(s.band);
    }
    if all && let Some(missing) = names.iter().find(|c| !map.contains_key(c.as_str())) {
        return Err(Error::invalid(format!(
            "{function}: the {word} map lacks channel '{missing}' (rig {} has {word} channels {})",
            rig.path,
            names.join(", ")
        )));
    }
    let n = n.ok_or_else(|| Error::invalid(format!("{function}: no {word} channel given")))?;
    let records = names
        .iter()
        .map(|c| {
            map.get(c.as_str())
                .and_then(|v| v.clone().try_cast::<Signal>())
                .map_or_else(|| vec![0.0; n], |s| s.data.to_vec())
        })
        .collect();
    Ok(Channels { records, n, band })
}

/// `#{ channel: Signal }` from records in the order of `names` (checked against the limits by
/// the caller before they were made).
pub fn signal_map(ctx: &Context, names: &[String], records: Vec<Vec<f64>>, fs: f64, band: Option<Band>) -> Map {
    names
        .iter()
        .zip(records)
        .map(|(n, r)| (n.as_str().into(), Dynamic::from(ctx.records.signal(r, fs, band))))
        .collect()
}

/// A record of the channels `names`: a Signal on one channel, else `#{ channel: Signal }`
/// (checked against the limits by the caller before they were made).
pub fn record_value(ctx: &Context, names: &[String], records: Vec<Vec<f64>>, fs: f64, band: Option<Band>) -> Dynamic {
    if names.len() == 1 {
        Dynamic::from(ctx.records.signal(records.into_iter().next().unwrap_or_default(), fs, band))
    } else {
        signal_map(ctx, names, records, fs, band).into()
    }
}

/// A map's Signals in the order of its keys, for functions not tied to a rig.
pub fn signals(function: &str, what: &str, map: &Map) -> Result<Vec<(String, Signal)>> {
    map.iter()
        .map(|(name, v)| {
            v.clone().try_cast::<Signal>().map(|s| (name.to_string(), s)).ok_or_else(|| {
                Error::invalid(format!("{function}: {what} channel '{name}' must be a Signal, got {}", v.type_name()))
            })
        })
        .collect()
}
