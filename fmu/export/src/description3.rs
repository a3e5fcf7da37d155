//! `modelDescription.xml` in the FMI 3.0 schema (fmi3ModelDescription.xsd) from the same
//! declaration as the 2.0 one: Float64/Int32/Boolean variables, the independent `time`, a
//! `der(<input>)` slope input per real input (see `layout3`), `<Output>` and
//! `<InitialUnknown>` by value reference, units. Only what is implemented is advertised: no event
//! mode, no intermediate update, no early return, no directional derivatives, no clocks.

use std::collections::BTreeSet;
use std::fmt::Write;

use crate::description::{causality, esc, initial, variability};
use crate::layout3::Layout3;
use crate::logger::STANDARD_CATEGORIES;
use crate::plant::Plant;
use crate::variable::{Causality, Initial, Var, VarType};

fn element(ty: VarType) -> &'static str {
    match ty {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
    }
}

fn start_text(v: &Var, start: f64) -> String {
    match v.ty {
        VarType::Real => format!("{start:?}"),
        VarType::Integer => format!("{}", start as i32),
        VarType::Boolean => (if start != 0.0 { "true" } else { "false" }).to_string(),
    }
}

/// ` dependencies="vr vr"` (FMI 3.0 lists value references), or nothing when the output
/// declares none (then it may depend on every input).
fn dependencies(vars: &[Var], v: &Var) -> String {
    match v.depends_on {
        None => String::new(),
        Some(names) => {
            let vrs: Vec<String> =
                names.iter().filter_map(|n| vars.iter().find(|w| w.name == *n)).map(|w| w.vr.to_string()).collect();
            format!(r#" dependencies="{}""#, vrs.join(" "))
        }
    }
}

pub fn render<P: Plant>(token: &str, layout: &Layout3) -> String {
    let info = P::INFO;
    let vars = P::VARIABLES;
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{}" instantiationToken="{}" description="{}" author="{}" version="{}" generationTool="rig-iteration fmu-export {}" variableNamingConvention="flat">"#,
        esc(info.model_name),
        token,
        esc(info.description),
        esc(info.author),
        esc(info.version),
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#,
        esc(info.model_identifier)
    );
    // the plant's units, the time's and the slopes' (unit per second)
    let slope_units = layout.real_inputs.iter().filter_map(|&p| vars[p].unit).map(|u| format!("{u}/s"));
    let units: BTreeSet<String> =
        vars.iter().filter_map(|v| v.unit.map(str::to_owned)).chain(slope_units).chain(["s".to_owned()]).collect();
    let _ = writeln!(x, "  <UnitDefinitions>");
    for u in &units {
        let _ = writeln!(x, r#"    <Unit name="{}"/>"#, esc(u));
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, description) in STANDARD_CATEGORIES.iter().chain(info.log_categories) {
        let _ = writeln!(x, r#"    <Category name="{}" description="{}"/>"#, esc(name), esc(description));
    }
    let _ = writeln!(x, "  </LogCategories>");
    let d = info.default_experiment;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{:?}" stopTime="{:?}" tolerance="{:?}" stepSize="{:?}"/>"#,
        d.start_time, d.stop_time, d.tolerance, d.step_size
    );
    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="{}" description="Simulation time" causality="independent" variability="continuous" unit="s"/>"#,
        layout.time_vr
    );
    for v in vars {
        let _ = write!(
            x,
            r#"    <{} name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
            element(v.ty),
            esc(v.name),
            v.vr,
            esc(v.description),
            causality(v.causality),
            variability(v.variability)
        );
        if let Some(init) = v.initial {
            let _ = write!(x, r#" initial="{}""#, initial(init));
        }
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
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    for v in vars.iter().filter(|v| v.causality == Causality::Output) {
        let _ = writeln!(x, r#"    <Output valueReference="{}"{}/>"#, v.vr, dependencies(vars, v));
    }
    for v in vars.iter().filter(|v| {
        (v.causality == Causality::Output
            && matches!(v.effective_initial(), Some(Initial::Approx | Initial::Calculated)))
            || v.causality == Causality::CalculatedParameter
    }) {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{}"/>"#, v.vr);
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}
