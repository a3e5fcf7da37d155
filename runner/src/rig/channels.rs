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
        let fail = |message: String| Error::Config { path: rig.path.clone(), line: None, column: None, message };
        let fmu = rig.fmu_path.display();
        let find = |what: &str, channel: &str, variable: &str, causality: Causality| -> Result<&Variable> {
            let candidates: Vec<&str> = md.with_causality(causality.clone()).map(|v| v.name.as_str()).collect();
            match md.variable(variable) {
                Some(v) if v.causality == causality && matches!(v.value, Value::Real(_)) => Ok(v),
                found => {
                    let problem = match found {
                        Some(v) => {
                            format!("is a {} {} variable, not a Real {causality}", v.causality, v.value.type_name())
                        }
                        None => "does not exist".into(),
                    };
                    let hint = nearest(variable, candidates.iter().copied())
                        .map(|n| format!("; did you mean '{n}'?"))
                        .unwrap_or_default();
                    Err(fail(format!(
                        "{what} channel '{channel}' maps to FMU variable '{variable}', which {problem} in {fmu}. \
                         The FMU's {causality}s are: {}{hint}",
                        if candidates.is_empty() { "(none)".to_owned() } else { candidates.join(", ") }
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
                let params: Vec<&str> = md.with_causality(Causality::Parameter).map(|v| v.name.as_str()).collect();
                let hint =
                    nearest(name, params.iter().copied()).map(|n| format!("; did you mean '{n}'?")).unwrap_or_default();
                return Err(fail(format!(
                    "parameter '{name}' is not a parameter of {fmu}. Its parameters are: {}{hint}",
                    if params.is_empty() { "(none)".to_owned() } else { params.join(", ") }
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

#[cfg(test)]
mod tests {
    use super::nearest;

    #[test]
    fn suggests_the_closest_name() {
        assert_eq!(nearest("drv", ["drive", "y", "v"]), Some("drive"));
        assert_eq!(nearest("Disp", ["displacement", "velocity"]), Some("displacement"));
        assert_eq!(nearest("zzzzzz", ["a"]), None);
    }
}
