//! Files and paths: writing that never leaves a half-written result behind, and paths resolved
//! through their symlinks before they are checked against a directory.

use std::collections::VecDeque;
use std::io::Write;
use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

/// Writes `bytes` to a temporary file in the same directory, syncs it, then renames it over
/// `path`: readers see the old file or the new one, never a torn one (also after kill -9 and,
/// the file being synced first, after a system crash).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    put(path, bytes, true)
}

/// [`write_atomic`] without the sync: the file appears whole under `path` or not at all, also
/// after kill -9 (a dead process's writes are in the kernel already), but a system crash before
/// the kernel writes it back may leave it empty. For files written often whose loss a reader
/// detects (the run records, see `iterate::records`).
pub fn write_renamed(path: &Path, bytes: &[u8]) -> Result<()> {
    put(path, bytes, false)
}

fn put(path: &Path, bytes: &[u8], sync: bool) -> Result<()> {
    let dir = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| Error::io(dir, e))?;
    tmp.write_all(bytes).map_err(|e| Error::io(path, e))?;
    // tempfile creates 0600; results are ordinary files that others on the machine may read.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file().set_permissions(std::fs::Permissions::from_mode(0o644)).map_err(|e| Error::io(path, e))?;
    }
    if sync {
        tmp.as_file().sync_all().map_err(|e| Error::io(path, e))?;
    }
    tmp.persist(path).map_err(|e| Error::io(path, e.error))?;
    Ok(())
}

/// Symlinks followed in one path before [`resolve`] gives up (Linux's own limit is 40).
const MAX_SYMLINKS: usize = 40;

/// Where `path` leads once every symlink in it is followed, also when its tail does not exist
/// yet: the absolute path without `.`, `..` or links, as `canonicalize` gives for an existing
/// path. A dangling symlink is followed to where it points, since a write would create the file
/// there. The text of a path says nothing about where it leads (`out/link/x.csv` may be
/// `/etc/x.csv`); check this instead.
pub fn resolve(path: &Path) -> std::io::Result<PathBuf> {
    let absolute = if path.is_absolute() { path.to_path_buf() } else { std::env::current_dir()?.join(path) };
    let mut pending: VecDeque<PathBuf> = absolute.components().map(|c| PathBuf::from(c.as_os_str())).collect();
    let mut resolved = PathBuf::new();
    let mut links = 0;
    while let Some(part) = pending.pop_front() {
        match part.components().next() {
            Some(Component::Prefix(_) | Component::RootDir) => resolved.push(&part),
            Some(Component::Normal(name)) => {
                let next = resolved.join(name);
                match std::fs::symlink_metadata(&next) {
                    Ok(meta) if meta.file_type().is_symlink() => {
                        links += 1;
                        if links > MAX_SYMLINKS {
                            return Err(std::io::Error::other(format!(
                                "{}: more than {MAX_SYMLINKS} symlinks",
                                path.display()
                            )));
                        }
                        let target = std::fs::read_link(&next)?;
                        // An absolute target starts over from its root; a relative one from the link's directory.
                        for c in target.components().rev() {
                            pending.push_front(PathBuf::from(c.as_os_str()));
                        }
                    }
                    // What does not exist cannot be a link: the rest of the path is taken as written.
                    Ok(_) => resolved = next,
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => resolved = next,
                    Err(e) => return Err(e),
                }
            }
            // `resolved` holds no links, so its parent is the directory `..` leads to.
            Some(Component::ParentDir) => {
                resolved.pop();
            }
            Some(Component::CurDir) | None => {}
        }
    }
    Ok(resolved)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::{resolve, write_atomic, write_renamed};

    #[test]
    fn replaces_the_file_whole_and_leaves_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.csv");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new contents").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new contents");
        write_renamed(&path, b"newer").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"newer");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o644);
        }
    }

    #[cfg(unix)]
    #[test]
    fn resolves_symlinked_directories_dangling_links_dots_and_missing_tails() {
        use std::os::unix::fs::symlink;
        let root = tempfile::tempdir().unwrap();
        let root = root.path().canonicalize().unwrap();
        let (inside, outside) = (root.join("out"), root.join("elsewhere"));
        std::fs::create_dir_all(inside.join("sub")).unwrap();
        std::fs::create_dir(&outside).unwrap();
        // An existing path resolves as canonicalize resolves it.
        assert_eq!(resolve(&inside.join("sub")).unwrap(), inside.join("sub"));
        // A directory symlink: the text says out/link/x.csv, the file would be elsewhere/x.csv.
        symlink(&outside, inside.join("link")).unwrap();
        assert_eq!(resolve(&inside.join("link/new/x.csv")).unwrap(), outside.join("new/x.csv"));
        // A relative link is followed from the link's directory.
        symlink("../../elsewhere", inside.join("sub/up")).unwrap();
        assert_eq!(resolve(&inside.join("sub/up/x.csv")).unwrap(), outside.join("x.csv"));
        // A dangling link leads where a write would create the file.
        symlink(outside.join("not-yet.csv"), inside.join("dangling.csv")).unwrap();
        assert_eq!(resolve(&inside.join("dangling.csv")).unwrap(), outside.join("not-yet.csv"));
        // `..` and `.`, also after parts that do not exist.
        assert_eq!(resolve(&inside.join("sub/../../x.csv")).unwrap(), root.join("x.csv"));
        assert_eq!(resolve(&inside.join("a/./b/../c.csv")).unwrap(), inside.join("a/c.csv"));
        // `..` after a link leaves the link's target, not the directory holding the link.
        assert_eq!(resolve(&inside.join("link/..")).unwrap(), root);
        // A relative path resolves from the working directory.
        assert_eq!(
            resolve(Path::new("x")).unwrap(),
            std::env::current_dir().unwrap().canonicalize().unwrap().join("x")
        );
        // A loop of links is an error, not a hang.
        symlink(inside.join("loop_b"), inside.join("loop_a")).unwrap();
        symlink(inside.join("loop_a"), inside.join("loop_b")).unwrap();
        assert!(resolve(&inside.join("loop_a/x")).unwrap_err().to_string().contains("more than 40 symlinks"));
    }
}
