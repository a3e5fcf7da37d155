//! Private extraction directories: one per FMU archive (by content) per process, removed on
//! every exit path, and reaped at the next start when a killed runner left one behind.
//!
//! Layout: `$TMPDIR/runner-fmu-XXXXXX/` holds the owner marker (pid and start time of the
//! process that made it) and `fmu/`, the extracted archive. Only directories with a marker
//! whose owner is gone are reaped: never another user's, never a running runner's.

use std::collections::HashMap;
use std::hash::{BuildHasher, Hasher, RandomState};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, Once, OnceLock};

use super::cleanup;

pub const PREFIX: &str = "runner-fmu-";
/// The marker file, beside the extracted tree so no archive entry can collide with it.
pub const MARKER: &str = "runner-fmu-owner";
const MARKER_HEADER: &str = "runner FMU extraction directory v1";

/// An extracted archive; the directory is removed when the last reference drops or the
/// process exits.
#[derive(Debug)]
pub struct Extraction {
    dir: PathBuf,
    root: PathBuf,
}

impl Extraction {
    /// Where the archive's entries are.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The private directory around it (marker, host status files).
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl Drop for Extraction {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
        cleanup::forget_dir(&self.dir);
    }
}

/// Extractions of this process by archive content. Entries live until the process exits
/// (see [`cleanup`]), so each archive is extracted once however many rigs open it.
fn cache() -> &'static Mutex<HashMap<u64, Arc<Extraction>>> {
    static CACHE: OnceLock<Mutex<HashMap<u64, Arc<Extraction>>>> = OnceLock::new();
    CACHE.get_or_init(Default::default)
}

/// The archive's content hash, keyed per process: SipHash with random keys, so no file can
/// be made to collide with another on purpose.
fn content_hash(path: &Path) -> std::io::Result<u64> {
    static KEYS: OnceLock<RandomState> = OnceLock::new();
    let mut hasher = KEYS.get_or_init(RandomState::new).build_hasher();
    let mut file = std::fs::File::open(path)?;
    let mut buf = vec![0u8; 1 << 16];
    let mut len = 0u64;
    loop {
        let n = file.read(&mut buf)?;
        if n == 0 {
            break;
        }
        hasher.write(&buf[..n]);
        len += n as u64;
    }
    hasher.write_u64(len);
    Ok(hasher.finish())
}

/// The extraction of `archive`, made by `fill` (which writes the entries below the root it is
/// given) the first time this process sees these archive bytes.
pub fn extract(archive: &Path, fill: impl FnOnce(&Path) -> Result<(), String>) -> Result<Arc<Extraction>, String> {
    reap_stale_once();
    let hash = content_hash(archive).map_err(|e| format!("cannot read: {e}"))?;
    let mut cache = cache().lock().unwrap_or_else(|p| p.into_inner());
    if let Some(hit) = cache.get(&hash) {
        return Ok(hit.clone());
    }
    let dir = tempfile::Builder::new()
        .prefix(PREFIX)
        .tempdir()
        .map_err(|e| format!("cannot create a temporary directory: {e}"))?
        .keep();
    cleanup::remember_dir(&dir);
    // From here on the Extraction removes the directory, whatever fails below.
    let extraction = Extraction { root: dir.join("fmu"), dir };
    std::fs::write(extraction.dir.join(MARKER), marker_text(std::process::id()))
        .map_err(|e| format!("cannot write {}: {e}", extraction.dir.join(MARKER).display()))?;
    std::fs::create_dir(&extraction.root).map_err(|e| format!("cannot create {}: {e}", extraction.root.display()))?;
    fill(&extraction.root)?;
    let extraction = Arc::new(extraction);
    cache.insert(hash, extraction.clone());
    Ok(extraction)
}

fn marker_text(pid: u32) -> String {
    let start = process_start_time(pid).map_or_else(|| "unknown".to_owned(), |s| s.to_string());
    format!("{MARKER_HEADER}\npid {pid}\nstart {start}\n")
}

/// The start time of process `pid` in clock ticks since boot (field 22 of /proc/PID/stat),
/// which tells a live owner from a later process that reused its pid.
fn process_start_time(pid: u32) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // the command name (field 2) is in parentheses and may contain spaces
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(19)?.parse().ok()
}

/// Whether the marker text names a process that is still running.
fn owner_alive(marker: &str) -> bool {
    let field = |key: &str| marker.lines().find_map(|l| l.strip_prefix(key)).map(str::trim);
    let Some(pid) = field("pid ").and_then(|p| p.parse::<u32>().ok()) else { return true };
    match (process_start_time(pid), field("start ").and_then(|s| s.parse::<u64>().ok())) {
        (None, _) => false,
        (Some(now), Some(then)) => now == then,
        (Some(_), None) => true,
    }
}

/// Reaps the temporary directory once per process: at the runner's start, and at the first
/// extraction of any other program using the library.
pub fn reap_stale_once() {
    static REAP: Once = Once::new();
    REAP.call_once(|| {
        reap_stale(&std::env::temp_dir());
    });
}

/// Removes extraction directories in `tmp` whose marker names an owner that is gone.
/// Returns the directories removed.
pub fn reap_stale(tmp: &Path) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    let Ok(entries) = std::fs::read_dir(tmp) else { return removed };
    for entry in entries.flatten() {
        let name = entry.file_name();
        if !name.to_string_lossy().starts_with(PREFIX) || !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        let dir = entry.path();
        let Ok(marker) = std::fs::read_to_string(dir.join(MARKER)) else { continue };
        if !marker.starts_with(MARKER_HEADER) || owner_alive(&marker) {
            continue;
        }
        if std::fs::remove_dir_all(&dir).is_ok() {
            removed.push(dir);
        }
    }
    removed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn start_time_of_this_process_is_known_and_marks_it_alive() {
        let me = std::process::id();
        assert!(process_start_time(me).is_some());
        assert!(owner_alive(&marker_text(me)));
        // same pid, other start time: a reused pid, the owner is gone
        assert!(!owner_alive(&format!("{MARKER_HEADER}\npid {me}\nstart 1\n")));
    }

    #[test]
    fn reaps_only_marked_directories_of_dead_owners() {
        let tmp = tempfile::tempdir().unwrap();
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let make = |name: &str, marker: Option<String>| {
            let d = tmp.path().join(name);
            std::fs::create_dir_all(d.join("fmu")).unwrap();
            if let Some(m) = marker {
                std::fs::write(d.join(MARKER), m).unwrap();
            }
            d
        };
        let stale = make("runner-fmu-stale", Some(format!("{MARKER_HEADER}\npid {dead}\nstart 1\n")));
        let live = make("runner-fmu-live", Some(marker_text(std::process::id())));
        let foreign = make("runner-fmu-nomarker", None);
        let other = make("other-stale", Some(format!("{MARKER_HEADER}\npid {dead}\nstart 1\n")));
        assert_eq!(reap_stale(tmp.path()), vec![stale.clone()]);
        assert!(!stale.exists());
        assert!(live.exists() && foreign.exists() && other.exists());
    }
}
