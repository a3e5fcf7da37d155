//! The elements and attributes of the FMI 2.0 model-description schema (fmi2*.xsd), so that
//! anything else in a vendor's file is reported as a warning instead of refusing the file.
//!
//! Attributes in a namespace (`xsi:noNamespaceSchemaLocation`, a vendor's `abc:flag`) and
//! elements in a foreign namespace are extensions the schema allows and pass silently; so does
//! anything inside a `<Tool>` annotation, whose content the schema leaves open.

use std::collections::BTreeMap;

/// One element: its attributes and child elements; `open` content is not checked.
pub struct Element {
    pub name: &'static str,
    attributes: &'static [&'static str],
    children: &'static [&'static Element],
    open: bool,
}

const fn element(
    name: &'static str,
    attributes: &'static [&'static str],
    children: &'static [&'static Element],
) -> Element {
    Element { name, attributes, children, open: false }
}

const TOOL: Element = Element { name: "Tool", attributes: &["name"], children: &[], open: true };
const ANNOTATIONS: Element = element("Annotations", &[], &[&TOOL]);
const VENDOR_ANNOTATIONS: Element = element("VendorAnnotations", &[], &[&TOOL]);
const FILE: Element = element("File", &["name"], &[]);
const SOURCE_FILES: Element = element("SourceFiles", &[], &[&FILE]);
const COMMON_CAPABILITIES: [&str; 6] = [
    "modelIdentifier",
    "needsExecutionTool",
    "canBeInstantiatedOnlyOncePerProcess",
    "canNotUseMemoryManagementFunctions",
    "canGetAndSetFMUstate",
    "canSerializeFMUstate",
];
const MODEL_EXCHANGE: Element = element(
    "ModelExchange",
    &[
        COMMON_CAPABILITIES[0],
        COMMON_CAPABILITIES[1],
        COMMON_CAPABILITIES[2],
        COMMON_CAPABILITIES[3],
        COMMON_CAPABILITIES[4],
        COMMON_CAPABILITIES[5],
        "completedIntegratorStepNotNeeded",
        "providesDirectionalDerivative",
    ],
    &[&SOURCE_FILES],
);
const CO_SIMULATION: Element = element(
    "CoSimulation",
    &[
        COMMON_CAPABILITIES[0],
        COMMON_CAPABILITIES[1],
        COMMON_CAPABILITIES[2],
        COMMON_CAPABILITIES[3],
        COMMON_CAPABILITIES[4],
        COMMON_CAPABILITIES[5],
        "canHandleVariableCommunicationStepSize",
        "canInterpolateInputs",
        "maxOutputDerivativeOrder",
        "canRunAsynchronuously",
        "providesDirectionalDerivative",
    ],
    &[&SOURCE_FILES],
);
const BASE_UNIT: Element =
    element("BaseUnit", &["kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset"], &[]);
const DISPLAY_UNIT: Element = element("DisplayUnit", &["name", "factor", "offset"], &[]);
const UNIT: Element = element("Unit", &["name"], &[&BASE_UNIT, &DISPLAY_UNIT]);
const UNIT_DEFINITIONS: Element = element("UnitDefinitions", &[], &[&UNIT]);
const REAL_ATTRIBUTES: [&str; 8] =
    ["quantity", "unit", "displayUnit", "relativeQuantity", "min", "max", "nominal", "unbounded"];
const TYPE_REAL: Element = element("Real", &REAL_ATTRIBUTES, &[]);
const TYPE_INTEGER: Element = element("Integer", &["quantity", "min", "max"], &[]);
const TYPE_BOOLEAN: Element = element("Boolean", &[], &[]);
const TYPE_STRING: Element = element("String", &[], &[]);
const ITEM: Element = element("Item", &["name", "value", "description"], &[]);
const TYPE_ENUMERATION: Element = element("Enumeration", &["quantity"], &[&ITEM]);
const SIMPLE_TYPE: Element = element(
    "SimpleType",
    &["name", "description"],
    &[&TYPE_REAL, &TYPE_INTEGER, &TYPE_BOOLEAN, &TYPE_STRING, &TYPE_ENUMERATION],
);
const TYPE_DEFINITIONS: Element = element("TypeDefinitions", &[], &[&SIMPLE_TYPE]);
const CATEGORY: Element = element("Category", &["name", "description"], &[]);
const LOG_CATEGORIES: Element = element("LogCategories", &[], &[&CATEGORY]);
const DEFAULT_EXPERIMENT: Element =
    element("DefaultExperiment", &["startTime", "stopTime", "tolerance", "stepSize"], &[]);
const VAR_REAL: Element = element(
    "Real",
    &[
        "declaredType",
        REAL_ATTRIBUTES[0],
        REAL_ATTRIBUTES[1],
        REAL_ATTRIBUTES[2],
        REAL_ATTRIBUTES[3],
        REAL_ATTRIBUTES[4],
        REAL_ATTRIBUTES[5],
        REAL_ATTRIBUTES[6],
        REAL_ATTRIBUTES[7],
        "start",
        "derivative",
        "reinit",
    ],
    &[],
);
const VAR_INTEGER: Element = element("Integer", &["declaredType", "quantity", "min", "max", "start"], &[]);
const VAR_BOOLEAN: Element = element("Boolean", &["declaredType", "start"], &[]);
const VAR_STRING: Element = element("String", &["declaredType", "start"], &[]);
const VAR_ENUMERATION: Element = element("Enumeration", &["declaredType", "quantity", "min", "max", "start"], &[]);
const SCALAR_VARIABLE: Element = element(
    "ScalarVariable",
    &[
        "name",
        "valueReference",
        "description",
        "causality",
        "variability",
        "initial",
        "canHandleMultipleSetPerTimeInstant",
    ],
    &[&VAR_REAL, &VAR_INTEGER, &VAR_BOOLEAN, &VAR_STRING, &VAR_ENUMERATION, &ANNOTATIONS],
);
const MODEL_VARIABLES: Element = element("ModelVariables", &[], &[&SCALAR_VARIABLE]);
const UNKNOWN: Element = element("Unknown", &["index", "dependencies", "dependenciesKind"], &[]);
const OUTPUTS: Element = element("Outputs", &[], &[&UNKNOWN]);
const DERIVATIVES: Element = element("Derivatives", &[], &[&UNKNOWN]);
const INITIAL_UNKNOWNS: Element = element("InitialUnknowns", &[], &[&UNKNOWN]);
const MODEL_STRUCTURE: Element = element("ModelStructure", &[], &[&OUTPUTS, &DERIVATIVES, &INITIAL_UNKNOWNS]);

/// The root element, `<fmiModelDescription>`.
pub const ROOT: Element = element(
    "fmiModelDescription",
    &[
        "fmiVersion",
        "modelName",
        "guid",
        "description",
        "author",
        "version",
        "copyright",
        "license",
        "generationTool",
        "generationDateAndTime",
        "variableNamingConvention",
        "numberOfEventIndicators",
    ],
    &[
        &MODEL_EXCHANGE,
        &CO_SIMULATION,
        &UNIT_DEFINITIONS,
        &TYPE_DEFINITIONS,
        &LOG_CATEGORIES,
        &DEFAULT_EXPERIMENT,
        &VENDOR_ANNOTATIONS,
        &MODEL_VARIABLES,
        &MODEL_STRUCTURE,
    ],
);

/// Whether `node` is an element of the model description's own namespace (none, normally).
pub fn is_fmi(node: roxmltree::Node, namespace: Option<&str>) -> bool {
    node.is_element() && node.tag_name().namespace() == namespace
}

/// Walks `root` against the schema and returns one warning per kind of unknown attribute or
/// element, with how often it occurs and the first line, e.g. 10 000 variables with a vendor
/// attribute give one line, not 10 000.
pub fn unknown_parts(doc: &roxmltree::Document) -> Vec<String> {
    let root = doc.root_element();
    let namespace = root.tag_name().namespace();
    let mut found: BTreeMap<String, (usize, u32)> = BTreeMap::new();
    walk(doc, root, &ROOT, ROOT.name, namespace, &mut found);
    let mut by_line: Vec<(u32, String)> = found
        .into_iter()
        .map(|(what, (count, line))| {
            let times =
                if count > 1 { format!(" ({count} times, first on line {line})") } else { format!(" (line {line})") };
            (line, format!("{what}{times} is not part of the FMI 2.0 schema; ignored"))
        })
        .collect();
    by_line.sort();
    by_line.into_iter().map(|(_, w)| w).collect()
}

fn walk(
    doc: &roxmltree::Document,
    node: roxmltree::Node,
    schema: &Element,
    path: &str,
    namespace: Option<&str>,
    found: &mut BTreeMap<String, (usize, u32)>,
) {
    if schema.open {
        return;
    }
    let line_of = |n: roxmltree::Node| doc.text_pos_at(n.range().start).row;
    for a in node.attributes() {
        if a.namespace().is_none() && !schema.attributes.contains(&a.name()) {
            note(found, format!("attribute '{}' on <{path}>", a.name()), line_of(node));
        }
    }
    for child in node.children().filter(|c| c.is_element() && c.tag_name().namespace() == namespace) {
        let name = child.tag_name().name();
        let child_path = if path == ROOT.name { name.to_owned() } else { format!("{path}/{name}") };
        match schema.children.iter().find(|c| c.name == name) {
            Some(sub) => walk(doc, child, sub, &child_path, namespace, found),
            None => note(found, format!("element <{child_path}>"), line_of(child)),
        }
    }
}

fn note(found: &mut BTreeMap<String, (usize, u32)>, what: String, line: u32) {
    found.entry(what).or_insert((0, line)).0 += 1;
}
