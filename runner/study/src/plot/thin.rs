//! Thinning the points a figure draws, so its SVG stays small for any record length: a figure
//! shows no more than its pixels, and a 2^20-sample record drawn point by point made a 100 MB
//! `nonlinearity.svg`. Every selection is deterministic and keeps the extremes, so the axes
//! (computed from every point) and the peaks are those of the whole record.

/// At most this many points per scatter set (plus its extremes).
pub const SCATTER_POINTS: usize = 4000;
/// Pixel columns of a time-history trace; each gets its samples' minimum and maximum.
pub const TIME_COLUMNS: usize = 1000;
/// At most this many bins per FRF series, log-spaced like the frequency axis.
pub const FRF_BINS: usize = 2000;

/// Every k-th index of `0..len` (k the smallest stride leaving at most `max`) with the indices
/// of the finite minimum and maximum of each of `coordinates` added, ascending.
pub fn strided(len: usize, max: usize, coordinates: &[&[f64]]) -> Vec<usize> {
    if len <= max {
        return (0..len).collect();
    }
    let step = len.div_ceil(max.max(1));
    let mut keep: Vec<usize> = (0..len).step_by(step).collect();
    for values in coordinates {
        keep.extend(extreme_indices(&values[..len.min(values.len())]));
    }
    keep.sort_unstable();
    keep.dedup();
    keep
}

/// The indices of the finite minimum and maximum (none when no value is finite).
fn extreme_indices(values: &[f64]) -> impl Iterator<Item = usize> {
    let finite = || values.iter().enumerate().filter(|(_, v)| v.is_finite());
    let lo = finite().min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i);
    let hi = finite().max_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i);
    lo.into_iter().chain(hi)
}

/// Indices of `values[range]` (absolute) that draw its envelope in `columns` pixel columns: the
/// minimum and maximum of each column's samples, in time order, so every peak stays visible.
/// Every index when there are no more than two per column.
pub fn min_max(values: &[f64], range: std::ops::Range<usize>, columns: usize) -> Vec<usize> {
    let range = range.start.min(values.len())..range.end.min(values.len());
    let len = range.len();
    if len <= 2 * columns.max(1) {
        return range.collect();
    }
    let mut keep = Vec::with_capacity(2 * columns);
    for c in 0..columns {
        let (a, b) = (range.start + c * len / columns, range.start + (c + 1) * len / columns);
        let mut pair: Vec<usize> = extreme_indices(&values[a..b]).map(|i| a + i).collect();
        pair.sort_unstable();
        pair.dedup();
        keep.extend(pair);
    }
    keep
}

/// At most about `max` positions into `frequencies` (ascending, positive), spaced evenly in
/// log frequency like the axis: dense at the low end, thinned where bins crowd a pixel. Every
/// position when there are no more than `max`.
pub fn log_spaced(frequencies: &[f64], max: usize) -> Vec<usize> {
    let len = frequencies.len();
    if len <= max || max < 2 {
        return (0..len).collect();
    }
    let (lo, hi) = (frequencies[0].ln(), frequencies[len - 1].ln());
    let mut keep = Vec::with_capacity(max + 1);
    let mut at = 0;
    for k in 0..max {
        let f = lo + (hi - lo) * k as f64 / (max - 1) as f64;
        while at < len - 1 && frequencies[at].ln() < f {
            at += 1;
        }
        if keep.last() != Some(&at) {
            keep.push(at);
        }
    }
    if keep.last() != Some(&(len - 1)) {
        keep.push(len - 1);
    }
    keep
}

/// A legend label that says how many of how many points are drawn, when not all are:
/// `fitted samples (4,003 of 838,861 drawn)`.
pub fn label(base: &str, drawn: usize, total: usize, what: &str) -> String {
    if drawn >= total {
        base.to_owned()
    } else {
        format!("{base} ({} of {} {what} drawn)", grouped(drawn), grouped(total))
    }
}

/// 838861 as `838,861`.
fn grouped(n: usize) -> String {
    let digits = n.to_string();
    let mut out = String::with_capacity(digits.len() + digits.len() / 3);
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strided_keeps_at_most_max_and_the_extremes() {
        let mut y: Vec<f64> = (0..100_000).map(|i| (i as f64 * 0.01).sin()).collect();
        y[12_345] = 10.0;
        y[54_321] = -7.0;
        let keep = strided(y.len(), 1000, &[&y]);
        assert!(keep.len() <= 1002, "{}", keep.len());
        assert!(keep.contains(&12_345) && keep.contains(&54_321));
        assert!(keep.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(strided(5, 10, &[&y]), vec![0, 1, 2, 3, 4]);
    }

    #[test]
    fn min_max_keeps_every_column_s_peak() {
        let mut y = vec![0.0; 100_000];
        y[777] = 3.0;
        y[99_999] = -2.0;
        let keep = min_max(&y, 0..y.len(), 100);
        assert!(keep.len() <= 200);
        assert!(keep.contains(&777) && keep.contains(&99_999));
        assert_eq!(min_max(&y, 10..20, 100), (10..20).collect::<Vec<_>>());
    }

    #[test]
    fn log_spaced_is_bounded_keeps_both_ends_and_all_low_bins() {
        let f: Vec<f64> = (1..=80_000).map(|l| l as f64 * 6.1e-5).collect();
        let keep = log_spaced(&f, 2000);
        assert!(keep.len() <= 2001, "{}", keep.len());
        assert_eq!((keep[0], *keep.last().unwrap()), (0, f.len() - 1));
        assert_eq!(&keep[..5], &[0, 1, 2, 3, 4]);
    }

    #[test]
    fn labels_say_how_many_are_drawn() {
        assert_eq!(label("fitted", 4003, 838_861, "points"), "fitted (4,003 of 838,861 points drawn)");
        assert_eq!(label("fitted", 10, 10, "points"), "fitted");
    }
}
