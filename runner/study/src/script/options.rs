//! Option maps (`#{ rms: 0.1, seed: 3 }`) read with types checked and unknown keys refused,
//! so a misspelt option is an error naming the function, the key and the nearest valid key.

use std::path::PathBuf;

use rhai::{Dynamic, Map};

use crate::error::{Error, Result};
use crate::records::RecordFormat;
use crate::study::{IdentKind, RecordKind};
use runner_core::ident::DegreeChoice;
use runner_core::signal::{Band, MeasurementNoise};
use runner_core::system::RunMode;
use runner_rig::rig::nearest;

pub struct Options {
    function: &'static str,
    map: Map,
}

/// A number from a rhai value: floats and integers both count.
pub fn number(d: &Dynamic) -> Option<f64> {
    d.as_float().ok().or_else(|| d.as_int().ok().map(|i| i as f64))
}

/// A count from a rhai value: an integer, or a float holding a whole number (`n: 1e6`). NaN,
/// infinities, negative and fractional values and those beyond the integers' range (2^63) are
/// refused: a float never wraps or saturates into a count.
fn count(d: &Dynamic) -> Option<usize> {
    if let Ok(i) = d.as_int() {
        return usize::try_from(i).ok();
    }
    let f = d.as_float().ok()?;
    // i64::MAX as f64 is 2^63, itself out of range; every whole float below it converts exactly.
    (f >= 0.0 && f.fract() == 0.0 && f < i64::MAX as f64).then_some(f as u64).and_then(|v| usize::try_from(v).ok())
}

impl Options {
    pub fn new(function: &'static str, map: Map, allowed: &[&str]) -> Result<Options> {
        for key in map.keys() {
            if !allowed.contains(&key.as_str()) {
                let hint =
                    nearest(key, allowed.iter().copied()).map(|n| format!("; did you mean '{n}'?")).unwrap_or_default();
                return Err(Error::invalid(format!(
                    "{function}: unknown option '{key}' (options: {}){hint}",
                    allowed.join(", ")
                )));
            }
        }
        Ok(Options { function, map })
    }

    fn bad(&self, key: &str, want: &str, got: &Dynamic) -> Error {
        Error::invalid(format!("{}: option '{key}' must be {want}, got {} ({got})", self.function, got.type_name()))
    }

    /// An error prefixed with the function's name (an inner "invalid argument: " is dropped).
    pub fn invalid(&self, message: impl std::fmt::Display) -> Error {
        let text = message.to_string();
        let text = text.strip_prefix("invalid argument: ").unwrap_or(&text);
        Error::invalid(format!("{}: {text}", self.function))
    }

    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    pub fn opt_f64(&self, key: &str) -> Result<Option<f64>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(d) => number(d).filter(|v| v.is_finite()).map(Some).ok_or_else(|| self.bad(key, "a finite number", d)),
        }
    }

    pub fn f64(&self, key: &str, default: f64) -> Result<f64> {
        Ok(self.opt_f64(key)?.unwrap_or(default))
    }

    /// A number that must be > 0.
    pub fn positive(&self, key: &str, default: f64) -> Result<f64> {
        let v = self.f64(key, default)?;
        if v <= 0.0 {
            return Err(self.invalid(format!("option '{key}' must be positive, got {v}")));
        }
        Ok(v)
    }

    /// A count (see [`count`]).
    pub fn usize(&self, key: &str, default: usize) -> Result<usize> {
        match self.map.get(key) {
            None => Ok(default),
            Some(d) => count(d).ok_or_else(|| self.bad(key, "a non-negative whole number", d)),
        }
    }

    pub fn bool(&self, key: &str, default: bool) -> Result<bool> {
        match self.map.get(key) {
            None => Ok(default),
            Some(d) => d.as_bool().map_err(|_| self.bad(key, "true or false", d)),
        }
    }

    pub fn opt_string(&self, key: &str) -> Result<Option<String>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(d) if d.is_string() => Ok(Some(d.clone().into_string().expect("is a string"))),
            Some(d) => Err(self.bad(key, "a string", d)),
        }
    }

    pub fn string(&self, key: &str, default: &str) -> Result<String> {
        Ok(self.opt_string(key)?.unwrap_or_else(|| default.to_owned()))
    }

    pub fn get(&self, key: &str) -> Option<&Dynamic> {
        self.map.get(key)
    }

    /// One of `values` by name (`None`: not given).
    pub fn choice<T: Copy>(&self, key: &str, values: &[(&str, T)]) -> Result<Option<T>> {
        let Some(given) = self.opt_string(key)? else { return Ok(None) };
        values.iter().find(|(name, _)| *name == given).map(|(_, v)| Some(*v)).ok_or_else(|| {
            let names: Vec<String> = values.iter().map(|(n, _)| format!("\"{n}\"")).collect();
            self.invalid(format!("option '{key}' must be one of {}, got \"{given}\"", names.join(", ")))
        })
    }

    /// `band: [lo, hi]` in Hz.
    pub fn opt_band(&self, key: &str) -> Result<Option<Band>> {
        let Some(d) = self.map.get(key) else { return Ok(None) };
        let pair =
            d.clone().into_array().ok().filter(|a| a.len() == 2).and_then(|a| Some((number(&a[0])?, number(&a[1])?)));
        let (lo, hi) = pair.ok_or_else(|| self.bad(key, "an array [lo, hi] of two numbers in Hz", d))?;
        Band::new(lo, hi).map(Some).map_err(|e| self.invalid(e))
    }

    /// `mode: "periodic" | "transient"` with `lead_in` (periodic repetitions discarded, default 2).
    pub fn mode(&self) -> Result<RunMode> {
        let lead_in = self.usize("lead_in", 2)?;
        match self.string("mode", "periodic")?.as_str() {
            "periodic" => Ok(RunMode::Periodic { lead_in }),
            "transient" => Ok(RunMode::Transient),
            other => Err(self.invalid(format!("option 'mode' must be \"periodic\" or \"transient\", got \"{other}\""))),
        }
    }

    /// `noise` (level, noise rms over reference rms), `noise_ref` (absolute reference rms;
    /// default: each record's own rms) and `noise_seed` (default 5). Level 0 means no noise.
    pub fn noise(&self) -> Result<Option<MeasurementNoise>> {
        let level = self.f64("noise", 0.0)?;
        if level < 0.0 {
            return Err(self.invalid(format!("option 'noise' must be non-negative, got {level}")));
        }
        let reference_rms = self.opt_f64("noise_ref")?;
        if let Some(r) = reference_rms
            && r <= 0.0
        {
            return Err(self.invalid(format!("option 'noise_ref' must be positive, got {r}")));
        }
        let seed = self.usize("noise_seed", 5)? as u64;
        Ok((level > 0.0).then_some(MeasurementNoise { level, seed, reference_rms }))
    }
}

/// A study setting's value read from an options map by its key, `default` when not given
/// (`study`'s options: [`crate::study::StudyOptions::read_script`]).
pub trait FromScript: Sized {
    /// The value of `key`, which the map holds.
    fn given(o: &Options, key: &str) -> Result<Self>;

    fn read(o: &Options, key: &str, default: Self) -> Result<Self> {
        if o.has(key) { Self::given(o, key) } else { Ok(default) }
    }
}

macro_rules! from_script {
    ($($t:ty => |$o:ident, $key:ident| $read:expr;)*) => {$(
        impl FromScript for $t {
            fn given($o: &Options, $key: &str) -> Result<$t> {
                $read
            }
        }
    )*};
}

from_script! {
    f64 => |o, key| o.f64(key, 0.0);
    usize => |o, key| o.usize(key, 0);
    u64 => |o, key| Ok(o.usize(key, 0)? as u64);
    bool => |o, key| o.bool(key, false);
    String => |o, key| o.string(key, "");
    PathBuf => |o, key| Ok(PathBuf::from(o.string(key, "")?));
    // `band: [lo, hi]` in Hz.
    Band => |o, key| Ok(o.opt_band(key)?.expect("given"));
    // `mode: "periodic"` (two lead-in periods, as the CLI's) or `"transient"`.
    RunMode => |o, key| {
        let modes = [("periodic", RunMode::Periodic { lead_in: 2 }), ("transient", RunMode::Transient)];
        Ok(o.choice(key, &modes)?.expect("given"))
    };
    // `degree: 3` or `degree: "auto"` (lowest BIC up to 7, as the CLI's `--degree auto`).
    DegreeChoice => |o, key| match o.get(key) {
        Some(d) if d.clone().into_string().is_ok_and(|s| s == "auto") => Ok(DegreeChoice::Bic { max: 7 }),
        _ => Ok(DegreeChoice::Fixed(o.usize(key, 3)?)),
    };
}

/// The CLI's value names (`ident: "sine"`, `records: "rpc3"`).
macro_rules! value_enum_from_script {
    ($($t:ty),*) => {$(
        impl FromScript for $t {
            fn given(o: &Options, key: &str) -> Result<$t> {
                let names: Vec<(String, $t)> = <$t as clap::ValueEnum>::value_variants()
                    .iter()
                    .filter_map(|v| Some((clap::ValueEnum::to_possible_value(v)?.get_name().to_owned(), *v)))
                    .collect();
                let values: Vec<(&str, $t)> = names.iter().map(|(n, v)| (n.as_str(), *v)).collect();
                Ok(o.choice(key, &values)?.expect("given"))
            }
        }
    )*};
}
value_enum_from_script!(IdentKind, RecordKind, RecordFormat);

/// Given (`Some`) or not.
impl<T: FromScript> FromScript for Option<T> {
    fn given(o: &Options, key: &str) -> Result<Option<T>> {
        T::given(o, key).map(Some)
    }
}

/// The option names [`Options::noise`] reads.
pub const NOISE_KEYS: [&str; 3] = ["noise", "noise_ref", "noise_seed"];
/// The option names [`Options::mode`] reads.
pub const MODE_KEYS: [&str; 2] = ["mode", "lead_in"];

/// `keys` followed by groups of shared keys, for [`Options::new`].
pub fn keys(own: &[&'static str], groups: &[&[&'static str]]) -> Vec<&'static str> {
    own.iter().copied().chain(groups.iter().flat_map(|g| g.iter().copied())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_are_whole_non_negative_numbers_and_never_wrap() {
        assert_eq!(count(&Dynamic::from_int(12)), Some(12));
        assert_eq!(count(&Dynamic::from_float(1e8)), Some(100_000_000));
        assert_eq!(count(&Dynamic::from_float(4e9)), Some(4_000_000_000));
        for bad in [-1.0, 1.5, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e20, 2f64.powi(63)] {
            assert_eq!(count(&Dynamic::from_float(bad)), None, "{bad}");
        }
        assert_eq!(count(&Dynamic::from_int(-3)), None);
        assert_eq!(count(&Dynamic::from("12".to_owned())), None);
        let o = Options::new("sine", Map::from_iter([("n".into(), Dynamic::from_float(2.5))]), &["n"]).unwrap();
        let e = o.usize("n", 0).unwrap_err().to_string();
        assert!(e.contains("sine: option 'n' must be a non-negative whole number, got f64 (2.5)"), "{e}");
    }
}
