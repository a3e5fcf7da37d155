//! `modelDescription.xml` of FMI 3.0 (fmi3ModelDescription.xsd), read into the same
//! [`ModelDescription`] as 2.0, so the rig, `runner info` and the simulation see one shape.
//!
//! Mapped: Float64 → Real, Int32 → Integer, Boolean → Boolean, String and Enumeration as in
//! 2.0; the other types (Float32, Int8…UInt64, Binary, Clock) are kept with their 3.0 names and
//! cannot be channels or parameters. Array variables (`<Dimension>`) are refused where the rig
//! uses them, not when the file is read. The first-order hold maps to the input derivatives the
//! description declares: a Float64 input with `derivative="<vr of an input>"` is that input's
//! slope ([`ModelDescription::input_derivatives`]), and `canInterpolateInputs` is read as "every
//! continuous Float64 input has one". Refused with the element and its line: a missing
//! `<CoSimulation>` (Model Exchange or Scheduled Execution only), clocks (they need event mode,
//! which the runner does not run), a value reference used twice, a `derivative` or ModelStructure
//! reference to no variable.

use std::collections::HashMap;

use roxmltree::{Document, Node};

use super::{
    Attrs, Capabilities, Causality, DefaultExperiment, INVALID, Initial, ModelDescription, Value, Variability,
    Variable, check_model_identifier, describe, line, unit_definitions,
};
use crate::fmu::schema::is_fmi;

/// The variable elements of FMI 3.0 and what the runner makes of each.
const TYPES: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

pub(super) fn parse(doc: &Document, root: Node, fmi_version: String) -> Result<ModelDescription, String> {
    let ns = root.tag_name().namespace();
    let a = Attrs { doc, node: root };
    let child = |name: &str| root.children().find(|c| is_fmi(*c, ns) && c.tag_name().name() == name);
    let Some(cs) = child("CoSimulation") else {
        let kind = if child("ModelExchange").is_some() {
            "is Model Exchange only"
        } else if child("ScheduledExecution").is_some() {
            "is Scheduled Execution only"
        } else {
            "declares no interface"
        };
        return Err(format!("the FMU {kind}; the runner needs FMI 3.0 Co-Simulation (no <CoSimulation> element)"));
    };
    let mut warnings = Vec::new();
    let c = Attrs { doc, node: cs };
    let model_identifier = c.required("modelIdentifier")?.trim().to_owned();
    check_model_identifier(&model_identifier, &mut warnings)?;
    let mut capabilities = Capabilities {
        needs_execution_tool: c.flag("needsExecutionTool")?,
        can_handle_variable_communication_step_size: c.flag("canHandleVariableCommunicationStepSize")?,
        can_interpolate_inputs: false,
        max_output_derivative_order: c.u32("maxOutputDerivativeOrder")?.unwrap_or(0),
        can_run_asynchronously: false,
        can_be_instantiated_only_once_per_process: c.flag("canBeInstantiatedOnlyOncePerProcess")?,
        can_not_use_memory_management_functions: true,
        can_get_and_set_fmu_state: c.flag("canGetAndSetFMUState")?,
        can_serialize_fmu_state: c.flag("canSerializeFMUState")?,
        provides_directional_derivative: c.flag("providesDirectionalDerivatives")?,
    };
    let default_experiment = match child("DefaultExperiment") {
        Some(node) => {
            let d = Attrs { doc, node };
            Some(DefaultExperiment {
                start_time: d.f64("startTime")?,
                stop_time: d.f64("stopTime")?,
                tolerance: d.f64("tolerance")?,
                step_size: d.f64("stepSize")?,
            })
        }
        None => None,
    };
    let unit_definitions = unit_definitions(doc, child("UnitDefinitions"), ns)?;
    let types = simple_types(doc, child("TypeDefinitions"), ns)?;
    let Some(model_variables) = child("ModelVariables") else {
        return Err(format!("{INVALID}: <fmiModelDescription> has no <ModelVariables> element (required)"));
    };
    let nodes: Vec<Node> =
        model_variables.children().filter(|n| is_fmi(*n, ns) && TYPES.contains(&n.tag_name().name())).collect();
    let mut variables = Vec::with_capacity(nodes.len());
    let mut derivative_of: Vec<Option<u32>> = Vec::with_capacity(nodes.len());
    for &node in &nodes {
        let (v, derivative) = variable(doc, node, ns, &types)?;
        variables.push(v);
        derivative_of.push(derivative);
    }
    let mut by_vr: HashMap<u32, usize> = HashMap::new();
    for (i, v) in variables.iter().enumerate() {
        if let Some(first) = by_vr.insert(v.value_reference, i) {
            return Err(format!(
                "{} has valueReference {} of '{}' (line {}); FMI 3.0 value references are unique across all types",
                describe(doc, nodes[i]),
                v.value_reference,
                variables[first].name,
                line(doc, nodes[first])
            ));
        }
    }
    if let Some(i) = variables.iter().position(|v| v.value.type_name() == "Clock") {
        return Err(format!(
            "{} is a Clock: clocked FMUs need event mode, and the runner runs FMI 3.0 co-simulation without it",
            describe(doc, nodes[i])
        ));
    }
    if let Some(i) = nodes.iter().position(|n| n.attribute("clocks").is_some()) {
        return Err(format!(
            "{} is clocked (clocks=\"{}\"): clocked FMUs need event mode, and the runner runs FMI 3.0 \
             co-simulation without it",
            describe(doc, nodes[i]),
            nodes[i].attribute("clocks").unwrap_or_default()
        ));
    }
    // input derivatives: a Float64 input whose `derivative` names another input
    let mut input_derivatives = Vec::new();
    for (i, d) in derivative_of.iter().enumerate() {
        let Some(target) = *d else { continue };
        let Some(&t) = by_vr.get(&target) else {
            return Err(format!(
                "{}: derivative=\"{target}\" is the value reference of no variable",
                describe(doc, nodes[i])
            ));
        };
        if variables[i].causality == Causality::Input && variables[t].causality == Causality::Input {
            input_derivatives.push((variables[t].value_reference, variables[i].value_reference));
        }
    }
    let slopes: Vec<u32> = input_derivatives.iter().map(|&(_, s)| s).collect();
    let driven: Vec<&Variable> = variables
        .iter()
        .filter(|v| {
            v.causality == Causality::Input
                && v.variability == Variability::Continuous
                && matches!(v.value, Value::Real(_))
                && !slopes.contains(&v.value_reference)
        })
        .collect();
    capabilities.can_interpolate_inputs =
        !driven.is_empty() && driven.iter().all(|v| input_derivatives.iter().any(|&(u, _)| u == v.value_reference));
    if let Some(structure) = child("ModelStructure") {
        check_model_structure(doc, structure, ns, &by_vr)?;
    }
    Ok(ModelDescription {
        fmi_version,
        model_name: a.required("modelName")?.to_owned(),
        guid: a.required("instantiationToken")?.to_owned(),
        description: a.text("description").map(str::to_owned),
        author: a.text("author").map(str::to_owned),
        version: a.text("version").map(str::to_owned),
        generation_tool: a.text("generationTool").map(str::to_owned),
        generation_date_and_time: a.text("generationDateAndTime").map(str::to_owned),
        model_identifier,
        has_model_exchange: child("ModelExchange").is_some(),
        capabilities,
        default_experiment,
        variables,
        unit_definitions,
        input_derivatives,
        warnings,
    })
}

/// `<TypeDefinitions>`: FMI 3.0 names the element by its type (`<Float64Type name unit>`).
fn simple_types<'a>(
    doc: &Document,
    definitions: Option<Node<'a, '_>>,
    ns: Option<&str>,
) -> Result<HashMap<&'a str, (String, Option<&'a str>)>, String> {
    let mut types = HashMap::new();
    for node in definitions.into_iter().flat_map(|d| d.children()).filter(|n| is_fmi(*n, ns)) {
        let Some(kind) = node.tag_name().name().strip_suffix("Type") else { continue };
        let Some(name) = node.attribute("name") else {
            return Err(format!("{} has no name attribute (required)", describe(doc, node)));
        };
        types.insert(name, (kind.to_owned(), node.attribute("unit")));
    }
    Ok(types)
}

fn variable(
    doc: &Document,
    node: Node,
    ns: Option<&str>,
    types: &HashMap<&str, (String, Option<&str>)>,
) -> Result<(Variable, Option<u32>), String> {
    let a = Attrs { doc, node };
    let name = a.required("name")?;
    let Some(value_reference) = a.u32("valueReference")? else {
        return Err(format!("{} has no valueReference attribute (required)", describe(doc, node)));
    };
    let causality = match a.text("causality") {
        Some("structuralParameter") => {
            return Err(format!(
                "{}: causality=\"structuralParameter\" needs configuration mode, which the runner does not use",
                describe(doc, node)
            ));
        }
        _ => a.keyword("causality", Causality::ALL)?.unwrap_or_default(),
    };
    let kind = node.tag_name().name();
    // FMI 3.0: variability defaults to continuous for Float32/Float64 only, discrete otherwise
    let default_variability = if kind.starts_with("Float") { Variability::Continuous } else { Variability::Discrete };
    let variability = a.keyword("variability", Variability::ALL)?.unwrap_or(default_variability);
    let initial = a.keyword("initial", Initial::ALL)?;
    let declared = a.text("declaredType");
    let declared_unit = match declared {
        None => None,
        Some(d) => match types.get(d) {
            None => {
                return Err(format!(
                    "{}: declaredType=\"{d}\" names no type in <TypeDefinitions>",
                    describe(doc, node)
                ));
            }
            Some((_, unit)) => *unit,
        },
    };
    let array = node.children().any(|n| is_fmi(n, ns) && n.has_tag_name("Dimension"));
    let value = if array {
        Value::Unsupported(format!("{kind} array"))
    } else {
        match kind {
            "Float64" => {
                let start = a.f64("start")?;
                if let Some(v) = start.filter(|v| !v.is_finite()) {
                    return Err(format!("{}: start=\"{v}\" is not a finite number", describe(doc, node)));
                }
                Value::Real(start)
            }
            "Int32" => Value::Integer(a.i32("start")?),
            "Boolean" => Value::Boolean(a.bool("start")?),
            "String" => Value::String,
            "Enumeration" => Value::Enumeration,
            other => Value::Unsupported(other.to_owned()),
        }
    };
    let unit = match value {
        Value::Real(_) => a.text("unit").or(declared_unit).map(str::to_owned),
        _ => None,
    };
    let derivative = if kind.starts_with("Float") { a.u32("derivative")? } else { None };
    let variable = Variable {
        name: name.to_owned(),
        value_reference,
        causality,
        variability,
        initial,
        value,
        unit,
        description: a.text("description").map(str::to_owned),
    };
    Ok((variable, derivative))
}

/// Every `<Output>`, `<InitialUnknown>`… names a variable by value reference, and so does each
/// of its `dependencies`.
fn check_model_structure(
    doc: &Document,
    structure: Node,
    ns: Option<&str>,
    by_vr: &HashMap<u32, usize>,
) -> Result<(), String> {
    for unknown in structure.children().filter(|n| is_fmi(*n, ns)) {
        let a = Attrs { doc, node: unknown };
        let at = || format!("ModelStructure/{} (line {})", unknown.tag_name().name(), line(doc, unknown));
        let vr =
            a.u32("valueReference")?.ok_or_else(|| format!("{} has no valueReference attribute (required)", at()))?;
        if !by_vr.contains_key(&vr) {
            return Err(format!("{}: valueReference=\"{vr}\" is the value reference of no variable", at()));
        }
        for dep in a.text("dependencies").unwrap_or("").split_whitespace() {
            match dep.parse::<u32>() {
                Ok(d) if by_vr.contains_key(&d) => {}
                _ => {
                    return Err(format!(
                        "{}: dependencies entry \"{dep}\" is the value reference of no variable",
                        at()
                    ));
                }
            }
        }
    }
    Ok(())
}
