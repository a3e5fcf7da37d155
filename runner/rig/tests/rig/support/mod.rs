//! Builds FMU archives for the tests: the C probe FMU (compiled here with the system C
//! compiler), its model description with switchable capabilities, and broken variants.
#![allow(dead_code)]

pub mod raw_zip;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

pub const GUID: &str = "{probe-0001}";

/// Compiles probe_fmu.c into `dir/probe.so` with extra `-D` defines.
pub fn compile_probe(dir: &Path, defines: &[&str]) -> PathBuf {
    let src = Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .unwrap()
        .join("runner/rig/tests/rig/support/probe_fmu.c");
    let out = dir.join("probe.so");
    let mut cmd = Command::new(std::env::var("CC").unwrap_or_else(|_| "cc".into()));
    cmd.args(["-shared", "-fPIC", "-O2", "-fvisibility=hidden", "-o"]).arg(&out).arg(&src).arg("-lm");
    for d in defines {
        cmd.arg(format!("-D{d}"));
    }
    let status = cmd.status().expect("a C compiler (cc) is needed to build the probe FMU");
    assert!(status.success(), "compiling {} failed", src.display());
    out
}

/// Options for the probe's model description.
pub struct Xml {
    pub fmi_version: &'static str,
    pub guid: &'static str,
    pub co_simulation: bool,
    pub model_exchange: bool,
    pub can_interpolate: bool,
}

impl Default for Xml {
    fn default() -> Self {
        Xml { fmi_version: "2.0", guid: GUID, co_simulation: true, model_exchange: false, can_interpolate: true }
    }
}

impl Xml {
    pub fn render(&self) -> String {
        let cs = if self.co_simulation {
            format!(
                r#"<CoSimulation modelIdentifier="probe" canInterpolateInputs="{}" canHandleVariableCommunicationStepSize="true"/>"#,
                self.can_interpolate
            )
        } else {
            String::new()
        };
        let me = if self.model_exchange { r#"<ModelExchange modelIdentifier="probe"/>"# } else { "" };
        format!(
            r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="{v}" modelName="Probe" guid="{g}" generationTool="runner test harness" numberOfEventIndicators="0">
  {me}{cs}
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.015625"/>
  <ModelVariables>
    <ScalarVariable name="gain" valueReference="0" causality="parameter" variability="fixed" initial="exact"><Real start="1" unit="1"/></ScalarVariable>
    <ScalarVariable name="error_step" valueReference="1" causality="parameter" variability="fixed" initial="exact"><Integer start="-1"/></ScalarVariable>
    <ScalarVariable name="nan_step" valueReference="2" causality="parameter" variability="fixed" initial="exact"><Integer start="-1"/></ScalarVariable>
    <ScalarVariable name="warn_step" valueReference="3" causality="parameter" variability="fixed" initial="exact"><Integer start="-1"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="10" causality="input" variability="continuous"><Real start="0" unit="m"/></ScalarVariable>
    <ScalarVariable name="echo" valueReference="20" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="integral" valueReference="21" causality="output" variability="continuous"><Real unit="m.s"/></ScalarVariable>
    <ScalarVariable name="steps" valueReference="22" causality="output" variability="discrete"><Real/></ScalarVariable>
    <ScalarVariable name="spring" valueReference="23" causality="output" variability="continuous"><Real unit="m"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="6"/><Unknown index="7"/><Unknown index="8"/><Unknown index="9"/></Outputs>
    <InitialUnknowns><Unknown index="6"/><Unknown index="7"/><Unknown index="8"/><Unknown index="9"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#,
            v = self.fmi_version,
            g = self.guid,
        )
    }
}

/// Writes a zip with the given entries (name, bytes).
pub fn write_zip(path: &Path, entries: &[(&str, Vec<u8>)]) {
    let file = std::fs::File::create(path).unwrap();
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default();
    for (name, bytes) in entries {
        zip.start_file(*name, options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    zip.finish().unwrap();
}

/// A complete probe FMU at `dir/name`, built from `xml` and a probe library compiled with `defines`.
pub fn probe_fmu(dir: &Path, name: &str, xml: &Xml, defines: &[&str]) -> PathBuf {
    let build = dir.join(format!("build-{name}"));
    std::fs::create_dir_all(&build).unwrap();
    let so = compile_probe(&build, defines);
    let path = dir.join(name);
    write_zip(
        &path,
        &[
            ("modelDescription.xml", xml.render().into_bytes()),
            ("binaries/linux64/probe.so", std::fs::read(so).unwrap()),
            ("resources/readme.txt", b"probe".to_vec()),
        ],
    );
    path
}

/// A rig YAML for the probe FMU in `dir`, with extra top-level lines.
pub fn probe_rig(dir: &Path, fmu_file: &str, response: &[&str], extra: &str) -> PathBuf {
    let responses: String = response.iter().map(|r| format!("  - {{ name: {r}, variable: {r} }}\n")).collect();
    let text = format!(
        "fmu: {fmu_file}\nsample_rate: 64\nrecord_length: 64\ndrive:\n  - {{ name: x, variable: u, unit: m, limits: {{ peak: 10.0 }} }}\nresponse:\n{responses}{extra}"
    );
    let path = dir.join(format!("{fmu_file}.yaml"));
    std::fs::write(&path, text).unwrap();
    path
}
