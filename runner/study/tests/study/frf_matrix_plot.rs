//! The FRF-matrix figure on a synthetic matrix with known ill-conditioned bins: one panel per
//! entry with the units in the label, and exactly those bins marked on the condition number.

use nalgebra::DMatrix;
use num_complex::Complex64;
use runner_core::circulant_block::PseudoInverse;
use runner_core::frf::{FitConfig, FrfMatrix};
use runner_core::signal::Band;
use runner_study::plot::frf_matrix::{FIT_LABEL, MARKED_LABEL};
use runner_study::study::{ReportChannel, ill_conditioned_raw_bins, write_frf_matrix_svg};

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
fn panels_units_and_marked_bins() {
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
    write_frf_matrix_svg(&path, &frf, Some(&fit), &drives, &responses, &marked).unwrap();
    let svg = std::fs::read_to_string(&path).unwrap();
    roxmltree::Document::parse(&svg).expect("well-formed SVG");
    for caption in ["acc_a / force_a", "acc_a / force_b", "acc_b / force_a", "acc_b / force_b"] {
        assert!(svg.contains(caption), "no panel {caption}");
    }
    assert!(svg.contains("|H| [(m/s2)/N]") && svg.contains(FIT_LABEL) && svg.contains(MARKED_LABEL));
    // One filled red circle per marked bin, plus the legend's.
    assert_eq!(svg.matches("fill=\"#FF0000\"").count(), weak.len() + 1, "marked bins");

    write_frf_matrix_svg(&path, &frf, None, &drives, &responses, &[]).unwrap();
    let plain = std::fs::read_to_string(&path).unwrap();
    assert!(!plain.contains(MARKED_LABEL) && !plain.contains(FIT_LABEL));
    let err = write_frf_matrix_svg(&path, &frf, None, &drives[..1], &responses, &[]).unwrap_err().to_string();
    assert!(err.contains("2 × 2") && err.contains("1 input"), "{err}");
}
