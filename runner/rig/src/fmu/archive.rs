//! Reading an FMU archive safely. Before anything is written, every entry's name, method,
//! flags and declared size are checked; while extracting, the bytes actually inflated are
//! counted, because the headers are the attacker's to write.

use std::collections::HashMap;
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::{Component, Path};

use zip::{CompressionMethod, ZipArchive};

pub const MODEL_DESCRIPTION: &str = "modelDescription.xml";

/// Resource caps for one archive. Each can be changed by an environment variable (bytes, or
/// with a K, M or G suffix for KiB, MiB, GiB), for the rare FMU that needs more.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArchiveLimits {
    /// Bytes all entries together may inflate to: `RUNNER_FMU_MAX_BYTES`, default 1 GiB.
    pub total_bytes: u64,
    /// Entries in the archive: `RUNNER_FMU_MAX_ENTRIES`, default 10 000.
    pub entries: u64,
    /// Bytes of modelDescription.xml, which is read into memory: `RUNNER_FMU_MAX_XML_BYTES`,
    /// default 64 MiB (large Modelica models reach tens of MB).
    pub xml_bytes: u64,
}

pub const MAX_BYTES_VAR: &str = "RUNNER_FMU_MAX_BYTES";
pub const MAX_ENTRIES_VAR: &str = "RUNNER_FMU_MAX_ENTRIES";
pub const MAX_XML_BYTES_VAR: &str = "RUNNER_FMU_MAX_XML_BYTES";

impl Default for ArchiveLimits {
    fn default() -> Self {
        ArchiveLimits { total_bytes: 1 << 30, entries: 10_000, xml_bytes: 64 << 20 }
    }
}

impl ArchiveLimits {
    /// The defaults, overridden by any of the three environment variables that is set.
    pub fn from_env() -> Result<ArchiveLimits, String> {
        let mut limits = ArchiveLimits::default();
        for (var, field) in [
            (MAX_BYTES_VAR, &mut limits.total_bytes),
            (MAX_ENTRIES_VAR, &mut limits.entries),
            (MAX_XML_BYTES_VAR, &mut limits.xml_bytes),
        ] {
            if let Ok(text) = std::env::var(var) {
                *field = parse_size(&text)
                    .ok_or_else(|| format!("{var}={text:?} is not a size (bytes, or a number with K, M or G)"))?;
            }
        }
        Ok(limits)
    }
}

/// `1048576`, `512K`, `64M`, `2G` (binary multiples; an optional `iB`/`B` is accepted).
pub fn parse_size(text: &str) -> Option<u64> {
    let t = text.trim();
    let t = t.strip_suffix("iB").or_else(|| t.strip_suffix('B')).unwrap_or(t);
    let (digits, shift) = match t.char_indices().last()? {
        (i, 'K' | 'k') => (&t[..i], 10),
        (i, 'M' | 'm') => (&t[..i], 20),
        (i, 'G' | 'g') => (&t[..i], 30),
        _ => (t, 0),
    };
    let n: u64 = digits.trim().parse().ok()?;
    n.checked_mul(1 << shift).filter(|&v| v > 0)
}

/// Human-readable bytes for messages: `1 GiB`, `64 MiB`, `1500 bytes`.
fn bytes(n: u64) -> String {
    for (shift, unit) in [(30, "GiB"), (20, "MiB"), (10, "KiB")] {
        if n >= 1 << shift && n & ((1 << shift) - 1) == 0 {
            return format!("{} {unit}", n >> shift);
        }
    }
    format!("{n} bytes")
}

/// An opened archive whose entries have all been checked.
pub struct Archive {
    zip: ZipArchive<File>,
    limits: ArchiveLimits,
}

impl Archive {
    /// Opens the zip with the limits from the environment (see [`ArchiveLimits`]).
    pub fn open(path: &Path) -> Result<Archive, String> {
        Archive::open_with(path, ArchiveLimits::from_env()?)
    }

    /// Opens the zip and refuses it if it has too many entries, two entries of one name, or an
    /// entry that is absolute, climbs out with `..`, is a symlink, is encrypted, uses a
    /// compression method other than store and deflate, or if the declared sizes exceed the cap.
    pub fn open_with(path: &Path, limits: ArchiveLimits) -> Result<Archive, String> {
        let file = File::open(path).map_err(|e| format!("cannot open: {e}"))?;
        let scan = file.try_clone().map_err(|e| format!("cannot open: {e}"))?;
        let mut zip = ZipArchive::new(file).map_err(|e| format!("not a zip archive (an FMU is a zip file): {e}"))?;
        check_central_directory(scan, zip.central_directory_start(), limits.entries)?;
        let mut total = 0u64;
        for i in 0..zip.len() {
            let entry = zip.by_index_raw(i).map_err(|e| format!("unreadable zip entry {i}: {e}"))?;
            let name = entry.name();
            check_entry_name(name)?;
            if entry.is_symlink() {
                return Err(format!("archive entry '{name}' is a symbolic link; refused"));
            }
            if entry.encrypted() {
                return Err(format!(
                    "archive entry '{name}' is encrypted; an FMU must be readable without a password (refused)"
                ));
            }
            let method = entry.compression();
            if !matches!(method, CompressionMethod::Stored | CompressionMethod::Deflated) {
                return Err(format!(
                    "archive entry '{name}' uses compression method {}; the runner reads only stored and \
                     deflated entries, the methods FMUs use (refused before extracting anything)",
                    method_name(method)
                ));
            }
            total = total.saturating_add(entry.size());
        }
        if total > limits.total_bytes {
            return Err(format!(
                "archive declares {total} bytes unpacked, more than the {} allowed ({MAX_BYTES_VAR} raises the cap)",
                bytes(limits.total_bytes)
            ));
        }
        Ok(Archive { zip, limits })
    }

    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.zip.file_names()
    }

    pub fn contains(&self, name: &str) -> bool {
        self.zip.index_for_name(name).is_some()
    }

    /// The bytes of one entry (the model description), read with its own size cap.
    pub fn read_small(&mut self, name: &str) -> Result<Vec<u8>, String> {
        let cap = self.limits.xml_bytes;
        let mut entry = self.zip.by_name(name).map_err(|_| format!("archive has no {name} at its root"))?;
        let declared = entry.size();
        if declared > cap {
            return Err(format!(
                "{name} is {declared} bytes, more than the {} allowed ({MAX_XML_BYTES_VAR} raises the cap)",
                bytes(cap)
            ));
        }
        let mut buf = Vec::new();
        // one byte more than declared: reaching the end there lets the zip reader check the CRC
        (&mut entry).take(declared + 1).read_to_end(&mut buf).map_err(|e| format!("cannot read {name}: {e}"))?;
        if buf.len() as u64 > declared {
            return Err(inflates_beyond(name, declared));
        }
        Ok(buf)
    }

    /// Extracts every entry below `dir` (the names were checked in [`Archive::open_with`]).
    /// No entry may inflate beyond the size its header declares, and the declared sizes sum
    /// within the cap, so the bytes written are bounded by the cap whatever the headers say.
    pub fn extract_to(&mut self, dir: &Path) -> Result<(), String> {
        for i in 0..self.zip.len() {
            let mut entry = self.zip.by_index(i).map_err(|e| format!("unreadable zip entry {i}: {e}"))?;
            let name = entry.name().to_owned();
            let target = dir.join(&name);
            let fail = |e: std::io::Error| format!("cannot extract '{name}' to {}: {e}", target.display());
            if entry.is_dir() {
                std::fs::create_dir_all(&target).map_err(fail)?;
                continue;
            }
            if let Some(parent) = target.parent() {
                std::fs::create_dir_all(parent).map_err(fail)?;
            }
            let declared = entry.size();
            let mut out = File::create(&target).map_err(fail)?;
            // one byte more than declared: a lie is caught, the truth reaches the CRC check
            let written = std::io::copy(&mut (&mut entry).take(declared + 1), &mut out)
                .map_err(|e| format!("cannot extract '{name}': {e}"))?;
            if written > declared {
                return Err(inflates_beyond(&name, declared));
            }
        }
        Ok(())
    }
}

fn inflates_beyond(name: &str, declared: u64) -> String {
    format!(
        "archive entry '{name}' inflates to more than the {declared} bytes its header declares \
         (a zip bomb or a corrupt archive); extraction stopped there"
    )
}

fn method_name(method: CompressionMethod) -> String {
    #[allow(deprecated)]
    let code = method.to_u16();
    let name = match code {
        1 => "shrink",
        2..=5 => "reduce",
        6 => "implode",
        9 => "deflate64",
        12 => "bzip2",
        14 => "LZMA",
        93 => "zstd",
        95 => "xz",
        98 => "PPMd",
        99 => "AES",
        _ => "unknown",
    };
    format!("{name} ({code})")
}

/// Walks the central directory itself: the zip reader keeps only the last of two entries
/// with one name, so duplicates (two `modelDescription.xml`) are only visible here.
fn check_central_directory(file: File, start: u64, max_entries: u64) -> Result<(), String> {
    let unreadable = |e: std::io::Error| format!("unreadable central directory: {e}");
    let mut r = BufReader::new(file);
    r.seek(SeekFrom::Start(start)).map_err(unreadable)?;
    let mut seen: HashMap<String, u64> = HashMap::new();
    let mut count = 0u64;
    let mut header = [0u8; 46];
    loop {
        match r.read_exact(&mut header) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => break,
            Err(e) => return Err(unreadable(e)),
        }
        if header[..4] != 0x0201_4b50u32.to_le_bytes() {
            break;
        }
        count += 1;
        if count > max_entries {
            return Err(format!(
                "archive has more than {max_entries} entries ({MAX_ENTRIES_VAR} raises the cap); refused"
            ));
        }
        let field = |at: usize| u16::from_le_bytes([header[at], header[at + 1]]);
        let mut name = vec![0u8; usize::from(field(28))];
        r.read_exact(&mut name).map_err(unreadable)?;
        r.seek_relative(i64::from(field(30)) + i64::from(field(32))).map_err(unreadable)?;
        let name = String::from_utf8_lossy(&name).into_owned();
        let key = normalised(&name);
        if let Some(first) = seen.insert(key, count) {
            return Err(format!(
                "archive has two entries named '{name}' (entries {first} and {count}); which one is meant \
                 is ambiguous (refused)"
            ));
        }
    }
    Ok(())
}

/// The path an entry name extracts to: `./a\b` and `a/b` are the same file.
fn normalised(name: &str) -> String {
    name.replace('\\', "/").split('/').filter(|p| !p.is_empty() && *p != ".").collect::<Vec<_>>().join("/")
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
#[path = "../../tests/rig/support/raw_zip.rs"]
mod raw_zip;

#[cfg(test)]
mod tests {
    use super::raw_zip::{RawEntry, write_raw_zip};
    use super::*;

    const MIB: u64 = 1 << 20;

    fn limits(total_bytes: u64) -> ArchiveLimits {
        ArchiveLimits { total_bytes, entries: 100, xml_bytes: MIB }
    }

    fn open_err(path: &Path, limits: ArchiveLimits) -> String {
        match Archive::open_with(path, limits) {
            Ok(_) => panic!("{} was accepted", path.display()),
            Err(e) => e,
        }
    }

    /// Bytes of every file below `dir`.
    fn disk_usage(dir: &Path) -> u64 {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| {
                let e = e.unwrap();
                if e.file_type().unwrap().is_dir() { disk_usage(&e.path()) } else { e.metadata().unwrap().len() }
            })
            .sum()
    }

    #[test]
    fn entry_names_must_stay_inside() {
        for ok in ["modelDescription.xml", "binaries/linux64/m.so", "resources/", "./a"] {
            assert!(check_entry_name(ok).is_ok(), "{ok}");
        }
        for bad in ["../evil", "a/../../b", "/etc/passwd", "\\x", "C:/x", "a\\..\\b", ""] {
            assert!(check_entry_name(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn sizes_parse_with_binary_suffixes() {
        assert_eq!(parse_size("1048576"), Some(MIB));
        assert_eq!(parse_size("64M"), Some(64 * MIB));
        assert_eq!(parse_size("2GiB"), Some(2 << 30));
        assert_eq!(parse_size("512 KB"), Some(512 << 10));
        for bad in ["", "0", "lots", "-1", "1T", "99999999999G"] {
            assert_eq!(parse_size(bad), None, "{bad}");
        }
        assert_eq!(bytes(1 << 30), "1 GiB");
        assert_eq!(bytes(1500), "1500 bytes");
    }

    /// A deflate entry that declares 4 KiB and inflates to 256 MiB stops at 4 KiB + 1 byte on
    /// disk, under a cap of 1 MiB.
    #[test]
    fn lying_header_stops_at_the_declared_size() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bomb.fmu");
        write_raw_zip(
            &path,
            &[
                RawEntry::stored("modelDescription.xml", b"<x/>"),
                RawEntry::zeros("resources/zeros.bin", 256 * MIB, 4096),
            ],
        );
        let mut archive = Archive::open_with(&path, limits(MIB)).unwrap();
        let out = dir.path().join("out");
        std::fs::create_dir(&out).unwrap();
        let err = archive.extract_to(&out).unwrap_err();
        assert!(
            err.contains("'resources/zeros.bin' inflates to more than the 4096 bytes its header declares"),
            "{err}"
        );
        let written = disk_usage(&out);
        assert!(written <= 4096 + 4 + 1, "{written} bytes written");
    }

    #[test]
    fn honest_sizes_beyond_the_cap_are_refused_before_extraction() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.fmu");
        let mut big = RawEntry::zeros("resources/big.bin", 3 * MIB, 3 * MIB as u32);
        big.crc = raw_zip_crc_of_zeros(3 * MIB);
        write_raw_zip(&path, &[RawEntry::stored("modelDescription.xml", b"<x/>"), big]);
        let err = open_err(&path, limits(2 * MIB));
        assert!(err.contains("more than the 2 MiB allowed") && err.contains(MAX_BYTES_VAR), "{err}");
        // within the cap, the same archive extracts and its CRC is checked
        let mut archive = Archive::open_with(&path, limits(4 * MIB)).unwrap();
        let out = tempfile::tempdir().unwrap();
        archive.extract_to(out.path()).unwrap();
        assert_eq!(disk_usage(out.path()), 3 * MIB + 4);
    }

    fn raw_zip_crc_of_zeros(n: u64) -> u32 {
        super::raw_zip::crc32(&vec![0u8; n as usize])
    }

    #[test]
    fn model_description_has_its_own_cap() {
        let dir = tempfile::tempdir().unwrap();
        let honest = dir.path().join("honest.fmu");
        let mut xml = RawEntry::zeros(MODEL_DESCRIPTION, 2 * MIB, 2 * MIB as u32);
        xml.crc = raw_zip_crc_of_zeros(2 * MIB);
        write_raw_zip(&honest, &[xml]);
        let err = Archive::open_with(&honest, limits(4 * MIB)).unwrap().read_small(MODEL_DESCRIPTION).unwrap_err();
        assert!(err.contains("modelDescription.xml is 2097152 bytes, more than the 1 MiB allowed"), "{err}");
        let lying = dir.path().join("lying.fmu");
        write_raw_zip(&lying, &[RawEntry::zeros(MODEL_DESCRIPTION, 64 * MIB, 100)]);
        let err = Archive::open_with(&lying, limits(4 * MIB)).unwrap().read_small(MODEL_DESCRIPTION).unwrap_err();
        assert!(err.contains("inflates to more than the 100 bytes"), "{err}");
    }

    #[test]
    fn encrypted_duplicate_and_bzip2_entries_are_refused_by_name() {
        let dir = tempfile::tempdir().unwrap();
        let md = || RawEntry::stored(MODEL_DESCRIPTION, b"<x/>");
        let path = dir.path().join("enc.fmu");
        let mut secret = RawEntry::stored("binaries/linux64/m.so", b"ELF?");
        secret.flags = 1;
        write_raw_zip(&path, &[md(), secret]);
        let err = open_err(&path, limits(MIB));
        assert!(err.contains("'binaries/linux64/m.so' is encrypted"), "{err}");

        let path = dir.path().join("dup.fmu");
        write_raw_zip(&path, &[md(), RawEntry::stored("./modelDescription.xml", b"<y/>")]);
        let err = open_err(&path, limits(MIB));
        assert!(err.contains("two entries named './modelDescription.xml' (entries 1 and 2)"), "{err}");

        let path = dir.path().join("bz.fmu");
        let mut bz = RawEntry::stored("resources/table.bin", b"BZh91AY&SY");
        bz.method = 12;
        write_raw_zip(&path, &[md(), bz]);
        let err = open_err(&path, limits(MIB));
        assert!(err.contains("'resources/table.bin' uses compression method bzip2 (12)"), "{err}");
    }

    #[test]
    fn too_many_entries_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("many.fmu");
        let entries: Vec<RawEntry> = (0..101).map(|i| RawEntry::stored(&format!("resources/{i}"), b"")).collect();
        write_raw_zip(&path, &entries);
        let err = open_err(&path, limits(MIB));
        assert!(err.contains("more than 100 entries") && err.contains(MAX_ENTRIES_VAR), "{err}");
    }
}
