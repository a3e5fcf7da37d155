//! The study manifest (`manifest.yaml` in the output directory): what the study there was made
//! with — runner version, rig file and parameters, FMU, target, method, gain and every option
//! that changes the records. It is written before the first run, so a resume can refuse to
//! continue a different study under the old records (a sysid study resumed as conventional with
//! another gain would otherwise go on silently, its report calling every run conventional).
//!
//! On resume every field must match except those [`may_change`]: the settings that say where the
//! study stops (`Resume::MayChange` in the settings table: more runs, a tighter tolerance, a
//! longer divergence guard: the records stay those of one uninterrupted study with the new rule,
//! as the engine replays the stored runs through the same stop test) and the paths the rig, FMU
//! and target were read from (their contents are compared by SHA-256). The FMU archive may change when its GUID does not (a vendor's fixed binary
//! behind the same model description), with a warning. The report window is not in the
//! manifest: it changes no record. A directory with
//! records but no manifest (written by a runner before manifests) is refused: its settings
//! cannot be checked.

use std::collections::BTreeMap;
use std::fmt::{self, Debug, Write as _};
use std::path::Path;

use serde::Serialize;
use serde_yaml::{Mapping, Value};
use sha2::{Digest, Sha256};

use super::method::Method;
use super::settings::{Recorded, StudyOptions, may_change_fields};
use super::setup::{INVERSE_ESTIMATE_CUTOFF, IdentExcitation, StudySetup};
use crate::error::{Error, Result};
use crate::fs_util::write_atomic;
use crate::records::RecordFormat;
use runner_core::ident::SysidStructure;
use runner_core::ident::{DegreeChoice, RecordSelection};
use runner_core::iterate::{GainPolicy, IterationConfig};
use runner_core::system::RunMode;
use runner_rig::rig::StartValue;
use runner_rig::simulate::FmuSystem;

/// The manifest's file name in the output directory.
pub const MANIFEST_FILE: &str = "manifest.yaml";

/// Fields besides the settings' that a resume may change: where the inputs were read from (their
/// contents are compared by SHA-256) and which measurements were reused.
const INPUT_PATHS: [&str; 5] = ["rig.path", "fmu.path", "target.path", "strategy.frf.path", "reused"];

/// Whether a resume may change `field` (see the module documentation); the manifest is
/// rewritten with the new values.
pub fn may_change(field: &str) -> bool {
    INPUT_PATHS.contains(&field) || may_change_fields().contains(&field)
}

/// The method's own settings, in the order they are written: the FRF the strategy is built
/// from, the identification, the pseudo-inverse. Only settings that change the records belong
/// here (an option the method ignores does not).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct Settings(Mapping);

impl Settings {
    pub fn set(&mut self, key: &str, value: impl Into<Value>) -> &mut Settings {
        self.0.insert(key.into(), value.into());
        self
    }

    /// The settings `build_strategy` resolves from `setup`, and the table-written options
    /// ([`Recorded::Given`]) of `options` not at their defaults.
    pub fn of_setup(setup: &StudySetup, options: &StudyOptions) -> Settings {
        let mut s = Settings::default();
        let given = |s: &mut Settings| {
            for (setting, _, value, changed) in options.values() {
                if let (Recorded::Given(field, _), true) = (setting.recorded, changed) {
                    s.set(field.strip_prefix("strategy.").unwrap_or(field), value);
                }
            }
        };
        match &setup.frf_file {
            Some(kept) => s.set(
                "frf",
                mapping([("path", kept.path.display().to_string().into()), ("sha256", kept.sha256.clone().into())]),
            ),
            None => s.set("frf_rms", setup.frf_rms).set("frf_frames", setup.frf_frames).set("frf_seed", setup.frf_seed),
        };
        // Only when it differs from the record's, so manifests of full-length frames stay as they were.
        if let (None, Some(len)) = (&setup.frf_file, setup.frf_frame_len) {
            s.set("frf_frame_len", len);
        }
        if setup.method == Method::Inverse {
            s.set("inverse_cutoff", INVERSE_ESTIMATE_CUTOFF);
            given(&mut s);
            return s;
        }
        s.set("frf_fit", format!("{}/{}", setup.fit_orders.0, setup.fit_orders.1)).set(
            "pseudo_inverse",
            mapping([
                ("relative_cutoff", setup.pseudo_inverse.relative_cutoff.into()),
                ("warn_condition", setup.pseudo_inverse.warn_condition.into()),
            ]),
        );
        given(&mut s);
        if setup.method.identifies() {
            s.identification(setup.ident, setup.ident_repeats, setup.selection, setup.degree);
            // Only when it differs from the record's, as `frf_frame_len`.
            if let Some(len) = setup.ident_frame_len {
                s.set("ident_frame_len", len);
            }
            let structure = match &setup.structure {
                SysidStructure::Static(coupling) => format!("static polynomials ({coupling:?} coupling)"),
                SysidStructure::Transformed(t) => format!("transformed coordinates, sha256 {}", debug_sha256(t)),
            };
            s.set("structure", structure);
            s.set("hold_modelled", setup.hold.map_or("none".to_owned(), |h| format!("{h:?}")));
        }
        s
    }

    fn identification(
        &mut self,
        ident: IdentExcitation,
        repeats: usize,
        selection: RecordSelection,
        degree: DegreeChoice,
    ) {
        let excitation = match ident {
            IdentExcitation::Sine { amplitude, frequency_hz } => mapping([
                ("kind", "sine".into()),
                ("amplitude", amplitude.into()),
                ("frequency_hz", frequency_hz.into()),
            ]),
            IdentExcitation::Random { rms, seed } => {
                mapping([("kind", "random".into()), ("rms", rms.into()), ("seed", seed.into())])
            }
        };
        let selection = match selection {
            RecordSelection::Full => "full".to_owned(),
            RecordSelection::Trim { fraction } => format!("trim {fraction} at each end"),
            RecordSelection::Window { taper } => format!("Tukey window, taper {taper}"),
        };
        let degree: Value = match degree {
            DegreeChoice::Fixed(d) => d.into(),
            DegreeChoice::Bic { max } => format!("lowest BIC up to {max}").into(),
        };
        self.set("ident", excitation)
            .set("ident_repeats", repeats)
            .set("ident_record", selection)
            .set("degree", degree);
    }
}

fn mapping<const N: usize>(entries: [(&str, Value); N]) -> Value {
    Value::Mapping(entries.into_iter().map(|(k, v)| (Value::from(k), v)).collect())
}

/// Everything the manifest is built from, resolved: the rig as loaded (parameter overrides
/// included), the target samples the iteration uses, the method, the iteration configuration
/// and the method's settings.
pub struct StudyInputs<'a> {
    pub system: &'a FmuSystem,
    pub target: &'a [Vec<f64>],
    /// Where the target came from: its file, or what made it in a script.
    pub target_source: String,
    pub method: &'a str,
    pub config: &'a IterationConfig,
    pub records: RecordFormat,
    pub settings: Settings,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Manifest {
    pub runner_version: String,
    pub method: String,
    pub gain: f64,
    /// `false`, or the smallest gain of the backtracking line search.
    pub line_search: Value,
    /// A gain per band: its bands and gain bounds; absent for one gain (as before the option).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adaptive_gain: Option<Value>,
    /// `true` when each update sees the band-limited error and response; absent when off.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band_limited_update: Option<bool>,
    /// Levels of the level continuation; absent for none (1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuation: Option<usize>,
    pub mode: String,
    pub band: [f64; 2],
    /// `none`, or level (noise rms / reference rms), seed and the reference rms when fixed.
    pub noise: Value,
    /// The peak every drive channel is clipped to before a run (`none`: the rig's limits only).
    pub drive_limit: Option<f64>,
    pub runs: usize,
    pub tolerance: f64,
    pub divergence_runs: usize,
    /// `rpc3` when the run records have RPC III copies; absent for CSV alone (as before the
    /// option), so a resume with another `--records` is refused as a difference.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub records: Option<String>,
    pub strategy: Settings,
    pub rig: RigEntry,
    pub fmu: FmuEntry,
    pub target: TargetEntry,
    /// Measurements taken from files instead of rig runs (a resume's kept FRF and
    /// identification response); empty when everything was measured.
    pub reused: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RigEntry {
    /// Start values set before the run: the rig file's, with a script's overrides.
    pub parameters: BTreeMap<String, Value>,
    pub hold: String,
    pub sample_rate: f64,
    /// Peak and rate limit per drive channel.
    pub drive_limits: BTreeMap<String, Value>,
    pub path: String,
    /// Of the file: any other change to it (channels, FMU path, even a comment) differs too.
    pub sha256: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FmuEntry {
    pub path: String,
    pub model_name: String,
    pub guid: String,
    pub sha256: String,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TargetEntry {
    pub path: String,
    pub channels: usize,
    pub samples: usize,
    /// Of the samples used (little-endian f64, channel after channel).
    pub sha256: String,
}

/// SHA-256 of a file's bytes, in hex.
pub fn file_sha256(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    Ok(hex(&Sha256::digest(&bytes)))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().fold(String::with_capacity(2 * bytes.len()), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

/// SHA-256 of a record's samples.
fn record_sha256(record: &[Vec<f64>]) -> String {
    let mut h = Sha256::new();
    for channel in record {
        for v in channel {
            h.update(v.to_le_bytes());
        }
    }
    hex(&h.finalize())
}

/// Feeds formatted text into a hash without building the string.
struct HashWriter(Sha256);

impl fmt::Write for HashWriter {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.0.update(s.as_bytes());
        Ok(())
    }
}

/// SHA-256 of a value's `Debug` form: a fingerprint of fitted models (FRF fits, identified
/// nonlinearities) whose every number changes the iteration. Floats print in their shortest
/// round-trip form, so equal values give equal fingerprints.
pub fn debug_sha256(value: &impl Debug) -> String {
    let mut w = HashWriter(Sha256::new());
    let _ = write!(w, "{value:?}");
    hex(&w.0.finalize())
}

/// Builds the manifest of a study: the one function the CLI (one channel or several) and rhai's
/// `iterate` use. Reads the rig file and the FMU archive to hash them.
pub fn study_manifest(inputs: StudyInputs) -> Result<Manifest> {
    let system = inputs.system;
    let rig = system.rig();
    let cfg = inputs.config;
    let parameters = rig
        .config
        .parameters
        .iter()
        .map(|(k, v)| {
            let v = match v {
                StartValue::Number(x) => Value::from(*x),
                StartValue::Boolean(b) => Value::from(*b),
            };
            (k.clone(), v)
        })
        .collect();
    let drive_limits = rig
        .config
        .drive
        .iter()
        .map(|c| {
            let rate = c.limits.rate.map_or(Value::from("none"), Value::from);
            (c.name.clone(), mapping([("peak", c.limits.peak.into()), ("rate", rate)]))
        })
        .collect();
    let description = system.fmu().description();
    let noise = match cfg.noise {
        None => Value::from("none"),
        Some(z) => {
            let reference = z.reference_rms.map_or(Value::from("each record's rms"), Value::from);
            mapping([("level", z.level.into()), ("seed", z.seed.into()), ("reference_rms", reference)])
        }
    };
    Ok(Manifest {
        runner_version: env!("CARGO_PKG_VERSION").to_owned(),
        method: inputs.method.to_owned(),
        gain: cfg.gain,
        line_search: match cfg.gain_policy {
            GainPolicy::Fixed | GainPolicy::PerBand { .. } => Value::Bool(false),
            GainPolicy::Backtracking { min_gain } => mapping([("min_gain", min_gain.into())]),
        },
        adaptive_gain: match cfg.gain_policy {
            GainPolicy::PerBand { bands, min_gain, max_gain } => {
                Some(mapping([("bands", bands.into()), ("min_gain", min_gain.into()), ("max_gain", max_gain.into())]))
            }
            _ => None,
        },
        band_limited_update: cfg.band_limited_update.then_some(true),
        continuation: (cfg.continuation > 1).then_some(cfg.continuation),
        mode: match cfg.mode {
            RunMode::Transient => "transient".to_owned(),
            RunMode::Periodic { lead_in } => format!("periodic, {lead_in} lead-in periods"),
        },
        band: [cfg.band.lo, cfg.band.hi],
        noise,
        drive_limit: cfg.drive_limit,
        runs: cfg.max_runs,
        tolerance: cfg.tolerance,
        divergence_runs: cfg.divergence_runs,
        records: (inputs.records != RecordFormat::Csv).then(|| inputs.records.name().to_owned()),
        strategy: inputs.settings,
        rig: RigEntry {
            parameters,
            hold: format!("{:?}", system.hold()),
            sample_rate: rig.config.sample_rate,
            drive_limits,
            path: rig.path.display().to_string(),
            sha256: file_sha256(&rig.path)?,
        },
        fmu: FmuEntry {
            path: rig.fmu_path.display().to_string(),
            model_name: description.model_name.clone(),
            guid: description.guid.clone(),
            sha256: file_sha256(&rig.fmu_path)?,
        },
        target: TargetEntry {
            path: inputs.target_source,
            channels: inputs.target.len(),
            samples: inputs.target.first().map_or(0, Vec::len),
            sha256: record_sha256(inputs.target),
        },
        reused: Vec::new(),
    })
}

impl Manifest {
    /// Starts the study in `dir`: writes the manifest for a new study; on resume first checks it
    /// against the stored one and refuses any difference outside [`may_change`], naming every
    /// differing field with both values. `flag` names the resume option in messages; `force`
    /// (given, and its name) lets a new study replace another one's files.
    pub fn begin(&self, dir: &Path, resume: bool, flag: &str, force: (bool, &str)) -> Result<()> {
        let path = dir.join(MANIFEST_FILE);
        if resume {
            self.check(&path, flag)?;
        } else {
            self.check_fresh(dir, flag, force)?;
        }
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let text = serde_yaml::to_string(self).map_err(|e| Error::invalid(format!("{}: {e}", path.display())))?;
        let header = format!(
            "# The study in this directory, written by runner before its first run; a resume must match it\n\
             # (only {} and the paths may change).\n",
            may_change_fields().join(", ")
        );
        write_atomic(&path, format!("{header}{text}").as_bytes())
    }

    /// A study starts afresh only in a new or empty directory, or in one holding the same study
    /// (its manifest matches but for [`may_change`]), whose earlier records are then removed so
    /// none is left behind; another study's directory, or one with files but no manifest, is
    /// refused with what is there, and nothing is written. With `force`, another study's
    /// directory is accepted and its files go (only those a study writes: [`written_by_a_study`]
    /// and the manifest); a directory without a manifest is refused all the same.
    fn check_fresh(&self, dir: &Path, flag: &str, (force, force_flag): (bool, &str)) -> Result<()> {
        let entries = match std::fs::read_dir(dir) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
            Err(e) => return Err(Error::io(dir, e)),
            Ok(entries) => entries,
        };
        let mut names: Vec<String> = entries
            .map(|e| e.map(|e| e.file_name().to_string_lossy().into_owned()).map_err(|e| Error::io(dir, e)))
            .collect::<Result<_>>()?;
        if names.is_empty() {
            return Ok(());
        }
        names.sort();
        let listed = |names: &[String]| {
            let shown: Vec<&str> = names.iter().take(8).map(String::as_str).collect();
            let more = if names.len() > 8 { format!(", and {} more", names.len() - 8) } else { String::new() };
            format!("{} file{}: {}{more}", names.len(), if names.len() == 1 { "" } else { "s" }, shown.join(", "))
        };
        let path = dir.join(MANIFEST_FILE);
        if !path.exists() {
            let forced =
                force.then(|| format!(" ({force_flag} removes only a study's own files, named by its manifest)"));
            return Err(Error::invalid(format!(
                "{} is not empty and holds no study manifest ({}); a study writes into a new or empty directory, \
                 or one holding the same study: give another output directory{}",
                dir.display(),
                listed(&names),
                forced.unwrap_or_default()
            )));
        }
        let differences = self.differences(&path)?;
        if !differences.is_empty() && !force {
            let mut text: Vec<String> = differences
                .iter()
                .take(3)
                .map(|d| {
                    format!("{} differs ({} says {}, this study is {})", d.field, MANIFEST_FILE, d.stored, d.current)
                })
                .collect();
            if differences.len() > 3 {
                text.push(format!("{} more differences", differences.len() - 3));
            }
            return Err(Error::invalid(format!(
                "{} holds another study ({}; {}): give a new or empty output directory ({flag} continues only \
                 the same study; {force_flag} replaces it, removing only its own files)",
                dir.display(),
                text.join("; "),
                listed(&names)
            )));
        }
        // The same study from its start (or, forced, another): its earlier records go, so none
        // outlives this run; files no study writes stay.
        for name in names.iter().filter(|n| written_by_a_study(n) || n.as_str() == MANIFEST_FILE) {
            let file = dir.join(name);
            std::fs::remove_file(&file).map_err(|e| Error::io(&file, e))?;
        }
        Ok(())
    }

    /// The stored manifest's fields that differ from this one's, but for [`may_change`].
    fn differences(&self, path: &Path) -> Result<Vec<Difference>> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let stored: Value = serde_yaml::from_str(&text).map_err(|e| Error::Config {
            path: path.to_path_buf(),
            line: e.location().map(|l| l.line()),
            column: e.location().map(|l| l.column()),
            message: format!("not a study manifest: {e}"),
        })?;
        let current = serde_yaml::to_value(self).map_err(|e| Error::invalid(format!("{}: {e}", path.display())))?;
        let mut differences = Vec::new();
        compare("", &stored, &current, &mut differences);
        differences.retain(|d| !may_change(&d.field));
        Ok(differences)
    }

    fn check(&self, path: &Path, flag: &str) -> Result<()> {
        if !path.exists() {
            let dir = path.parent().unwrap_or(Path::new("."));
            return Err(Error::invalid(format!(
                "{flag}: {} holds run records but no {MANIFEST_FILE} (written by a runner before study manifests), \
                 so its settings cannot be checked against this study; run it afresh without {flag}",
                dir.display()
            )));
        }
        let mut differences = self.differences(path)?;
        // A vendor's fixed binary behind the same model description (same GUID) may replace a
        // crashing one: the records before the crash stay valid (README, "Isolation").
        if !differences.iter().any(|d| d.field == "fmu.guid")
            && let Some(i) = differences.iter().position(|d| d.field == "fmu.sha256")
        {
            let d = differences.remove(i);
            eprintln!(
                "warning: {flag}: the FMU archive changed ({} says sha256 {}, now {}) but its GUID is the same; \
                 continuing with the new archive",
                path.display(),
                d.stored,
                d.current
            );
        }
        if differences.is_empty() {
            return Ok(());
        }
        let text: Vec<String> = differences
            .iter()
            .map(|d| format!("{} differs: {} says {}, this study is {}", d.field, path.display(), d.stored, d.current))
            .collect();
        Err(Error::invalid(format!("{flag}: {}", text.join("; "))))
    }
}

/// Whether a file name is one a study writes into its directory (records, best drive,
/// figures, report, summary), and so may be removed when the same study starts again.
pub fn written_by_a_study(name: &str) -> bool {
    let numbered = |prefix: &str, extensions: &[&str]| {
        name.strip_prefix(prefix)
            .and_then(|rest| extensions.iter().find_map(|e| rest.strip_suffix(e)))
            .is_some_and(|n| n.len() >= 3 && n.bytes().all(|b| b.is_ascii_digit()))
    };
    numbered("drive_", &[".csv", ".drv"])
        || numbered("response_", &[".csv", ".rsp"])
        || matches!(
            name,
            "convergence.csv"
                | "best_drive.csv"
                | "best_drive.drv"
                | "target.csv"
                | "target.rsp"
                | "report.html"
                | "summary.json"
                | super::kept::FRF_SPECTRA
                | super::kept::IDENT_RESPONSE
                | super::kept::MODEL_JSON
        )
        || (name.ends_with(".svg") && !name.contains('/'))
}

/// One field whose stored and current values differ, both rendered.
struct Difference {
    field: String,
    stored: String,
    current: String,
}

/// Collects the leaves where `a` (stored) and `b` (current) differ, named by dotted paths.
fn compare(field: &str, a: &Value, b: &Value, out: &mut Vec<Difference>) {
    if let (Value::Mapping(ma), Value::Mapping(mb)) = (a, b) {
        let mut keys: Vec<&Value> = mb.keys().collect();
        keys.extend(ma.keys().filter(|k| !mb.contains_key(*k)));
        for key in keys {
            let name = render(key);
            let child = if field.is_empty() { name } else { format!("{field}.{name}") };
            let absent = Value::String("absent".into());
            compare(&child, ma.get(key).unwrap_or(&absent), mb.get(key).unwrap_or(&absent), out);
        }
    } else if a != b {
        out.push(Difference { field: field.to_owned(), stored: render(a), current: render(b) });
    }
}

/// A value on one line: scalars as written, mappings and lists in flow style.
fn render(v: &Value) -> String {
    match v {
        Value::Null => "none".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => s.clone(),
        Value::Sequence(items) => format!("[{}]", items.iter().map(render).collect::<Vec<_>>().join(", ")),
        Value::Mapping(m) => {
            format!(
                "{{{}}}",
                m.iter().map(|(k, v)| format!("{}: {}", render(k), render(v))).collect::<Vec<_>>().join(", ")
            )
        }
        Value::Tagged(t) => format!("!{} {}", t.tag, render(&t.value)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(yaml: &str) -> Value {
        serde_yaml::from_str(yaml).unwrap()
    }

    #[test]
    fn the_files_a_study_writes_are_told_from_others() {
        let rpc3 = ["drive_001.drv", "response_012.rsp", "target.rsp"];
        for name in ["drive_001.csv", "response_012.csv", "convergence.csv", "best_drive.drv", "report.html"]
            .iter()
            .chain(&rpc3)
        {
            assert!(written_by_a_study(name), "{name}");
        }
        assert!(written_by_a_study("summary.json") && written_by_a_study("frf.svg"));
        for name in ["drive_1.csv", "drive_001.rsp", "response_001.drv", "notes.txt", "summary.json.bak", MANIFEST_FILE]
        {
            assert!(!written_by_a_study(name), "{name}");
        }
    }

    #[test]
    fn differences_are_named_by_their_dotted_field_with_both_values() {
        let stored = value("method: sysid\ngain: 0.5\nnoise: none\nrig: { parameters: { kp: 0.4 }, sha256: ab }\n");
        let current = value(
            "method: conventional\ngain: 0.5\nnoise: { level: 0.05, seed: 5 }\nrig: { parameters: { kp: 0.3 }, sha256: ab }\n",
        );
        let mut d = Vec::new();
        compare("", &stored, &current, &mut d);
        let text: Vec<String> = d.iter().map(|d| format!("{}: {} -> {}", d.field, d.stored, d.current)).collect();
        assert_eq!(
            text,
            ["method: sysid -> conventional", "noise: none -> {level: 0.05, seed: 5}", "rig.parameters.kp: 0.4 -> 0.3"]
        );
    }

    #[test]
    fn numbers_survive_the_file_exactly_and_a_fingerprint_follows_every_digit() {
        let x = [0.1f64, 1e-3, 1.0 / 3.0, 2048.0];
        let text = serde_yaml::to_string(&x).unwrap();
        let back: Vec<f64> = serde_yaml::from_str(&text).unwrap();
        assert_eq!(back, x);
        assert_eq!(debug_sha256(&vec![0.1, 0.2]), debug_sha256(&vec![0.1, 0.2]));
        assert_ne!(debug_sha256(&vec![0.1, 0.2]), debug_sha256(&vec![0.1, f64::from_bits(0.2f64.to_bits() + 1)]));
        assert_eq!(record_sha256(&[vec![1.0]]).len(), 64);
    }
}
