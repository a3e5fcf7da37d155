//! Population statistics of a results table. A group is every study that shares its inputs
//! but for the target realisation (seed or file) and the FRF seed: those two are the
//! population. Per group: the convergence fraction with its Wilson 95% interval, the
//! distribution of runs to tolerance, and the error per run as median and quartiles (a study
//! that stopped early, converged or diverged, keeps its last error for the later runs).

use std::collections::BTreeMap;

use super::table::Row;
use crate::error::Result;

/// The standard normal quantile for a two-sided 95% interval.
const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval (without continuity correction) for `k` successes in `n` trials
/// at `z`: better than the normal approximation near 0 and 1 and for small n, where ours live.
pub fn wilson(k: usize, n: usize, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (k as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = z / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // At k = 0 and k = n the bound is 0 and 1 exactly (rounding would leave 1 - 1e-16).
    let lo = if k == 0.0 { 0.0 } else { (centre - half).max(0.0) };
    let hi = if k == n { 1.0 } else { (centre + half).min(1.0) };
    (lo, hi)
}

/// The q-quantile of sorted `v`, linear between order statistics (R's type 7, numpy's default).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let h = (sorted.len() - 1) as f64 * q;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
}

/// What identifies a group: every input but the population's.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct GroupKey {
    pub rig: String,
    pub parameters: String,
    pub method: String,
    /// Exact text of the numbers, so keys order and compare exactly.
    pub gain: String,
    pub noise: String,
    pub band: String,
    pub target_rms: String,
}

impl GroupKey {
    fn of(r: &Row) -> GroupKey {
        GroupKey {
            rig: r.rig.clone(),
            parameters: r.parameters.clone(),
            method: r.method.clone(),
            gain: r.gain.to_string(),
            noise: r.noise.to_string(),
            band: r.band.clone().unwrap_or_default(),
            target_rms: r.target_rms.map_or(String::new(), |x| x.to_string()),
        }
    }

    /// `conventional, kp=0.3, gain 0.5, rms 1` (what differs is what matters; all is shown).
    pub fn label(&self) -> String {
        let mut parts = vec![self.method.clone()];
        if !self.parameters.is_empty() {
            parts.push(self.parameters.replace(';', ", "));
        }
        parts.push(format!("λ = {}", self.gain));
        if self.noise != "0" {
            parts.push(format!("noise {}", self.noise));
        }
        if !self.target_rms.is_empty() {
            parts.push(format!("rms {}", self.target_rms));
        }
        parts.join(", ")
    }

    /// The group's series in a figure against drive level: everything but the level.
    pub fn series(&self) -> String {
        GroupKey { target_rms: String::new(), ..self.clone() }.label()
    }
}

/// One group's statistics.
#[derive(Clone, Debug)]
pub struct GroupStats {
    pub key: GroupKey,
    pub studies: usize,
    pub converged: usize,
    pub fraction: f64,
    /// Wilson 95% interval of the fraction.
    pub interval: (f64, f64),
    /// Studies per outcome.
    pub outcomes: BTreeMap<String, usize>,
    /// `runs_to_tolerance[r]`: studies that reached the tolerance at run r (index 0 unused).
    pub runs_to_tolerance: Vec<usize>,
    /// Per run r = 0..=max_runs: (first quartile, median, third quartile) of the error in %.
    pub error_bands: Vec<(f64, f64, f64)>,
}

/// The groups of `rows`, in key order.
pub fn groups(rows: &[Row]) -> Result<Vec<GroupStats>> {
    let mut by_key: BTreeMap<GroupKey, Vec<&Row>> = BTreeMap::new();
    for r in rows {
        by_key.entry(GroupKey::of(r)).or_default().push(r);
    }
    by_key.into_iter().map(|(key, rows)| group(key, &rows)).collect()
}

fn group(key: GroupKey, rows: &[&Row]) -> Result<GroupStats> {
    let studies = rows.len();
    let converged = rows.iter().filter(|r| r.converged()).count();
    let mut outcomes = BTreeMap::new();
    for r in rows {
        *outcomes.entry(r.outcome.clone()).or_insert(0) += 1;
    }
    let max_runs = rows.iter().map(|r| r.max_runs).max().unwrap_or(0);
    let mut runs_to_tolerance = vec![0; max_runs + 1];
    for r in rows.iter().filter(|r| r.converged()) {
        if let Some(n) = r.runs_to_tolerance.filter(|&n| n <= max_runs) {
            runs_to_tolerance[n] += 1;
        }
    }
    let errors: Vec<Vec<f64>> = rows.iter().map(|r| r.errors()).collect::<Result<_>>()?;
    let error_bands = (0..=max_runs)
        .map(|run| {
            let mut at: Vec<f64> =
                errors.iter().filter_map(|e| e.get(run).or(e.last()).copied()).filter(|e| e.is_finite()).collect();
            at.sort_by(f64::total_cmp);
            (quantile(&at, 0.25), quantile(&at, 0.5), quantile(&at, 0.75))
        })
        .collect();
    Ok(GroupStats {
        key,
        studies,
        converged,
        fraction: if studies == 0 { 0.0 } else { converged as f64 / studies as f64 },
        interval: wilson(converged, studies, Z95),
        outcomes,
        runs_to_tolerance,
        error_bands,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: (f64, f64), b: (f64, f64)) -> bool {
        (a.0 - b.0).abs() < 5e-5 && (a.1 - b.1).abs() < 5e-5
    }

    /// Newcombe (1998), "Two-sided confidence intervals for the single proportion", Stat. Med.
    /// 17:857–872, Table I, method 3 (Wilson score without continuity correction).
    #[test]
    fn wilson_matches_newcombes_table() {
        for (k, n, expected) in [
            (81, 263, (0.2553, 0.3662)),
            (15, 148, (0.0624, 0.1605)),
            (0, 20, (0.0, 0.1611)),
            (1, 29, (0.0061, 0.1718)),
        ] {
            let got = wilson(k, n, Z95);
            assert!(close(got, expected), "{k}/{n}: {got:?}, Newcombe {expected:?}");
        }
    }

    #[test]
    fn wilson_is_symmetric_and_bounded() {
        let (lo, hi) = wilson(3, 10, Z95);
        let (lo2, hi2) = wilson(7, 10, Z95);
        assert!((lo - (1.0 - hi2)).abs() < 1e-12 && (hi - (1.0 - lo2)).abs() < 1e-12);
        assert_eq!(wilson(10, 10, Z95).1, 1.0);
        assert_eq!(wilson(0, 0, Z95), (0.0, 1.0));
    }

    #[test]
    fn quantiles_interpolate_as_numpy_does() {
        let v = [1.0, 2.0, 3.0, 4.0];
        // numpy.quantile([1, 2, 3, 4], [0.25, 0.5, 0.75]) = [1.75, 2.5, 3.25]
        assert_eq!((quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75)), (1.75, 2.5, 3.25));
        assert_eq!(quantile(&[5.0], 0.25), 5.0);
        assert!(quantile(&[], 0.5).is_nan());
    }
}
