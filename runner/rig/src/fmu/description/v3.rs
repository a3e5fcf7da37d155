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
    Attrs, CapabilityAttributes, Causality, Dialect, Flag, Head, Model, Sections, Types, Value, Variability, Variable,
    check_unknown, declared_type, describe, identity, line, unit_definitions,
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

pub(super) struct Fmi3;

impl Dialect for Fmi3 {
    const NAME: &'static str = "FMI 3.0";
    const TOKEN: &'static str = "instantiationToken";
    const OTHER_INTERFACES: &'static [(&'static str, &'static str)] =
        &[("ModelExchange", "is Model Exchange only"), ("ScheduledExecution", "is Scheduled Execution only")];
    const CAPABILITIES: CapabilityAttributes = CapabilityAttributes {
        // read from the input derivatives instead (see `can_interpolate_inputs`)
        can_interpolate_inputs: Flag::Fixed(false),
        can_run_asynchronously: Flag::Fixed(false),
        // FMI 3.0 hands the FMU no memory functions
        can_not_use_memory_management_functions: Flag::Fixed(true),
        can_get_and_set_fmu_state: "canGetAndSetFMUState",
        can_serialize_fmu_state: "canSerializeFMUState",
        provides_directional_derivative: "providesDirectionalDerivatives",
    };

    /// The runner checks FMI 3.0 descriptions against no schema table.
    fn schema_warnings(_: &Document) -> Vec<String> {
        Vec::new()
    }

    fn model(doc: &Document, sections: Sections, _: &mut Vec<String>) -> Result<Model, String> {
        let ns = sections.ns;
        let unit_definitions = unit_definitions(doc, sections.get("UnitDefinitions"), ns)?;
        let types = simple_types(doc, sections.get("TypeDefinitions"), ns)?;
        let nodes = sections.variables(|tag| TYPES.contains(&tag))?;
        let mut variables = Vec::with_capacity(nodes.len());
        let mut derivative_of: Vec<Option<u32>> = Vec::with_capacity(nodes.len());
        for &node in &nodes {
            let (v, derivative) = variable(doc, node, ns, &types)?;
            variables.push(v);
            derivative_of.push(derivative);
        }
        let by_vr = check_value_references(doc, &nodes, &variables)?;
        check_clocks(doc, &nodes, &variables)?;
        let input_derivatives = input_derivatives(doc, &nodes, &variables, &derivative_of, &by_vr)?;
        let can_interpolate_inputs = Some(can_interpolate_inputs(&variables, &input_derivatives));
        if let Some(structure) = sections.get("ModelStructure") {
            check_model_structure(doc, structure, ns, &by_vr)?;
        }
        Ok(Model { variables, unit_definitions, input_derivatives, can_interpolate_inputs })
    }
}

/// FMI 3.0 value references are unique across all types: value reference → variable index.
fn check_value_references(
    doc: &Document,
    nodes: &[Node],
    variables: &[Variable],
) -> Result<HashMap<u32, usize>, String> {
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
    Ok(by_vr)
}

/// Clocks and clocked variables need event mode.
fn check_clocks(doc: &Document, nodes: &[Node], variables: &[Variable]) -> Result<(), String> {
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
    Ok(())
}

/// (input, its slope) value references: a Float64 input whose `derivative` names another input.
fn input_derivatives(
    doc: &Document,
    nodes: &[Node],
    variables: &[Variable],
    derivative_of: &[Option<u32>],
    by_vr: &HashMap<u32, usize>,
) -> Result<Vec<(u32, u32)>, String> {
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
    Ok(input_derivatives)
}

/// `canInterpolateInputs` as FMI 3.0 means it here: every continuous Float64 input that is not
/// itself a slope has one.
fn can_interpolate_inputs(variables: &[Variable], input_derivatives: &[(u32, u32)]) -> bool {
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
    !driven.is_empty() && driven.iter().all(|v| input_derivatives.iter().any(|&(u, _)| u == v.value_reference))
}

/// `<TypeDefinitions>`: FMI 3.0 names the element by its type (`<Float64Type name unit>`).
fn simple_types<'a>(doc: &Document, definitions: Option<Node<'a, '_>>, ns: Option<&str>) -> Result<Types<'a>, String> {
    let mut types = HashMap::new();
    for node in definitions.into_iter().flat_map(|d| d.children()).filter(|n| is_fmi(*n, ns)) {
        let Some(kind) = node.tag_name().name().strip_suffix("Type") else { continue };
        let Some(name) = node.attribute("name") else {
            return Err(format!("{} has no name attribute (required)", describe(doc, node)));
        };
        types.insert(name, (kind, node.attribute("unit")));
    }
    Ok(types)
}

fn variable(doc: &Document, node: Node, ns: Option<&str>, types: &Types) -> Result<(Variable, Option<u32>), String> {
    let a = Attrs { doc, node };
    let identity = identity(&a)?;
    if a.text("causality") == Some("structuralParameter") {
        return Err(format!(
            "{}: causality=\"structuralParameter\" needs configuration mode, which the runner does not use",
            describe(doc, node)
        ));
    }
    let kind = node.tag_name().name();
    // FMI 3.0: variability defaults to continuous for Float32/Float64 only, discrete otherwise
    let default_variability = if kind.starts_with("Float") { Variability::Continuous } else { Variability::Discrete };
    let head = Head::read(&a, identity, default_variability)?;
    let no_such = |d: &str| format!("declaredType=\"{d}\" names no type in <TypeDefinitions>");
    let declared_unit = declared_type(doc, node, types, a.text("declaredType"), no_such)?.and_then(|(_, unit)| *unit);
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
    let derivative = if kind.starts_with("Float") { a.u32("derivative")? } else { None };
    Ok((head.variable(&a, value, a.text("unit"), declared_unit), derivative))
}

/// Every `<Output>`, `<InitialUnknown>`… names a variable by value reference, and so does each
/// of its `dependencies`.
fn check_model_structure(
    doc: &Document,
    structure: Node,
    ns: Option<&str>,
    by_vr: &HashMap<u32, usize>,
) -> Result<(), String> {
    let known = |vr: u64| u32::try_from(vr).is_ok_and(|vr| by_vr.contains_key(&vr));
    for unknown in structure.children().filter(|n| is_fmi(*n, ns)) {
        let at = format!("ModelStructure/{} (line {})", unknown.tag_name().name(), line(doc, unknown));
        check_unknown(
            &Attrs { doc, node: unknown },
            &at,
            "valueReference",
            known,
            "is the value reference of no variable",
        )?;
    }
    Ok(())
}
