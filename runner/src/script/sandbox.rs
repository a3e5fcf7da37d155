//! The engine experiment scripts run in: the nonlinearity models' sandbox (no `import`, no
//! `eval`, so no file access but through the API), with limits sized for whole experiments and
//! a wall-clock guard against endless loops.

use std::sync::Arc;
use std::time::Duration;

use rhai::{Dynamic, Engine};

use super::context::Context;
use crate::nonlinearity::sandbox;

/// Operations a whole experiment script may take (an API call costs a few, whatever it does).
pub const MAX_OPERATIONS: u64 = 200_000_000;
/// Longest stretch of pure script computation between two API calls.
pub const MAX_SCRIPT_TIME: Duration = Duration::from_millis(500);
pub const MAX_CALL_LEVELS: usize = 64;
pub const MAX_STRING_SIZE: usize = 1_000_000;
pub const MAX_ARRAY_SIZE: usize = 1_000_000;
pub const MAX_MAP_SIZE: usize = 10_000;

/// The value `on_progress` terminates a script with when the guard trips.
pub const WALL_CLOCK_TOKEN: &str = "wall-clock guard";

/// The sandboxed engine with printing to stdout and the guard bound to `ctx`.
pub fn engine(ctx: &Arc<Context>) -> Engine {
    let mut engine = sandbox::engine();
    engine.set_max_operations(MAX_OPERATIONS);
    engine.set_max_call_levels(MAX_CALL_LEVELS);
    engine.set_max_string_size(MAX_STRING_SIZE);
    engine.set_max_array_size(MAX_ARRAY_SIZE);
    engine.set_max_map_size(MAX_MAP_SIZE);
    engine.on_print(|s| println!("{s}"));
    engine.on_debug(|s, _, pos| eprintln!("debug {pos}: {s}"));
    let guard = ctx.clone();
    engine.on_progress(move |ops| {
        // A stop request ends the script too, also one that caught its study's error.
        if let Some(signal) = crate::stop::requested() {
            return Some(Dynamic::from(signal));
        }
        // Checking the clock every 1024 operations costs nothing measurable.
        if ops % 1024 == 0 && guard.script_time() > MAX_SCRIPT_TIME {
            return Some(Dynamic::from(WALL_CLOCK_TOKEN));
        }
        None
    });
    engine
}
