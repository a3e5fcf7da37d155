//! The FRF spectra file (`*.frf.json`): a measured FRF matrix (1 × 1 on one channel) kept for
//! reuse by `runner iterate --frf`, rhai and a resumed study, with what it was measured on, so
//! that a reuse on another FMU, channel set or sample rate is refused rather than inverted.
//!
//! JSON, because it holds long arrays compactly and every f64 round-trips exactly (shortest
//! representation out, correctly rounded parsing in). Only the excited bins are stored: every
//! use of the FRF (H1, coherence, fit, inverse estimate) reads those alone.

use std::path::Path;

use nalgebra::DMatrix;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::fs_util::write_atomic;
use runner_core::frf::FrfMatrix;
use runner_core::signal::Band;

/// The `format` line every spectra file starts with.
pub const SPECTRA_FORMAT: &str = "rig-iteration FRF spectra, version 1";

/// What an FRF was measured on and how: checked before a reuse, shown in reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrfProvenance {
    pub fmu_model: String,
    pub fmu_guid: String,
    /// The rig file the FRF was measured with.
    pub rig: String,
    pub drives: Vec<SpectraChannel>,
    pub responses: Vec<SpectraChannel>,
    /// Drive rms per channel of the excitation.
    pub drive_rms: f64,
    /// How it was measured, in words (excitation, frames, seed, noise).
    pub measurement: String,
}

/// A channel's name and unit as the FRF's rows and columns are in.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpectraChannel {
    pub name: String,
    pub unit: Option<String>,
}

#[derive(Serialize, Deserialize)]
struct SpectraFile {
    format: String,
    provenance: FrfProvenance,
    sample_rate: f64,
    frame_len: usize,
    frames: usize,
    band: [f64; 2],
    /// The first stored bin; bins first_bin.. follow in order (the band's bins).
    first_bin: usize,
    /// Per bin, ⟨X Xᴴ⟩, ⟨Y Xᴴ⟩ and ⟨Y Yᴴ⟩ row-major as re, im pairs.
    sxx: Vec<Vec<f64>>,
    syx: Vec<Vec<f64>>,
    syy: Vec<Vec<f64>>,
}

fn flat(m: &DMatrix<Complex64>) -> Vec<f64> {
    let mut v = Vec::with_capacity(2 * m.len());
    for i in 0..m.nrows() {
        for j in 0..m.ncols() {
            v.extend([m[(i, j)].re, m[(i, j)].im]);
        }
    }
    v
}

/// Writes the excited bins of `frf` with `provenance` (atomically).
pub fn write_spectra(frf: &FrfMatrix, path: &Path, provenance: &FrfProvenance) -> Result<()> {
    let bins = frf.band_bins();
    let file = SpectraFile {
        format: SPECTRA_FORMAT.to_owned(),
        provenance: provenance.clone(),
        sample_rate: frf.fs,
        frame_len: frf.frame_len,
        frames: frf.frames,
        band: [frf.band.lo, frf.band.hi],
        first_bin: *bins.start(),
        sxx: bins.clone().map(|l| flat(&frf.sxx[l])).collect(),
        syx: bins.clone().map(|l| flat(&frf.syx[l])).collect(),
        syy: bins.map(|l| flat(&frf.syy[l])).collect(),
    };
    let text = serde_json::to_string(&file).map_err(|e| Error::invalid(format!("{}: {e}", path.display())))?;
    write_atomic(path, text.as_bytes())
}

/// Reads a spectra file, checking its format and that every matrix has the size its
/// channels say; bins outside the stored band are zero.
pub fn read_spectra(path: &Path) -> Result<(FrfMatrix, FrfProvenance)> {
    let bad = |message: String| Error::Config { path: path.to_path_buf(), line: None, column: None, message };
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let file: SpectraFile = serde_json::from_str(&text).map_err(|e| Error::Config {
        path: path.to_path_buf(),
        line: Some(e.line()),
        column: Some(e.column()),
        message: format!("not an FRF spectra file (`runner frf` writes them): {e}"),
    })?;
    if file.format != SPECTRA_FORMAT {
        return Err(bad(format!("format is '{}', this runner reads '{SPECTRA_FORMAT}'", file.format)));
    }
    let band = Band::new(file.band[0], file.band[1]).map_err(|e| bad(e.to_string()))?;
    if !(file.sample_rate > 0.0 && file.sample_rate.is_finite()) || file.frame_len < 4 || file.frames == 0 {
        return Err(bad(format!(
            "sample rate {} Hz, frame length {}, {} frames: not a measurement",
            file.sample_rate, file.frame_len, file.frames
        )));
    }
    let expected = band.bins(file.frame_len, file.sample_rate);
    let stored = file.sxx.len();
    if *expected.start() != file.first_bin || expected.clone().count() != stored {
        return Err(bad(format!(
            "holds {stored} bins from bin {}, but band {}–{} Hz of a {}-sample frame at {} Hz has bins {}..={}",
            file.first_bin,
            band.lo,
            band.hi,
            file.frame_len,
            file.sample_rate,
            expected.start(),
            expected.end()
        )));
    }
    let (n_in, n_out) = (file.provenance.drives.len(), file.provenance.responses.len());
    if n_in == 0 || n_out == 0 {
        return Err(bad("names no drive or no response channel".into()));
    }
    let n_bins = file.frame_len / 2 + 1;
    let matrices = |name: &str, rows: usize, cols: usize, data: &[Vec<f64>]| -> Result<Vec<DMatrix<Complex64>>> {
        if data.len() != stored {
            return Err(bad(format!("{name} holds {} bins, sxx {stored}", data.len())));
        }
        let mut all = vec![DMatrix::zeros(rows, cols); n_bins];
        for (k, values) in data.iter().enumerate() {
            if values.len() != 2 * rows * cols || values.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "{name} at bin {} must be {} finite numbers ({rows} × {cols} complex), got {}",
                    file.first_bin + k,
                    2 * rows * cols,
                    values.len()
                )));
            }
            all[file.first_bin + k] = DMatrix::from_fn(rows, cols, |i, j| {
                let at = 2 * (i * cols + j);
                Complex64::new(values[at], values[at + 1])
            });
        }
        Ok(all)
    };
    let frf = FrfMatrix {
        fs: file.sample_rate,
        frame_len: file.frame_len,
        frames: file.frames,
        band,
        sxx: matrices("sxx", n_in, n_in, &file.sxx)?,
        syx: matrices("syx", n_out, n_in, &file.syx)?,
        syy: matrices("syy", n_out, n_out, &file.syy)?,
    };
    Ok((frf, file.provenance))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn provenance() -> FrfProvenance {
        let ch = |n: &str| SpectraChannel { name: n.into(), unit: Some("m".into()) };
        FrfProvenance {
            fmu_model: "duffing".into(),
            fmu_guid: "{g}".into(),
            rig: "models/duffing.yaml".into(),
            drives: vec![ch("x")],
            responses: vec![ch("y"), ch("z")],
            drive_rms: 0.1,
            measurement: "10 periodic frames".into(),
        }
    }

    fn matrix() -> FrfMatrix {
        let (n, fs) = (64, 16.0);
        let band = Band { lo: 1.0, hi: 4.0 };
        let at = |l: usize, r: usize, c: usize, k: f64| {
            (0..=n / 2)
                .map(|_| {
                    DMatrix::from_fn(r, c, |i, j| Complex64::new(k * (l + i) as f64 / 3.0, -(j as f64) * 0.1 + 1e-17))
                })
                .collect::<Vec<_>>()
        };
        FrfMatrix {
            fs,
            frame_len: n,
            frames: 10,
            band,
            sxx: at(1, 1, 1, 1.0),
            syx: at(2, 2, 1, 0.7),
            syy: at(3, 2, 2, 0.3),
        }
    }

    #[test]
    fn band_bins_round_trip_exactly_and_the_rest_is_zero() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.frf.json");
        let frf = matrix();
        write_spectra(&frf, &path, &provenance()).unwrap();
        let (back, prov) = read_spectra(&path).unwrap();
        assert_eq!(prov, provenance());
        for l in frf.band_bins() {
            assert_eq!(back.sxx[l], frf.sxx[l]);
            assert_eq!(back.syx[l], frf.syx[l]);
            assert_eq!(back.syy[l], frf.syy[l]);
        }
        assert_eq!(back.syx[0], DMatrix::zeros(2, 1));
        assert_eq!((back.fs, back.frame_len, back.frames, back.band), (frf.fs, frf.frame_len, frf.frames, frf.band));
    }

    #[test]
    fn damaged_files_are_refused_with_the_file_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.frf.json");
        std::fs::write(&path, "time [s],y [m]\n0,1\n").unwrap();
        let e = read_spectra(&path).err().unwrap().to_string();
        assert!(e.contains("a.frf.json") && e.contains("not an FRF spectra file"), "{e}");
        write_spectra(&matrix(), &path, &provenance()).unwrap();
        let text = std::fs::read_to_string(&path).unwrap().replacen("\"syy\":[[", "\"syy\":[[1,", 1);
        std::fs::write(&path, text).unwrap();
        let e = read_spectra(&path).err().unwrap().to_string();
        assert!(e.contains("syy at bin 4 must be 8 finite numbers (2 × 2 complex), got 9"), "{e}");
    }
}
