//! What the FMI 3.0 schema (fmi3ModelDescription.xsd) writes differently in the shared skeleton
//! (`description`): the instantiation token, the 3.0 capability flags, typed variable elements
//! (Float64/Int32/Boolean), the independent `time`, a `der(<input>)` slope input per real input
//! (see `layout3`), their units, and `<Output>` and `<InitialUnknown>` by value reference. Only
//! what is implemented is advertised: no event mode, no intermediate update, no early return, no
//! directional derivatives, no clocks.

use std::fmt::Write;

use crate::description::{
    Schema, dependencies, esc, is_initial_unknown, is_output, start_text, units, write_attributes,
};
use crate::layout3::Layout3;
use crate::plant::Plant;
use crate::variable::VarType;

const CO_SIMULATION: &str = r#" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false""#;

fn element(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

pub fn render<P: Plant>(token: &str, layout: &Layout3) -> String {
    let vars = P::VARIABLES;
    let variables = |x: &mut String| {
        let _ = writeln!(
            x,
            r#"    <Float64 name="time" valueReference="{}" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
            layout.time_vr
        );
        for v in vars {
            let _ = write!(x, "    <{}", element(v.ty));
            write_attributes(x, v);
            if let Some(s) = v.start {
                let _ = write!(x, r#" start="{}""#, start_text(v, s));
            }
            if let Some(u) = v.unit {
                let _ = write!(x, r#" unit="{}""#, esc(u));
            }
            let _ = writeln!(x, "/>");
        }
        for (k, &pos) in layout.real_inputs.iter().enumerate() {
            let input = &vars[pos];
            let _ = write!(
                x,
                r#"    <Float64 name="der({})" valueReference="{}" description="Slope of {} over the communication step (first-order hold)" causality="input" variability="continuous" start="0.0" derivative="{}""#,
                esc(input.name),
                layout.slope_vr(k),
                esc(input.name),
                input.vr
            );
            if let Some(u) = input.unit {
                let _ = write!(x, r#" unit="{}/s""#, esc(u));
            }
            let _ = writeln!(x, "/>");
        }
    };
    // variables by value reference
    let structure = |x: &mut String| {
        for v in vars.iter().filter(|v| is_output(v)) {
            let deps = dependencies(vars, v, |p| vars[p].vr.to_string());
            let _ = writeln!(x, r#"    <Output valueReference="{}"{deps}/>"#, v.vr);
        }
        for v in vars.iter().filter(|v| is_initial_unknown(v)) {
            let _ = writeln!(x, r#"    <InitialUnknown valueReference="{}"/>"#, v.vr);
        }
    };
    // the plant's units, the time's and the slopes' (unit per second)
    let slope_units = layout.real_inputs.iter().filter_map(|&p| vars[p].unit).map(|u| format!("{u}/s"));
    let schema = Schema {
        fmi_version: "3.0",
        token_attribute: "instantiationToken",
        root_attributes: "",
        co_simulation_attributes: CO_SIMULATION,
        units: units(vars).chain(slope_units).chain(["s".to_owned()]).collect(),
        variables: &variables,
        structure: &structure,
    };
    crate::description::render::<P>(token, schema)
}
