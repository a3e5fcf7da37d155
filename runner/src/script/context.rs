//! What one `runner run` shares between the API functions and nested scripts: the output
//! directory, the report being assembled, the settings, and the wall-clock guard's clock.

use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use crate::error::{Error, Result};
use crate::report::Block;

pub struct Context {
    /// Every write goes below this directory.
    pub out_dir: PathBuf,
    /// `run_script` may only run scripts from this directory (the top-level script's).
    pub script_dir: PathBuf,
    /// `--set` values, in the order given.
    pub settings: Vec<(String, rhai::Dynamic)>,
    /// Progress bars on a terminal unless quiet.
    pub progress: bool,
    pub blocks: Mutex<Vec<Block>>,
    /// FMU name and GUID of the first rig loaded, for the report's versions table.
    pub fmu: Mutex<Option<(String, String)>>,
    /// Iterations run so far: names default output subdirectories.
    pub iterations: Mutex<usize>,
    /// When the last API call returned (or the script started).
    last_api: Mutex<Instant>,
    /// Scripts currently running, outermost first (for messages and recursion checks).
    pub stack: Mutex<Vec<PathBuf>>,
}

impl Context {
    pub fn new(
        out_dir: PathBuf,
        script_dir: PathBuf,
        settings: Vec<(String, rhai::Dynamic)>,
        progress: bool,
    ) -> Context {
        Context {
            out_dir,
            script_dir,
            settings,
            progress,
            blocks: Mutex::new(Vec::new()),
            fmu: Mutex::new(None),
            iterations: Mutex::new(0),
            last_api: Mutex::new(Instant::now()),
            stack: Mutex::new(Vec::new()),
        }
    }

    /// Pure script time since the last API call returned.
    pub fn script_time(&self) -> Duration {
        self.last_api.lock().expect("not poisoned").elapsed()
    }

    /// Marks the end of an API call: script time counts from here.
    pub fn api_returned(&self) {
        *self.last_api.lock().expect("not poisoned") = Instant::now();
    }

    pub fn push_block(&self, block: Block) {
        self.blocks.lock().expect("not poisoned").push(block);
    }

    /// `relative` inside the output directory, its parent directories created. Absolute paths,
    /// `..` and empty names are refused: scripts write only where the command said.
    pub fn out_path(&self, relative: &str) -> Result<PathBuf> {
        let p = Path::new(relative);
        let ok = !relative.is_empty() && p.components().all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
        if !ok {
            return Err(Error::invalid(format!(
                "'{relative}' is not a path inside the output directory {} (absolute paths and '..' are refused)",
                self.out_dir.display()
            )));
        }
        let path = self.out_dir.join(p);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        Ok(path)
    }

    /// The next default output subdirectory for an iteration, e.g. `iterations/03-sysid`.
    pub fn next_iteration_dir(&self, strategy: &str) -> String {
        let mut n = self.iterations.lock().expect("not poisoned");
        *n += 1;
        format!("iterations/{:02}-{strategy}", *n)
    }
}
