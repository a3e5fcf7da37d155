//! An imported FMU (FMI 2.0 or 3.0, as its description says): the archive checked and extracted once per process, the library loaded
//! and bound (in this process, or in an isolated host given the extracted [`FmuFile`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::archive::{Archive, MODEL_DESCRIPTION};
use super::binding::Functions;
use super::binding3::Functions3;
use super::callbacks::{LogVerbosity, log_verbosity};
use super::description::ModelDescription;
use super::extraction::{self, Extraction};
use super::inflight::{self, Call};
use super::instance::{Api, Instance};
use crate::error::{Error, Result};

/// Keeps the library loaded and its extraction directory alive while instances exist.
pub(super) struct Loaded {
    /// The bound functions of the FMU's FMI version.
    pub api: Api,
    /// Whether the FMU is FMI 3.0, for the names of its functions and statuses.
    pub fmi3: bool,
    /// FMI 2.0: the `file://` URI of `resources/`; FMI 3.0: its native path with a trailing `/`.
    pub resource_uri: String,
    _dir: Option<Arc<Extraction>>,
}

/// An FMU archive checked and extracted, its library not loaded: what the parent of an
/// isolated host holds, and what either process loads.
#[derive(Clone, Debug)]
pub struct FmuFile {
    path: PathBuf,
    description: ModelDescription,
    /// The extracted archive's root.
    root: PathBuf,
    /// `None` in a host process, whose parent owns the directory.
    extraction: Option<Arc<Extraction>>,
}

impl FmuFile {
    /// Checks every archive entry name, the model description and the binary, then extracts
    /// the archive into a private temporary directory (once per archive per process).
    pub fn open(path: &Path) -> Result<FmuFile> {
        let import = |message: String| Error::Import { path: path.to_owned(), message };
        let mut archive = Archive::open(path).map_err(import)?;
        let xml = archive.read_small(MODEL_DESCRIPTION).map_err(import)?;
        let description = ModelDescription::parse_bytes(&xml).map_err(import)?;
        if log_verbosity() > LogVerbosity::Quiet {
            for warning in &description.warnings {
                eprintln!("warning: FMU '{}': {warning}", path.display());
            }
        }
        let binary = binary_entry(&description);
        if !archive.contains(&binary) {
            return Err(import(format!(
                "no {binary} in the archive: the FMU has no binary for this platform ({})",
                platform(&description)
            )));
        }
        let extraction = extraction::extract(path, |root| archive.extract_to(root)).map_err(import)?;
        Ok(FmuFile {
            path: path.to_owned(),
            description,
            root: extraction.root().to_owned(),
            extraction: Some(extraction),
        })
    }

    /// An archive another process extracted into `root` (an isolated host's view).
    pub fn extracted(path: &Path, root: &Path) -> Result<FmuFile> {
        let import = |message: String| Error::Import { path: path.to_owned(), message };
        let xml_path = root.join(MODEL_DESCRIPTION);
        let xml = std::fs::read(&xml_path).map_err(|e| import(format!("cannot read {}: {e}", xml_path.display())))?;
        let description = ModelDescription::parse_bytes(&xml).map_err(import)?;
        Ok(FmuFile { path: path.to_owned(), description, root: root.to_owned(), extraction: None })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The extracted archive.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The private directory the extraction sits in, if this process owns it.
    pub fn private_dir(&self) -> Option<&Path> {
        self.extraction.as_deref().map(Extraction::dir)
    }

    /// The name used in messages: the file name of the archive.
    pub fn name(&self) -> String {
        file_name(&self.path)
    }
}

fn file_name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| path.display().to_string())
}

/// An FMI 2.0 or 3.0 co-simulation FMU ready to instantiate.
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

/// The platform directory under `binaries/`: FMI 2.0 names it `linux64`, FMI 3.0 by the
/// platform tuple `x86_64-linux` (FMI 3.0 section 2.5.1.1).
fn platform(md: &ModelDescription) -> &'static str {
    if md.is_fmi3() { "x86_64-linux" } else { "linux64" }
}

/// Where the shared library of a model sits in the archive for this platform.
pub fn binary_entry(md: &ModelDescription) -> String {
    format!("binaries/{}/{}.so", platform(md), md.model_identifier)
}

impl Fmu {
    /// Checks and extracts the archive (see [`FmuFile::open`]) and binds all required functions.
    pub fn open(path: &Path) -> Result<Fmu> {
        Fmu::load(FmuFile::open(path)?)
    }

    /// Loads the library of an extracted archive into this process and binds all required
    /// functions of its FMI version.
    pub fn load(file: FmuFile) -> Result<Fmu> {
        let import = |message: String| Error::Import { path: file.path.clone(), message };
        let binary = file.root.join(binary_entry(&file.description));
        let fmi3 = file.description.is_fmi3();
        let api = {
            let _busy = inflight::busy(Call::Load, 0.0);
            if fmi3 {
                Api::Fmi3(Functions3::load(&binary).map_err(import)?)
            } else {
                Api::Fmi2(Functions::load(&binary).map_err(import)?)
            }
        };
        let resources = file.root.join("resources");
        let resource_uri = if fmi3 {
            format!("{}/", resources.display())
        } else {
            url::Url::from_directory_path(&resources)
                .map_err(|()| import(format!("cannot form a file URI for {}", resources.display())))?
                .to_string()
        };
        let loaded = Loaded { api, fmi3, resource_uri, _dir: file.extraction };
        Ok(Fmu { path: file.path, description: file.description, loaded: Arc::new(loaded) })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn description(&self) -> &ModelDescription {
        &self.description
    }

    /// The name used in messages: the file name of the archive.
    pub fn name(&self) -> String {
        file_name(&self.path)
    }

    /// A new co-simulation instance; `echo_log` prints the FMU's warnings and errors to stderr.
    pub fn instantiate(&self, instance_name: &str, echo_log: bool) -> Result<Instance> {
        Instance::new(self.loaded.clone(), &self.name(), instance_name, &self.description.guid, echo_log)
    }
}
