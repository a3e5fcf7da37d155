//! Broken FMUs, each refused with a message that says what is wrong.

use crate::support;

use std::path::Path;

use runner_rig::fmu::Fmu;
use support::{Xml, probe_fmu, write_zip};

fn open_error(path: &Path) -> String {
    match Fmu::open(path) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(e) => e.to_string(),
    }
}

fn assert_contains(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "message {message:?} lacks {p:?}");
    }
}

#[test]
fn not_a_zip() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("text.fmu");
    std::fs::write(&path, "this is not an archive").unwrap();
    assert_contains(&open_error(&path), &["text.fmu", "not a zip archive"]);
}

#[test]
fn missing_file() {
    assert_contains(&open_error(Path::new("/nonexistent/x.fmu")), &["/nonexistent/x.fmu", "cannot open"]);
}

#[test]
fn no_model_description() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.fmu");
    write_zip(&path, &[("binaries/linux64/probe.so", vec![0u8; 8])]);
    assert_contains(&open_error(&path), &["empty.fmu", "no modelDescription.xml"]);
}

#[test]
fn malformed_xml() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.fmu");
    write_zip(&path, &[("modelDescription.xml", b"<fmiModelDescription fmiVersion=\"2.0\" <oops".to_vec())]);
    assert_contains(&open_error(&path), &["bad.fmu", "not a valid FMI model description"]);
}

#[test]
fn versions_other_than_2_and_3_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for version in ["1.0", "4.0"] {
        let path = dir.path().join(format!("v{version}.fmu"));
        let xml = Xml { fmi_version: version, ..Xml::default() }.render();
        write_zip(&path, &[("modelDescription.xml", xml.into_bytes())]);
        assert_contains(&open_error(&path), &[&format!("fmiVersion is \"{version}\""), "FMI 2.0 and 3.0"]);
    }
}

#[test]
fn model_exchange_only() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("me.fmu");
    let xml = Xml { co_simulation: false, model_exchange: true, ..Xml::default() }.render();
    write_zip(&path, &[("modelDescription.xml", xml.into_bytes())]);
    assert_contains(&open_error(&path), &["me.fmu", "Model Exchange only", "Co-Simulation"]);
}

#[test]
fn no_linux64_binary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("win.fmu");
    write_zip(
        &path,
        &[("modelDescription.xml", Xml::default().render().into_bytes()), ("binaries/win64/probe.dll", vec![0u8; 8])],
    );
    assert_contains(&open_error(&path), &["win.fmu", "no binaries/linux64/probe.so"]);
}

#[test]
fn library_missing_functions_lists_all_of_them() {
    let dir = tempfile::tempdir().unwrap();
    let path = probe_fmu(
        dir.path(),
        "partial.fmu",
        &Xml::default(),
        &["PROBE_OMIT_CANCEL_STEP", "PROBE_OMIT_GET_STRING_STATUS"],
    );
    let message = open_error(&path);
    assert_contains(&message, &["partial.fmu", "2 of the 34", "fmi2CancelStep", "fmi2GetStringStatus"]);
    assert!(!message.contains("fmi2DoStep"), "{message}");
}

#[test]
fn library_that_is_not_a_library() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("garbage.fmu");
    write_zip(
        &path,
        &[
            ("modelDescription.xml", Xml::default().render().into_bytes()),
            ("binaries/linux64/probe.so", b"not ELF".to_vec()),
        ],
    );
    assert_contains(&open_error(&path), &["garbage.fmu", "cannot load", "probe.so"]);
}

#[test]
fn guid_mismatch_fails_at_instantiate_with_the_fmu_log() {
    let dir = tempfile::tempdir().unwrap();
    let path = probe_fmu(dir.path(), "guid.fmu", &Xml { guid: "{someone-else}", ..Xml::default() }, &[]);
    let fmu = Fmu::open(&path).unwrap();
    let message = match fmu.instantiate("probe", false) {
        Ok(_) => panic!("instantiated despite the GUID mismatch"),
        Err(e) => e.to_string(),
    };
    // the FMU logs with a NULL category and printf arguments; our logger formats it
    assert_contains(
        &message,
        &[
            "guid.fmu",
            "fmi2Instantiate",
            "returned NULL",
            "GUID {someone-else} does not match the binary's {probe-0001}",
            "(no category)",
        ],
    );
}

/// Entries that escape the extraction directory are refused before anything is written:
/// the would-be targets must not exist afterwards, and nothing else from the archive either.
#[test]
fn path_traversal_and_absolute_entries_are_refused_before_extraction() {
    let dir = tempfile::tempdir().unwrap();
    let canary = format!("runner-canary-{}", std::process::id());
    let good =
        [("modelDescription.xml", Xml::default().render().into_bytes()), ("binaries/linux64/probe.so", vec![1u8; 4])];
    let cases = [
        (format!("../../../../../../tmp/{canary}-dotdot"), "climbs out"),
        (format!("/tmp/{canary}-abs"), "absolute path"),
        (format!("resources/../../{canary}-inner"), "climbs out"),
    ];
    for (i, (evil, why)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("evil{i}.fmu"));
        let mut entries = good.to_vec();
        entries.push((evil.as_str(), b"pwned".to_vec()));
        write_zip(&path, &entries);
        assert_contains(&open_error(&path), &[&format!("evil{i}.fmu"), evil, why, "before extracting anything"]);
    }
    let leaked: Vec<_> = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(&canary))
        .collect();
    assert!(leaked.is_empty(), "files written outside the extraction directory: {leaked:?}");
    assert!(!dir.path().parent().unwrap().join(format!("{canary}-inner")).exists());
}
