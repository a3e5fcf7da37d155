//! What the FMI 2.0 schema (fmi2ModelDescription.xsd) writes differently in the shared skeleton
//! (`description`): `guid` and `numberOfEventIndicators` on the root, the 2.0 co-simulation
//! capability flags, `<ScalarVariable>` with a typed child, and a model structure by index.

use std::fmt::Write;

use crate::description::{
    Schema, dependencies, esc, is_initial_unknown, is_output, start_text, units, write_attributes,
};
use crate::plant::Plant;
use crate::variable::{Var, VarType};

const CO_SIMULATION: &str = r#" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false""#;

pub fn render<P: Plant>(guid: &str) -> String {
    let vars = P::VARIABLES;
    let variables = |x: &mut String| {
        for v in vars {
            let _ = write!(x, "    <ScalarVariable");
            write_attributes(x, v);
            let tag = match v.ty {
                VarType::Real => "Real",
                VarType::Integer => "Integer",
                VarType::Boolean => "Boolean",
            };
            let _ = write!(x, "><{tag}");
            if let Some(u) = v.unit {
                let _ = write!(x, r#" unit="{}""#, esc(u));
            }
            if let Some(s) = v.start {
                let _ = write!(x, r#" start="{}""#, start_text(v, s));
            }
            let _ = writeln!(x, "/></ScalarVariable>");
        }
    };
    // variables by their 1-based index in <ModelVariables>
    let index = |pred: fn(&Var) -> bool| -> Vec<usize> {
        vars.iter().enumerate().filter(|(_, v)| pred(v)).map(|(i, _)| i + 1).collect()
    };
    let structure = |x: &mut String| {
        let outputs = index(is_output);
        if !outputs.is_empty() {
            let _ = writeln!(x, "    <Outputs>");
            for i in &outputs {
                let deps = dependencies(vars, &vars[i - 1], |p| (p + 1).to_string());
                let _ = writeln!(x, r#"      <Unknown index="{i}"{deps}/>"#);
            }
            let _ = writeln!(x, "    </Outputs>");
        }
        let initial_unknowns = index(is_initial_unknown);
        if !initial_unknowns.is_empty() {
            let _ = writeln!(x, "    <InitialUnknowns>");
            for i in &initial_unknowns {
                let _ = writeln!(x, r#"      <Unknown index="{i}"/>"#);
            }
            let _ = writeln!(x, "    </InitialUnknowns>");
        }
    };
    let schema = Schema {
        fmi_version: "2.0",
        token_attribute: "guid",
        root_attributes: r#" numberOfEventIndicators="0""#,
        co_simulation_attributes: CO_SIMULATION,
        units: units(vars).collect(),
        variables: &variables,
        structure: &structure,
    };
    crate::description::render::<P>(guid, schema)
}
