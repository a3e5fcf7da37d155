//! The model-description corpus in `tests/model_descriptions/`, written for these tests in the
//! style of real exporters (Dymola, OpenModelica, Amesim, Simulink, the Reference FMUs):
//! - `accepted/`: parse; fmpy's validation accepts them too (tests/python/test_model_descriptions.py);
//! - `tolerated/`: parse, with exactly the warnings their comments list (`warning: ...`);
//! - `refused/`: refused with the message their comment gives (`expect: ...`).

use std::path::{Path, PathBuf};

use runner_rig::fmu::{Causality, ModelDescription, Value};

fn corpus(kind: &str) -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/rig/model_descriptions").join(kind);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no corpus files in {}", dir.display());
    files
}

/// The text after `key` on each comment line that has it.
fn annotations(xml: &str, key: &str) -> Vec<String> {
    xml.lines()
        .filter_map(|l| l.split_once(key))
        .map(|(_, rest)| rest.trim_end().trim_end_matches("-->").trim_end().to_owned())
        .collect()
}

fn parse(path: &Path) -> (String, Result<ModelDescription, String>) {
    let xml = std::fs::read_to_string(path).unwrap();
    let parsed = ModelDescription::parse(&xml);
    (xml, parsed)
}

#[test]
fn accepted_and_tolerated_files_parse_with_the_listed_warnings() {
    for path in corpus("accepted").into_iter().chain(corpus("tolerated")) {
        let (xml, parsed) = parse(&path);
        let md = parsed.unwrap_or_else(|e| panic!("{} refused: {e}", path.display()));
        let expected = annotations(&xml, "warning: ");
        assert_eq!(md.warnings.len(), expected.len(), "{}: warnings {:#?}", path.display(), md.warnings);
        for (got, want) in md.warnings.iter().zip(&expected) {
            assert!(got.contains(want.as_str()), "{}: warning {got:?} lacks {want:?}", path.display());
        }
    }
}

#[test]
fn refused_files_name_what_is_wrong() {
    for path in corpus("refused") {
        let (xml, parsed) = parse(&path);
        let expected = annotations(&xml, "expect: ");
        assert_eq!(expected.len(), 1, "{}: one `expect:` comment", path.display());
        match parsed {
            Ok(_) => panic!("{} was accepted", path.display()),
            Err(e) => assert!(e.contains(&expected[0]), "{}: {e:?} lacks {:?}", path.display(), expected[0]),
        }
    }
}

/// What the runner reads from the richest files: aliases, declared-type units, all types.
#[test]
fn tolerated_features_keep_their_meaning() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/rig/model_descriptions/accepted");
    let md = parse(&dir.join("dymola_style.xml")).1.unwrap();
    assert_eq!(md.model_identifier, "RigLib_Actuators_ServoCylinder");
    assert!(md.has_model_exchange && md.capabilities.can_interpolate_inputs);
    assert_eq!(md.capabilities.max_output_derivative_order, 1);
    let x = md.variable("x").unwrap();
    let alias = md.variable("piston.s").unwrap();
    assert_eq!((x.value_reference, x.unit.as_deref()), (alias.value_reference, Some("m")));
    assert_eq!(md.variable("mass").unwrap().value, Value::Real(Some(250.0)));
    assert_eq!(md.variable("k_servo").unwrap().unit.as_deref(), Some("N/m"));
    assert_eq!(md.default_experiment.as_ref().unwrap().tolerance, Some(1e-4));

    let md = parse(&dir.join("reference_feedthrough_style.xml")).1.unwrap();
    let types: Vec<(&str, &str)> =
        md.with_causality(Causality::Output).map(|v| (v.name.as_str(), v.value.type_name())).collect();
    assert_eq!(
        types,
        [
            ("Float64_continuous_output", "Real"),
            ("Float64_discrete_output", "Real"),
            ("Int32_output", "Integer"),
            ("Boolean_output", "Boolean"),
            ("Enumeration_output", "Enumeration"),
        ]
    );
    assert_eq!(md.variable("Boolean_input").unwrap().value, Value::Boolean(Some(false)));

    let md = parse(&dir.join("amesim_style.xml")).1.unwrap();
    assert_eq!(md.variables.len(), 3);
    assert!(md.capabilities.can_be_instantiated_only_once_per_process);
    assert_eq!(md.variable("supply_pressure").unwrap().value, Value::Real(Some(2.1e7)));
}
