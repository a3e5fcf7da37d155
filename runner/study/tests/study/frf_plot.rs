//! The FRF plot (paper Figs. 2/5 style) and CSV table are written with the expected content.

use crate::frf_support;

use frf_support::*;
use num_complex::Complex64;
use runner_core::frf::{FitConfig, FrfConfig, fit_rational, measure};
use runner_study::frf_files::write_csv;
use runner_study::plot::frf::{ANALYTIC_LABEL, RAW_LABEL, SMOOTHED_LABEL, write_svg};

#[test]
fn svg_has_raw_smoothed_and_analytic_series_and_csv_has_every_bin() {
    let frf = measure(&mut rig(0.4), &FrfConfig { frames: 3, ..FrfConfig::default() }).unwrap();
    let model = fit_rational(&frf, &FitConfig::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();

    let svg_path = dir.path().join("frf.svg");
    let analytic: &dyn Fn(f64) -> Complex64 = &h_lin;
    write_svg(&svg_path, &frf, Some(&model), Some(analytic), (Some("m"), Some("m"))).unwrap();
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for text in [
        RAW_LABEL,
        SMOOTHED_LABEL,
        ANALYTIC_LABEL,
        "FRF magnitude",
        "FRF phase",
        "coherence",
        "frequency [Hz]",
        "|H| [m/m]",
    ] {
        assert!(svg.contains(&text.replace('&', "&amp;")), "SVG lacks '{text}'");
    }
    // Raw H1 is one solid blue polyline per panel (magnitude, phase; coherence too); the
    // smoothed (red) and analytic (black) curves are dashed: many short segments, in two panels.
    let strokes =
        |color: &str, width: u32| svg.matches(&format!("stroke=\"{color}\" stroke-width=\"{width}\"")).count();
    assert_eq!(strokes("#0000FF", 1), 3, "raw magnitude, raw phase, coherence");
    assert!(strokes("#FF0000", 2) > 50, "smoothed dashes: {}", strokes("#FF0000", 2));
    assert!(strokes("#000000", 2) > 50, "analytic dashes: {}", strokes("#000000", 2));
    let raw_only = dir.path().join("raw.svg");
    write_svg(&raw_only, &frf, None, None, (None, None)).unwrap();
    let svg_raw = std::fs::read_to_string(&raw_only).unwrap();
    assert!(svg_raw.contains(RAW_LABEL) && !svg_raw.contains(SMOOTHED_LABEL) && !svg_raw.contains(ANALYTIC_LABEL));
    assert!(svg_raw.len() < svg.len());

    let csv_path = dir.path().join("frf.csv");
    write_csv(&csv_path, &frf, Some(&model)).unwrap();
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 1024);
    let at_1hz = &rows[31]; // bin 32 = 1 Hz
    assert_eq!(at_1hz[0], 1.0);
    assert!((at_1hz[1] - frf.h1()[32].norm()).abs() < 1e-12 && (at_1hz[3] - model.eval(1.0).norm()).abs() < 1e-12);
    assert!(at_1hz[5] > 0.99 && at_1hz[5] <= 1.0);

    let bad =
        write_svg(&dir.path().join("no/such/dir/frf.svg"), &frf, None, None, (None, None)).unwrap_err().to_string();
    assert!(bad.contains("no/such/dir/frf.svg"), "{bad}");
}
