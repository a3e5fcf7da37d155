//! Measurements a study keeps, so that no rig run is repeated: the FRF (a `runner frf` file
//! given with `--frf`, or the study's own in `frf_spectra.json`) and sysid's averaged
//! identification response (`ident_response.csv`), reused on `--resume`. The fits are
//! recomputed from them by the same code (so a resumed study is the uninterrupted one), and
//! `model.json` keeps the fitted FRF model and the identified polynomials for other tools.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

use super::manifest::file_sha256;
use super::method::Method;
use super::setup::{BuiltStrategy, StudySetup};
use crate::error::{Error, Result};
use crate::frf_files::{FrfProvenance, SpectraChannel, read_spectra, write_spectra};
use crate::fs_util::write_atomic;
use crate::record_io::{self, WriteOptions, channel_record};
use runner_core::frf::FrfMatrix;
use runner_core::ident::Polynomial;
use runner_core::iterate::Channels;
use runner_rig::rig::{Rig, RigUnits};
use runner_rig::simulate::FmuSystem;

/// The study's FRF in its directory.
pub const FRF_SPECTRA: &str = "frf_spectra.json";
/// Sysid's averaged identification response in the study's directory.
pub const IDENT_RESPONSE: &str = "ident_response.csv";
/// The fitted FRF model and identified polynomials, for other tools.
pub const MODEL_JSON: &str = "model.json";

/// An FRF read from a file, checked against the rig it is used on.
#[derive(Clone, Debug)]
pub struct KeptFrf {
    pub path: PathBuf,
    pub sha256: String,
    pub frf: Arc<FrfMatrix>,
    pub provenance: FrfProvenance,
}

impl PartialEq for KeptFrf {
    fn eq(&self, other: &KeptFrf) -> bool {
        self.sha256 == other.sha256
    }
}

/// How a periodic-noise FRF was measured, in words, for a spectra file: `frames` frames of
/// `frame_len` samples from `seed`, with the measurement noise (level, seed) when added.
pub fn periodic_measurement(frames: usize, frame_len: usize, seed: u64, noise: Option<(f64, u64)>) -> String {
    format!(
        "{frames} periodic-noise frames of {frame_len} samples (2 lead-in periods), seed {seed} (drive c: stream c){}",
        noise.map(|(level, seed)| format!(", measurement noise {level} seed {seed}")).unwrap_or_default()
    )
}

/// What the FRF of `system` is measured on, for a spectra file.
pub fn provenance(system: &FmuSystem, units: &RigUnits, drive_rms: f64, measurement: String) -> FrfProvenance {
    let rig = system.rig();
    let md = system.fmu().description();
    let channel =
        |name: &str| SpectraChannel { name: name.to_owned(), unit: units.channel(name).and_then(|c| c.unit.clone()) };
    FrfProvenance {
        fmu_model: md.model_name.clone(),
        fmu_guid: md.guid.clone(),
        rig: rig.path.display().to_string(),
        drives: rig.config.drive.iter().map(|c| channel(&c.name)).collect(),
        responses: rig.config.response.iter().map(|c| channel(&c.name)).collect(),
        drive_rms,
        measurement,
    }
}

/// Reads the FRF at `path` for a study of `n`-sample records with `method` on `system`:
/// refused when it was measured on another FMU (GUID), other channels or units, another sample
/// rate, or (inverse, which uses the raw bins) another record length. `what` names the option.
pub fn read_kept_frf(path: &Path, what: &str, system: &FmuSystem, units: &RigUnits) -> Result<KeptFrf> {
    let (frf, provenance) = read_spectra(path)?;
    let expected = self::provenance(system, units, provenance.drive_rms, provenance.measurement.clone());
    let refuse = |why: String| Err(Error::invalid(format!("{what} {}: {why}", path.display())));
    if provenance.fmu_guid != expected.fmu_guid {
        return refuse(format!(
            "measured on FMU '{}' (GUID {}), but the rig's FMU is '{}' (GUID {}); measure the FRF on this rig",
            provenance.fmu_model, provenance.fmu_guid, expected.fmu_model, expected.fmu_guid
        ));
    }
    let describe = |c: &[SpectraChannel]| -> String {
        c.iter()
            .map(|c| format!("{} [{}]", c.name, c.unit.as_deref().unwrap_or("no unit")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (side, stored, now) in
        [("drive", &provenance.drives, &expected.drives), ("response", &provenance.responses, &expected.responses)]
    {
        if stored != now {
            return refuse(format!("its {side} channels are {}, the rig's are {}", describe(stored), describe(now)));
        }
    }
    let fs = system.rig().config.sample_rate;
    if (frf.fs - fs).abs() > 1e-9 * fs {
        return refuse(format!("measured at {} Hz, the rig samples at {fs} Hz", frf.fs));
    }
    Ok(KeptFrf { path: path.to_path_buf(), sha256: file_sha256(path)?, frf: Arc::new(frf), provenance })
}

/// Checks a kept FRF against the study's band and record length.
pub fn check_kept_for(
    kept: &KeptFrf,
    what: &str,
    method: Method,
    setup_band: runner_core::signal::Band,
    n: usize,
) -> Result<()> {
    let frf = &kept.frf;
    let refuse = |why: String| Err(Error::invalid(format!("{what} {}: {why}", kept.path.display())));
    let covers = frf.band.lo <= setup_band.lo * (1.0 + 1e-9) && frf.band.hi >= setup_band.hi * (1.0 - 1e-9);
    if !covers {
        return refuse(format!(
            "measured over {}–{} Hz, which does not cover the study's drive band {}–{} Hz (give --band within it, \
             or measure the FRF over the band)",
            frf.band.lo, frf.band.hi, setup_band.lo, setup_band.hi
        ));
    }
    if method.uses_inverse_estimate() && frf.frame_len != n {
        return refuse(format!(
            "has {}-sample frames; the inverse method uses the raw bins and needs frames of the target's {n} samples",
            frf.frame_len
        ));
    }
    Ok(())
}

/// What a resumed study finds kept in `dir`: its FRF and, for sysid, the identification
/// response (each `None` when absent, as in a directory of an older runner).
pub fn read_kept(
    dir: &Path,
    system: &FmuSystem,
    units: &RigUnits,
    setup: &StudySetup,
) -> Result<(Option<FrfMatrix>, Option<Channels>)> {
    let spectra = dir.join(FRF_SPECTRA);
    let frf = if spectra.exists() {
        Some(Arc::unwrap_or_clone(read_kept_frf(&spectra, "the kept FRF", system, units)?.frf))
    } else {
        None
    };
    let response = dir.join(IDENT_RESPONSE);
    let ident = if setup.method.identifies() && response.exists() {
        let rig = system.rig();
        let names: Vec<&str> = rig.config.response.iter().map(|c| c.name.as_str()).collect();
        let loaded = record_io::read_for_rig(&response, "identification response", rig, units)?;
        Some(loaded.record.columns(&response, &names)?)
    } else {
        None
    };
    Ok((frf, ident))
}

/// A kept identification response must have the identification record's `len` samples (the
/// manifest refuses a resume with another `ident_frame_len` first; this catches a file edited or
/// left by another runner, which would otherwise be fitted with C̃ of the wrong length).
pub fn check_kept_ident(dir: &Path, response: Option<&Channels>, len: usize) -> Result<()> {
    match response.and_then(|r| r.first()).map(Vec::len) {
        Some(got) if got != len => Err(Error::invalid(format!(
            "{}: the kept identification response has {got} samples, this study identifies on {len} (the \
             identification record, ident_frame_len or the target's length); remove the file to measure it again",
            dir.join(IDENT_RESPONSE).display()
        ))),
        _ => Ok(()),
    }
}

/// Keeps the study's measurements in `dir`; the FRF only when it is the study's own (one
/// given by a file stays where it is, named in the manifest).
pub fn write_kept(
    dir: &Path,
    rig: &Rig,
    units: &RigUnits,
    built: &BuiltStrategy,
    own_frf: Option<&FrfProvenance>,
) -> Result<()> {
    if let Some(provenance) = own_frf {
        write_spectra(&built.frf, &dir.join(FRF_SPECTRA), provenance)?;
    }
    if let Some(id) = &built.identification {
        let names: Vec<&str> = rig.config.response.iter().map(|c| c.name.as_str()).collect();
        let record = channel_record(&names, units, rig.config.sample_rate, id.response.clone());
        record_io::write(&dir.join(IDENT_RESPONSE), &record, &WriteOptions::default())?;
    }
    write_model(&dir.join(MODEL_JSON), rig, built)
}

/// Writes `model.json` again after the runs, when the strategy refitted its nonlinearity (the
/// hybrid method): the file then also holds the q its last step used.
pub fn rewrite_refitted_model(dir: &Path, rig: &Rig, built: &BuiltStrategy) -> Result<()> {
    match built.strategy.refitted_nonlinearity() {
        Some(_) => write_model(&dir.join(MODEL_JSON), rig, built),
        None => Ok(()),
    }
}

#[derive(Serialize)]
struct ModelFile<'a> {
    /// What the fit is of: H1, or H1/S with the rig's hold S removed (sysid's continuous plant).
    fit_of: &'static str,
    /// H_ij(s) = Σ bₖ sᵏ / Σ aₖ sᵏ, ascending powers of s in rad/s, denominator monic.
    frf_fit: Vec<FitEntry<'a>>,
    /// Sysid's q_ij(y_j) = Σ cₖ y_jᵏ, ascending powers (none for transformed coordinates).
    nonlinearity: Vec<PolynomialEntry<'a>>,
    /// The hybrid method's q after its last refit (to the identification's points and those of
    /// its first `runs` runs): the model its last step used. Absent for the other methods.
    #[serde(skip_serializing_if = "Option::is_none")]
    nonlinearity_refitted: Option<Refitted<'a>>,
}

#[derive(Serialize)]
struct Refitted<'a> {
    runs: usize,
    polynomials: Vec<PolynomialEntry<'a>>,
}

#[derive(Serialize)]
struct FitEntry<'a> {
    response: &'a str,
    drive: &'a str,
    numerator: Vec<f64>,
    denominator: Vec<f64>,
    residual: f64,
}

#[derive(Serialize)]
struct PolynomialEntry<'a> {
    drive: &'a str,
    response: &'a str,
    coefficients: &'a [f64],
}

fn write_model<'a>(path: &Path, rig: &'a Rig, built: &'a BuiltStrategy) -> Result<()> {
    let (drives, responses) = (&rig.config.drive, &rig.config.response);
    let held = built.identification.as_ref().is_some_and(|id| id.hold.is_some());
    let fit_of = if held { "H1/S, the rig's hold S removed" } else { "H1" };
    let mut file = ModelFile { fit_of, frf_fit: Vec::new(), nonlinearity: Vec::new(), nonlinearity_refitted: None };
    if let Some(fit) = &built.fit {
        for (i, r) in responses.iter().enumerate() {
            for (j, d) in drives.iter().enumerate() {
                let m = fit.entry(i, j);
                file.frf_fit.push(FitEntry {
                    response: &r.name,
                    drive: &d.name,
                    numerator: m.numerator(),
                    denominator: m.denominator(),
                    residual: m.residual(),
                });
            }
        }
    }
    let entries = |polynomial: &dyn Fn(usize, usize) -> Option<&'a Polynomial>| {
        let mut out = Vec::new();
        for (i, d) in drives.iter().enumerate() {
            for (j, r) in responses.iter().enumerate() {
                if let Some(p) = polynomial(i, j) {
                    out.push(PolynomialEntry { drive: &d.name, response: &r.name, coefficients: &p.coefficients });
                }
            }
        }
        out
    };
    if let Some(id) = &built.identification {
        file.nonlinearity = entries(&|i, j| id.polynomial(i, j));
    }
    if let Some((q, runs)) = built.strategy.refitted_nonlinearity() {
        let polynomials = entries(&|i, j| q.terms.get(i)?.get(j)?.as_ref());
        file.nonlinearity_refitted = Some(Refitted { runs, polynomials });
    }
    let text = serde_json::to_string_pretty(&file).map_err(|e| Error::invalid(format!("{}: {e}", path.display())))?;
    write_atomic(path, text.as_bytes())
}
