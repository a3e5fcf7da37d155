//! The parts of `modelDescription.xml` the runner uses: read tolerantly, then checked strictly.
//! What FMI 2.0 and 3.0 describe alike is read here, once; where the versions differ is a
//! [`Dialect`] each ([`v2`], [`v3`]), and both give the same [`ModelDescription`].
//!
//! Tolerant, because vendors' exporters bend the schema in harmless ways: namespaces and
//! `xsi:*` attributes, annotations anywhere the schema allows them, attributes of newer schema
//! revisions; anything outside the FMI 2.0 schema is a warning (see `schema`), and a
//! `modelIdentifier` that is not a C identifier is a warning (the binary is found by file name).
//! Strict, where the runner relies on it and the standard requires it: every variable has a
//! name, a value reference and one type element; names are unique; a value reference is shared
//! only by aliases, of which at most one can be set; ModelStructure indices are in range;
//! start values are finite. Each refusal names the element and its line.

use std::collections::HashMap;
use std::fmt;
use std::str::FromStr;

use roxmltree::{Document, Node};

use super::schema::{self, is_fmi};
use crate::units::{BASE_UNITS, DisplayUnit, Unit, UnitDefinition};

mod v2;
mod v3;

/// A variable's type and start value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(Option<f64>),
    Integer(Option<i32>),
    Boolean(Option<bool>),
    String,
    Enumeration,
    /// An FMI 3.0 type the runner does not exchange (Float32, Int8…UInt64, Binary, Clock) or
    /// an array variable, by its FMI 3.0 name ("Float32", "Float64 array").
    Unsupported(String),
}

impl Value {
    pub fn type_name(&self) -> &str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
            Value::String => "String",
            Value::Enumeration => "Enumeration",
            Value::Unsupported(name) => name,
        }
    }

    pub fn start_text(&self) -> String {
        match self {
            Value::Real(Some(v)) => format!("{v}"),
            Value::Integer(Some(v)) => format!("{v}"),
            Value::Boolean(Some(v)) => format!("{v}"),
            _ => String::new(),
        }
    }

    /// The value-reference namespace: Integer and Enumeration share one (FMI 2.0, 2.2.7).
    fn base_type(&self) -> &str {
        match self {
            Value::Enumeration => "Integer",
            other => other.type_name(),
        }
    }
}

/// Declares an enumeration of schema keywords, parsed from and shown as the XML spelling.
macro_rules! keywords {
    ($(#[$doc:meta])* $name:ident, default $default:ident { $($variant:ident = $text:literal,)* }) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum $name { $($variant,)* }

        impl Default for $name {
            fn default() -> Self { $name::$default }
        }

        impl FromStr for $name {
            type Err = ();
            fn from_str(s: &str) -> Result<Self, ()> {
                match s.trim() { $($text => Ok($name::$variant),)* _ => Err(()) }
            }
        }

        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(match self { $($name::$variant => $text,)* })
            }
        }

        impl $name {
            const ALL: &'static str = concat!($($text, " "),*);
        }
    };
}

keywords!(
    /// FMI 2.0 causality; absent means local.
    Causality, default Local {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
);
keywords!(
    /// FMI 2.0 variability; absent means continuous.
    Variability, default Continuous {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
);
keywords!(
    /// FMI 2.0 initial; absent means the default of the causality/variability table.
    Initial, default Exact {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
);

#[derive(Clone, Debug)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub value: Value,
    pub unit: Option<String>,
    pub description: Option<String>,
}

/// The co-simulation capability flags (absent attributes are false, per the standard).
#[derive(Clone, Debug, Default)]
pub struct Capabilities {
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

/// A validated FMI 2.0 or 3.0 co-simulation model description.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    pub description: Option<String>,
    pub author: Option<String>,
    pub version: Option<String>,
    pub generation_tool: Option<String>,
    pub generation_date_and_time: Option<String>,
    pub model_identifier: String,
    pub has_model_exchange: bool,
    pub capabilities: Capabilities,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<Variable>,
    /// `<UnitDefinitions>`: the FMU's own units, which take precedence over the runner's table
    /// (see [`crate::units`]).
    pub unit_definitions: Vec<UnitDefinition>,
    /// FMI 3.0: (input, its slope) value references, from the Float64 inputs declared with
    /// `derivative="<input>"`: how the first-order hold reaches a 3.0 FMU. Empty for 2.0.
    pub input_derivatives: Vec<(u32, u32)>,
    /// What was tolerated: parts outside the schema, a modelIdentifier that is not a C identifier.
    pub warnings: Vec<String>,
}

const INVALID: &str = "modelDescription.xml is not a valid FMI model description";

/// An element as messages name it: `<ScalarVariable name="x"> (line 12)`.
fn describe(doc: &Document, node: Node) -> String {
    let line = doc.text_pos_at(node.range().start).row;
    match node.attribute("name") {
        Some(name) => format!("<{} name=\"{name}\"> (line {line})", node.tag_name().name()),
        None => format!("<{}> (line {line})", node.tag_name().name()),
    }
}

/// Typed attribute access whose errors name the element, the attribute and the text.
struct Attrs<'a, 'input> {
    doc: &'a Document<'input>,
    node: Node<'a, 'input>,
}

impl<'a, 'input> Attrs<'a, 'input> {
    fn text(&self, name: &str) -> Option<&'a str> {
        self.node.attribute(name)
    }

    fn required(&self, name: &str) -> Result<&'a str, String> {
        self.text(name).ok_or_else(|| format!("{} has no {name} attribute (required)", describe(self.doc, self.node)))
    }

    fn parse<T>(&self, name: &str, kind: &str, parse: impl Fn(&str) -> Option<T>) -> Result<Option<T>, String> {
        match self.text(name) {
            None => Ok(None),
            Some(text) => parse(text.trim())
                .map(Some)
                .ok_or_else(|| format!("{}: {name}=\"{text}\" is not {kind}", describe(self.doc, self.node))),
        }
    }

    fn bool(&self, name: &str) -> Result<Option<bool>, String> {
        self.parse(name, "a boolean (true, false, 1 or 0)", |t| match t {
            "true" | "1" => Some(true),
            "false" | "0" => Some(false),
            _ => None,
        })
    }

    fn flag(&self, name: &str) -> Result<bool, String> {
        Ok(self.bool(name)?.unwrap_or(false))
    }

    fn f64(&self, name: &str) -> Result<Option<f64>, String> {
        self.parse(name, "a number", |t| t.parse().ok())
    }

    fn i32(&self, name: &str) -> Result<Option<i32>, String> {
        self.parse(name, "a 32-bit integer", |t| t.parse().ok())
    }

    fn u32(&self, name: &str) -> Result<Option<u32>, String> {
        self.parse(name, "an unsigned 32-bit integer", |t| t.parse().ok())
    }

    fn keyword<T: FromStr>(&self, name: &str, all: &str) -> Result<Option<T>, String> {
        self.parse(name, &format!("one of: {}", all.trim_end().replace(' ', ", ")), |t| t.parse().ok())
    }
}

impl ModelDescription {
    /// [`ModelDescription::parse`] of the file's bytes. FMI requires UTF-8, but some exporters
    /// write ISO-8859-1 and say so in the XML declaration, which XML parsers such as fmpy's
    /// honour: such a file is decoded, with a warning.
    pub fn parse_bytes(bytes: &[u8]) -> Result<ModelDescription, String> {
        match std::str::from_utf8(bytes) {
            Ok(xml) => ModelDescription::parse(xml),
            Err(e) => {
                let head = String::from_utf8_lossy(&bytes[..bytes.len().min(256)]).to_lowercase();
                let declaration = head.split("?>").next().unwrap_or("");
                let latin1 = ["iso-8859-1", "iso8859-1", "latin1", "latin-1"].iter().any(|e| {
                    declaration.contains(&format!("encoding=\"{e}\""))
                        || declaration.contains(&format!("encoding='{e}'"))
                });
                if !latin1 {
                    return Err(format!(
                        "modelDescription.xml is not UTF-8, as FMI requires, and declares no ISO-8859-1 encoding: {e}"
                    ));
                }
                let text: String = bytes.iter().map(|&b| char::from(b)).collect();
                let mut md = ModelDescription::parse(&text)?;
                md.warnings.insert(
                    0,
                    "modelDescription.xml is ISO-8859-1, not UTF-8 as FMI requires; decoded as declared".into(),
                );
                Ok(md)
            }
        }
    }

    /// Parses and checks (see the module comment); warnings are in [`ModelDescription::warnings`].
    pub fn parse(xml: &str) -> Result<ModelDescription, String> {
        let xml = xml.strip_prefix('\u{feff}').unwrap_or(xml);
        let doc = Document::parse(xml).map_err(|e| format!("{INVALID}: not well-formed XML: {e}"))?;
        let root = doc.root_element();
        if root.tag_name().name() != schema::ROOT.name {
            return Err(format!(
                "{INVALID}: the root element is <{}>, not <fmiModelDescription>",
                root.tag_name().name()
            ));
        }
        let fmi_version = Attrs { doc: &doc, node: root }.required("fmiVersion")?.trim().to_owned();
        if fmi_version.starts_with("3.") {
            return parse_as::<v3::Fmi3>(&doc, fmi_version);
        }
        if fmi_version != "2.0" {
            return Err(format!("fmiVersion is \"{fmi_version}\"; the runner imports FMI 2.0 and 3.0"));
        }
        parse_as::<v2::Fmi2>(&doc, fmi_version)
    }

    /// Whether the FMU is FMI 3.0 (its functions are `fmi3*`), read from the archive's description.
    pub fn is_fmi3(&self) -> bool {
        self.fmi_version.starts_with("3.")
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The FMU's definition of unit `name`, if it has one.
    pub fn unit_definition(&self, name: &str) -> Option<&UnitDefinition> {
        self.unit_definitions.iter().find(|u| u.name == name)
    }

    pub fn with_causality(&self, causality: Causality) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(move |v| v.causality == causality)
    }
}

/// The binary is `binaries/linux64/<modelIdentifier>.so`: it must be a plain file name. The
/// standard also asks for a C identifier, but FMUs whose identifier has a hyphen or a dot
/// load fine (their functions are unprefixed), so that is only a warning.
fn check_model_identifier(id: &str, warnings: &mut Vec<String>) -> Result<(), String> {
    if id.is_empty() || id.contains(['/', '\\', '\0']) || id.starts_with('.') {
        return Err(format!("CoSimulation modelIdentifier \"{id}\" cannot name a binary file"));
    }
    let c_identifier =
        id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') && !id.starts_with(|c: char| c.is_ascii_digit());
    if !c_identifier {
        warnings.push(format!(
            "CoSimulation modelIdentifier \"{id}\" is not a C identifier, as the standard requires; \
             accepted, since the binary is found by its file name"
        ));
    }
    Ok(())
}

/// `<UnitDefinitions>`: each `<Unit name>` with its optional `<BaseUnit>` (integer exponents of
/// kg, m, s, A, K, mol, cd, rad; `factor`, default 1, nonzero; `offset`, default 0) and its
/// `<DisplayUnit>`s. A malformed one is refused naming the element and line, since a wrong unit
/// would convert drive files wrongly.
fn unit_definitions(
    doc: &Document,
    definitions: Option<Node>,
    ns: Option<&str>,
) -> Result<Vec<UnitDefinition>, String> {
    let mut units: Vec<UnitDefinition> = Vec::new();
    for node in definitions.into_iter().flat_map(|d| d.children()).filter(|n| is_fmi(*n, ns) && n.has_tag_name("Unit"))
    {
        let a = Attrs { doc, node };
        let name = a.required("name")?.to_owned();
        if units.iter().any(|u| u.name == name) {
            return Err(format!("{}: the unit is defined twice in <UnitDefinitions>", describe(doc, node)));
        }
        let finite = |attrs: &Attrs, key: &str, default: f64| -> Result<f64, String> {
            let v = attrs.f64(key)?.unwrap_or(default);
            if v.is_finite() && (key != "factor" || v != 0.0) {
                Ok(v)
            } else {
                Err(format!(
                    "{}: {key}=\"{v}\" must be a finite{} number",
                    describe(doc, attrs.node),
                    if key == "factor" { ", nonzero" } else { "" }
                ))
            }
        };
        let mut base = None;
        let mut display_units = Vec::new();
        for child in node.children().filter(|n| is_fmi(*n, ns)) {
            let c = Attrs { doc, node: child };
            if child.has_tag_name("BaseUnit") {
                let mut exponents = [0i32; 8];
                for (e, key) in exponents.iter_mut().zip(BASE_UNITS) {
                    *e = c.i32(key)?.unwrap_or(0);
                }
                base = Some(Unit::new(exponents, finite(&c, "factor", 1.0)?, finite(&c, "offset", 0.0)?));
            } else if child.has_tag_name("DisplayUnit") {
                display_units.push(DisplayUnit {
                    name: c.required("name")?.to_owned(),
                    factor: finite(&c, "factor", 1.0)?,
                    offset: finite(&c, "offset", 0.0)?,
                });
            }
        }
        units.push(UnitDefinition { name, base, display_units });
    }
    Ok(units)
}

/// Where the FMI 2.0 and 3.0 schemas differ in what both versions describe alike.
trait Dialect {
    /// "FMI 2.0", for messages.
    const NAME: &'static str;
    /// The root attribute that holds the GUID (2.0) or instantiation token (3.0).
    const TOKEN: &'static str;
    /// The interfaces besides co-simulation, each with what an FMU that has only it is.
    const OTHER_INTERFACES: &'static [(&'static str, &'static str)];
    /// The co-simulation capabilities whose attributes are spelled differently, or that one
    /// version does not declare.
    const CAPABILITIES: CapabilityAttributes;
    /// What is outside the version's schema, as warnings.
    fn schema_warnings(doc: &Document) -> Vec<String>;
    /// Types, units, variables and model structure, in the version's terms, checked.
    fn model(doc: &Document, sections: Sections, warnings: &mut Vec<String>) -> Result<Model, String>;
}

/// A capability flag: read from an attribute, or fixed where the version has no attribute for it.
enum Flag {
    Attribute(&'static str),
    Fixed(bool),
}

struct CapabilityAttributes {
    can_interpolate_inputs: Flag,
    can_run_asynchronously: Flag,
    can_not_use_memory_management_functions: Flag,
    can_get_and_set_fmu_state: &'static str,
    can_serialize_fmu_state: &'static str,
    provides_directional_derivative: &'static str,
}

/// The version-specific part of a description.
struct Model {
    variables: Vec<Variable>,
    unit_definitions: Vec<UnitDefinition>,
    input_derivatives: Vec<(u32, u32)>,
    /// FMI 3.0: whether every continuous input has a slope input, in place of the attribute.
    can_interpolate_inputs: Option<bool>,
}

/// The parts both versions have: the interface, the capabilities, the default experiment and
/// the root's attributes; the rest is `D::model`.
fn parse_as<D: Dialect>(doc: &Document, fmi_version: String) -> Result<ModelDescription, String> {
    let root = doc.root_element();
    let a = Attrs { doc, node: root };
    let sections = Sections { root, ns: root.tag_name().namespace() };
    let Some(cs) = sections.get("CoSimulation") else {
        let kind = D::OTHER_INTERFACES
            .iter()
            .find(|(element, _)| sections.get(element).is_some())
            .map_or("declares no interface", |(_, only)| only);
        return Err(format!("the FMU {kind}; the runner needs {} Co-Simulation (no <CoSimulation> element)", D::NAME));
    };
    let mut warnings = D::schema_warnings(doc);
    let c = Attrs { doc, node: cs };
    let model_identifier = c.required("modelIdentifier")?.trim().to_owned();
    check_model_identifier(&model_identifier, &mut warnings)?;
    let mut capabilities = capabilities(&c, &D::CAPABILITIES)?;
    let default_experiment =
        sections.get("DefaultExperiment").map(|node| default_experiment(&Attrs { doc, node })).transpose()?;
    let model = D::model(doc, sections, &mut warnings)?;
    if let Some(interpolates) = model.can_interpolate_inputs {
        capabilities.can_interpolate_inputs = interpolates;
    }
    Ok(ModelDescription {
        fmi_version,
        model_name: a.required("modelName")?.to_owned(),
        guid: a.required(D::TOKEN)?.to_owned(),
        description: a.text("description").map(str::to_owned),
        author: a.text("author").map(str::to_owned),
        version: a.text("version").map(str::to_owned),
        generation_tool: a.text("generationTool").map(str::to_owned),
        generation_date_and_time: a.text("generationDateAndTime").map(str::to_owned),
        model_identifier,
        has_model_exchange: sections.get("ModelExchange").is_some(),
        capabilities,
        default_experiment,
        variables: model.variables,
        unit_definitions: model.unit_definitions,
        input_derivatives: model.input_derivatives,
        warnings,
    })
}

/// The `<CoSimulation>` flags; absent ones are false, per the standard.
fn capabilities(c: &Attrs, names: &CapabilityAttributes) -> Result<Capabilities, String> {
    let flag = |flag: &Flag| match flag {
        Flag::Attribute(name) => c.flag(name),
        Flag::Fixed(value) => Ok(*value),
    };
    Ok(Capabilities {
        needs_execution_tool: c.flag("needsExecutionTool")?,
        can_handle_variable_communication_step_size: c.flag("canHandleVariableCommunicationStepSize")?,
        can_interpolate_inputs: flag(&names.can_interpolate_inputs)?,
        max_output_derivative_order: c.u32("maxOutputDerivativeOrder")?.unwrap_or(0),
        can_run_asynchronously: flag(&names.can_run_asynchronously)?,
        can_be_instantiated_only_once_per_process: c.flag("canBeInstantiatedOnlyOncePerProcess")?,
        can_not_use_memory_management_functions: flag(&names.can_not_use_memory_management_functions)?,
        can_get_and_set_fmu_state: c.flag(names.can_get_and_set_fmu_state)?,
        can_serialize_fmu_state: c.flag(names.can_serialize_fmu_state)?,
        provides_directional_derivative: c.flag(names.provides_directional_derivative)?,
    })
}

fn default_experiment(d: &Attrs) -> Result<DefaultExperiment, String> {
    Ok(DefaultExperiment {
        start_time: d.f64("startTime")?,
        stop_time: d.f64("stopTime")?,
        tolerance: d.f64("tolerance")?,
        step_size: d.f64("stepSize")?,
    })
}

/// The root's elements in the description's namespace, found by name.
#[derive(Clone, Copy)]
struct Sections<'a, 'input> {
    root: Node<'a, 'input>,
    ns: Option<&'a str>,
}

impl<'a, 'input> Sections<'a, 'input> {
    fn get(&self, name: &str) -> Option<Node<'a, 'input>> {
        self.root.children().find(|c| is_fmi(*c, self.ns) && c.tag_name().name() == name)
    }

    /// The variable elements in `<ModelVariables>`, which both versions require.
    fn variables(&self, is_variable: impl Fn(&str) -> bool) -> Result<Vec<Node<'a, 'input>>, String> {
        let Some(model_variables) = self.get("ModelVariables") else {
            return Err(format!("{INVALID}: <fmiModelDescription> has no <ModelVariables> element (required)"));
        };
        Ok(model_variables.children().filter(|n| is_fmi(*n, self.ns) && is_variable(n.tag_name().name())).collect())
    }
}

/// `<TypeDefinitions>` by name: the type as variable elements name it, and its unit.
type Types<'a> = HashMap<&'a str, (&'a str, Option<&'a str>)>;

/// The type that `declared` (a variable's declaredType) names, if given; a name that is no type
/// is refused, naming the variable and saying `no_such`.
fn declared_type<'t>(
    doc: &Document,
    variable: Node,
    types: &'t Types,
    declared: Option<&str>,
    no_such: impl Fn(&str) -> String,
) -> Result<Option<&'t (&'t str, Option<&'t str>)>, String> {
    let Some(name) = declared else { return Ok(None) };
    types.get(name).map(Some).ok_or_else(|| format!("{}: {}", describe(doc, variable), no_such(name)))
}

/// What every variable element has, in both versions, before its type.
struct Head<'a> {
    name: &'a str,
    value_reference: u32,
    causality: Causality,
    variability: Variability,
    initial: Option<Initial>,
}

/// The variable's name and value reference, both required.
fn identity<'a>(a: &Attrs<'a, '_>) -> Result<(&'a str, u32), String> {
    let name = a.required("name")?;
    let Some(value_reference) = a.u32("valueReference")? else {
        return Err(format!("{} has no valueReference attribute (required)", describe(a.doc, a.node)));
    };
    Ok((name, value_reference))
}

impl<'a> Head<'a> {
    /// Reads causality, variability (absent: `default_variability`) and initial.
    fn read(
        a: &Attrs<'a, '_>,
        (name, value_reference): (&'a str, u32),
        default_variability: Variability,
    ) -> Result<Head<'a>, String> {
        Ok(Head {
            name,
            value_reference,
            causality: a.keyword("causality", Causality::ALL)?.unwrap_or_default(),
            variability: a.keyword("variability", Variability::ALL)?.unwrap_or(default_variability),
            initial: a.keyword("initial", Initial::ALL)?,
        })
    }

    /// The variable, with `unit` (or the declared type's) if it is Real.
    fn variable(self, a: &Attrs, value: Value, unit: Option<&str>, declared_unit: Option<&str>) -> Variable {
        let unit = match value {
            Value::Real(_) => unit.or(declared_unit).map(str::to_owned),
            _ => None,
        };
        Variable {
            name: self.name.to_owned(),
            value_reference: self.value_reference,
            causality: self.causality,
            variability: self.variability,
            initial: self.initial,
            value,
            unit,
            description: a.text("description").map(str::to_owned),
        }
    }
}

/// One ModelStructure entry: `key` (an index in 2.0, a value reference in 3.0) and each of its
/// `dependencies` must name a variable (`known`); `at` names the entry, `none` says what a
/// number that names none is.
fn check_unknown(a: &Attrs, at: &str, key: &str, known: impl Fn(u64) -> bool, none: &str) -> Result<(), String> {
    let id = a.u32(key)?.ok_or_else(|| format!("{at} has no {key} attribute (required)"))?;
    if !known(u64::from(id)) {
        return Err(format!("{at}: {key}=\"{id}\" {none}"));
    }
    for dep in a.text("dependencies").unwrap_or("").split_whitespace() {
        if !dep.parse::<u64>().is_ok_and(&known) {
            return Err(format!("{at}: dependencies entry \"{dep}\" {none}"));
        }
    }
    Ok(())
}

fn line(doc: &Document, node: Node) -> u32 {
    doc.text_pos_at(node.range().start).row
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{abc}" generationTool="hand">
  <CoSimulation modelIdentifier="m_1" canInterpolateInputs="true"/>
  <TypeDefinitions><SimpleType name="Len"><Real unit="mm"/></SimpleType></TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="fixed"><Real start="0.4" unit="1/m2"/></ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input"><Real start="0" declaredType="Len"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="3" causality="parameter" variability="fixed"><Integer start="8"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>"#;

    #[test]
    fn parses_capabilities_units_and_starts() {
        let md = ModelDescription::parse(XML).unwrap();
        assert_eq!(md.model_identifier, "m_1");
        assert!(md.capabilities.can_interpolate_inputs);
        assert!(!md.capabilities.can_get_and_set_fmu_state);
        assert_eq!(md.default_experiment.as_ref().unwrap().step_size, Some(0.01));
        let k = md.variable("k").unwrap();
        assert_eq!((k.unit.as_deref(), &k.value), (Some("1/m2"), &Value::Real(Some(0.4))));
        assert_eq!((k.causality, k.variability), (Causality::Parameter, Variability::Fixed));
        assert_eq!(md.variable("u").unwrap().unit.as_deref(), Some("mm"));
        assert_eq!(md.variable("u").unwrap().variability, Variability::Continuous);
        assert_eq!(md.variable("n").unwrap().value, Value::Integer(Some(8)));
        assert!(md.warnings.is_empty(), "{:?}", md.warnings);
    }

    #[test]
    fn rejects_other_versions_and_model_exchange_only() {
        let v1 = XML.replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
        assert!(
            ModelDescription::parse(&v1)
                .unwrap_err()
                .contains("fmiVersion is \"1.0\"; the runner imports FMI 2.0 and 3.0")
        );
        let me = XML.replace(
            "<CoSimulation modelIdentifier=\"m_1\" canInterpolateInputs=\"true\"/>",
            "<ModelExchange modelIdentifier=\"m_1\"/>",
        );
        assert!(ModelDescription::parse(&me).unwrap_err().contains("Model Exchange only"));
    }

    #[test]
    fn unknown_attributes_and_elements_are_counted_warnings() {
        let xml = XML
            .replace("valueReference=\"1\"", "valueReference=\"1\" vendorFlag=\"x\"")
            .replace("valueReference=\"2\"", "valueReference=\"2\" vendorFlag=\"y\"")
            .replace("<ModelStructure/>", "<ModelStructure/><Extras/>");
        let md = ModelDescription::parse(&xml).unwrap();
        assert_eq!(
            md.warnings,
            [
                "attribute 'vendorFlag' on <ModelVariables/ScalarVariable> (2 times, first on line 7) is not part of the FMI 2.0 schema; ignored",
                "element <Extras> (line 11) is not part of the FMI 2.0 schema; ignored",
            ]
        );
    }

    #[test]
    fn iso_8859_1_is_decoded_when_declared() {
        let latin1 = |xml: &str| -> Vec<u8> { xml.chars().map(|c| c as u32 as u8).collect() };
        let xml = XML.replace("UTF-8", "ISO-8859-1").replace("generationTool=\"hand\"", "generationTool=\"h\u{e9}\"");
        let md = ModelDescription::parse_bytes(&latin1(&xml)).unwrap();
        assert_eq!(md.generation_tool.as_deref(), Some("h\u{e9}"));
        assert!(md.warnings[0].contains("ISO-8859-1"), "{:?}", md.warnings);
        let undeclared = latin1(&XML.replace("generationTool=\"hand\"", "generationTool=\"h\u{e9}\""));
        assert!(ModelDescription::parse_bytes(&undeclared).unwrap_err().contains("not UTF-8"));
    }

    #[test]
    fn keywords_name_the_allowed_values() {
        let err = ModelDescription::parse(&XML.replace("causality=\"input\"", "causality=\"inpt\"")).unwrap_err();
        assert!(
            err.contains("<ScalarVariable name=\"u\"> (line 8): causality=\"inpt\" is not one of: parameter, calculatedParameter, input, output, local, independent"),
            "{err}"
        );
    }

    #[test]
    fn unit_definitions_as_in_the_standard() {
        // FMI 2.0, section 2.2.2
        let xml = XML.replace(
            "<TypeDefinitions>",
            r#"<UnitDefinitions>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="bar"><BaseUnit kg="1" m="-1" s="-2" factor="100000"/></Unit>
    <Unit name="degC"><BaseUnit K="1" offset="273.15"/><DisplayUnit name="degF" factor="1.8" offset="32"/></Unit>
    <Unit name="m"/>
  </UnitDefinitions>
  <TypeDefinitions>"#,
        );
        let md = ModelDescription::parse(&xml).unwrap();
        assert!(md.warnings.is_empty(), "{:?}", md.warnings);
        let bar = md.unit_definition("bar").unwrap().base.unwrap();
        assert_eq!((bar.exponents, bar.factor, bar.offset), ([1, -1, -2, 0, 0, 0, 0, 0], 1e5, 0.0));
        let deg_c = md.unit_definition("degC").unwrap();
        assert_eq!(deg_c.base.unwrap().offset, 273.15);
        assert_eq!(deg_c.display_units[0].name, "degF");
        assert_eq!((deg_c.display_units[0].factor, deg_c.display_units[0].offset), (1.8, 32.0));
        assert_eq!(md.unit_definition("m").unwrap().base, None);
        let units = crate::units::Units::with_definitions(&md.unit_definitions);
        let c = crate::units::Conversion::between(&units.parse("degF").unwrap(), &units.parse("K").unwrap()).unwrap();
        assert!((c.apply(212.0) - 373.15).abs() < 1e-9);
        // malformed: a fractional exponent, a zero factor
        let bad = xml.replace(r#"kg="1" m="-1""#, r#"kg="1.5" m="-1""#);
        assert!(ModelDescription::parse(&bad).unwrap_err().contains("kg=\"1.5\" is not a 32-bit integer"));
        let bad = xml.replace(r#"factor="100000""#, r#"factor="0""#);
        assert!(ModelDescription::parse(&bad).unwrap_err().contains("factor=\"0\" must be a finite, nonzero number"));
    }
}
