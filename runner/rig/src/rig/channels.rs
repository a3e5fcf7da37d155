//! Maps a rig's channels and start values onto the FMU's variables.

use crate::error::{Error, Result};
use crate::fmu::{Causality, ModelDescription, Value, Variable};

use super::{Limits, Rig, StartValue};

/// A start value with its value reference and FMI type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    Real(u32, f64),
    Integer(u32, i32),
    Boolean(u32, bool),
}

/// The rig in terms of value references, ready for the simulation loop.
#[derive(Clone, Debug, PartialEq)]
pub struct ResolvedRig {
    pub drive_vrs: Vec<u32>,
    pub response_vrs: Vec<u32>,
    pub limits: Vec<Limits>,
    pub starts: Vec<Start>,
}

/// The candidate closest to `name` (normalised Levenshtein), if any is reasonably close.
pub fn nearest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    candidates
        .into_iter()
        .map(|c| (strsim::normalized_levenshtein(&name.to_lowercase(), &c.to_lowercase()), c))
        .filter(|(score, _)| *score >= 0.3)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c)
}

impl ResolvedRig {
    pub fn new(rig: &Rig, md: &ModelDescription) -> Result<ResolvedRig> {
        let resolved = ResolvedRig::map(rig, md)?;
        // the rig file's units must agree with the FMU's (refused otherwise, never ignored)
        super::RigUnits::new(rig, md)?;
        Ok(resolved)
    }

    fn map(rig: &Rig, md: &ModelDescription) -> Result<ResolvedRig> {
        let fail = |message: String| Error::Config { path: rig.path.clone(), line: None, column: None, message };
        let fmu = rig.fmu_path.display();
        let find = |what: &str, channel: &str, variable: &str, causality: Causality| -> Result<&Variable> {
            let usable: Vec<&str> = md
                .with_causality(causality)
                .filter(|v| matches!(v.value, Value::Real(_)))
                .map(|v| v.name.as_str())
                .collect();
            match md.variable(variable) {
                Some(v) if v.causality == causality && matches!(v.value, Value::Real(_)) => Ok(v),
                found => {
                    let problem = match found {
                        Some(v) => format!("is {}, not a Real {causality}", a_kind(v)),
                        None => "does not exist".into(),
                    };
                    // only what could be used in this role, never the variable just refused
                    let hint = nearest(variable, usable.iter().copied().filter(|n| *n != variable))
                        .map(|n| format!("; did you mean '{n}'?"))
                        .unwrap_or_default();
                    let listing = match usable.as_slice() {
                        [] => format!("The FMU has no Real {causality}"),
                        names => format!("The FMU's Real {causality}s are: {}", names.join(", ")),
                    };
                    let others = by_type(md.with_causality(causality).filter(|v| !matches!(v.value, Value::Real(_))));
                    let others = if others.is_empty() {
                        String::new()
                    } else {
                        format!(" (not usable as a {what} channel: {others})")
                    };
                    Err(fail(format!(
                        "{what} channel '{channel}' maps to FMU variable '{variable}', which {problem} in {fmu}. \
                         {listing}{others}{hint}"
                    )))
                }
            }
        };
        let drive = rig
            .config
            .drive
            .iter()
            .map(|c| find("drive", &c.name, &c.variable, Causality::Input))
            .collect::<Result<Vec<_>>>()?;
        let response = rig
            .config
            .response
            .iter()
            .map(|c| find("response", &c.name, &c.variable, Causality::Output))
            .collect::<Result<Vec<_>>>()?;
        let mut starts = Vec::new();
        for (name, value) in &rig.config.parameters {
            let Some(var) = md.variable(name).filter(|v| v.causality == Causality::Parameter) else {
                let fits = |v: &&Variable| match value {
                    StartValue::Number(_) => matches!(v.value, Value::Real(_) | Value::Integer(_)),
                    StartValue::Boolean(_) => matches!(v.value, Value::Boolean(_)),
                };
                let hint = nearest(name, md.with_causality(Causality::Parameter).filter(fits).map(|v| v.name.as_str()))
                    .map(|n| format!("; did you mean '{n}'?"))
                    .unwrap_or_default();
                let params = by_type(md.with_causality(Causality::Parameter));
                return Err(fail(format!(
                    "parameter '{name}' is not a parameter of {fmu}. Its parameters are: {}{hint}",
                    if params.is_empty() { "(none)".to_owned() } else { params }
                )));
            };
            let vr = var.value_reference;
            let start = match (&var.value, *value) {
                (Value::Real(_), StartValue::Number(x)) => Start::Real(vr, x),
                (Value::Integer(_), StartValue::Number(x)) if x.fract() == 0.0 && x.abs() <= i32::MAX as f64 => {
                    Start::Integer(vr, x as i32)
                }
                (Value::Boolean(_), StartValue::Boolean(b)) => Start::Boolean(vr, b),
                (ty, v) => {
                    return Err(fail(format!(
                        "parameter '{name}' is {} in the FMU; {v:?} does not fit",
                        ty.type_name()
                    )));
                }
            };
            starts.push(start);
        }
        Ok(ResolvedRig {
            drive_vrs: drive.iter().map(|v| v.value_reference).collect(),
            response_vrs: response.iter().map(|v| v.value_reference).collect(),
            limits: rig.config.drive.iter().map(|c| c.limits).collect(),
            starts,
        })
    }
}

/// "a Real input", "an Integer output".
fn a_kind(v: &Variable) -> String {
    let ty = v.value.type_name();
    let article = if ty.starts_with(['A', 'E', 'I', 'O', 'U']) { "an" } else { "a" };
    format!("{article} {ty} {}", v.causality)
}

/// Names grouped by type, in the FMU's order: `Real: a, b; Integer: n`.
fn by_type<'a>(variables: impl Iterator<Item = &'a Variable>) -> String {
    let mut groups: Vec<(&str, Vec<&str>)> = Vec::new();
    for v in variables {
        let ty = v.value.type_name();
        match groups.iter_mut().find(|(t, _)| *t == ty) {
            Some((_, names)) => names.push(&v.name),
            None => groups.push((ty, vec![&v.name])),
        }
    }
    groups.iter().map(|(ty, names)| format!("{ty}: {}", names.join(", "))).collect::<Vec<_>>().join("; ")
}

#[cfg(test)]
mod tests {
    use super::{ResolvedRig, nearest};

    #[test]
    fn suggests_the_closest_name() {
        assert_eq!(nearest("drv", ["drive", "y", "v"]), Some("drive"));
        assert_eq!(nearest("Disp", ["displacement", "velocity"]), Some("displacement"));
        assert_eq!(nearest("zzzzzz", ["a"]), None);
    }

    #[test]
    fn suggestions_and_listings_only_name_usable_variables() {
        use crate::fmu::ModelDescription;
        use crate::rig::Rig;
        let md = ModelDescription::parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="F" guid="{f}">
  <CoSimulation modelIdentifier="f"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="Float64_output" valueReference="1" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="Int32_output" valueReference="1" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="Boolean_output" valueReference="1" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="mass" valueReference="2" causality="parameter" variability="fixed"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="mast" valueReference="3" causality="parameter" variability="fixed"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#,
        )
        .unwrap();
        let rig = |response: &str, params: &str| {
            let yaml = format!(
                "fmu: f.fmu\nsample_rate: 10\nrecord_length: 8\ndrive:\n  - {{ name: x, variable: u, limits: {{ peak: 1 }} }}\nresponse:\n  - {{ name: r, variable: {response} }}\n{params}"
            );
            let rig = Rig::parse(std::path::Path::new("f.yaml"), &yaml).unwrap();
            ResolvedRig::new(&rig, &md).unwrap_err().to_string()
        };
        let err = rig("Int32_output", "");
        for part in [
            "which is an Integer output, not a Real output",
            "The FMU's Real outputs are: Float64_output (not usable as a response channel: Integer: Int32_output; Boolean: Boolean_output)",
        ] {
            assert!(err.contains(part), "{err} lacks {part}");
        }
        assert!(!err.contains("did you mean 'Int32_output'"), "{err}");
        // a number is suggested a Real or Integer parameter, a boolean a Boolean one
        let err = rig("Float64_output", "parameters: { masss: 2 }\n");
        assert!(err.contains("did you mean 'mass'?") && err.contains("Real: mass; Boolean: mast"), "{err}");
        let err = rig("Float64_output", "parameters: { masss: true }\n");
        assert!(err.contains("did you mean 'mast'?"), "{err}");
    }
}
