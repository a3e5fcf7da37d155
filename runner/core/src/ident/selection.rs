//! Which samples of a record enter the nonlinearity fit (DESIGN.md note 4, paper Figs. 6–7).
//!
//! The DFT treats a record as periodic, so a record that is not (one from rest, or a sine
//! whose period does not divide the record) gives outliers in x − C̃y near its ends.

use crate::error::{Error, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RecordSelection {
    /// Every sample, outliers included (the paper's "full record").
    Full,
    /// Drop `fraction` of the record at each end (the paper's "reduced record").
    Trim { fraction: f64 },
    /// Weight samples by a Tukey window whose cosine tapers cover `taper` of the record at each end.
    Window { taper: f64 },
}

impl RecordSelection {
    /// The selection in words, for reports and printouts.
    pub fn describe(&self) -> String {
        match *self {
            RecordSelection::Full => "the full record".to_owned(),
            RecordSelection::Trim { fraction } => {
                format!("the reduced record ({}% trimmed at each end)", 100.0 * fraction)
            }
            RecordSelection::Window { taper } => format!("a Tukey window ({}% taper at each end)", 100.0 * taper),
        }
    }

    /// Least-squares weights for a record of `n` samples.
    pub fn weights(&self, n: usize) -> Result<Vec<f64>> {
        match *self {
            RecordSelection::Full => Ok(vec![1.0; n]),
            RecordSelection::Trim { fraction } => {
                if !(0.0..0.5).contains(&fraction) {
                    return Err(Error::invalid(format!("trim fraction must be in [0, 0.5), got {fraction}")));
                }
                let cut = (fraction * n as f64).round() as usize;
                Ok((0..n).map(|i| if i >= cut && i + cut < n { 1.0 } else { 0.0 }).collect())
            }
            RecordSelection::Window { taper } => {
                if !(taper > 0.0 && taper <= 0.5) {
                    return Err(Error::invalid(format!("window taper must be in (0, 0.5], got {taper}")));
                }
                let edge = taper * n as f64;
                Ok((0..n)
                    .map(|i| {
                        let d = (i as f64 + 0.5).min(n as f64 - i as f64 - 0.5);
                        if d >= edge { 1.0 } else { 0.5 * (1.0 - (std::f64::consts::PI * d / edge).cos()) }
                    })
                    .collect())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trim_drops_both_ends_and_window_tapers_symmetrically() {
        let w = RecordSelection::Trim { fraction: 0.1 }.weights(100).unwrap();
        assert_eq!(w.iter().filter(|&&v| v == 1.0).count(), 80);
        assert_eq!(w[9], 0.0);
        assert_eq!(w[10], 1.0);
        assert_eq!(w[89], 1.0);
        assert_eq!(w[90], 0.0);
        let t = RecordSelection::Window { taper: 0.25 }.weights(100).unwrap();
        assert!(t[0] < 0.01 && t[50] == 1.0);
        for i in 0..100 {
            assert!((t[i] - t[99 - i]).abs() < 1e-12);
        }
        assert!(RecordSelection::Trim { fraction: 0.6 }.weights(10).is_err());
        assert!(RecordSelection::Window { taper: 0.0 }.weights(10).is_err());
    }
}
