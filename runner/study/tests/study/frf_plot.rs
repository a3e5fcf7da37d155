//! The FRF figure, one for every rig: on a synthetic 2 × 2 matrix with known ill-conditioned
//! bins (one panel per entry with the units in the label, exactly those bins marked on the
//! condition number), and on the Duffing rig's measured 1 × 1 FRF with its fit and the analytic
//! reference (paper Figs. 2 and 5: magnitude, phase, coherence; no condition number).

use crate::frf_support;

use frf_support::*;
use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::circulant_block::PseudoInverse;
use runner_core::frf::{FitConfig, FrfMatrix, FrfMatrixConfig, measure_matrix};
use runner_core::signal::{Band, RandomSpec};
use runner_study::plot::frf::{ChannelLabel, FIT_LABEL, FrfPlot, MARKED_LABEL, RAW_LABEL, REFERENCE_LABEL, write_svg};
use runner_study::study::{DuffingLinear, ReportChannel, ill_conditioned_raw_bins, write_frf_svg};

/// 2 × 2 at fs = 64 Hz, 256 samples (0.25 Hz bins), excited 1–10 Hz; H = a damped mode times a
/// coupled matrix, with the second singular value 10⁻⁴ of the first at `weak` bins (condition
/// 10⁴: the default pseudo-inverse cuts it) and Sxx = I, Syy = H Hᴴ (coherence 1).
fn synthetic(weak: &[usize]) -> FrfMatrix {
    let (fs, n) = (64.0, 256);
    let bins = n / 2 + 1;
    let h = |l: usize| {
        let f = l as f64 * fs / n as f64;
        let mode = Complex64::new(1.0, 0.0) / Complex64::new(1.0 - (f / 3.0).powi(2), 0.1 * f / 3.0);
        let second = if weak.contains(&l) { 1e-4 } else { 0.5 };
        let u = DMatrix::from_row_slice(2, 2, &[1.0, 0.3, -0.3, 1.0]).map(Complex64::from);
        u * DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![mode, mode * second]))
    };
    let syx: Vec<DMatrix<Complex64>> = (0..bins).map(h).collect();
    FrfMatrix {
        fs,
        frame_len: n,
        frames: 10,
        band: Band { lo: 1.0, hi: 10.0 },
        sxx: vec![DMatrix::identity(2, 2); bins],
        syy: syx.iter().map(|h| h * h.adjoint()).collect(),
        syx,
    }
}

#[test]
fn matrix_panels_units_and_marked_bins() {
    let weak = [12, 13, 30];
    let frf = synthetic(&weak);
    let marked = ill_conditioned_raw_bins(&frf, PseudoInverse::default());
    assert_eq!(marked, weak, "the bins whose second singular value the 1e-3 cutoff drops");
    let fit = frf.fit_rational(&FitConfig { num_order: 2, den_order: 2, ..FitConfig::default() }).unwrap();
    let drives =
        [ReportChannel { name: "force_a", unit: Some("N") }, ReportChannel { name: "force_b", unit: Some("N") }];
    let responses =
        [ReportChannel { name: "acc_a", unit: Some("m/s2") }, ReportChannel { name: "acc_b", unit: Some("m/s2") }];
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frf.svg");
    write_frf_svg(&path, &frf, Some(&fit), None, (&drives, &responses), &marked).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
    for caption in ["acc_a / force_a", "acc_a / force_b", "acc_b / force_a", "acc_b / force_b"] {
        assert!(svg.contains(caption), "no panel {caption}");
    }
    for text in ["|H| [(m/s2)/N]", "phase [deg]", FIT_LABEL, MARKED_LABEL, "multiple coherence", "condition number"] {
        assert!(svg.contains(text), "SVG lacks '{text}'");
    }
    // One filled red circle per marked bin, plus the legend's.
    assert_eq!(svg.matches("fill=\"#FF0000\"").count(), weak.len() + 1, "marked bins");

    write_frf_svg(&path, &frf, None, None, (&drives, &responses), &[]).unwrap();
    let plain = std::fs::read_to_string(&path).unwrap();
    assert!(!plain.contains(MARKED_LABEL) && !plain.contains(FIT_LABEL));
    let err = write_frf_svg(&path, &frf, None, None, (&drives[..1], &responses), &[]).unwrap_err().to_string();
    assert!(err.contains("2 × 2") && err.contains("1 input"), "{err}");
}

#[test]
fn one_channel_figure_has_raw_fit_and_analytic_magnitude_and_phase() {
    let cfg = FrfMatrixConfig {
        excitation: RandomSpec::white(0.1, 5.0, 0.1),
        frame_len: 2048,
        frames: 3,
        lead_in: 1,
        seed: 1,
        noise: None,
    };
    let frf = measure_matrix(&mut rig(0.4), &cfg).unwrap();
    let fit = frf.fit_rational(&FitConfig::default()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("frf.svg");
    let reference = |f: f64| DMatrix::from_element(1, 1, h_lin(f));
    let (inputs, outputs) =
        ([ChannelLabel { name: "drive", unit: Some("m") }], [ChannelLabel { name: "y", unit: Some("m") }]);
    let plot = FrfPlot {
        title: "FRF",
        inputs: &inputs,
        outputs: &outputs,
        fit: Some(&fit),
        reference: Some(&reference),
        marked_bins: &[],
    };
    write_svg(&path, &frf, &plot).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
    for text in [RAW_LABEL, FIT_LABEL, REFERENCE_LABEL, "y / drive", "|H| [m/m]", "phase [deg]", "coherence"] {
        assert!(svg.contains(text), "SVG lacks '{text}'");
    }
    assert!(!svg.contains("condition number"), "one entry is its own σ_max and σ_min");
    // Raw H1 solid blue in magnitude and phase, the coherence solid blue too; the fit (red) and
    // the reference (black) dashed: many short segments, in two panels.
    let strokes =
        |color: &str, width: u32| svg.matches(&format!("stroke=\"{color}\" stroke-width=\"{width}\"")).count();
    assert!(strokes("#1F77B4", 1) >= 1, "coherence");
    assert_eq!(strokes("#0000FF", 1), 2, "raw magnitude and phase");
    assert!(strokes("#FF0000", 2) > 50, "fit dashes: {}", strokes("#FF0000", 2));
    assert!(strokes("#000000", 2) > 50, "reference dashes: {}", strokes("#000000", 2));

    // The bundled Duffing's reference through the report's writer.
    let lin = DuffingLinear { m: M, c: C, k: K };
    let channels = (&[ReportChannel { name: "drive", unit: None }][..], &[ReportChannel { name: "y", unit: None }][..]);
    write_frf_svg(&path, &frf, Some(&fit), Some(lin), channels, &[]).unwrap();
    assert!(std::fs::read_to_string(&path).unwrap().contains(REFERENCE_LABEL));
    let bad = write_svg(&dir.path().join("no/such/dir/frf.svg"), &frf, &plot).unwrap_err().to_string();
    assert!(bad.contains("no/such/dir/frf.svg"), "{bad}");
}
