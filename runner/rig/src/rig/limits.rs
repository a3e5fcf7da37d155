//! Drive limits, enforced by the simulation service on exactly the samples it sends.
//!
//! Policy: **clip, and report**. A sample beyond ±peak is set to ±peak. If a rate limit is given,
//! the record is slew-limited in time order (each increment clamped to ±rate/fs after the peak
//! clip), so the first-order-hold slope sent with each sample never exceeds the rate. The slope
//! after the last sample points back to the first (records are periodic, as in `NativeSystem`):
//! in transient mode that slope is clipped too; in periodic mode a wrap-around jump beyond the
//! rate cannot be clipped consistently, so the record is refused. Every clipped sample is
//! counted in a [`LimitReport`].

use crate::error::{Error, Result};

use super::Limits;

/// How many samples of each drive channel were changed by the limits in one run.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LimitReport {
    /// Per channel: samples clipped to ±peak.
    pub peak_clipped: Vec<usize>,
    /// Per channel: samples (or the final slope) changed by the rate limit.
    pub rate_clipped: Vec<usize>,
}

impl LimitReport {
    pub fn any(&self) -> bool {
        self.peak_clipped.iter().chain(&self.rate_clipped).any(|&n| n > 0)
    }
}

/// The limited drive, its final FOH slopes (per channel, to the record start) and the report.
pub struct Limited {
    pub drive: Vec<Vec<f64>>,
    pub wrap_slope: Vec<f64>,
    pub report: LimitReport,
}

/// Applies `limits` (one per channel) to `drive` sampled at `fs`; `names` are for messages.
pub fn enforce_limits(
    drive: &[Vec<f64>],
    limits: &[Limits],
    names: &[&str],
    fs: f64,
    periodic: bool,
) -> Result<Limited> {
    let mut report = LimitReport { peak_clipped: vec![0; drive.len()], rate_clipped: vec![0; drive.len()] };
    let mut out = Vec::with_capacity(drive.len());
    let mut wrap_slope = Vec::with_capacity(drive.len());
    for (c, (x, lim)) in drive.iter().zip(limits).enumerate() {
        // One pass that the compiler can vectorise: clip, count and note any non-finite sample
        // (found again only to name it).
        let (mut clipped, mut finite) = (0usize, true);
        let mut y = vec![0.0; x.len()];
        for (out, &v) in y.iter_mut().zip(x) {
            finite &= v.is_finite();
            *out = v.clamp(-lim.peak, lim.peak);
            clipped += usize::from(*out != v);
        }
        if !finite {
            let i = x.iter().position(|v| !v.is_finite()).unwrap_or_default();
            return Err(Error::invalid(format!("drive channel '{}' sample {i} is {}", names[c], x[i])));
        }
        report.peak_clipped[c] = clipped;
        let n = y.len();
        let mut wrap = (y[0] - y[n - 1]) * fs;
        if let Some(rate) = lim.rate {
            let step = rate / fs;
            for i in 1..n {
                let d = y[i] - y[i - 1];
                if d.abs() > step {
                    y[i] = y[i - 1] + step.copysign(d);
                    report.rate_clipped[c] += 1;
                }
            }
            wrap = (y[0] - y[n - 1]) * fs;
            if wrap.abs() > rate * (1.0 + 1e-12) {
                if periodic {
                    return Err(Error::invalid(format!(
                        "drive channel '{}': the periodic record jumps from {} back to {} ({:.4} per second), beyond the rate limit {rate}; \
                         a periodic drive must be continuous across its end",
                        names[c],
                        y[n - 1],
                        y[0],
                        wrap.abs()
                    )));
                }
                wrap = rate.copysign(wrap);
                report.rate_clipped[c] += 1;
            }
        }
        out.push(y);
        wrap_slope.push(wrap);
    }
    Ok(Limited { drive: out, wrap_slope, report })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clips_peak_and_rate_and_counts() {
        let lim = [Limits { peak: 1.0, rate: Some(64.0) }];
        // rate 64/s at fs 64 allows steps of 1.0 per sample
        let drive = vec![vec![0.0, 0.5, 3.0, -3.0, 0.0]];
        let got = enforce_limits(&drive, &lim, &["x"], 64.0, false).unwrap();
        assert_eq!(got.drive[0], vec![0.0, 0.5, 1.0, 0.0, 0.0]);
        assert_eq!(got.report.peak_clipped, vec![2]);
        assert_eq!(got.report.rate_clipped, vec![1]);
        assert!(got.report.any());
    }

    #[test]
    fn periodic_wrap_beyond_rate_is_refused_and_transient_wrap_clipped() {
        let lim = [Limits { peak: 10.0, rate: Some(64.0) }];
        let ramp = vec![vec![0.0, 1.0, 2.0, 3.0]];
        let err = enforce_limits(&ramp, &lim, &["x"], 64.0, true).err().unwrap().to_string();
        assert!(err.contains("drive channel 'x'") && err.contains("rate limit"), "{err}");
        let got = enforce_limits(&ramp, &lim, &["x"], 64.0, false).unwrap();
        assert_eq!(got.drive[0], ramp[0]);
        assert_eq!(got.wrap_slope, vec![-64.0]);
        assert_eq!(got.report.rate_clipped, vec![1]);
    }

    #[test]
    fn within_limits_is_untouched() {
        let lim = [Limits { peak: 2.0, rate: None }];
        let drive = vec![vec![1.0, -2.0, 2.0]];
        let got = enforce_limits(&drive, &lim, &["x"], 64.0, true).unwrap();
        assert_eq!(got.drive, drive);
        assert!(!got.report.any());
        assert_eq!(got.wrap_slope, vec![-64.0]);
    }
}
