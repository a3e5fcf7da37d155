//! FMI 3.0 FMUs as vendors send them, built here: the exported Duffing binary under
//! hand-written 3.0 descriptions (only Float64, no input derivatives, units, arrays, clocks), and
//! a C library that lacks most functions. Arrays are refused where the rig uses them; clocks and
//! Model Exchange only are refused when the FMU is opened.

use crate::support;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::Command;

use runner_core::AppliedHold;
use runner_core::RunMode;
use runner_core::System;
use runner_rig::fmu::{Fmu, FmuFile, inspect};
use runner_rig::simulate::FmuSystem;
use support::write_zip;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().join("models")
}

/// The exported 3.0 Duffing library and its instantiation token.
fn duffing3() -> (Vec<u8>, String) {
    let path = models().join("duffing.fmi3.fmu");
    let token =
        inspect(&path).expect("models/duffing.fmi3.fmu is built (cargo run --release -p fmu-pack)").description.guid;
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
    let mut so = Vec::new();
    zip.by_name("binaries/x86_64-linux/duffing.so").unwrap().read_to_end(&mut so).unwrap();
    (so, token)
}

/// A vendor-style description of the Duffing binary: Float64 variables only (no Int32, no
/// Boolean), no input derivatives, units with base units; `variables` and `structure` are added.
fn vendor_xml(token: &str, interface: &str, variables: &str, structure: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="VendorDuffing" instantiationToken="{token}" generationTool="a vendor tool">
  {interface}
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="mm"><BaseUnit m="1" factor="0.001"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1/m2"><BaseUnit m="-2"/></Unit>
  </UnitDefinitions>
  <DefaultExperiment startTime="0" stopTime="8" stepSize="0.015625"/>
  <ModelVariables>
    <Float64 name="time" valueReference="23" causality="independent" variability="continuous"/>
    <Float64 name="m" valueReference="0" causality="parameter" variability="fixed" start="100" unit="kg"/>
    <Float64 name="kp" valueReference="3" causality="parameter" variability="fixed" start="0" unit="1/m2"/>
    <Float64 name="drive" valueReference="10" causality="input" start="0" unit="m"/>
    <Float64 name="y" valueReference="20" causality="output" unit="m"/>
    <Float64 name="v" valueReference="21" causality="output" unit="m/s"/>
    {variables}
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    {structure}
  </ModelStructure>
</fmiModelDescription>
"#
    )
}

const CO_SIMULATION: &str = r#"<CoSimulation modelIdentifier="duffing" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true"/>"#;

fn vendor_fmu(dir: &Path, name: &str, xml: &str) -> PathBuf {
    let (so, _) = duffing3();
    let path = dir.join(name);
    write_zip(&path, &[("modelDescription.xml", xml.as_bytes().to_vec()), ("binaries/x86_64-linux/duffing.so", so)]);
    path
}

fn rig(dir: &Path, fmu: &Path, hold: &str, responses: &[&str]) -> PathBuf {
    let mut yaml = format!(
        "fmu: {}\nsample_rate: 64.0\nrecord_length: 256\nhold: {hold}\nisolation: in-process\nparameters:\n  kp: 0.4\ndrive:\n  - {{ name: x, variable: drive, limits: {{ peak: 10.0 }} }}\nresponse:\n",
        fmu.display()
    );
    for r in responses {
        yaml += &format!("  - {{ name: {r}, variable: {r} }}\n");
    }
    let path = dir.join(format!("{}_{hold}.yaml", fmu.file_stem().unwrap().to_string_lossy()));
    std::fs::write(&path, yaml).unwrap();
    path
}

fn drive() -> Vec<f64> {
    (0..256).map(|i| (0.2 * i as f64).sin() + 0.5 * (0.05 * i as f64).cos()).collect()
}

fn open_error(path: &Path) -> String {
    match FmuFile::open(path) {
        Ok(_) => panic!("{} was accepted", path.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_float64_only_fmu_without_input_derivatives_runs_with_a_zero_order_hold() {
    let dir = tempfile::tempdir().unwrap();
    let (_, token) = duffing3();
    let fmu = vendor_fmu(dir.path(), "vendor.fmu", &vendor_xml(&token, CO_SIMULATION, "", ""));
    let md = inspect(&fmu).unwrap().description;
    assert!(md.is_fmi3() && !md.capabilities.can_interpolate_inputs && md.input_derivatives.is_empty());
    // units as declared, base units included
    let mm = md.unit_definition("mm").unwrap().base.unwrap();
    assert_eq!((mm.exponents[1], mm.factor), (1, 0.001));
    assert_eq!(md.variable("v").unwrap().unit.as_deref(), Some("m/s"));
    assert_eq!(md.variable("kp").unwrap().variability, runner_rig::fmu::Variability::Fixed);

    // no derivative inputs: foh is refused, auto compensates a zero-order hold
    let err = FmuSystem::from_rig_file(&rig(dir.path(), &fmu, "foh", &["y"])).err().expect("foh refused").to_string();
    assert!(err.contains("declares no derivative input"), "{err}");
    let auto = FmuSystem::from_rig_file(&rig(dir.path(), &fmu, "auto", &["y"])).unwrap();
    assert_eq!(auto.hold(), AppliedHold::ZeroOrderCompensated);

    // with hold: zoh it is the 2.0 FMU with a zero slope, sample for sample
    let mut vendor = FmuSystem::from_rig_file(&rig(dir.path(), &fmu, "zoh", &["y", "v"])).unwrap();
    let mut ours =
        FmuSystem::from_rig_file(&rig(dir.path(), &models().join("duffing.fmu"), "zoh", &["y", "v"])).unwrap();
    let a = vendor.run(&[drive()], RunMode::Transient).unwrap();
    let b = ours.run(&[drive()], RunMode::Transient).unwrap();
    assert!(b[0].iter().any(|v| v.abs() > 0.1), "the drive moves the rig");
    assert_eq!(a, b);
}

#[test]
fn array_variables_are_refused_where_the_rig_uses_them() {
    let dir = tempfile::tempdir().unwrap();
    let (_, token) = duffing3();
    let array =
        r#"<Float64 name="modes" valueReference="40" causality="output" unit="m"><Dimension start="3"/></Float64>"#;
    let fmu = vendor_fmu(
        dir.path(),
        "arrays.fmu",
        &vendor_xml(&token, CO_SIMULATION, array, r#"<Output valueReference="40"/>"#),
    );
    // declared but unused: the FMU runs
    let mut ok = FmuSystem::from_rig_file(&rig(dir.path(), &fmu, "zoh", &["y"])).unwrap();
    ok.run(&[drive()], RunMode::Transient).unwrap();
    // as a response channel: refused, saying why
    let err = FmuSystem::from_rig_file(&rig(dir.path(), &fmu, "zoh", &["modes"])).err().expect("refused").to_string();
    assert!(err.contains("'modes'") && err.contains("Float64 array"), "{err}");
}

#[test]
fn clocks_are_refused_since_they_need_event_mode() {
    let dir = tempfile::tempdir().unwrap();
    let (_, token) = duffing3();
    let clock = r#"<Clock name="tick" valueReference="41" causality="input" intervalVariability="constant" intervalDecimal="0.1"/>"#;
    let fmu = vendor_fmu(dir.path(), "clock.fmu", &vendor_xml(&token, CO_SIMULATION, clock, ""));
    let err = open_error(&fmu);
    assert!(err.contains("clock.fmu") && err.contains("<Clock name=\"tick\">") && err.contains("event mode"), "{err}");
    let clocked =
        r#"<Float64 name="sampled" valueReference="42" causality="output" variability="discrete" clocks="41"/>"#;
    let fmu = vendor_fmu(dir.path(), "clocked.fmu", &vendor_xml(&token, CO_SIMULATION, clocked, ""));
    let err = open_error(&fmu);
    assert!(err.contains("clocks=\"41\"") && err.contains("event mode"), "{err}");
}

#[test]
fn model_exchange_only_and_shared_value_references_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, token) = duffing3();
    let me = vendor_xml(&token, r#"<ModelExchange modelIdentifier="duffing"/>"#, "", "");
    let err = open_error(&vendor_fmu(dir.path(), "me.fmu", &me));
    assert!(err.contains("Model Exchange only") && err.contains("FMI 3.0 Co-Simulation"), "{err}");
    let twice = r#"<Int32 name="n" valueReference="20" causality="parameter" variability="fixed" start="1"/>"#;
    let err = open_error(&vendor_fmu(dir.path(), "twice.fmu", &vendor_xml(&token, CO_SIMULATION, twice, "")));
    assert!(err.contains("<Int32 name=\"n\">") && err.contains("unique across all types"), "{err}");
    let dangling = r#"<Float64 name="der(drive)" valueReference="24" causality="input" start="0" derivative="99"/>"#;
    let err = open_error(&vendor_fmu(dir.path(), "dangling.fmu", &vendor_xml(&token, CO_SIMULATION, dangling, "")));
    assert!(err.contains("derivative=\"99\" is the value reference of no variable"), "{err}");
}

/// A library with two of the 62 functions: loading names the other 60, all at once.
#[test]
fn a_library_missing_functions_is_refused_listing_them() {
    let dir = tempfile::tempdir().unwrap();
    let src = dir.path().join("partial.c");
    std::fs::write(
        &src,
        "const char* fmi3GetVersion(void) { return \"3.0\"; }\nvoid* fmi3InstantiateCoSimulation(void) { return 0; }\n",
    )
    .unwrap();
    let so = dir.path().join("partial.so");
    let status = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()))
        .args(["-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(&src)
        .status()
        .expect("a C compiler (cc) is needed");
    assert!(status.success());
    let (_, token) = duffing3();
    let xml = vendor_xml(&token, CO_SIMULATION, "", "")
        .replace(r#"modelIdentifier="duffing""#, r#"modelIdentifier="partial""#);
    let path = dir.path().join("partial.fmu");
    write_zip(
        &path,
        &[
            ("modelDescription.xml", xml.into_bytes()),
            ("binaries/x86_64-linux/partial.so", std::fs::read(&so).unwrap()),
        ],
    );
    let err = match Fmu::open(&path) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    assert!(err.contains("does not export 60 of the 62 required FMI 3.0 co-simulation functions"), "{err}");
    assert!(err.contains("fmi3DoStep") && err.contains("fmi3GetFloat64") && !err.contains("fmi3GetVersion,"), "{err}");
    // a 3.0 archive with only a 2.0 platform directory is refused naming the 3.0 one
    let (so, _) = duffing3();
    let path = dir.path().join("linux64.fmu");
    let xml = vendor_xml(&token, CO_SIMULATION, "", "");
    write_zip(&path, &[("modelDescription.xml", xml.into_bytes()), ("binaries/linux64/duffing.so", so)]);
    let err = open_error(&path);
    assert!(err.contains("no binaries/x86_64-linux/duffing.so") && err.contains("(x86_64-linux)"), "{err}");
}
