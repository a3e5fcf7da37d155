//! `modelDescription.xml` of FMI 2.0 (fmi2ModelDescription.xsd): the parts in which it differs
//! from 3.0. Variables are `<ScalarVariable>`s with one type element; a value reference is shared
//! only by aliases, of which at most one can be set; ModelStructure refers to variables by index.

use std::collections::HashMap;

use roxmltree::{Document, Node};

use super::{
    Attrs, CapabilityAttributes, Causality, Dialect, Flag, Head, Model, Sections, Types, Value, Variability, Variable,
    check_unknown, declared_type, describe, identity, line, unit_definitions,
};
use crate::fmu::schema::{self, is_fmi};

pub(super) struct Fmi2;

impl Dialect for Fmi2 {
    const NAME: &'static str = "FMI 2.0";
    const TOKEN: &'static str = "guid";
    const OTHER_INTERFACES: &'static [(&'static str, &'static str)] = &[("ModelExchange", "is Model Exchange only")];
    const CAPABILITIES: CapabilityAttributes = CapabilityAttributes {
        can_interpolate_inputs: Flag::Attribute("canInterpolateInputs"),
        can_run_asynchronously: Flag::Attribute("canRunAsynchronuously"),
        can_not_use_memory_management_functions: Flag::Attribute("canNotUseMemoryManagementFunctions"),
        can_get_and_set_fmu_state: "canGetAndSetFMUstate",
        can_serialize_fmu_state: "canSerializeFMUstate",
        provides_directional_derivative: "providesDirectionalDerivative",
    };

    fn schema_warnings(doc: &Document) -> Vec<String> {
        schema::unknown_parts(doc)
    }

    fn model(doc: &Document, sections: Sections, warnings: &mut Vec<String>) -> Result<Model, String> {
        let ns = sections.ns;
        let types = simple_types(doc, sections.get("TypeDefinitions"), ns)?;
        let unit_definitions = unit_definitions(doc, sections.get("UnitDefinitions"), ns)?;
        let nodes = sections.variables(|tag| tag == "ScalarVariable")?;
        let variables = nodes
            .iter()
            .map(|&node| variable(doc, node, ns, &types, nodes.len(), warnings))
            .collect::<Result<Vec<_>, _>>()?;
        check_unique_names(doc, &nodes, &variables)?;
        check_aliases(doc, &nodes, &variables)?;
        if let Some(structure) = sections.get("ModelStructure") {
            check_model_structure(doc, structure, ns, variables.len())?;
        }
        Ok(Model { variables, unit_definitions, input_derivatives: Vec::new(), can_interpolate_inputs: None })
    }
}

/// `<SimpleType>` name → (base type, unit), for declaredType checks and inherited units.
fn simple_types<'a>(doc: &Document, definitions: Option<Node<'a, '_>>, ns: Option<&str>) -> Result<Types<'a>, String> {
    let mut types = HashMap::new();
    for node in definitions.into_iter().flat_map(|d| d.children()).filter(|n| is_fmi(*n, ns)) {
        if !node.has_tag_name("SimpleType") {
            continue;
        }
        let Some(name) = node.attribute("name") else {
            return Err(format!("{} has no name attribute (required)", describe(doc, node)));
        };
        let Some(elem) = node.children().find(|n| is_fmi(*n, ns)) else {
            return Err(format!(
                "{} has no type element: one of <Real>, <Integer>, <Boolean>, <String> or <Enumeration> is required",
                describe(doc, node)
            ));
        };
        types.insert(name, (elem.tag_name().name(), elem.attribute("unit")));
    }
    Ok(types)
}

fn variable(
    doc: &Document,
    node: Node,
    ns: Option<&str>,
    types: &Types,
    count: usize,
    warnings: &mut Vec<String>,
) -> Result<Variable, String> {
    let a = Attrs { doc, node };
    let head = Head::read(&a, identity(&a)?, Variability::Continuous)?;
    a.bool("canHandleMultipleSetPerTimeInstant")?;
    const TYPES: [&str; 5] = ["Real", "Integer", "Boolean", "String", "Enumeration"];
    let typed: Vec<Node> = node.children().filter(|n| is_fmi(*n, ns) && TYPES.contains(&n.tag_name().name())).collect();
    let elem = match typed.as_slice() {
        [one] => *one,
        [] => {
            return Err(format!(
                "{} has no type element: one of <Real>, <Integer>, <Boolean>, <String> or <Enumeration> is required",
                describe(doc, node)
            ));
        }
        [_, second, ..] => {
            return Err(format!(
                "{} has more than one type element (<{}> on line {})",
                describe(doc, node),
                second.tag_name().name(),
                doc.text_pos_at(second.range().start).row
            ));
        }
    };
    let t = Attrs { doc, node: elem };
    let kind = elem.tag_name().name();
    let declared = t.text("declaredType");
    let no_such = |d: &str| format!("<{kind} declaredType=\"{d}\"> names no <SimpleType> in <TypeDefinitions>");
    let declared_unit = match declared_type(doc, node, types, declared, no_such)? {
        None => None,
        Some((base, _)) if *base != kind => {
            warnings.push(format!(
                "{}: <{kind} declaredType=\"{}\"> names a SimpleType of type {base}, not {kind}; the type is ignored",
                describe(doc, node),
                declared.unwrap_or_default()
            ));
            None
        }
        Some((_, unit)) => *unit,
    };
    let value = match kind {
        "Real" => {
            let start = t.f64("start")?;
            if let Some(v) = start.filter(|v| !v.is_finite()) {
                return Err(format!("{}: <Real start=\"{v}\"> is not a finite number", describe(doc, node)));
            }
            if let Some(d) = t.u32("derivative")?.filter(|&d| d == 0 || d as usize > count) {
                return Err(format!(
                    "{}: <Real derivative=\"{d}\"> is not the index of a ScalarVariable (1 to {count})",
                    describe(doc, node)
                ));
            }
            Value::Real(start)
        }
        "Integer" => Value::Integer(t.i32("start")?),
        "Boolean" => Value::Boolean(t.bool("start")?),
        "Enumeration" => {
            t.i32("start")?;
            Value::Enumeration
        }
        _ => Value::String,
    };
    Ok(head.variable(&a, value, t.text("unit"), declared_unit))
}

fn check_unique_names(doc: &Document, nodes: &[Node], variables: &[Variable]) -> Result<(), String> {
    let mut seen: HashMap<&str, usize> = HashMap::new();
    for (i, v) in variables.iter().enumerate() {
        if let Some(first) = seen.insert(&v.name, i) {
            return Err(format!(
                "{} has the name of the ScalarVariable on line {}; variable names must be unique",
                describe(doc, nodes[i]),
                line(doc, nodes[first])
            ));
        }
    }
    Ok(())
}

/// Variables of one base type that share a value reference are aliases (FMI 2.0, 2.2.7).
/// The runner sets inputs and parameters by value reference, so an alias set with two
/// settable members would make setting one silently set the other: refused.
fn check_aliases(doc: &Document, nodes: &[Node], variables: &[Variable]) -> Result<(), String> {
    let mut settable: HashMap<(&str, u32), usize> = HashMap::new();
    for (i, v) in variables.iter().enumerate() {
        if !matches!(v.causality, Causality::Input | Causality::Parameter) {
            continue;
        }
        if let Some(first) = settable.insert((v.value.base_type(), v.value_reference), i) {
            let other = &variables[first];
            return Err(format!(
                "{} has valueReference {} of the {} {} '{}' (line {}); aliases may share a value reference, \
                 but at most one of them may be an input or parameter",
                describe(doc, nodes[i]),
                v.value_reference,
                other.value.base_type(),
                other.causality,
                other.name,
                line(doc, nodes[first])
            ));
        }
    }
    Ok(())
}

/// Every `<Unknown index>` and each of its `dependencies` must be a ScalarVariable index.
fn check_model_structure(doc: &Document, structure: Node, ns: Option<&str>, count: usize) -> Result<(), String> {
    let none = format!("is not the index of a ScalarVariable (there are {count})");
    for list in structure.children().filter(|n| is_fmi(*n, ns)) {
        for unknown in list.children().filter(|n| is_fmi(*n, ns) && n.has_tag_name("Unknown")) {
            let at = format!("ModelStructure/{}/Unknown (line {})", list.tag_name().name(), line(doc, unknown));
            check_unknown(&Attrs { doc, node: unknown }, &at, "index", |i| i >= 1 && i <= count as u64, &none)?;
        }
    }
    Ok(())
}
