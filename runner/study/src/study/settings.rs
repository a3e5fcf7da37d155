//! Every study setting, declared once: [`StudyOptions`] (the options as given, with their
//! defaults) and [`SETTINGS`] (per setting its CLI flag, rhai key, default, manifest field with
//! its resume rule, and report line) come from one table below. The plan reads the options;
//! rhai's `study` reads them by key ([`StudyOptions::read_script`]); the manifest takes its
//! may-change fields and the table-written entries from here; the report takes its line labels
//! from here; a test in `runner iterate` checks its clap flags and defaults against the table.
//!
//! A new option is a row here, its clap field in `runner/cli/src/iterate.rs`, and the code that
//! acts on it (the plan or the engine). Recorded as [`Recorded::Given`] and shown as
//! [`Shown::Value`], it needs no manifest or report code: absent from the manifest at its
//! default, so older manifests stay valid.

use std::path::PathBuf;

use serde_yaml::Value;

use super::method::Method;
use super::plan::{IdentKind, RecordKind};
use crate::error::Result;
use crate::records::RecordFormat;
use crate::script::options::{FromScript, Options};
use runner_core::ident::DegreeChoice;
use runner_core::signal::Band;
use runner_core::system::RunMode;

/// Whether a resume may change a manifest field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resume {
    MustMatch,
    /// Where the study stops: the records stay those of one uninterrupted study with the new
    /// rule (the engine replays the stored runs through the same stop test).
    MayChange,
}

/// Where a setting lands in the manifest (dotted field path).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Recorded {
    /// Written by the manifest's own code from the resolved plan (the value as used, defaults
    /// applied, which may differ from the option given).
    Field(&'static str, Resume),
    /// Written from the option into `strategy.<key>` by the table, only when it is not at its
    /// default (so manifests from before the option stay valid).
    Given(&'static str, Resume),
}

impl Recorded {
    pub fn field(self) -> &'static str {
        match self {
            Recorded::Field(f, _) | Recorded::Given(f, _) => f,
        }
    }

    pub fn resume(self) -> Resume {
        match self {
            Recorded::Field(_, r) | Recorded::Given(_, r) => r,
        }
    }
}

/// Where a setting shows in the report's configuration table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    /// A line of its own, `label: value`, written by the table after the method line.
    Value(&'static str),
    /// Part of the line of this label, which the report composes from the resolved plan.
    In(&'static str),
    /// Not in the configuration table (the convergence section tells its effect).
    Nowhere,
}

/// One setting's row of the table.
#[derive(Clone, Copy, Debug)]
pub struct Setting {
    /// rhai's option key (snake case).
    pub key: &'static str,
    /// `runner iterate`'s flag.
    pub flag: &'static str,
    /// The default when not given, in the CLI's words: the value, or the plan's rule.
    pub default: &'static str,
    pub recorded: Recorded,
    pub shown: Shown,
}

/// A setting's value in words (the CLI's spelling) and in the manifest.
pub trait SettingValue {
    fn text(&self) -> String;
    fn yaml(&self) -> Value {
        Value::from(self.text())
    }
}

macro_rules! display_value {
    ($($t:ty),*) => {$(
        impl SettingValue for $t {
            fn text(&self) -> String { self.to_string() }
        }
    )*};
}
display_value!(f64, usize, u64, String);

impl SettingValue for bool {
    fn text(&self) -> String {
        self.to_string()
    }
    fn yaml(&self) -> Value {
        Value::Bool(*self)
    }
}

impl SettingValue for RunMode {
    fn text(&self) -> String {
        match self {
            RunMode::Periodic { .. } => "periodic".to_owned(),
            RunMode::Transient => "transient".to_owned(),
        }
    }
}

impl SettingValue for PathBuf {
    fn text(&self) -> String {
        self.display().to_string()
    }
}

impl SettingValue for Band {
    fn text(&self) -> String {
        format!("{}:{}", self.lo, self.hi)
    }
}

impl SettingValue for DegreeChoice {
    fn text(&self) -> String {
        match self {
            DegreeChoice::Fixed(d) => d.to_string(),
            DegreeChoice::Bic { .. } => "auto".to_owned(),
        }
    }
}

macro_rules! value_enum_value {
    ($($t:ty),*) => {$(
        impl SettingValue for $t {
            fn text(&self) -> String {
                clap::ValueEnum::to_possible_value(self).map_or_else(String::new, |v| v.get_name().to_owned())
            }
        }
    )*};
}
value_enum_value!(IdentKind, RecordKind, RecordFormat);

impl<T: SettingValue> SettingValue for Option<T> {
    fn text(&self) -> String {
        self.as_ref().map_or("none".to_owned(), T::text)
    }
    fn yaml(&self) -> Value {
        self.as_ref().map_or(Value::Null, T::yaml)
    }
}

/// The table: per setting its field and type, default, rhai key, CLI flag, the plan's default
/// rule (`""`: the typed default), manifest field and report line. `method` is no row: it is
/// required, given to [`StudyOptions::new`].
macro_rules! settings {
    ($(
        $(#[$doc:meta])*
        $field:ident: $ty:ty = $default:expr,
            key $key:literal, flag $flag:literal, rule $rule:literal, $recorded:expr, $shown:expr;
    )*) => {
        /// A study's options as given; `None` is "not given" (the plan's defaults apply).
        #[derive(Clone, Debug, PartialEq)]
        pub struct StudyOptions {
            pub method: Method,
            $($(#[$doc])* pub $field: $ty,)*
        }

        impl StudyOptions {
            /// The defaults for everything not given.
            pub fn new(method: Method) -> StudyOptions {
                StudyOptions { method, $($field: $default,)* }
            }

            /// A script's options map read by the table's keys over the defaults of `method`.
            pub(crate) fn read_script(method: Method, o: &Options) -> Result<StudyOptions> {
                let d = StudyOptions::new(method);
                Ok(StudyOptions { method, $($field: FromScript::read(o, $key, d.$field)?,)* })
            }

            /// The value of the setting `key` in words (`None`: no such setting).
            pub fn text(&self, key: &str) -> Option<String> {
                match key {
                    $($key => Some(SettingValue::text(&self.$field)),)*
                    _ => None,
                }
            }

            /// Each setting's row with its value, in words and for the manifest, and whether it
            /// differs from the default.
            pub fn values(&self) -> Vec<(&'static Setting, String, Value, bool)> {
                let d = StudyOptions::new(self.method);
                let mut rows = SETTINGS.iter();
                let mut out = Vec::with_capacity(SETTINGS.len());
                $(
                    let row = rows.next().expect("one row per field");
                    out.push((row, self.$field.text(), self.$field.yaml(), self.$field != d.$field));
                )*
                out
            }
        }

        /// Every setting, in the table's order.
        pub const SETTINGS: &[Setting] = &[$(
            Setting { key: $key, flag: $flag, default: $rule, recorded: $recorded, shown: $shown },
        )*];

        /// The typed defaults in words, by key (`""` for rows whose default is the plan's rule).
        fn typed_default(key: &str) -> String {
            let d = StudyOptions::new(Method::Conventional);
            match key {
                $($key => if $rule.is_empty() { d.$field.text() } else { String::new() },)*
                _ => String::new(),
            }
        }
    };
}

use Recorded::{Field, Given};
use Resume::{MayChange, MustMatch};
use Shown::{In, Nowhere, Value as Line};

const RUNS_LINE: &str = "runs, tolerance, divergence guard";
const FRF_LINE: &str = "FRF";
const IDENT_LINE: &str = "identification";
const NOISE_LINE: &str = "measurement noise";

settings! {
    /// Gain λ (eq. 4); with line search the largest gain tried.
    gain: f64 = 0.5, key "gain", flag "--gain", rule "", Field("gain", MustMatch), Line("gain λ");
    runs: usize = 9, key "runs", flag "--runs", rule "", Field("runs", MayChange), In(RUNS_LINE);
    tol: f64 = 1e-3, key "tol", flag "--tol", rule "", Field("tolerance", MayChange), In(RUNS_LINE);
    /// Measurement noise rms as a fraction of the target rms, on every measured response.
    noise: Option<f64> = None, key "noise", flag "--noise", rule "", Field("noise", MustMatch), In(NOISE_LINE);
    noise_seed: u64 = 5, key "noise_seed", flag "--noise-seed", rule "", Field("noise", MustMatch), In(NOISE_LINE);
    line_search: bool = false,
        key "line_search", flag "--line-search", rule "", Field("line_search", MustMatch), In("method");
    /// A gain per frequency band (`GainPolicy::PerBand`), a method of its own.
    adaptive_gain: bool = false,
        key "adaptive_gain", flag "--adaptive-gain", rule "", Field("adaptive_gain", MustMatch), In("method");
    /// Each update sees the error band-limited to the drive band and the response to its
    /// harmonics (`IterationConfig::band_limited_update`).
    band_limited_update: bool = false, key "band_limited_update", flag "--band-limited-update", rule "",
        Field("band_limited_update", MustMatch), Nowhere;
    /// Level continuation over this many runs (1: none).
    continuation: usize = 1,
        key "continuation", flag "--continuation", rule "", Field("continuation", MustMatch), Nowhere;
    divergence_runs: usize = 3,
        key "divergence_runs", flag "--divergence-runs", rule "", Field("divergence_runs", MayChange), In(RUNS_LINE);
    mode: RunMode = RunMode::Periodic { lead_in: 2 },
        key "mode", flag "--mode", rule "", Field("mode", MustMatch), In("mode");
    /// The drive band; `None`: from the target's spectrum.
    band: Option<Band> = None, key "band", flag "--band", rule "the band holding 99.9% of the target's power",
        Field("band", MustMatch), In("band");
    frf_rms: Option<f64> = None, key "frf_rms", flag "--frf-rms", rule "the rms of the drive beside the target",
        Field("strategy.frf_rms", MustMatch), In(FRF_LINE);
    sysid_frf_rms: Option<f64> = None, key "sysid_frf_rms", flag "--sysid-frf-rms", rule "0.1",
        Field("strategy.frf_rms", MustMatch), In(FRF_LINE);
    /// FRF frames averaged.
    frf_frames: Option<usize> = None, key "frf_frames", flag "--frf-frames", rule "10",
        Field("strategy.frf_frames", MustMatch), In(FRF_LINE);
    /// Samples per FRF frame.
    frf_frame_len: Option<usize> = None, key "frf_frame_len", flag "--frf-frame-len", rule "the target's length",
        Field("strategy.frf_frame_len", MustMatch), In(FRF_LINE);
    /// Seed of the FRF excitation.
    frf_seed: Option<u64> = None, key "frf_seed", flag "--frf-seed", rule "1000",
        Field("strategy.frf_seed", MustMatch), In(FRF_LINE);
    fit_num: Option<usize> = None, key "fit_num", flag "--fit-num", rule "the denominator's less one",
        Field("strategy.frf_fit", MustMatch), In(FRF_LINE);
    fit_den: Option<usize> = None, key "fit_den", flag "--fit-den", rule "2 × the response channels",
        Field("strategy.frf_fit", MustMatch), In(FRF_LINE);
    ident: Option<IdentKind> = None, key "ident", flag "--ident", rule "sine; MIMO: random",
        Field("strategy.ident", MustMatch), In(IDENT_LINE);
    ident_amplitude: Option<f64> = None, key "ident_amplitude", flag "--ident-amplitude", rule "2.0",
        Field("strategy.ident.amplitude", MustMatch), In(IDENT_LINE);
    ident_frequency: Option<f64> = None, key "ident_frequency", flag "--ident-frequency", rule "1.4",
        Field("strategy.ident.frequency_hz", MustMatch), In(IDENT_LINE);
    ident_rms: Option<f64> = None, key "ident_rms", flag "--ident-rms", rule "1.0",
        Field("strategy.ident.rms", MustMatch), In(IDENT_LINE);
    ident_seed: Option<u64> = None, key "ident_seed", flag "--ident-seed", rule "99",
        Field("strategy.ident.seed", MustMatch), In(IDENT_LINE);
    ident_repeats: Option<usize> = None, key "ident_repeats", flag "--ident-repeats", rule "5",
        Field("strategy.ident_repeats", MustMatch), In(IDENT_LINE);
    ident_record: Option<RecordKind> = None, key "ident_record", flag "--ident-record", rule "reduced; MIMO: full",
        Field("strategy.ident_record", MustMatch), In(IDENT_LINE);
    /// Samples per identification record.
    ident_frame_len: Option<usize> = None, key "ident_frame_len", flag "--ident-frame-len",
        rule "the FRF frame when shorter than the target", Field("strategy.ident_frame_len", MustMatch), In(IDENT_LINE);
    /// Transient mode: the strategy's model (conventional, Broyden, sysid) acts on each record
    /// extended by a settling tail (the hybrid always does so in transient mode).
    settling_tail: bool = false, key "settling_tail", flag "--settling-tail", rule "",
        Given("strategy.settling_tail", MustMatch), In("settling tail");
    degree: Option<DegreeChoice> = None, key "degree", flag "--degree", rule "3",
        Field("strategy.degree", MustMatch), In(IDENT_LINE);
    /// Fit q in the coordinates of this response channel and its rate.
    sysid_rate_of: Option<String> = None, key "sysid_rate_of", flag "--sysid-rate-of", rule "",
        Field("strategy.structure", MustMatch), In(IDENT_LINE);
    /// An FRF measured before (`runner frf`), reused instead of measuring one.
    frf_file: Option<PathBuf> = None, key "frf", flag "--frf", rule "", Field("strategy.frf", MustMatch), In(FRF_LINE);
    /// CSV run records, or CSV and RPC III copies.
    records: RecordFormat = RecordFormat::Csv,
        key "records", flag "--records", rule "", Field("records", MustMatch), Nowhere;
}

impl Setting {
    /// The setting of rhai key `key`.
    pub fn of(key: &str) -> &'static Setting {
        SETTINGS.iter().find(|s| s.key == key).unwrap_or_else(|| panic!("no study setting '{key}'"))
    }

    /// The default in the CLI's words: the typed value, or the plan's rule.
    pub fn default_text(&self) -> String {
        if self.default.is_empty() { typed_default(self.key) } else { self.default.to_owned() }
    }

    /// The report's label of the line showing this setting.
    pub fn label(&self) -> &'static str {
        match self.shown {
            Shown::Value(label) | Shown::In(label) => label,
            Shown::Nowhere => panic!("study setting '{}' is not in the report", self.key),
        }
    }
}

/// The report's label of the line showing setting `key`.
pub fn label(key: &str) -> String {
    Setting::of(key).label().to_owned()
}

/// The settings a resume may change, by manifest field, in the table's order.
pub fn may_change_fields() -> Vec<&'static str> {
    let mut fields: Vec<&str> =
        SETTINGS.iter().filter(|s| s.recorded.resume() == Resume::MayChange).map(|s| s.recorded.field()).collect();
    fields.dedup();
    fields
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_flags_and_fields_are_each_one_setting_s() {
        for (i, s) in SETTINGS.iter().enumerate() {
            assert!(SETTINGS[..i].iter().all(|t| t.key != s.key && t.flag != s.flag), "{} twice", s.key);
            assert!(s.flag.starts_with("--") && !s.flag.contains('_'), "{}", s.flag);
            if let Recorded::Given(field, _) = s.recorded {
                assert!(field.strip_prefix("strategy.").is_some_and(|k| !k.contains('.')), "{field}");
            }
        }
        assert_eq!(may_change_fields(), ["runs", "tolerance", "divergence_runs"]);
        assert_eq!(Setting::of("tol").default_text(), "0.001");
        assert_eq!(Setting::of("mode").default_text(), "periodic");
        assert_eq!(Setting::of("frf_seed").default_text(), "1000");
        assert_eq!(label("gain"), "gain λ");
    }

    #[test]
    fn values_follow_the_table_and_tell_what_was_given() {
        let mut o = StudyOptions::new(Method::Sysid);
        o.settling_tail = true;
        let values = o.values();
        assert_eq!(values.len(), SETTINGS.len());
        let changed: Vec<&str> = values.iter().filter(|v| v.3).map(|v| v.0.key).collect();
        assert_eq!(changed, ["settling_tail"]);
        let tail = values.iter().find(|v| v.0.key == "settling_tail").unwrap();
        assert_eq!((tail.1.as_str(), &tail.2), ("true", &Value::Bool(true)));
        assert_eq!(o.text("frf").as_deref(), Some("none"));
    }
}
