//! The unit of every rig channel, and the check of the rig file's units against the FMU's.
//!
//! A channel's unit is the rig file's `unit`, else the FMU variable's (its `unit` attribute,
//! else its declaredType's). Where both are given they must mean the same unit (`N.m` and
//! `Nm` do); a rig unit that differs from the FMU's is refused, never ignored: the runner sends
//! and reads the FMU's values as they are, and the limits are in the same unit, so a rig
//! `unit: mm` on a variable in m would put every drive and limit out by 1000. Drive and target
//! files in other units are converted when read (see `record_io`).

use std::path::Path;

use crate::error::{Error, Result};
use crate::fmu::ModelDescription;
use crate::units::{Conversion, Unit, UnitDefinition, Units};

use super::Rig;

/// Drive or response.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Drive,
    Response,
}

impl Role {
    pub fn name(self) -> &'static str {
        match self {
            Role::Drive => "drive",
            Role::Response => "response",
        }
    }
}

/// Where a channel's unit came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitSource {
    /// The rig file's `unit` (equal to the FMU's, or the FMU declares none).
    Rig,
    /// The FMU variable's `unit` or declaredType.
    Fmu,
    /// Neither declares one.
    None,
}

/// One channel's unit.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelUnit {
    pub channel: String,
    pub role: Role,
    /// The FMU variable it maps to.
    pub variable: String,
    /// The unit's name; `None` when neither the rig file nor the FMU gives one.
    pub unit: Option<String>,
    pub source: UnitSource,
    /// The unit interpreted (FMU definitions first, then the table); `None` for no unit or a
    /// name nothing defines (then only that exact name matches it).
    pub resolved: Option<Unit>,
}

/// The units of a rig's channels, with the FMU's unit definitions to interpret file units.
#[derive(Clone, Debug, PartialEq)]
pub struct RigUnits {
    pub channels: Vec<ChannelUnit>,
    pub definitions: Vec<UnitDefinition>,
}

impl RigUnits {
    /// Checks the rig file's units against the FMU's (see the module comment).
    pub fn new(rig: &Rig, md: &ModelDescription) -> Result<RigUnits> {
        let units = Units::with_definitions(&md.unit_definitions);
        let fail = |message: String| Error::Config { path: rig.path.clone(), line: None, column: None, message };
        let drive = rig.config.drive.iter().map(|c| (Role::Drive, &c.name, &c.variable, &c.unit));
        let response = rig.config.response.iter().map(|c| (Role::Response, &c.name, &c.variable, &c.unit));
        let mut channels = Vec::new();
        for (role, name, variable, rig_unit) in drive.chain(response) {
            let fmu_unit = md.variable(variable).and_then(|v| v.unit.clone()).filter(|u| !u.trim().is_empty());
            let rig_unit = rig_unit.clone().filter(|u| !u.trim().is_empty());
            let (unit, source) = match (rig_unit, fmu_unit) {
                (None, None) => (None, UnitSource::None),
                (None, Some(f)) => (Some(f), UnitSource::Fmu),
                (Some(r), None) => (Some(r), UnitSource::Rig),
                (Some(r), Some(f)) => {
                    check_against_fmu(&units, role, name, variable, &r, &f, &rig.fmu_path).map_err(fail)?;
                    (Some(r), UnitSource::Rig)
                }
            };
            let resolved = unit.as_deref().and_then(|u| units.parse(u).ok());
            channels.push(ChannelUnit {
                channel: name.clone(),
                role,
                variable: variable.clone(),
                unit,
                source,
                resolved,
            });
        }
        Ok(RigUnits { channels, definitions: md.unit_definitions.clone() })
    }

    /// [`RigUnits::new`] with the model description read from the rig's FMU archive (nothing is
    /// extracted or loaded).
    pub fn of_rig(rig: &Rig) -> Result<RigUnits> {
        let inspection = crate::fmu::inspect(&rig.fmu_path)?;
        RigUnits::new(rig, &inspection.description)
    }

    pub fn channel(&self, name: &str) -> Option<&ChannelUnit> {
        self.channels.iter().find(|c| c.channel == name)
    }

    /// The channel mapped to FMU variable `variable`, if exactly one is.
    pub fn by_variable(&self, variable: &str) -> Option<&ChannelUnit> {
        let mut found = self.channels.iter().filter(|c| c.variable == variable);
        match (found.next(), found.next()) {
            (Some(c), None) => Some(c),
            _ => None,
        }
    }

    /// Unit names as this FMU understands them.
    pub fn units(&self) -> Units<'_> {
        Units::with_definitions(&self.definitions)
    }
}

/// `'m' (length)`, or `'furlong'` for a name nothing defines.
pub fn described(units: &Units, name: &str) -> String {
    match units.parse(name) {
        Ok(u) => format!("'{name}' ({})", u.dimension()),
        Err(_) => format!("'{name}'"),
    }
}

fn check_against_fmu(
    units: &Units,
    role: Role,
    channel: &str,
    variable: &str,
    rig_unit: &str,
    fmu_unit: &str,
    fmu: &Path,
) -> std::result::Result<(), String> {
    if rig_unit == fmu_unit {
        return Ok(());
    }
    let what = format!("{} channel '{channel}'", role.name());
    let theirs = format!("FMU variable '{variable}' in {}", fmu.display());
    let (r, f) = match (units.parse(rig_unit), units.parse(fmu_unit)) {
        (Ok(r), Ok(f)) => (r, f),
        (Err(e), _) | (_, Err(e)) => {
            return Err(format!(
                "{what}: unit '{rig_unit}' cannot be checked against the unit '{fmu_unit}' of {theirs} ({e}); \
                 write unit: {fmu_unit} or leave the unit out to use the FMU's"
            ));
        }
    };
    match Conversion::between(&r, &f) {
        None => Err(format!(
            "{what}: unit {} is incompatible with the unit {} of {theirs}; \
             write unit: {fmu_unit} or leave the unit out to use the FMU's",
            described(units, rig_unit),
            described(units, fmu_unit)
        )),
        Some(c) if c.is_identity() => Ok(()),
        Some(_) => Err(format!(
            "{what}: unit '{rig_unit}' differs from the unit '{fmu_unit}' of {theirs}; the runner sends and \
             reads the FMU's values as they are, limits included, so write unit: {fmu_unit} and give the \
             limits in {fmu_unit} (drive and target files in {rig_unit} are converted when read)"
        )),
    }
}
