//! The FRF as a CSV table: one row per DFT bin above DC.

use std::path::Path;

use crate::error::{Error, Result};
use runner_core::frf::{Frf, RationalModel};

/// Writes columns `frequency_hz, raw_magnitude, raw_phase_deg, [smoothed_magnitude,
/// smoothed_phase_deg,] coherence, excited` for bins 1..=N/2. Raw is H1; phases are wrapped to
/// (−180°, 180°]; the smoothed columns appear only when a model is given. `excited` is 1 at the
/// bins the excitation band drove and 0 elsewhere, where H1 is a ratio of rounding residues
/// (values up to 1e13 are seen there) and no estimate: a reader must not take it for one.
pub fn write_csv(path: &Path, frf: &Frf, model: Option<&RationalModel>) -> Result<()> {
    let io_err = |e: csv::Error| Error::io(path, std::io::Error::other(e.to_string()));
    let mut writer = csv::Writer::from_path(path).map_err(io_err)?;
    let mut header = vec!["frequency_hz", "raw_magnitude", "raw_phase_deg"];
    if model.is_some() {
        header.extend(["smoothed_magnitude", "smoothed_phase_deg"]);
    }
    header.extend(["coherence", "excited"]);
    writer.write_record(&header).map_err(io_err)?;
    let (h1, coherence) = (frf.h1(), frf.coherence());
    let excited = |l: usize| frf.band.is_none_or(|b| b.bins(frf.frame_len, frf.fs).contains(&l));
    for l in 1..frf.n_bins() {
        let f = frf.frequency(l);
        let mut row = vec![f, h1[l].norm(), h1[l].arg().to_degrees()];
        if let Some(model) = model {
            let hs = model.eval(f);
            row.extend([hs.norm(), hs.arg().to_degrees()]);
        }
        row.extend([coherence[l], if excited(l) { 1.0 } else { 0.0 }]);
        writer.write_record(row.iter().map(|v| v.to_string())).map_err(io_err)?;
    }
    writer.flush().map_err(|e| Error::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    #[test]
    fn writes_header_and_one_row_per_bin() {
        let n = 8;
        let frf = Frf {
            fs: 8.0,
            frame_len: n,
            frames: 1,
            band: None,
            sxx: vec![1.0; n / 2 + 1],
            syy: vec![4.0; n / 2 + 1],
            sxy: vec![Complex64::new(0.0, -2.0); n / 2 + 1],
        };
        let model = RationalModel::from_coefficients(&[1.0], &[1.0, 1.0]).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frf.csv");
        write_csv(&path, &frf, Some(&model)).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "frequency_hz,raw_magnitude,raw_phase_deg,smoothed_magnitude,smoothed_phase_deg,coherence,excited"
        );
        assert_eq!(lines.len(), 1 + n / 2);
        let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(&first[..3], &[1.0, 2.0, -90.0]);
        let expected = Complex64::new(1.0, 0.0) / Complex64::new(1.0, 2.0 * std::f64::consts::PI);
        assert!((first[3] - expected.norm()).abs() < 1e-12);
        assert_eq!((first[5], first[6]), (1.0, 1.0), "no band given: every bin counts as excited");
        write_csv(&path, &frf, None).unwrap();
        assert!(
            std::fs::read_to_string(&path)
                .unwrap()
                .starts_with("frequency_hz,raw_magnitude,raw_phase_deg,coherence,excited\n")
        );
        let err = write_csv(&dir.path().join("missing/frf.csv"), &frf, None).unwrap_err().to_string();
        assert!(err.contains("missing/frf.csv"), "{err}");
    }
}
