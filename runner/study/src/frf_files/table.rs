//! The FRF as a CSV table for other tools: one row per excited bin, any channel count.

use std::path::Path;

use crate::error::Result;
use runner_core::frf::{FrfMatrix, RationalMatrix};

/// Writes `frequency [Hz]`, then per (output, input) entry `|H o/i|` and `phase o/i [deg]` of
/// H1 (and `|fit o/i|`, `fit phase o/i [deg]` of the rational fit when given), then
/// `coherence o` (multiple coherence) per output and `condition` (σ_max/σ_min of H1), at every
/// excited bin: outside the band H1 is a ratio of rounding residues, no estimate. Phases are
/// wrapped to (−180°, 180°].
pub fn write_csv(
    path: &Path,
    frf: &FrfMatrix,
    fit: Option<&RationalMatrix>,
    inputs: &[String],
    outputs: &[String],
) -> Result<()> {
    let mut header = vec!["frequency [Hz]".to_owned()];
    for o in outputs {
        for i in inputs {
            header.push(format!("|H {o}/{i}|"));
            header.push(format!("phase {o}/{i} [deg]"));
            if fit.is_some() {
                header.push(format!("|fit {o}/{i}|"));
                header.push(format!("fit phase {o}/{i} [deg]"));
            }
        }
    }
    header.extend(outputs.iter().map(|o| format!("coherence {o}")));
    header.push("condition".to_owned());
    let mut text = header.join(",");
    text.push('\n');
    for l in frf.band_bins() {
        let Some(h) = frf.h1_at(l) else { continue };
        let f = frf.frequency(l);
        let fitted = fit.map(|m| m.eval(f));
        let mut row = vec![format!("{f:e}")];
        for o in 0..outputs.len() {
            for i in 0..inputs.len() {
                let entry = std::iter::once(h[(o, i)]).chain(fitted.as_ref().map(|m| m[(o, i)]));
                row.extend(entry.flat_map(|z| [format!("{:e}", z.norm()), format!("{:e}", z.arg().to_degrees())]));
            }
        }
        row.extend((0..outputs.len()).map(|o| format!("{:e}", frf.multiple_coherence(o, l))));
        row.push(format!("{:e}", frf.condition(l)));
        text.push_str(&row.join(","));
        text.push('\n');
    }
    crate::fs_util::write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use num_complex::Complex64;
    use runner_core::frf::RationalModel;
    use runner_core::signal::Band;

    #[test]
    fn writes_header_and_one_row_per_excited_bin() {
        let n = 8;
        let one = |z: Complex64| DMatrix::from_element(1, 1, z);
        let frf = FrfMatrix {
            fs: 8.0,
            frame_len: n,
            frames: 1,
            band: Band::new(1.0, 3.0).unwrap(),
            sxx: vec![one(Complex64::new(1.0, 0.0)); n / 2 + 1],
            syx: vec![one(Complex64::new(0.0, -2.0)); n / 2 + 1],
            syy: vec![one(Complex64::new(4.0, 0.0)); n / 2 + 1],
        };
        let model = RationalModel::from_coefficients(&[1.0], &[1.0, 1.0]).unwrap();
        let fit = RationalMatrix { rows: 1, cols: 1, models: vec![model] };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("frf.csv");
        let names = |n: &str| vec![n.to_owned()];
        write_csv(&path, &frf, Some(&fit), &names("drive"), &names("y")).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "frequency [Hz],|H y/drive|,phase y/drive [deg],|fit y/drive|,fit phase y/drive [deg],coherence y,condition"
        );
        assert_eq!(lines.len(), 1 + 3, "bins 1, 2 and 3 Hz");
        let first: Vec<f64> = lines[1].split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(&first[..3], &[1.0, 2.0, -90.0]);
        let expected = Complex64::new(1.0, 0.0) / Complex64::new(1.0, 2.0 * std::f64::consts::PI);
        assert!((first[3] - expected.norm()).abs() < 1e-12);
        assert_eq!((first[5], first[6]), (1.0, 1.0));
        write_csv(&path, &frf, None, &names("drive"), &names("y")).unwrap();
        assert!(
            std::fs::read_to_string(&path)
                .unwrap()
                .starts_with("frequency [Hz],|H y/drive|,phase y/drive [deg],coherence y,condition\n")
        );
        let err = write_csv(&dir.path().join("missing/frf.csv"), &frf, None, &names("drive"), &names("y"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("missing"), "{err}");
    }
}
