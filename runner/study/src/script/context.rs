//! What one `runner run` shares between the API functions and nested scripts: the output
//! directory, the report being assembled, the settings, the limits with the records held
//! against them, and the operations guard's mark of the last API call. Scripts that
//! `run_scripts` runs side by side each get a child context ([`Context::child`]) whose printed
//! lines and report blocks are handed to the parent in list order ([`Context::absorb`]), so the
//! output is that of running them one after another.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use super::limits::Limits;
use super::records::Records;
use crate::error::{Error, Result};
use crate::fs_util::resolve;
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
    pub limits: Limits,
    /// The records the script holds, counted against `limits`.
    pub records: Arc<Records>,
    pub blocks: Mutex<Vec<Block>>,
    /// FMU name and GUID of the first rig loaded, for the report's versions table.
    pub fmu: Mutex<Option<(String, String)>>,
    /// Iterations run so far: names default output subdirectories.
    pub iterations: Mutex<usize>,
    /// API calls returned so far; the guard notices a new one by the count changing.
    api_calls: AtomicU64,
    /// The count of API calls the guard last saw, and rhai's operation count when it saw it.
    seen_calls: AtomicU64,
    operations_at_call: AtomicU64,
    /// Scripts currently running, outermost first (for messages and recursion checks).
    pub stack: Mutex<Vec<PathBuf>>,
    /// Where printed lines go: stdout, or (a child's) a buffer the parent prints later.
    printed: Option<Mutex<String>>,
    /// Default iteration directories of a child are numbered below its script's name.
    iteration_prefix: String,
    /// Scripts `run_scripts` runs at once.
    pub jobs: usize,
}

impl Context {
    pub fn new(
        out_dir: PathBuf,
        script_dir: PathBuf,
        settings: Vec<(String, rhai::Dynamic)>,
        progress: bool,
        limits: Limits,
    ) -> Context {
        Context {
            out_dir,
            script_dir,
            settings,
            progress,
            limits,
            records: Arc::new(Records::new(limits.samples, limits.memory)),
            blocks: Mutex::new(Vec::new()),
            fmu: Mutex::new(None),
            iterations: Mutex::new(0),
            api_calls: AtomicU64::new(0),
            seen_calls: AtomicU64::new(0),
            operations_at_call: AtomicU64::new(0),
            stack: Mutex::new(Vec::new()),
            printed: None,
            iteration_prefix: String::new(),
            jobs: 1,
        }
    }

    /// The context of `script`, run by `run_scripts` beside its siblings: the same directories,
    /// settings, limits and held records; its own printed lines, report blocks and iteration
    /// numbers (`iterations/<script>/01-…`, as siblings run at once cannot share a count).
    pub fn child(&self, script: &std::path::Path) -> Context {
        let stem = script.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let mut stack = self.stack.lock().expect("not poisoned").clone();
        stack.push(script.to_path_buf());
        let mut child = Context::new(
            self.out_dir.clone(),
            self.script_dir.clone(),
            self.settings.clone(),
            self.progress,
            self.limits,
        );
        child.records = self.records.clone();
        child.stack = Mutex::new(stack);
        child.printed = Some(Mutex::new(String::new()));
        child.iteration_prefix = format!("{}{stem}/", self.iteration_prefix);
        child.jobs = self.jobs;
        child
    }

    /// Takes a finished child's printed lines (printing them here), report blocks and FMU.
    pub fn absorb(&self, child: Context) {
        if let Some(text) = child.printed {
            let text = text.into_inner().expect("not poisoned");
            self.print_text(&text);
        }
        self.blocks.lock().expect("not poisoned").extend(child.blocks.into_inner().expect("not poisoned"));
        let mut fmu = self.fmu.lock().expect("not poisoned");
        if fmu.is_none() {
            *fmu = child.fmu.into_inner().expect("not poisoned");
        }
    }

    /// Prints one line (a newline is added) where this context's output goes.
    pub fn print(&self, line: &str) {
        self.print_text(&format!("{line}\n"));
    }

    fn print_text(&self, text: &str) {
        match &self.printed {
            Some(buffer) => buffer.lock().expect("not poisoned").push_str(text),
            None => {
                use std::io::Write;
                let mut out = std::io::stdout().lock();
                // stdout closed (a pipe's reader gone): the printed text has nowhere to go
                let _ = out.write_all(text.as_bytes()).and_then(|_| out.flush());
            }
        }
    }

    /// Script operations since the last API call returned, from rhai's running count `ops` (a
    /// nested script counts from 0 again; it starts with an API call, so the mark moves too).
    /// Plain loads and stores: this runs at every operation.
    pub fn operations_since_api(&self, ops: u64) -> u64 {
        let calls = self.api_calls.load(Ordering::Relaxed);
        if calls != self.seen_calls.load(Ordering::Relaxed) {
            self.seen_calls.store(calls, Ordering::Relaxed);
            self.operations_at_call.store(ops, Ordering::Relaxed);
        }
        ops.saturating_sub(self.operations_at_call.load(Ordering::Relaxed))
    }

    /// Marks the end of an API call: the guard counts operations from here.
    pub fn api_returned(&self) {
        self.api_calls.fetch_add(1, Ordering::Relaxed);
    }

    pub fn push_block(&self, block: Block) {
        self.blocks.lock().expect("not poisoned").push(block);
    }

    /// `relative` inside the output directory, its parent directories created. Where the path
    /// leads is checked, not its text: a symlink inside pointing outside, or `..` leaving the
    /// directory, is refused, and the path returned is the resolved one (what a write opens).
    pub fn out_path(&self, relative: &str) -> Result<PathBuf> {
        let refused = |why: String| {
            Error::invalid(format!(
                "'{relative}' is not a path inside the output directory {} ({why}): scripts write only below --out",
                self.out_dir.display()
            ))
        };
        if relative.is_empty() {
            return Err(refused("an empty name".into()));
        }
        let root = resolve(&self.out_dir).map_err(|e| Error::io(&self.out_dir, e))?;
        let wanted = self.out_dir.join(relative);
        let resolved = resolve(&wanted).map_err(|e| Error::io(&wanted, e))?;
        let Ok(inside) = resolved.strip_prefix(&root) else {
            return Err(refused(format!("it leads to {}", resolved.display())));
        };
        let path = self.out_dir.join(inside);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| Error::io(parent, e))?;
        }
        Ok(path)
    }

    /// The script `name` of the script directory, resolved: a symlink there leading elsewhere is
    /// refused as `..` is (the caller has checked that `name` is a plain file name).
    pub fn script_path(&self, name: &str) -> Result<PathBuf> {
        let wanted = self.script_dir.join(name);
        let root = resolve(&self.script_dir).map_err(|e| Error::io(&self.script_dir, e))?;
        let resolved = resolve(&wanted).map_err(|e| Error::io(&wanted, e))?;
        if !resolved.starts_with(&root) {
            return Err(Error::invalid(format!(
                "run_script: '{name}' leads to {}, outside the script directory {}",
                resolved.display(),
                self.script_dir.display()
            )));
        }
        Ok(wanted)
    }

    /// The next default output subdirectory for an iteration, e.g. `iterations/03-sysid`.
    pub fn next_iteration_dir(&self, strategy: &str) -> String {
        let mut n = self.iterations.lock().expect("not poisoned");
        *n += 1;
        format!("iterations/{}{:02}-{strategy}", self.iteration_prefix, *n)
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn context(out: &Path) -> Context {
        Context::new(out.to_path_buf(), out.to_path_buf(), Vec::new(), false, Limits::default())
    }

    #[test]
    fn the_guard_counts_operations_from_the_last_api_call() {
        let ctx = context(Path::new("."));
        assert_eq!(ctx.operations_since_api(500), 500);
        ctx.api_returned();
        assert_eq!(ctx.operations_since_api(600), 0);
        assert_eq!(ctx.operations_since_api(650), 50);
        // A nested script's count starts at 0 after its first API call.
        ctx.api_returned();
        assert_eq!(ctx.operations_since_api(3), 0);
        assert_eq!(ctx.operations_since_api(10), 7);
    }

    #[cfg(unix)]
    #[test]
    fn out_paths_are_checked_where_they_lead() {
        let dir = tempfile::tempdir().unwrap();
        let (out, outside) = (dir.path().join("out"), dir.path().join("elsewhere"));
        std::fs::create_dir_all(&out).unwrap();
        std::fs::create_dir(&outside).unwrap();
        std::os::unix::fs::symlink(&outside, out.join("link")).unwrap();
        let ctx = context(&out);
        let e = ctx.out_path("link/x.csv").unwrap_err().to_string();
        assert!(e.contains("'link/x.csv' is not a path inside the output directory") && e.contains("leads to"), "{e}");
        assert!(!outside.join("x.csv").exists());
        assert!(ctx.out_path("../x.csv").is_err());
        assert!(ctx.out_path("").unwrap_err().to_string().contains("an empty name"));
        assert_eq!(ctx.out_path("a/../b.csv").unwrap(), out.join("b.csv"));
        // An absolute path that leads inside is the same file as the relative one.
        assert_eq!(ctx.out_path(&out.join("c.csv").display().to_string()).unwrap(), out.join("c.csv"));
        assert!(ctx.out_path("/tmp/x.csv").is_err());
    }
}
