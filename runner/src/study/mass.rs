//! The moving mass of a rig, which k and c of a fitted FRF need (see `MassSpringDamper`): the
//! rig file's `mass` study setting, else the FMU's own mass parameter, whatever it is called,
//! as the rig sets it or as the FMU starts it.

use crate::fmu::{Causality, ModelDescription, Value, Variable};
use crate::rig::{Rig, StartValue};

/// The one element of `found`, if there is exactly one.
fn only(found: Vec<&Variable>) -> Option<&Variable> {
    if found.len() == 1 { Some(found[0]) } else { None }
}

/// A parameter as the rig sets it, else the FMU's start value.
pub(super) fn parameter(rig: &Rig, md: &ModelDescription, name: &str) -> Option<f64> {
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
    rig.config
        .mass
        .or_else(|| parameter(rig, md, &mass_parameter(md)?.name))
        .filter(|m| *m > 0.0 && m.is_finite())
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
