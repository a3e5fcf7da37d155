//! Experiments as rhai scripts: `runner run <script.rhai> [--set key=value ...] [--out DIR]`.
//!
//! One engine per run, with the API registered once ([`api`]): rigs, signals, simulation, FRFs,
//! identification, iteration, files, plots and the HTML report, channel-major for a rig of any
//! channel count (records of several channels are maps of channels). Scripts run in a sandbox
//! ([`sandbox`]): no `import`/`eval`, limits on call depth and container sizes, an operations
//! guard against endless loops, writes only inside the output directory; records the API makes
//! are limited in size and in the memory a script holds ([`Limits`]).
//! Errors name the file, line and column with the source line and a caret. The API is
//! documented with an example per function in `scripts/README.md`.

mod api;
#[cfg(test)]
mod api_docs;
mod context;
mod errors;
mod limits;
pub(crate) mod options;
mod records;
mod run;
pub mod sandbox;
mod types;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rhai::Dynamic;

pub use context::Context;
pub use limits::{DEFAULT_MEMORY, DEFAULT_OPERATIONS, DEFAULT_SAMPLES, Limits};
pub use types::{FrfHandle, NonlinearityHandle, RigHandle, Signal, StrategyHandle};

use crate::error::{Error, Result};

/// A `--set key=value` setting as the script sees it: an integer, a float, else a string.
pub fn parse_setting(text: &str) -> Result<(String, Dynamic)> {
    let (key, value) =
        text.split_once('=').ok_or_else(|| Error::invalid(format!("--set '{text}': expected key=value")))?;
    let key = key.trim();
    let identifier = !key.is_empty()
        && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !key.starts_with(|c: char| c.is_ascii_digit());
    if !identifier {
        return Err(Error::invalid(format!("--set '{text}': '{key}' is not a valid variable name")));
    }
    let value = value.trim();
    let dynamic = if let Ok(i) = value.parse::<i64>() {
        Dynamic::from_int(i)
    } else if let Ok(f) = value.parse::<f64>() {
        Dynamic::from_float(f)
    } else {
        Dynamic::from(value.to_owned())
    };
    Ok((key.to_owned(), dynamic))
}

/// How a script run is set up.
pub struct RunOptions {
    pub settings: Vec<(String, Dynamic)>,
    pub out_dir: PathBuf,
    /// Progress bars (on a terminal only).
    pub progress: bool,
    pub limits: Limits,
    /// Scripts `run_scripts` runs at once (at least 1).
    pub jobs: usize,
}

/// Runs the experiment script at `path`, creating the output directory first.
pub fn run_file(path: &Path, options: RunOptions) -> Result<Dynamic> {
    std::fs::create_dir_all(&options.out_dir).map_err(|e| Error::io(&options.out_dir, e))?;
    let script_dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new(".")).to_path_buf();
    let mut ctx = Context::new(options.out_dir, script_dir, options.settings, options.progress, options.limits);
    ctx.jobs = options.jobs.max(1);
    let ctx = Arc::new(ctx);
    run::run_in(&engine_for(&ctx), &ctx, path)
}

/// The sandboxed engine with the whole API bound to `ctx`.
pub(crate) fn engine_for(ctx: &Arc<Context>) -> rhai::Engine {
    let mut engine = sandbox::engine(ctx);
    api::register(&mut engine, ctx);
    engine
}
