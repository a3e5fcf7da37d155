//! The parts of `modelDescription.xml` the runner uses, checked for FMI 2.0 co-simulation.
//!
//! The schema is the `fmi` crate's (`Fmi2ModelDescription`). fmi-schema 0.8 drops the `unit`
//! attribute of a variable's `<Real>` element, so units are read in a second, tolerant pass
//! with roxmltree.

use std::collections::HashMap;
use std::str::FromStr;

use fmi::schema::fmi2::{self, Fmi2ModelDescription, ScalarVariableElement, SimpleTypeElement};
use fmi::schema::minimal::MinModelDescription;

pub use fmi::schema::fmi2::{Causality, Initial, Variability};

/// A variable's type and start value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(Option<f64>),
    Integer(Option<i32>),
    Boolean(Option<bool>),
    String,
    Enumeration,
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
            Value::String => "String",
            Value::Enumeration => "Enumeration",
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
}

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

/// A validated FMI 2.0 co-simulation model description.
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
}

impl ModelDescription {
    /// Parses and checks: fmiVersion 2.0, a CoSimulation element, a usable model identifier.
    pub fn parse(xml: &str) -> Result<ModelDescription, String> {
        let min: MinModelDescription = fmi::schema::deserialize(xml)
            .map_err(|e| format!("modelDescription.xml is not a valid FMI model description: {e}"))?;
        if min.fmi_version.trim() != "2.0" {
            return Err(format!("fmiVersion is \"{}\"; the runner imports FMI 2.0 only", min.fmi_version));
        }
        let md = Fmi2ModelDescription::from_str(xml)
            .map_err(|e| format!("modelDescription.xml does not follow the FMI 2.0 schema: {e}"))?;
        let Some(cs) = &md.co_simulation else {
            let kind = if md.model_exchange.is_some() { "is Model Exchange only" } else { "declares no interface" };
            return Err(format!("the FMU {kind}; the runner needs FMI 2.0 Co-Simulation (no <CoSimulation> element)"));
        };
        let id = &cs.model_identifier;
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(format!("CoSimulation modelIdentifier \"{id}\" is not a C identifier"));
        }
        let units = units(xml)?;
        let type_units: HashMap<&str, &str> = md
            .type_definitions
            .iter()
            .flat_map(|t| t.types.iter())
            .filter_map(|t| match &t.elem {
                SimpleTypeElement::Real(r) => r.unit.as_deref().map(|u| (t.name.as_str(), u)),
                _ => None,
            })
            .collect();
        let variables = md
            .model_variables
            .variables
            .iter()
            .enumerate()
            .map(|(i, sv)| variable(sv, units.get(i).cloned().flatten(), &type_units))
            .collect();
        let capabilities = Capabilities {
            needs_execution_tool: cs.needs_execution_tool.unwrap_or(false),
            can_handle_variable_communication_step_size: cs
                .can_handle_variable_communication_step_size
                .unwrap_or(false),
            can_interpolate_inputs: cs.can_interpolate_inputs.unwrap_or(false),
            max_output_derivative_order: cs.max_output_derivative_order.unwrap_or(0),
            can_run_asynchronously: cs.can_run_asynchronuously.unwrap_or(false),
            can_be_instantiated_only_once_per_process: cs.can_be_instantiated_only_once_per_process.unwrap_or(false),
            can_not_use_memory_management_functions: cs.can_not_use_memory_management_functions.unwrap_or(false),
            can_get_and_set_fmu_state: cs.can_get_and_set_fmu_state.unwrap_or(false),
            can_serialize_fmu_state: cs.can_serialize_fmu_state.unwrap_or(false),
            provides_directional_derivative: cs.provides_directional_derivative.unwrap_or(false),
        };
        Ok(ModelDescription {
            fmi_version: md.fmi_version.clone(),
            model_name: md.model_name.clone(),
            guid: md.guid.clone(),
            description: md.description.clone(),
            author: md.author.clone(),
            version: md.version.clone(),
            generation_tool: md.generation_tool.clone(),
            generation_date_and_time: md.generation_date_and_time.clone(),
            model_identifier: id.clone(),
            has_model_exchange: md.model_exchange.is_some(),
            capabilities,
            default_experiment: md.default_experiment.as_ref().map(|d| DefaultExperiment {
                start_time: d.start_time,
                stop_time: d.stop_time,
                tolerance: d.tolerance,
                step_size: d.step_size,
            }),
            variables,
        })
    }

    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn with_causality(&self, causality: Causality) -> impl Iterator<Item = &Variable> {
        self.variables.iter().filter(move |v| v.causality == causality)
    }
}

fn variable(sv: &fmi2::ScalarVariable, unit: Option<String>, type_units: &HashMap<&str, &str>) -> Variable {
    let (value, declared) = match &sv.elem {
        ScalarVariableElement::Real(r) => (Value::Real(r.start), r.declared_type.as_deref()),
        ScalarVariableElement::Integer(i) => (Value::Integer(i.start), i.declared_type.as_deref()),
        ScalarVariableElement::Boolean(b) => (Value::Boolean(b.start), b.declared_type.as_deref()),
        ScalarVariableElement::String => (Value::String, None),
        ScalarVariableElement::Enumeration => (Value::Enumeration, None),
    };
    let unit = unit.or_else(|| declared.and_then(|d| type_units.get(d)).map(|u| u.to_string()));
    Variable {
        name: sv.name.clone(),
        value_reference: sv.value_reference,
        causality: sv.causality.clone(),
        variability: sv.variability.unwrap_or_default(),
        initial: sv.initial.clone(),
        value,
        unit,
        description: sv.description.clone(),
    }
}

/// The `unit` attribute of each ScalarVariable's `<Real>` element, in document order.
fn units(xml: &str) -> Result<Vec<Option<String>>, String> {
    let doc = roxmltree::Document::parse(xml).map_err(|e| format!("modelDescription.xml is malformed: {e}"))?;
    let Some(vars) = doc.root_element().children().find(|n| n.has_tag_name("ModelVariables")) else {
        return Ok(Vec::new());
    };
    Ok(vars
        .children()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .map(|sv| sv.children().find(|n| n.has_tag_name("Real")).and_then(|r| r.attribute("unit")).map(str::to_owned))
        .collect())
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
        assert_eq!(md.variable("u").unwrap().unit.as_deref(), Some("mm"));
        assert_eq!(md.variable("n").unwrap().value, Value::Integer(Some(8)));
    }

    #[test]
    fn rejects_other_versions_and_model_exchange_only() {
        let v3 = XML.replace("fmiVersion=\"2.0\"", "fmiVersion=\"3.0\"");
        assert!(ModelDescription::parse(&v3).unwrap_err().contains("fmiVersion is \"3.0\""));
        let me = XML.replace(
            "<CoSimulation modelIdentifier=\"m_1\" canInterpolateInputs=\"true\"/>",
            "<ModelExchange modelIdentifier=\"m_1\"/>",
        );
        assert!(ModelDescription::parse(&me).unwrap_err().contains("Model Exchange only"));
    }
}
