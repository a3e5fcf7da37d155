//! Hostile archives through the public import API, with the default caps: a zip bomb whose
//! headers lie stops at once, in bounded memory and time; a 1 GiB model description is never
//! read whole; encrypted, duplicate and bzip2 entries are refused by name. (The bytes written
//! to the extraction directory are asserted in `fmu::archive`'s unit tests.)

use crate::support;

use std::path::Path;
use std::time::Instant;

use runner_rig::fmu::{Fmu, inspect};
use support::Xml;
use support::raw_zip::{RawEntry, write_raw_zip};

const GIB: u64 = 1 << 30;

fn open_error(path: &Path) -> String {
    match Fmu::open(path) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(e) => e.to_string(),
    }
}

/// Peak resident memory of this test process so far, in bytes (Linux).
fn peak_rss() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmHWM:")).expect("VmHWM in /proc/self/status");
    line.split_whitespace().nth(1).unwrap().parse::<u64>().unwrap() * 1024
}

fn model_description() -> RawEntry {
    RawEntry::stored("modelDescription.xml", Xml::default().render().as_bytes())
}

/// 2 GiB of zeros declared as 4 KiB (13 MB on disk): the import stops after 4 KiB.
#[test]
fn lying_zip_bomb_stops_at_once_in_bounded_memory() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bomb.fmu");
    write_raw_zip(
        &path,
        &[
            model_description(),
            RawEntry::stored("binaries/linux64/probe.so", b"ELF"),
            RawEntry::zeros("resources/table.bin", 2 * GIB, 4096),
        ],
    );
    let start = Instant::now();
    let err = open_error(&path);
    let seconds = start.elapsed().as_secs_f64();
    assert!(
        err.contains("bomb.fmu") && err.contains("'resources/table.bin' inflates to more than the 4096 bytes"),
        "{err}"
    );
    assert!(seconds < 2.0, "took {seconds} s");
    let rss = peak_rss();
    let size = std::fs::metadata(&path).unwrap().len();
    eprintln!("bomb of {size} bytes (2 GiB inflated) refused in {seconds:.3} s, peak RSS {} MiB", rss >> 20);
    assert!(rss < 256 << 20, "peak RSS {rss} bytes");
}

/// A model description that declares 1 GiB is refused before reading; one that lies about
/// its size is read only up to the size it declares.
#[test]
fn huge_model_description_is_never_read_whole() {
    let dir = tempfile::tempdir().unwrap();
    let honest = dir.path().join("honest.fmu");
    let mut xml = RawEntry::zeros("modelDescription.xml", GIB, GIB as u32);
    xml.crc = 0;
    write_raw_zip(&honest, &[xml]);
    let err = inspect(&honest).err().unwrap().to_string();
    assert!(err.contains("modelDescription.xml is 1073741824 bytes, more than the 64 MiB allowed"), "{err}");
    assert!(err.contains("RUNNER_FMU_MAX_XML_BYTES"), "{err}");

    let lying = dir.path().join("lying.fmu");
    write_raw_zip(&lying, &[RawEntry::zeros("modelDescription.xml", GIB, 1000)]);
    let err = inspect(&lying).err().unwrap().to_string();
    assert!(err.contains("inflates to more than the 1000 bytes"), "{err}");
    let rss = peak_rss();
    assert!(rss < 256 << 20, "peak RSS {rss} bytes");
}

#[test]
fn encrypted_duplicate_and_bzip2_entries_are_refused_by_name() {
    let dir = tempfile::tempdir().unwrap();
    // encrypted: today's message would have been "no modelDescription.xml at its root"
    let path = dir.path().join("locked.fmu");
    let mut md = model_description();
    md.flags = 1;
    write_raw_zip(&path, &[md]);
    let err = open_error(&path);
    assert!(err.contains("locked.fmu") && err.contains("'modelDescription.xml' is encrypted"), "{err}");

    let path = dir.path().join("twice.fmu");
    write_raw_zip(&path, &[model_description(), model_description()]);
    let err = inspect(&path).err().unwrap().to_string();
    assert!(err.contains("two entries named 'modelDescription.xml'"), "{err}");

    let path = dir.path().join("bz.fmu");
    let mut so = RawEntry::stored("binaries/linux64/probe.so", b"BZh91AY&SY");
    so.method = 12;
    write_raw_zip(&path, &[model_description(), so]);
    let err = open_error(&path);
    assert!(err.contains("'binaries/linux64/probe.so' uses compression method bzip2 (12)"), "{err}");
}
