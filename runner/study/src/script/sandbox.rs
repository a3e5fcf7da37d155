//! The engine experiment scripts run in: the nonlinearity models' sandbox (no `import`, no
//! `eval`, so no file access but through the API), with limits sized for whole experiments and
//! an operations guard against endless loops. The guard counts work, not time: a loop over a
//! long record is as legitimate on a slow machine as on a fast one.

use std::sync::Arc;

use rhai::{Dynamic, Engine};

use super::context::Context;
use crate::nonlinearity::sandbox;

pub const MAX_CALL_LEVELS: usize = 64;
pub const MAX_STRING_SIZE: usize = 1_000_000;
pub const MAX_ARRAY_SIZE: usize = 1_000_000;
pub const MAX_MAP_SIZE: usize = 10_000;

/// The value `on_progress` terminates a script with when the operations guard trips.
pub const OPERATIONS_TOKEN: &str = "operations guard";

/// The sandboxed engine with printing to stdout and the guard bound to `ctx` and its limits.
pub fn engine(ctx: &Arc<Context>) -> Engine {
    let mut engine = sandbox::engine();
    engine.set_max_operations(ctx.limits.total_operations);
    engine.set_max_call_levels(MAX_CALL_LEVELS);
    engine.set_max_string_size(MAX_STRING_SIZE);
    engine.set_max_array_size(MAX_ARRAY_SIZE);
    engine.set_max_map_size(MAX_MAP_SIZE);
    let out = ctx.clone();
    engine.on_print(move |s| out.print(s));
    engine.on_debug(|s, _, pos| eprintln!("debug {pos}: {s}"));
    let guard = ctx.clone();
    let max = ctx.limits.operations;
    engine.on_progress(move |ops| {
        // A stop request ends the script too, also one that caught its study's error.
        if let Some(signal) = runner_core::stop::requested() {
            return Some(Dynamic::from(signal));
        }
        if max > 0 && guard.operations_since_api(ops) > max {
            return Some(Dynamic::from(OPERATIONS_TOKEN));
        }
        None
    });
    engine
}
