//! An imported FMU: the archive checked and extracted once, the library loaded and bound.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::archive::{Archive, MODEL_DESCRIPTION};
use super::binding::Functions;
use super::callbacks::{LogVerbosity, log_verbosity};
use super::description::ModelDescription;
use super::instance::Instance;
use crate::error::{Error, Result};

/// Keeps the library loaded and its extraction directory alive while instances exist.
pub(super) struct Loaded {
    pub functions: Functions,
    pub resource_uri: String,
    _dir: tempfile::TempDir,
}

/// An FMI 2.0 co-simulation FMU ready to instantiate.
pub struct Fmu {
    path: PathBuf,
    description: ModelDescription,
    loaded: Arc<Loaded>,
}

/// What `runner info` shows: the model description and the binaries in the archive.
pub struct Inspection {
    pub description: ModelDescription,
    /// Archive entries under `binaries/`.
    pub binaries: Vec<String>,
}

/// Reads and validates the model description without extracting or loading anything.
pub fn inspect(path: &Path) -> Result<Inspection> {
    let import = |message: String| Error::Import { path: path.to_owned(), message };
    let mut archive = Archive::open(path).map_err(import)?;
    let xml = archive.read_small(MODEL_DESCRIPTION).map_err(import)?;
    let description = ModelDescription::parse_bytes(&xml).map_err(import)?;
    let binaries =
        archive.names().filter(|n| n.starts_with("binaries/") && !n.ends_with('/')).map(str::to_owned).collect();
    Ok(Inspection { description, binaries })
}

/// Where the shared library of a model sits in the archive for this platform.
pub fn binary_entry(model_identifier: &str) -> String {
    format!("binaries/linux64/{model_identifier}.so")
}

impl Fmu {
    /// Checks every archive entry name, the model description and the binary, then extracts
    /// the archive into a private temporary directory and binds all 34 functions.
    pub fn open(path: &Path) -> Result<Fmu> {
        let import = |message: String| Error::Import { path: path.to_owned(), message };
        let mut archive = Archive::open(path).map_err(import)?;
        let xml = archive.read_small(MODEL_DESCRIPTION).map_err(import)?;
        let description = ModelDescription::parse_bytes(&xml).map_err(import)?;
        if log_verbosity() > LogVerbosity::Quiet {
            for warning in &description.warnings {
                eprintln!("warning: FMU '{}': {warning}", path.display());
            }
        }
        let binary = binary_entry(&description.model_identifier);
        if !archive.contains(&binary) {
            return Err(import(format!(
                "no {binary} in the archive: the FMU has no binary for this platform (linux64)"
            )));
        }
        let dir = tempfile::Builder::new()
            .prefix("runner-fmu-")
            .tempdir()
            .map_err(|e| import(format!("cannot create a temporary directory: {e}")))?;
        archive.extract_to(dir.path()).map_err(import)?;
        let functions = Functions::load(&dir.path().join(&binary)).map_err(import)?;
        let resources = dir.path().join("resources");
        let resource_uri = url::Url::from_directory_path(&resources)
            .map_err(|()| import(format!("cannot form a file URI for {}", resources.display())))?
            .to_string();
        Ok(Fmu { path: path.to_owned(), description, loaded: Arc::new(Loaded { functions, resource_uri, _dir: dir }) })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The name used in messages: the file name of the archive.
    pub fn name(&self) -> String {
        self.path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.path.display().to_string())
    }

    /// A new co-simulation instance; `echo_log` prints the FMU's warnings and errors to stderr.
    pub fn instantiate(&self, instance_name: &str, echo_log: bool) -> Result<Instance> {
        Instance::new(self.loaded.clone(), &self.name(), instance_name, &self.description.guid, echo_log)
    }
}
