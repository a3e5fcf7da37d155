//! `-v` / `-q`: which FMU log messages reach stderr (the probe FMU logs "instantiated" at
//! fmi2OK and, with warn_step, a warning from fmi2DoStep).

use crate::cli_support;
use crate::support;

use std::process::Output;

use cli_support::{Arg, runner};
use support::{Xml, probe_fmu, probe_rig};

fn stderr_of(out: Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{err}");
    err
}

#[test]
fn verbose_shows_every_fmu_message_quiet_none_default_warnings() {
    let dir = tempfile::tempdir().unwrap();
    probe_fmu(dir.path(), "probe.fmu", &Xml::default(), &[]);
    let rig = probe_rig(dir.path(), "probe.fmu", &["echo"], "parameters: { warn_step: 3 }\n");
    let drive = dir.path().join("drive.csv");
    let rows: String = (0..8).map(|i| format!("{},{}\n", i as f64 / 64.0, i)).collect();
    std::fs::write(&drive, format!("time,x\n{rows}")).unwrap();
    let out = dir.path().join("y.csv");
    let run = |flag: Option<&str>| {
        let mut args: Vec<Arg> = flag.iter().map(|f| f as Arg).collect();
        args.extend([&"simulate" as Arg, &"--rig", &rig, &"--drive", &drive, &"--out", &out]);
        stderr_of(runner(&args))
    };
    let default = run(None);
    assert!(default.contains("step 3 was suspicious") && !default.contains("instantiated"), "{default}");
    let verbose = run(Some("-v"));
    assert!(
        verbose.contains("fmi2OK") && verbose.contains("instantiated") && verbose.contains("step 3 was suspicious"),
        "{verbose}"
    );
    let quiet = run(Some("-q"));
    assert!(
        !quiet.contains("suspicious") && !quiet.contains("instantiated") && !quiet.contains("fmi2Warning"),
        "{quiet}"
    );
    let both = runner(&[&"-q", &"-v", &"info", &"x.fmu"]);
    assert_eq!(both.status.code(), Some(2));
}
