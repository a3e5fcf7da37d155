//! Whether a record is one period of a periodic signal: periodic mode repeats the target, so
//! a record whose end does not run on into its start leaves a jump no drive can remove.

/// How far continuing the record's last two samples on a straight line misses its first
/// sample, in units of the record's rms second difference (its typical change of slope per
/// sample). One period of a band-limited signal scores about 1 (below 2 in the targets we
/// measured); a transient record or an arbitrary cut of a road record scores 10 and more.
/// `None` for records too short or too smooth (no second difference) to judge.
pub fn wrap_mismatch(x: &[f64]) -> Option<f64> {
    let n = x.len();
    if n < 4 {
        return None;
    }
    let second: Vec<f64> = x.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect();
    let rms = (second.iter().map(|d| d * d).sum::<f64>() / second.len() as f64).sqrt();
    if !(rms > 0.0 && rms.is_finite()) {
        return None;
    }
    let predicted = 2.0 * x[n - 1] - x[n - 2];
    Some((x[0] - predicted).abs() / rms)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::wrap_mismatch;

    #[test]
    fn whole_periods_wrap_and_a_cut_does_not() {
        let n = 2048;
        let period = |k: usize| {
            (2.0 * PI * 3.0 * k as f64 / n as f64).sin() + 0.5 * (2.0 * PI * 7.0 * k as f64 / n as f64).cos()
        };
        let whole: Vec<f64> = (0..n).map(period).collect();
        assert!(wrap_mismatch(&whole).unwrap() < 2.0);
        // the same signal cut at 3.3 periods of its slowest component
        let cut: Vec<f64> = (0..n).map(|k| period(k) + (2.0 * PI * 3.3 * k as f64 / n as f64).sin()).collect();
        assert!(wrap_mismatch(&cut).unwrap() > 10.0, "{:?}", wrap_mismatch(&cut));
        assert_eq!(wrap_mismatch(&[1.0, 2.0, 3.0, 4.0]), None);
    }
}
