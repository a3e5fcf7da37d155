//! Figures of a 2^20-sample record stay small: the scatter and the time history draw a bounded
//! number of points, chosen so the extremes are drawn and the axes are those of every point.

use std::collections::BTreeSet;
use std::path::Path;

use runner_study::plot::scatter::{self, ScatterSet};
use runner_study::plot::time_history::{self, Trace};

const N: usize = 1 << 20;
const BOUND: u64 = 2_000_000;

/// A record with lone extremes at samples no stride of the thinning would hit by chance.
fn record() -> (Vec<f64>, Vec<f64>) {
    let y: Vec<f64> = (0..N).map(|i| (i as f64 * 0.0123).sin() + 0.3 * (i as f64 * 0.000_77).sin()).collect();
    let mut r: Vec<f64> = y.iter().map(|v| 0.4 * v * v * v).collect();
    let mut y = y;
    y[333_331] = 4.0;
    y[777_773] = -3.5;
    r[123_457] = 9.0;
    r[999_983] = -6.0;
    (y, r)
}

fn svg(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

/// The `<circle>` elements of data points (radius 2; the legend's have 3), as written.
fn point_circles(svg: &str) -> BTreeSet<String> {
    svg.split("<circle")
        .skip(1)
        .map(|c| c[..c.find("/>").unwrap()].to_owned())
        .filter(|c| c.contains("r=\"2\""))
        .collect()
}

/// The text of every `<text>` element: title, axis descriptions, tick labels, legend.
fn texts(svg: &str) -> BTreeSet<String> {
    svg.split("<text")
        .skip(1)
        .map(|t| {
            let body = &t[t.find('>').unwrap() + 1..];
            body[..body.find("</text>").unwrap()].trim().to_owned()
        })
        .collect()
}

#[test]
fn a_scatter_of_2_20_points_stays_small_and_draws_its_extremes_on_the_same_axes() {
    let (y, r) = record();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scatter.svg");
    let sets = [ScatterSet { label: "fitted samples", y: &y, residual: &r }];
    scatter::write_svg(&path, "x - C~ y against y", &sets, None, ("y [m]", "x - C~ y [m]")).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    let thinned = svg(&path);
    assert!(size < BOUND, "scatter of {N} points: {size} bytes");
    assert!(thinned.contains("fitted samples (") && thinned.contains(" of 1,048,576 points drawn)"), "legend");

    // The extremes alone span the same range, so the same axes: every circle and tick label of
    // that figure must be in the thinned one.
    let extremes = [333_331, 777_773, 123_457, 999_983];
    let (ye, re): (Vec<f64>, Vec<f64>) = extremes.iter().map(|&i| (y[i], r[i])).unzip();
    let reference = dir.path().join("extremes.svg");
    let only = [ScatterSet { label: "fitted samples", y: &ye, residual: &re }];
    scatter::write_svg(&reference, "x - C~ y against y", &only, None, ("y [m]", "x - C~ y [m]")).unwrap();
    let reference = svg(&reference);
    let (drawn, wanted) = (point_circles(&thinned), point_circles(&reference));
    assert_eq!(wanted.len(), 4);
    assert!(drawn.len() <= 4004, "{} points drawn", drawn.len());
    assert!(wanted.is_subset(&drawn), "extreme points missing: {:?}", wanted.difference(&drawn).collect::<Vec<_>>());
    let ticks = |s: &str| texts(s).into_iter().filter(|t| t.parse::<f64>().is_ok()).collect::<BTreeSet<_>>();
    assert_eq!(ticks(&thinned), ticks(&reference), "axis tick labels");
}

/// The vertical pixel extent of the data lines of one colour (polylines of three points or
/// more: the legend's sample line has two).
fn line_extent(svg: &str, color: &str) -> (i64, i64) {
    let ys: Vec<i64> = svg
        .split("<polyline")
        .skip(1)
        .filter(|p| p.contains(&format!("stroke=\"{color}\"")))
        .map(|p| {
            let at = p.find("points=\"").unwrap() + 8;
            p[at..at + p[at..].find('"').unwrap()]
                .split_whitespace()
                .map(|xy| xy.split(',').nth(1).unwrap().parse().unwrap())
                .collect::<Vec<i64>>()
        })
        .filter(|ys| ys.len() >= 3)
        .flatten()
        .collect();
    (*ys.iter().min().unwrap(), *ys.iter().max().unwrap())
}

#[test]
fn a_time_history_of_2_20_samples_stays_small_and_keeps_its_peaks() {
    let (y, r) = record();
    let fs = 64.0;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("th.svg");
    let window = (0.0, N as f64 / fs);
    let traces =
        [Trace { label: "target", data: &y, dashed: false }, Trace { label: "achieved", data: &r, dashed: false }];
    time_history::write_svg(&path, "y: target against achieved", fs, window, &traces, &[]).unwrap();
    let size = std::fs::metadata(&path).unwrap().len();
    let thinned = svg(&path);
    assert!(size < BOUND, "time history of {N} samples: {size} bytes");
    assert!(thinned.contains("target (") && thinned.contains(" of 1,048,576 samples drawn)"), "legend");

    // Records of only the peaks span the same response range: the same tick labels, and each
    // line reaches its peaks' pixels.
    let (target_peaks, achieved_peaks) = ([4.0, -3.5, 0.0], [9.0, -6.0, 0.0]);
    let reference = dir.path().join("peaks.svg");
    let short = [
        Trace { label: "target", data: &target_peaks, dashed: false },
        Trace { label: "achieved", data: &achieved_peaks, dashed: false },
    ];
    time_history::write_svg(&reference, "y: target against achieved", 3.0, (0.0, 1.0), &short, &[]).unwrap();
    let reference = svg(&reference);
    let y_ticks = |s: &str| {
        // y tick labels are right-anchored; the time axis's are centred
        s.split("<text")
            .skip(1)
            .filter(|t| t.contains("text-anchor=\"end\""))
            .map(|t| {
                let body = &t[t.find('>').unwrap() + 1..];
                body[..body.find("</text>").unwrap()].trim().to_owned()
            })
            .collect::<BTreeSet<_>>()
    };
    assert_eq!(y_ticks(&thinned), y_ticks(&reference), "response axis tick labels");
    for color in ["#1F77B4", "#D62728"] {
        assert_eq!(line_extent(&thinned, color), line_extent(&reference, color), "peaks of the {color} line");
    }
}
