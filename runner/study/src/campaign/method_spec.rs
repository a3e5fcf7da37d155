//! A campaign's method axis: an iteration method and the variants that make it a method of its
//! own, written `method+variant+...`:
//!
//! - `line-search`: the backtracking line search on the gain (`runner iterate --line-search`);
//! - `adaptive`: a gain per frequency band (`--adaptive-gain`);
//! - `band-limited`: each update sees the band-limited error and response (`--band-limited-update`);
//! - `continuationN`: level continuation over N runs (`--continuation N`);
//! - `transient`: targets and runs from rest instead of the periodic steady state;
//! - `settling-tail`: the model sees each record from rest with a settling tail
//!   (`--settling-tail`; with `transient`; conventional, Broyden, sysid).
//!
//! A plain method (`sysid`) is written as before, so the keys of older campaigns stay; the
//! variants are written back in the order above, so `sysid+transient+adaptive` and
//! `sysid+adaptive+transient` are one study.

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};
use crate::study::{Method, StudyOptions};
use runner_core::system::RunMode;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MethodSpec {
    pub method: Method,
    pub line_search: bool,
    pub adaptive_gain: bool,
    pub band_limited_update: bool,
    /// 1: none.
    pub continuation: usize,
    pub transient: bool,
    pub settling_tail: bool,
}

impl MethodSpec {
    pub fn plain(method: Method) -> MethodSpec {
        MethodSpec {
            method,
            line_search: false,
            adaptive_gain: false,
            band_limited_update: false,
            continuation: 1,
            transient: false,
            settling_tail: false,
        }
    }

    /// The run mode of the cell's target, FRF, identification and iteration.
    pub fn mode(&self) -> RunMode {
        if self.transient { RunMode::Transient } else { RunMode::Periodic { lead_in: 2 } }
    }

    /// The study options this spec sets over `StudyOptions::new(method)`.
    pub fn options(&self) -> StudyOptions {
        let mut o = StudyOptions::new(self.method);
        o.line_search = self.line_search;
        o.adaptive_gain = self.adaptive_gain;
        o.band_limited_update = self.band_limited_update;
        o.continuation = self.continuation;
        o.mode = self.mode();
        o.settling_tail = self.settling_tail;
        o
    }
}

const VARIANTS: &str = "line-search, adaptive, band-limited, continuationN, transient, settling-tail";

impl FromStr for MethodSpec {
    type Err = Error;
    fn from_str(s: &str) -> Result<MethodSpec> {
        let mut parts = s.split('+');
        let method: Method = parts.next().unwrap_or_default().trim().parse()?;
        let mut spec = MethodSpec::plain(method);
        for part in parts {
            let part = part.trim();
            let seen = match part {
                "line-search" => std::mem::replace(&mut spec.line_search, true),
                "adaptive" => std::mem::replace(&mut spec.adaptive_gain, true),
                "band-limited" => std::mem::replace(&mut spec.band_limited_update, true),
                "transient" => std::mem::replace(&mut spec.transient, true),
                "settling-tail" => std::mem::replace(&mut spec.settling_tail, true),
                _ => match part.strip_prefix("continuation").map(str::parse::<usize>) {
                    Some(Ok(n)) if n >= 2 => std::mem::replace(&mut spec.continuation, n) > 1,
                    Some(_) => {
                        return Err(Error::invalid(format!(
                            "'{s}': continuationN needs N ≥ 2 runs (the levels 1/N, 2/N, …, 1)"
                        )));
                    }
                    None => return Err(Error::invalid(format!("'{s}': unknown variant '{part}' ({VARIANTS})"))),
                },
            };
            if seen {
                return Err(Error::invalid(format!("'{s}': variant '{part}' is given twice")));
            }
        }
        if spec.line_search && spec.adaptive_gain {
            return Err(Error::invalid(format!(
                "'{s}': line-search and adaptive are two methods of setting the gain; give one"
            )));
        }
        Ok(spec)
    }
}

impl fmt::Display for MethodSpec {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.method.name())?;
        for (on, name) in [
            (self.line_search, "line-search"),
            (self.adaptive_gain, "adaptive"),
            (self.band_limited_update, "band-limited"),
        ] {
            if on {
                write!(f, "+{name}")?;
            }
        }
        if self.continuation > 1 {
            write!(f, "+continuation{}", self.continuation)?;
        }
        if self.transient {
            f.write_str("+transient")?;
        }
        if self.settling_tail {
            f.write_str("+settling-tail")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variants_parse_in_any_order_and_print_in_one() {
        let a: MethodSpec = "sysid+transient+adaptive".parse().unwrap();
        let b: MethodSpec = "sysid+adaptive+transient".parse().unwrap();
        assert_eq!(a, b);
        assert_eq!(a.to_string(), "sysid+adaptive+transient");
        assert_eq!(a.mode(), RunMode::Transient);
        let c: MethodSpec = "conventional+continuation3+band-limited".parse().unwrap();
        assert_eq!((c.continuation, c.band_limited_update), (3, true));
        assert_eq!(c.to_string(), "conventional+band-limited+continuation3");
        assert_eq!("broyden".parse::<MethodSpec>().unwrap().to_string(), "broyden");
        let d: MethodSpec = "sysid+settling-tail+transient".parse().unwrap();
        assert_eq!(d.to_string(), "sysid+transient+settling-tail");
        assert!(d.options().settling_tail && d.options().mode == RunMode::Transient);
    }

    #[test]
    fn bad_variants_are_named() {
        let err = |s: &str| s.parse::<MethodSpec>().unwrap_err().to_string();
        assert!(err("sysid+fast").contains("unknown variant 'fast'"), "{}", err("sysid+fast"));
        assert!(err("sysid+adaptive+adaptive").contains("given twice"));
        assert!(err("sysid+continuation1").contains("N ≥ 2"));
        assert!(err("sysid+line-search+adaptive").contains("give one"));
        assert!(err("newton").contains("unknown iteration method 'newton'"));
    }
}
