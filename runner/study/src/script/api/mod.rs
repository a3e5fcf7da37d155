//! The script API, registered once per engine. Each file registers one area; every host
//! function goes through [`call`], which turns a runner error into a script error (located at
//! the call by rhai) and restarts the operations guard's count.

mod channels;
mod files;
mod frf;
mod identify;
mod iterate;
mod manifest;
mod plots;
mod report;
mod rig;
mod scripts;
mod signals;
mod strategies;
mod study;

use std::io::IsTerminal;
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressStyle};
use rhai::{Engine, EvalAltResult, Position};

use super::context::Context;
use crate::error::{Error, Result};
use runner_core::system::{RunMode, System};

pub fn register(engine: &mut Engine, ctx: &Arc<Context>) {
    signals::register(engine, ctx);
    rig::register(engine, ctx);
    frf::register(engine, ctx);
    identify::register(engine, ctx);
    iterate::register(engine, ctx);
    strategies::register(engine, ctx);
    files::register(engine, ctx);
    plots::register(engine, ctx);
    report::register(engine, ctx);
    scripts::register(engine, ctx);
    study::register(engine, ctx);
}

pub type ScriptResult<T> = std::result::Result<T, Box<EvalAltResult>>;

/// A runner error as a script error; its message is what the user reads.
pub fn script_error(e: Error) -> Box<EvalAltResult> {
    Box::new(EvalAltResult::ErrorRuntime(e.to_string().into(), Position::NONE))
}

/// Runs a host function body: errors become script errors, and the guard counts from here.
pub fn call<T>(ctx: &Context, f: impl FnOnce() -> Result<T>) -> ScriptResult<T> {
    let r = f();
    ctx.api_returned();
    r.map_err(script_error)
}

/// A progress bar over `len` system runs, drawn only on a terminal and unless quiet.
pub fn progress(ctx: &Context, len: usize, what: &str) -> ProgressBar {
    if !(ctx.progress && std::io::stderr().is_terminal()) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg:30} [{bar:30}] {pos}/{len} runs {elapsed}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(what.to_owned());
    bar
}

/// A system that ticks a progress bar once per run.
pub struct Counted<'a> {
    pub inner: &'a mut dyn System,
    pub bar: ProgressBar,
}

impl System for Counted<'_> {
    fn sample_rate(&self) -> f64 {
        self.inner.sample_rate()
    }
    fn n_inputs(&self) -> usize {
        self.inner.n_inputs()
    }
    fn n_outputs(&self) -> usize {
        self.inner.n_outputs()
    }
    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> runner_core::Result<Vec<Vec<f64>>> {
        let r = self.inner.run(drive, mode);
        self.bar.inc(1);
        r
    }
}

impl Drop for Counted<'_> {
    fn drop(&mut self) {
        self.bar.finish_and_clear();
    }
}
