//! Reading an FMU archive safely: every entry name is checked before anything is written.

use std::fs::File;
use std::io::Read;
use std::path::{Component, Path};

use zip::ZipArchive;

/// Entries larger than this in total are refused (a zip bomb, not a rig model).
const MAX_UNPACKED_BYTES: u64 = 4 << 30;

pub const MODEL_DESCRIPTION: &str = "modelDescription.xml";

/// An opened archive whose entry names have all been checked.
pub struct Archive {
    zip: ZipArchive<File>,
}

impl Archive {
    /// Opens the zip and refuses it if any entry is absolute, climbs out with `..`, or is a symlink.
    pub fn open(path: &Path) -> Result<Archive, String> {
        let file = File::open(path).map_err(|e| format!("cannot open: {e}"))?;
        let mut zip = ZipArchive::new(file).map_err(|e| format!("not a zip archive (an FMU is a zip file): {e}"))?;
        let mut total = 0u64;
        for i in 0..zip.len() {
            let entry = zip.by_index_raw(i).map_err(|e| format!("unreadable zip entry {i}: {e}"))?;
            check_entry_name(entry.name())?;
            if entry.is_symlink() {
                return Err(format!("archive entry '{}' is a symbolic link; refused", entry.name()));
            }
            total = total.saturating_add(entry.size());
        }
        if total > MAX_UNPACKED_BYTES {
            return Err(format!("archive unpacks to {total} bytes, more than the {MAX_UNPACKED_BYTES} allowed"));
        }
        Ok(Archive { zip })
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.zip.file_names()
    }

    pub fn contains(&self, name: &str) -> bool {
        self.zip.index_for_name(name).is_some()
    }

    /// The text of one entry.
    pub fn read_text(&mut self, name: &str) -> Result<String, String> {
        let mut entry = self.zip.by_name(name).map_err(|_| format!("archive has no {name} at its root"))?;
        let mut text = String::new();
        entry.read_to_string(&mut text).map_err(|e| format!("cannot read {name}: {e}"))?;
        Ok(text)
    }

    /// Extracts every entry below `dir` (the names were checked in [`Archive::open`]).
    pub fn extract_to(&mut self, dir: &Path) -> Result<(), String> {
        for i in 0..self.zip.len() {
            let mut entry = self.zip.by_index(i).map_err(|e| format!("unreadable zip entry {i}: {e}"))?;
            let target = dir.join(entry.name());
            let fail = |e: std::io::Error| format!("cannot extract '{}' to {}: {e}", entry.name(), target.display());
            if entry.is_dir() {
                std::fs::create_dir_all(&target).map_err(fail)?;
                continue;
            }
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(fail)?;
            }
            let mut out = File::create(&target).map_err(fail)?;
            std::io::copy(&mut entry, &mut out).map_err(|e| format!("cannot extract '{}': {e}", entry.name()))?;
        }
        Ok(())
    }
}

/// A safe entry name is relative and stays inside the extraction directory.
fn check_entry_name(name: &str) -> Result<(), String> {
    let refuse = |why: &str| Err(format!("archive entry '{name}' {why}; refused before extracting anything"));
    if name.is_empty() || name.contains('\0') {
        return refuse("has an empty or invalid name");
    }
    if name.starts_with('/') || name.starts_with('\\') || name.as_bytes().get(1) == Some(&b':') {
        return refuse("has an absolute path");
    }
    if name.split(['/', '\\']).any(|part| part == "..") {
        return refuse("climbs out of the archive with '..'");
    }
    if !Path::new(name).components().all(|c| matches!(c, Component::Normal(_) | Component::CurDir)) {
        return refuse("is not a plain relative path");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::check_entry_name;

    #[test]
    fn entry_names_must_stay_inside() {
        for ok in ["modelDescription.xml", "binaries/linux64/m.so", "resources/", "./a"] {
            assert!(check_entry_name(ok).is_ok(), "{ok}");
        }
        for bad in ["../evil", "a/../../b", "/etc/passwd", "\\x", "C:/x", "a\\..\\b", ""] {
            assert!(check_entry_name(bad).is_err(), "{bad}");
        }
    }
}
