//! What a vendor's FMU may bend and still load: a modelIdentifier that is not a C identifier
//! (its binary is found by file name, its functions are unprefixed), and a root with
//! `xmlns:xsi` and `xsi:noNamespaceSchemaLocation`, as Dymola and Amesim write.

use crate::support;

use runner_rig::fmu::Fmu;
use support::{Xml, compile_probe, write_zip};

#[test]
fn hyphenated_model_identifier_and_xsi_attributes_load_with_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let so = compile_probe(dir.path(), &[]);
    let xml = Xml::default().render().replace("modelIdentifier=\"probe\"", "modelIdentifier=\"probe-rig.v2\"").replace(
        "<fmiModelDescription ",
        "<fmiModelDescription xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" \
             xsi:noNamespaceSchemaLocation=\"fmi2ModelDescription.xsd\" ",
    );
    let path = dir.path().join("vendor.fmu");
    write_zip(
        &path,
        &[("modelDescription.xml", xml.into_bytes()), ("binaries/linux64/probe-rig.v2.so", std::fs::read(so).unwrap())],
    );
    let fmu = Fmu::open(&path).unwrap_or_else(|e| panic!("{e}"));
    let md = fmu.description();
    assert_eq!(md.model_identifier, "probe-rig.v2");
    assert_eq!(md.warnings.len(), 1, "{:?}", md.warnings);
    assert!(md.warnings[0].contains("\"probe-rig.v2\" is not a C identifier"), "{:?}", md.warnings);
    let mut instance = fmu.instantiate("probe", false).unwrap();
    instance.setup_experiment(None, 0.0).unwrap();
    instance.enter_initialization_mode().unwrap();
    instance.exit_initialization_mode().unwrap();
    instance.do_step(0.0, 0.015625).unwrap();
}
