//! The engine as a study runs it, with its records on disk: an iteration configuration with
//! the directory its records go to, and `iterate`/`resume` through the study's recorder.

use std::ops::{Deref, DerefMut};
use std::path::PathBuf;

use runner_core::RunMode;
use runner_core::System;
use runner_core::iterate::{Executor, IterationConfig, IterationOutcome, Strategy};
use runner_core::signal::Band;
use runner_study::Result;
use runner_study::records::{Recording, iterate_recorded};

/// An iteration configuration and where its records go (none: the engine alone).
#[derive(Clone)]
pub struct Recorded {
    pub config: IterationConfig,
    pub dir: Option<PathBuf>,
    pub recording: Recording,
}

impl Recorded {
    pub fn new(band: Band, mode: RunMode) -> Recorded {
        Recorded { config: IterationConfig::new(band, mode), dir: None, recording: Recording::default() }
    }
}

impl Deref for Recorded {
    type Target = IterationConfig;
    fn deref(&self) -> &IterationConfig {
        &self.config
    }
}

impl DerefMut for Recorded {
    fn deref_mut(&mut self) -> &mut IterationConfig {
        &mut self.config
    }
}

fn go(
    system: &mut dyn System,
    target: &[Vec<f64>],
    strategy: &mut dyn Strategy,
    cfg: &Recorded,
    resume: bool,
) -> Result<IterationOutcome> {
    match &cfg.dir {
        Some(dir) => iterate_recorded(system, target, strategy, &cfg.config, (dir, &cfg.recording), resume, None),
        None if resume => panic!("a resume needs records"),
        None => Ok(Executor::new(system, target, strategy, &cfg.config)?.run()?),
    }
}

/// Iterates from x⁽⁰⁾, recording into `cfg.dir` when it is set.
pub fn iterate(
    system: &mut dyn System,
    target: &[Vec<f64>],
    strategy: &mut dyn Strategy,
    cfg: &Recorded,
) -> Result<IterationOutcome> {
    go(system, target, strategy, cfg, false)
}

/// Continues after the runs recorded in `cfg.dir`.
pub fn resume(
    system: &mut dyn System,
    target: &[Vec<f64>],
    strategy: &mut dyn Strategy,
    cfg: &Recorded,
) -> Result<IterationOutcome> {
    go(system, target, strategy, cfg, true)
}
