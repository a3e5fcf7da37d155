//! The moving mass of a rig, which k and c of a fitted FRF need (see `MassSpringDamper`): the
//! rig file's `mass` study setting, else the FMU's own mass parameter, whatever it is called,
//! as the rig sets it or as the FMU starts it.

use super::{Rig, StartValue};
use crate::fmu::{Causality, ModelDescription, Value, Variable};

/// The one element of `found`, if there is exactly one.
fn only(found: Vec<&Variable>) -> Option<&Variable> {
    if found.len() == 1 { Some(found[0]) } else { None }
}

/// A parameter as the rig sets it, else the FMU's start value.
pub fn parameter(rig: &Rig, md: &ModelDescription, name: &str) -> Option<f64> {
    match rig.config.parameters.get(name) {
        Some(StartValue::Number(v)) => return Some(*v),
        Some(StartValue::Boolean(_)) => return None,
        None => {}
    }
    match md.variable(name)?.value {
        Value::Real(v) => v,
        Value::Integer(v) => v.map(f64::from),
        _ => None,
    }
}

/// The FMU's mass parameter: the one Real parameter named like a mass (`m`, `mass`,
/// `body.m`, `m_body`, ...) and in kg if several are; else the one Real parameter in kg.
pub fn mass_parameter(md: &ModelDescription) -> Option<&Variable> {
    let real = |v: &&Variable| v.causality == Causality::Parameter && matches!(v.value, Value::Real(_));
    let named = |v: &&Variable| {
        let last = v.name.rsplit('.').next().unwrap_or(&v.name).to_lowercase();
        last == "m" || last.contains("mass") || last.starts_with("m_") || last.ends_with("_m")
    };
    let in_kg = |v: &&Variable| v.unit.as_deref() == Some("kg");
    let params: Vec<&Variable> = md.variables.iter().filter(real).collect();
    let by_name: Vec<&Variable> = params.iter().copied().filter(named).collect();
    only(by_name.iter().copied().filter(in_kg).collect())
        .or_else(|| only(by_name))
        .or_else(|| only(params.iter().copied().filter(in_kg).collect()))
}

/// The moving mass of the rig, if the rig file gives it or the FMU has a mass parameter.
pub fn rig_mass(rig: &Rig, md: &ModelDescription) -> Option<f64> {
    rig.config.mass.or_else(|| parameter(rig, md, &mass_parameter(md)?.name)).filter(|m| *m > 0.0 && m.is_finite())
}

/// What to do when [`rig_mass`] is `None`, in the FMU's own terms.
pub fn mass_hint(rig: &Rig, md: &ModelDescription) -> String {
    match mass_parameter(md) {
        Some(p) => format!(
            "k and c need the moving mass: the FMU's mass parameter '{}' has no positive value; set it under \
             parameters: in {}",
            p.name,
            rig.path.display()
        ),
        None => format!(
            "k and c need the moving mass: {} has no mass parameter, so give it in {} as the study setting \
             `mass: <kg>`",
            rig.fmu_path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(),
            rig.path.display()
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn md(params: &str) -> ModelDescription {
        ModelDescription::parse(&format!(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{{m}}">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output"><Real/></ScalarVariable>
    {params}
  </ModelVariables>
</fmiModelDescription>"#
        ))
        .unwrap()
    }

    fn rig(extra: &str) -> Rig {
        let yaml = format!(
            "fmu: vendor.fmu\nsample_rate: 10\nrecord_length: 8\ndrive:\n  - {{ name: x, variable: u, limits: {{ peak: 1 }} }}\nresponse:\n  - {{ name: y, variable: y }}\n{extra}"
        );
        Rig::parse(Path::new("rigs/vendor.yaml"), &yaml).unwrap()
    }

    const MASS: &str = r#"<ScalarVariable name="mass" valueReference="2" causality="parameter" variability="fixed"><Real start="80" unit="kg"/></ScalarVariable>
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed"><Real start="1000" unit="N/m"/></ScalarVariable>"#;

    #[test]
    fn the_fmus_own_mass_parameter_is_found_and_named() {
        let md = md(MASS);
        assert_eq!(mass_parameter(&md).map(|v| v.name.as_str()), Some("mass"));
        assert_eq!(rig_mass(&rig(""), &md), Some(80.0));
        assert_eq!(rig_mass(&rig("parameters: { mass: 90 }\n"), &md), Some(90.0));
        assert_eq!(rig_mass(&rig("mass: 75\n"), &md), Some(75.0));
        let hint = mass_hint(&rig("parameters: { mass: 0 }\n"), &md);
        assert!(hint.contains("mass parameter 'mass'") && hint.contains("rigs/vendor.yaml"), "{hint}");
        // by unit alone, when the name says nothing
        let md2 = self::md(
            r#"<ScalarVariable name="load" valueReference="2" causality="parameter" variability="fixed"><Real start="5" unit="kg"/></ScalarVariable>"#,
        );
        assert_eq!(mass_parameter(&md2).map(|v| v.name.as_str()), Some("load"));
    }

    #[test]
    fn without_a_mass_parameter_the_hint_asks_for_the_study_setting() {
        let md = md(
            r#"<ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed"><Real start="1000" unit="N/m"/></ScalarVariable>"#,
        );
        assert_eq!(mass_parameter(&md).map(|v| v.name.as_str()), None);
        assert_eq!(rig_mass(&rig(""), &md), None);
        let hint = mass_hint(&rig(""), &md);
        assert!(hint.contains("vendor.fmu has no mass parameter") && hint.contains("`mass: <kg>`"), "{hint}");
        assert_eq!(rig_mass(&rig("mass: 12.5\n"), &md), Some(12.5));
    }
}
