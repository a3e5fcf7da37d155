//! The campaign file (YAML): grids over rigs, rig parameters, targets, methods, gains, noise
//! levels and FRF seeds. Checked as the rig file is: unknown keys, wrong types and values out
//! of range are errors naming the file, line and column (the value checks run while the YAML
//! is read, so the parser places them); a rig that cannot be loaded names the grid and the
//! line of its `rig:` key.
//!
//! ```yaml
//! name: fig3-4                  # default: the file's stem
//! description: ...              # a paragraph for the report
//! runs: 9                       # per study; also tol, divergence_runs
//! slurm: { cpus_per_task: 2, time: "00:30:00", mem_per_cpu: 1G }
//! grids:                        # the campaign is the union of the grids' cartesian products
//!   - rig: ../models/duffing.yaml          # relative to this file
//!     parameters: { kp: [0.3, 0.4] }       # start values over the rig file's
//!     target: { seeds: { from: 1, count: 30 }, rms: [0.4, 0.8, 1.2], band: [0.1, 5] }
//!     # or target: { files: [road_a.csv, road_b.csv] }
//!     method: [conventional, broyden]
//!     gain: 0.5                            # a value or a list, as every axis
//!     frf_seed: { from: 1000, count: 3 }
//!     noise: [0, 0.05]
//! ```

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize};

use super::method_spec::MethodSpec;
use crate::error::{Error, Result};

/// The campaign file as written (values already range-checked).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct CampaignFile {
    #[serde(default)]
    pub name: Option<String>,
    /// A paragraph for the report: what the campaign asks and what it is compared with.
    #[serde(default)]
    pub description: Option<String>,
    /// Most runs per study.
    #[serde(default = "default_runs")]
    pub runs: Count,
    /// Fractional error below which a study has converged.
    #[serde(default = "default_tol")]
    pub tol: Positive,
    /// Growing runs in a row that stop a study as diverging.
    #[serde(default = "default_divergence_runs")]
    pub divergence_runs: Count,
    #[serde(default)]
    pub slurm: SlurmResources,
    pub grids: Vec<Grid>,
}

fn default_runs() -> Count {
    Count(9)
}

fn default_tol() -> Positive {
    Positive(1e-3)
}

fn default_divergence_runs() -> Count {
    Count(3)
}

/// What each Slurm array task asks for (`runner campaign sbatch`).
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SlurmResources {
    /// Cores per task; the task runs that many workers [default: 1].
    #[serde(default)]
    pub cpus_per_task: Option<Count>,
    /// Wall-time limit per task, as sbatch takes it (`HH:MM:SS`, `D-HH:MM`).
    #[serde(default)]
    pub time: Option<String>,
    /// Memory per core, as sbatch takes it (`500M`, `1G`).
    #[serde(default)]
    pub mem_per_cpu: Option<String>,
    #[serde(default)]
    pub partition: Option<String>,
}

/// One cartesian product of studies.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Grid {
    /// The rig file, relative to the campaign file.
    pub rig: PathBuf,
    /// Start values over the rig file's, each a value or a list of values.
    #[serde(default)]
    pub parameters: BTreeMap<String, Values<f64>>,
    pub target: TargetSpec,
    pub method: Values<MethodName>,
    #[serde(default = "default_gain")]
    pub gain: Values<Positive>,
    /// Measurement noise, rms over the target's rms; 0 is none.
    #[serde(default = "no_noise")]
    pub noise: Values<NonNegative>,
    /// Seeds of the FRF excitation [default: the study's, 1000].
    #[serde(default)]
    pub frf_seed: Option<Seeds>,
}

fn default_gain() -> Values<Positive> {
    Values::One(Positive(0.5))
}

fn no_noise() -> Values<NonNegative> {
    Values::One(NonNegative(0.0))
}

/// The targets of a grid as written: `seeds` (with `rms` and `band`) for targets generated the
/// paper's way (`runner target`: white periodic noise through the rig), or `files`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    #[serde(default)]
    pub seeds: Option<Seeds>,
    /// Drive rms of generated targets [default: 1, the paper's].
    #[serde(default)]
    pub rms: Option<Values<Positive>>,
    /// `[lo, hi]` in Hz of generated targets [default: the paper's 0.1–5 Hz].
    #[serde(default)]
    pub band: Option<BandHz>,
    /// Target files (CSV or RPC III), relative to the campaign file; a drive beside one
    /// (`<stem>.drive.csv`) sets the full FRF level as in `runner iterate`.
    #[serde(default)]
    pub files: Option<Vec<PathBuf>>,
}

/// The targets of a grid, checked.
#[derive(Clone, Debug, PartialEq)]
pub enum TargetAxis {
    Generated { seeds: Vec<u64>, rms: Vec<f64>, band: BandHz },
    Files(Vec<PathBuf>),
}

impl TargetSpec {
    pub fn axis(&self) -> std::result::Result<TargetAxis, String> {
        match (&self.seeds, &self.files) {
            (Some(seeds), None) => Ok(TargetAxis::Generated {
                seeds: seeds.to_vec(),
                rms: self.rms.as_ref().map_or(vec![1.0], |r| r.to_vec().iter().map(|p| p.0).collect()),
                band: self.band.unwrap_or(BandHz(0.1, 5.0)),
            }),
            (None, Some(files)) if self.rms.is_none() && self.band.is_none() => Ok(TargetAxis::Files(files.clone())),
            (None, Some(_)) => Err("target: rms and band make generated targets; they do not apply to files".into()),
            (Some(_), Some(_)) => Err("target: give seeds (generated targets) or files, not both".into()),
            (None, None) => Err("target: give seeds (generated targets) or files".into()),
        }
    }
}

/// A value or a list of values. Read by hand rather than as an untagged enum, so that an
/// element's own error (and its line) reaches the user.
#[derive(Clone, Debug, PartialEq)]
pub enum Values<T> {
    One(T),
    Many(Vec<T>),
}

impl<T: Clone> Values<T> {
    pub fn to_vec(&self) -> Vec<T> {
        match self {
            Values::One(v) => vec![v.clone()],
            Values::Many(v) => v.clone(),
        }
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Values<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Values<T>, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> de::Visitor<'de> for V<T> {
            type Value = Values<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a value or a list of values")
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, mut seq: A) -> std::result::Result<Values<T>, A::Error> {
                let mut v = Vec::new();
                while let Some(x) = seq.next_element()? {
                    v.push(x);
                }
                Ok(Values::Many(v))
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> std::result::Result<Values<T>, E> {
                T::deserialize(de::value::U64Deserializer::<E>::new(x)).map(Values::One)
            }
            fn visit_i64<E: de::Error>(self, x: i64) -> std::result::Result<Values<T>, E> {
                T::deserialize(de::value::I64Deserializer::<E>::new(x)).map(Values::One)
            }
            fn visit_f64<E: de::Error>(self, x: f64) -> std::result::Result<Values<T>, E> {
                T::deserialize(de::value::F64Deserializer::<E>::new(x)).map(Values::One)
            }
            fn visit_str<E: de::Error>(self, x: &str) -> std::result::Result<Values<T>, E> {
                T::deserialize(de::value::StrDeserializer::<E>::new(x)).map(Values::One)
            }
            fn visit_bool<E: de::Error>(self, x: bool) -> std::result::Result<Values<T>, E> {
                T::deserialize(de::value::BoolDeserializer::<E>::new(x)).map(Values::One)
            }
        }
        d.deserialize_any(V(std::marker::PhantomData))
    }
}

/// Seeds: one, a list, or `{ from, count }`.
#[derive(Clone, Debug, PartialEq)]
pub enum Seeds {
    List(Values<u64>),
    Range { from: u64, count: u64 },
}

impl Seeds {
    pub fn to_vec(&self) -> Vec<u64> {
        match self {
            Seeds::List(s) => s.to_vec(),
            Seeds::Range { from, count } => (*from..from.saturating_add(*count)).collect(),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SeedRange {
    from: u64,
    count: u64,
}

impl<'de> Deserialize<'de> for Seeds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Seeds, D::Error> {
        struct V;
        impl<'de> de::Visitor<'de> for V {
            type Value = Seeds;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a seed, a list of seeds or { from: FIRST, count: N }")
            }
            fn visit_seq<A: de::SeqAccess<'de>>(self, seq: A) -> std::result::Result<Seeds, A::Error> {
                Values::deserialize(de::value::SeqAccessDeserializer::new(seq)).map(Seeds::List)
            }
            fn visit_u64<E: de::Error>(self, x: u64) -> std::result::Result<Seeds, E> {
                Ok(Seeds::List(Values::One(x)))
            }
            fn visit_map<A: de::MapAccess<'de>>(self, map: A) -> std::result::Result<Seeds, A::Error> {
                let r = SeedRange::deserialize(de::value::MapAccessDeserializer::new(map))?;
                Ok(Seeds::Range { from: r.from, count: r.count })
            }
        }
        d.deserialize_any(V)
    }
}

/// A whole number of at least 1.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Count(pub usize);

impl<'de> Deserialize<'de> for Count {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Count, D::Error> {
        let n = u64::deserialize(d)?;
        if n == 0 {
            return Err(de::Error::custom("must be at least 1, got 0"));
        }
        usize::try_from(n).map(Count).map_err(|_| de::Error::custom(format!("{n} is too large")))
    }
}

/// A finite number above zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Positive(pub f64);

impl<'de> Deserialize<'de> for Positive {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Positive, D::Error> {
        let v = f64::deserialize(d)?;
        if !(v > 0.0 && v.is_finite()) {
            return Err(de::Error::custom(format!("must be a positive number, got {v}")));
        }
        Ok(Positive(v))
    }
}

/// A finite number of at least zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonNegative(pub f64);

impl<'de> Deserialize<'de> for NonNegative {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<NonNegative, D::Error> {
        let v = f64::deserialize(d)?;
        if !(v >= 0.0 && v.is_finite()) {
            return Err(de::Error::custom(format!("must be a number of at least 0, got {v}")));
        }
        Ok(NonNegative(v))
    }
}

/// An iteration method by its CLI name.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodName(pub MethodSpec);

impl<'de> Deserialize<'de> for MethodName {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<MethodName, D::Error> {
        let s = String::deserialize(d)?;
        s.parse::<MethodSpec>().map(MethodName).map_err(|e| de::Error::custom(e.to_string()))
    }
}

/// `[lo, hi]` in Hz with 0 ≤ lo < hi.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandHz(pub f64, pub f64);

impl<'de> Deserialize<'de> for BandHz {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<BandHz, D::Error> {
        let v = <[f64; 2]>::deserialize(d)?;
        if !(v[0].is_finite() && v[1].is_finite() && v[0] >= 0.0 && v[1] > v[0]) {
            return Err(de::Error::custom(format!(
                "band must be [lo, hi] Hz with 0 <= lo < hi, got [{}, {}]",
                v[0], v[1]
            )));
        }
        Ok(BandHz(v[0], v[1]))
    }
}

impl CampaignFile {
    pub fn load(path: &Path) -> Result<CampaignFile> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        CampaignFile::parse(path, &text)
    }

    /// Parses `text` as if read from `path` (for messages).
    pub fn parse(path: &Path, text: &str) -> Result<CampaignFile> {
        let file: CampaignFile = serde_yaml::from_str(text).map_err(|e| {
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
        if file.grids.is_empty() {
            return Err(config(path, None, "grids: a campaign needs at least one grid".into()));
        }
        for (g, grid) in file.grids.iter().enumerate() {
            let line = line_of_key(text, "rig", g);
            let empty = |what: &str| config(path, line, format!("grid {}: {what} is an empty list", g + 1));
            if grid.method.to_vec().is_empty() {
                return Err(empty("method"));
            }
            if grid.gain.to_vec().is_empty() {
                return Err(empty("gain"));
            }
            if grid.noise.to_vec().is_empty() {
                return Err(empty("noise"));
            }
            if grid.frf_seed.as_ref().is_some_and(|s| s.to_vec().is_empty()) {
                return Err(empty("frf_seed"));
            }
            if let Some((name, _)) = grid.parameters.iter().find(|(_, v)| v.to_vec().is_empty()) {
                return Err(empty(&format!("parameters.{name}")));
            }
            let target_line = line_of_key(text, "target", g).or(line);
            match grid.target.axis().map_err(|m| config(path, target_line, format!("grid {}: {m}", g + 1)))? {
                TargetAxis::Generated { seeds, .. } if seeds.is_empty() => return Err(empty("target.seeds")),
                TargetAxis::Generated { rms, .. } if rms.is_empty() => return Err(empty("target.rms")),
                TargetAxis::Files(files) if files.is_empty() => return Err(empty("target.files")),
                _ => {}
            }
        }
        Ok(file)
    }
}

pub(crate) fn config(path: &Path, line: Option<usize>, message: String) -> Error {
    Error::Config { path: path.to_owned(), line, column: None, message }
}

/// The 1-based line of the `index`-th block-style `key:` (as `key:` or `- key:`), for errors
/// found after parsing; `None` where the file writes it otherwise (flow style).
pub(crate) fn line_of_key(text: &str, key: &str, index: usize) -> Option<usize> {
    let prefix = format!("{key}:");
    text.lines()
        .enumerate()
        .filter(|(_, l)| {
            let t = l.trim_start();
            let t = t.strip_prefix("- ").map_or(t, str::trim_start);
            t.starts_with(&prefix)
        })
        .nth(index)
        .map(|(i, _)| i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "runs: 9\ngrids:\n  - rig: duffing.yaml\n    parameters: { kp: [0.3, 0.4] }\n    target: { seeds: { from: 1, count: 3 }, rms: [0.4, 1.2] }\n    method: [conventional, sysid]\n    frf_seed: [1000, 1001]\n";

    fn error(text: &str) -> (Option<usize>, String) {
        match CampaignFile::parse(Path::new("c.yaml"), text) {
            Err(Error::Config { line, message, .. }) => (line, message),
            other => panic!("expected a config error, got {other:?}"),
        }
    }

    #[test]
    fn a_grid_reads_with_lists_ranges_and_defaults() {
        let c = CampaignFile::parse(Path::new("c.yaml"), GOOD).unwrap();
        let g = &c.grids[0];
        assert_eq!(g.parameters["kp"].to_vec(), vec![0.3, 0.4]);
        let TargetAxis::Generated { seeds, rms, band } = g.target.axis().unwrap() else { panic!("generated") };
        assert_eq!(seeds, vec![1, 2, 3]);
        assert_eq!(rms, vec![0.4, 1.2]);
        assert_eq!(band, BandHz(0.1, 5.0));
        assert_eq!(g.gain.to_vec(), vec![Positive(0.5)]);
        assert_eq!(g.noise.to_vec(), vec![NonNegative(0.0)]);
        assert_eq!((c.runs, c.tol, c.divergence_runs), (Count(9), Positive(1e-3), Count(3)));
    }

    #[test]
    fn bad_values_name_their_line() {
        let (line, m) = error(&GOOD.replace("method: [conventional, sysid]", "method: [conventional, newton]"));
        assert_eq!(line, Some(6), "{m}");
        assert!(m.contains("unknown iteration method 'newton'"), "{m}");
        let (line, m) = error(&GOOD.replace("rms: [0.4, 1.2]", "rms: [0.4, -1]"));
        assert_eq!(line, Some(5), "{m}");
        assert!(m.contains("must be a positive number, got -1"), "{m}");
        let (line, m) = error(&GOOD.replace("runs: 9", "runs: 0"));
        assert_eq!(line, Some(1), "{m}");
        assert!(m.contains("at least 1"), "{m}");
        let (line, m) = error(&format!("{GOOD}    gains: 0.5\n"));
        assert_eq!(line, Some(8), "{m}");
        assert!(m.contains("unknown field `gains`"), "{m}");
    }

    #[test]
    fn targets_are_generated_or_files_never_both() {
        let (line, m) = error(&GOOD.replace(
            "target: { seeds: { from: 1, count: 3 }, rms: [0.4, 1.2] }",
            "target: { files: [a.csv], rms: 1 }",
        ));
        assert_eq!(
            (line, m.as_str()),
            (Some(5), "grid 1: target: rms and band make generated targets; they do not apply to files")
        );
        let (_, m) = error(&GOOD.replace("seeds: { from: 1, count: 3 }", "seeds: { from: 1, cnt: 3 }"));
        assert!(m.contains("unknown field `cnt`"), "{m}");
        let (line, m) = error(&GOOD.replace("seeds: { from: 1, count: 3 }", "seeds: [1, -2]"));
        assert_eq!(line, Some(5), "{m}");
    }

    #[test]
    fn empty_axes_are_refused_at_their_grid() {
        let (line, m) = error(&GOOD.replace("frf_seed: [1000, 1001]", "frf_seed: []"));
        assert_eq!(line, Some(3));
        assert_eq!(m, "grid 1: frf_seed is an empty list");
        let (_, m) = error("grids: []\n");
        assert!(m.contains("at least one grid"), "{m}");
    }

    #[test]
    fn the_nth_rig_key_is_found_in_block_style() {
        let text = "grids:\n  - rig: a.yaml\n    method: sysid\n  -\n    rig: b.yaml\n";
        assert_eq!(line_of_key(text, "rig", 0), Some(2));
        assert_eq!(line_of_key(text, "rig", 1), Some(5));
        assert_eq!(line_of_key(text, "rig", 2), None);
    }
}
