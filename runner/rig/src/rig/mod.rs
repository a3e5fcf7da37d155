//! Rig configuration (YAML): which FMU, which channels, sample rate, start values and limits.
//!
//! ```yaml
//! fmu: duffing.fmu          # relative to this file
//! sample_rate: 64           # Hz
//! record_length: 2048       # samples, the default record for drives made for this rig
//! hold: auto                # auto | foh | zoh (see `Hold`)
//! isolation: process        # process (default) | in-process (see `Isolation`)
//! watchdog: 10              # seconds one FMI call may take (isolation: process only)
//! settling_time: 60         # seconds after which the rig has forgotten its start (optional)
//! drive:
//!   - { name: drive, variable: drive, unit: m, limits: { peak: 5.0, rate: 300.0 } }
//! response:
//!   - { name: y, variable: y, unit: m }
//! parameters: { kp: 0.4 }   # start values, set before initialisation
//! mass: 100                 # kg, study setting: only for an FMU without a mass parameter
//! ```
//!
//! `runner init` writes a skeleton of this file from an FMU (see `skeleton`), with `FILL_IN`
//! where only the user knows the value (the limits); the loader refuses a file that still has one.

mod channels;
mod fill_in;
mod limits;
mod mass;
mod skeleton;
mod units;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{Error, Result};

pub use channels::{ResolvedRig, Start, nearest};
pub use limits::{LimitReport, enforce_limits};
pub use mass::{mass_hint, mass_parameter, parameter, rig_mass};
pub use skeleton::skeleton;
pub use units::{ChannelUnit, RigUnits, Role, UnitSource, described};

/// How the drive is interpolated over a communication step (DESIGN.md note 1).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Hold {
    /// First-order hold if the FMU can interpolate inputs, otherwise a zero-order hold of the
    /// drive advanced by half a sample (FFT phase shift), which puts the step's mean input at
    /// the same instant as the first-order hold's.
    #[default]
    Auto,
    /// First-order hold via fmi2SetRealInputDerivatives; an error if the FMU cannot interpolate.
    Foh,
    /// Plain zero-order hold, uncompensated (drive and response half a sample apart); for
    /// comparison with tools that hold inputs constant, such as fmpy.
    Zoh,
}

/// Where the FMU's code runs.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Isolation {
    /// In a host process of its own (the default): a crash or a hang of the FMU becomes an
    /// error instead of ending the runner. Costs well under 5% on the paper study.
    Process,
    /// In the runner's process: for FMUs that cannot run in a child process, or to debug one.
    InProcess,
}

/// Per-channel drive limits. Samples beyond them are clipped, never sent (see `limits`).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest |x|, in the channel's unit.
    pub peak: f64,
    /// Largest |dx/dt|, in the channel's unit per second.
    #[serde(default)]
    pub rate: Option<f64>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DriveChannel {
    /// The channel's name in drive files.
    pub name: String,
    /// The FMU input it drives.
    pub variable: String,
    #[serde(default)]
    pub unit: Option<String>,
    pub limits: Limits,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ResponseChannel {
    pub name: String,
    /// The FMU output it reads.
    pub variable: String,
    #[serde(default)]
    pub unit: Option<String>,
}

/// A start value from the YAML: a number (Real or Integer variables) or a boolean.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum StartValue {
    Boolean(bool),
    Number(f64),
}

/// The rig file as written.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RigConfig {
    pub fmu: PathBuf,
    pub sample_rate: f64,
    pub record_length: usize,
    #[serde(default)]
    pub hold: Hold,
    /// Unset means `process`, or in-process with a warning where no host program is known
    /// (see `simulate::host`).
    #[serde(default)]
    pub isolation: Option<Isolation>,
    /// Seconds one FMI call may take in an isolated host before it is killed.
    #[serde(default)]
    pub watchdog: Option<f64>,
    /// Seconds within which the rig forgets its initial state (the responses to one drive from
    /// any two starts agree to rounding after it). A periodic run's lead-in is then this long
    /// when that is shorter than its whole lead-in periods: on a long record the lead-in
    /// periods would be most of the simulation. Unset: whole periods.
    #[serde(default)]
    pub settling_time: Option<f64>,
    pub drive: Vec<DriveChannel>,
    pub response: Vec<ResponseChannel>,
    #[serde(default)]
    pub parameters: BTreeMap<String, StartValue>,
    /// The moving mass in kg, for k and c of a fitted FRF: a study setting for FMUs that have
    /// no mass parameter (see `study::rig_mass`).
    #[serde(default)]
    pub mass: Option<f64>,
}

/// A rig file read and checked, with the FMU path made absolute.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    pub path: PathBuf,
    pub config: RigConfig,
    pub fmu_path: PathBuf,
}

impl Rig {
    pub fn load(path: &Path) -> Result<Rig> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Rig::parse(path, &text)
    }

    /// Parses `text` as if read from `path` (used for messages and to resolve the FMU path).
    pub fn parse(path: &Path, text: &str) -> Result<Rig> {
        fill_in::refuse_markers(path, text)?;
        let config: RigConfig = serde_yaml::from_str(text).map_err(|e| {
            let location = e.location();
            let message = e.to_string();
            // serde_yaml appends "at line L column C"; the location is reported separately.
            let message = match message.rfind(" at line ") {
                Some(i) if location.is_some() => message[..i].to_owned(),
                _ => message,
            };
            Error::Config {
                path: path.to_owned(),
                line: location.as_ref().map(|l| l.line()),
                column: location.as_ref().map(|l| l.column()),
                message,
            }
        })?;
        let invalid = |message: String| Error::Config { path: path.to_owned(), line: None, column: None, message };
        if !(config.sample_rate > 0.0 && config.sample_rate.is_finite()) {
            return Err(invalid(format!("sample_rate must be positive, got {}", config.sample_rate)));
        }
        if config.record_length < 2 {
            return Err(invalid(format!("record_length must be at least 2 samples, got {}", config.record_length)));
        }
        if let Some(w) = config.watchdog.filter(|w| !(*w > 0.0 && w.is_finite())) {
            return Err(invalid(format!("watchdog must be a positive number of seconds, got {w}")));
        }
        if let Some(s) = config.settling_time.filter(|s| !(*s > 0.0 && s.is_finite())) {
            return Err(invalid(format!("settling_time must be a positive number of seconds, got {s}")));
        }
        if config.watchdog.is_some() && config.isolation == Some(Isolation::InProcess) {
            return Err(invalid(
                "watchdog needs isolation: process (an FMU call in this process cannot be stopped)".into(),
            ));
        }
        if config.drive.is_empty() || config.response.is_empty() {
            return Err(invalid("a rig needs at least one drive and one response channel".into()));
        }
        let mut names: Vec<&str> = config
            .drive
            .iter()
            .map(|c| c.name.as_str())
            .chain(config.response.iter().map(|c| c.name.as_str()))
            .collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(format!("channel name '{}' is used twice", w[0])));
        }
        for c in &config.drive {
            let Limits { peak, rate } = c.limits;
            if !(peak > 0.0 && peak.is_finite()) {
                return Err(invalid(format!("drive channel '{}': limits.peak must be positive, got {peak}", c.name)));
            }
            if let Some(rate) = rate.filter(|r| !(*r > 0.0 && r.is_finite())) {
                return Err(invalid(format!("drive channel '{}': limits.rate must be positive, got {rate}", c.name)));
            }
        }
        if let Some(mass) = config.mass.filter(|m| !(*m > 0.0 && m.is_finite())) {
            return Err(invalid(format!("mass must be positive (kg), got {mass}")));
        }
        let base = path.parent().unwrap_or(Path::new("."));
        let fmu_path = if config.fmu.is_absolute() { config.fmu.clone() } else { base.join(&config.fmu) };
        Ok(Rig { path: path.to_owned(), config, fmu_path })
    }

    /// The lead-in of a periodic run, in samples: `periods` whole records of `n` samples, or the
    /// rig's settling time where that is shorter.
    pub fn lead_in_samples(&self, periods: usize, n: usize) -> usize {
        let whole = periods * n;
        match self.config.settling_time {
            Some(s) => whole.min((s * self.config.sample_rate).ceil() as usize),
            None => whole,
        }
    }

    /// The watchdog time per FMI call, in seconds.
    pub fn watchdog_s(&self) -> f64 {
        self.config.watchdog.unwrap_or(crate::simulate::host::DEFAULT_WATCHDOG_S)
    }

    pub fn drive_names(&self) -> Vec<&str> {
        self.config.drive.iter().map(|c| c.name.as_str()).collect()
    }

    pub fn response_names(&self) -> Vec<&str> {
        self.config.response.iter().map(|c| c.name.as_str()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const YAML: &str = "fmu: duffing.fmu\nsample_rate: 64\nrecord_length: 2048\ndrive:\n  - { name: drive, variable: drive, unit: m, limits: { peak: 5.0, rate: 300.0 } }\nresponse:\n  - { name: y, variable: y, unit: m }\nparameters:\n  kp: 0.4\n";

    fn config_error(text: &str) -> (Option<usize>, Option<usize>, String) {
        match Rig::parse(Path::new("models/r.yaml"), text).unwrap_err() {
            Error::Config { line, column, message, .. } => (line, column, message),
            other => panic!("expected a config error, got {other}"),
        }
    }

    #[test]
    fn parses_and_resolves_fmu_next_to_yaml() {
        let rig = Rig::parse(Path::new("models/r.yaml"), YAML).unwrap();
        assert_eq!(rig.fmu_path, Path::new("models/duffing.fmu"));
        assert_eq!(rig.config.hold, Hold::Auto);
        assert_eq!(rig.config.parameters["kp"], StartValue::Number(0.4));
        assert_eq!(rig.config.drive[0].limits, Limits { peak: 5.0, rate: Some(300.0) });
    }

    #[test]
    fn unknown_key_has_line_and_column() {
        let (line, column, message) =
            config_error(&YAML.replace("record_length: 2048", "record_length: 2048\nsampel_rate: 3"));
        assert_eq!((line, column), (Some(4), Some(1)));
        assert!(message.contains("unknown field `sampel_rate`"), "{message}");
    }

    #[test]
    fn wrong_type_has_line_and_column() {
        let (line, column, message) = config_error(&YAML.replace("peak: 5.0", "peak: big"));
        assert_eq!(line, Some(5));
        assert!(column.is_some());
        assert!(message.contains("invalid type"), "{message}");
        let (line, _, message) = config_error(
            &YAML.replace("hold: auto\n", "").replace("record_length: 2048\n", "record_length: 2048\nhold: cubic\n"),
        );
        assert_eq!(line, Some(4));
        assert!(message.contains("unknown variant `cubic`"), "{message}");
    }

    #[test]
    fn rejects_nonsense_values() {
        assert!(config_error(&YAML.replace("peak: 5.0", "peak: -1")).2.contains("limits.peak must be positive"));
        assert!(config_error(&YAML.replace("sample_rate: 64", "sample_rate: 0")).2.contains("sample_rate"));
        assert!(config_error(&YAML.replace("name: y,", "name: drive,")).2.contains("used twice"));
        assert!(config_error(&format!("{YAML}watchdog: 0\n")).2.contains("watchdog must be a positive"));
        let both = format!("{YAML}watchdog: 2\nisolation: in-process\n");
        assert!(config_error(&both).2.contains("watchdog needs isolation: process"));
    }

    #[test]
    fn settling_time_shortens_long_lead_ins_only() {
        let rig = Rig::parse(Path::new("r.yaml"), &format!("{YAML}settling_time: 64\n")).unwrap();
        let fs = rig.config.sample_rate;
        // two periods of a short record stay whole; a long record's lead-in is the settling time
        assert_eq!(rig.lead_in_samples(2, 100), 200);
        assert_eq!(rig.lead_in_samples(2, 1_000_000), (64.0 * fs).ceil() as usize);
        assert_eq!(rig.lead_in_samples(0, 1_000_000), 0);
        let plain = Rig::parse(Path::new("r.yaml"), YAML).unwrap();
        assert_eq!(plain.lead_in_samples(2, 1_000_000), 2_000_000);
        assert!(config_error(&format!("{YAML}settling_time: -1\n")).2.contains("settling_time must be a positive"));
        assert!(config_error(&format!("{YAML}settling_time: .nan\n")).2.contains("settling_time must be a positive"));
    }

    #[test]
    fn isolation_and_watchdog() {
        let rig = Rig::parse(Path::new("r.yaml"), YAML).unwrap();
        assert_eq!((rig.config.isolation, rig.watchdog_s()), (None, crate::simulate::host::DEFAULT_WATCHDOG_S));
        let rig = Rig::parse(Path::new("r.yaml"), &format!("{YAML}isolation: process\nwatchdog: 2.5\n")).unwrap();
        assert_eq!((rig.config.isolation, rig.watchdog_s()), (Some(Isolation::Process), 2.5));
        let rig = Rig::parse(Path::new("r.yaml"), &format!("{YAML}isolation: in-process\n")).unwrap();
        assert_eq!(rig.config.isolation, Some(Isolation::InProcess));
        assert!(config_error(&format!("{YAML}isolation: thread\n")).2.contains("unknown variant `thread`"));
    }
}
