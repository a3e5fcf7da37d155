//! `fmu-pack <plant>...`: builds each plant crate under `fmu/` in release mode, twice, and writes
//! `models/<plant>.fmu` (FMI 2.0, feature `export`) and `models/<plant>.fmi3.fmu` (FMI 3.0,
//! feature `export-fmi3`) from the same declaration. The `modelDescription.xml` in each archive is
//! read from the built library itself (symbol `fmu_export_model_description`), so code and XML
//! cannot drift apart.
#![deny(unsafe_code)]

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::str::FromStr;

use anyhow::{Context, Result, bail};
use clap::Parser;

#[allow(unsafe_code)]
mod library;

#[derive(Parser)]
#[command(about = "Build plant crates and package them as FMI 2.0 and FMI 3.0 co-simulation FMUs")]
struct Args {
    /// Plant crates (directory names under fmu/); empty means every plant.
    plants: Vec<String>,
    /// Which FMI versions to write: 2 (<plant>.fmu), 3 (<plant>.fmi3.fmu) or both.
    #[arg(long, value_enum, default_value = "both")]
    fmi: Versions,
    /// Output directory for the .fmu files.
    #[arg(long, default_value = "models")]
    out: PathBuf,
    /// Use an already built library instead of running cargo (for tests).
    #[arg(long)]
    no_build: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Versions {
    #[value(name = "2")]
    Two,
    #[value(name = "3")]
    Three,
    Both,
}

/// One FMI version's build: the plant feature, the export target directory and the file name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    fn feature(self) -> &'static str {
        match self {
            Version::Fmi2 => "export",
            Version::Fmi3 => "export-fmi3",
        }
    }

    /// `<plant>.fmu` or `<plant>.fmi3.fmu`: the 2.0 name is the one rig files have always used.
    fn file_name(self, plant: &str) -> String {
        match self {
            Version::Fmi2 => format!("{plant}.fmu"),
            Version::Fmi3 => format!("{plant}.fmi3.fmu"),
        }
    }

    /// Where the library goes in the archive: FMI 3.0 names platforms by tuple (section 2.5.1.1).
    fn binary_entry(self, id: &str) -> String {
        match self {
            Version::Fmi2 => format!("binaries/linux64/{id}.so"),
            Version::Fmi3 => format!("binaries/x86_64-linux/{id}.so"),
        }
    }

    /// The model identifier from the generated XML, checked by the schema crate of the version.
    fn model_identifier(self, xml: &str) -> Result<String> {
        match self {
            Version::Fmi2 => {
                let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(xml)
                    .map_err(|e| anyhow::anyhow!("generated modelDescription.xml does not parse: {e:?}"))?;
                let cs = md.co_simulation.as_ref().context("generated description has no CoSimulation element")?;
                Ok(cs.model_identifier.clone())
            }
            Version::Fmi3 => {
                // Not fmi_schema::fmi3: its 0.8 Float64 has no `unit` attribute and refuses the
                // file. fmpy validates the 3.0 description against the standard's XSD in CI.
                let doc =
                    roxmltree::Document::parse(xml).context("generated FMI 3.0 modelDescription.xml is not XML")?;
                let root = doc.root_element();
                if root.attribute("fmiVersion") != Some("3.0") {
                    bail!("generated description is not FMI 3.0 (fmiVersion {:?})", root.attribute("fmiVersion"));
                }
                let cs = root
                    .children()
                    .find(|n| n.has_tag_name("CoSimulation"))
                    .context("generated description has no CoSimulation element")?;
                Ok(cs.attribute("modelIdentifier").context("CoSimulation has no modelIdentifier")?.to_owned())
            }
        }
    }
}

impl Versions {
    fn list(self) -> &'static [Version] {
        match self {
            Versions::Two => &[Version::Fmi2],
            Versions::Three => &[Version::Fmi3],
            Versions::Both => &[Version::Fmi2, Version::Fmi3],
        }
    }
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root exists")
}

/// Plant crates: directories under fmu/ whose Cargo.toml has a `[package.metadata.fmu]` table.
/// The tooling crates (exporter, C types, this tool) have none.
fn all_plants(root: &Path) -> Result<Vec<String>> {
    let mut plants = Vec::new();
    for entry in std::fs::read_dir(root.join("fmu")).context("reading fmu/")? {
        let entry = entry?;
        let manifest = entry.path().join("Cargo.toml");
        if manifest.exists() && is_plant(&std::fs::read_to_string(&manifest)?) {
            plants.push(entry.file_name().to_string_lossy().into_owned());
        }
    }
    plants.sort();
    Ok(plants)
}

fn is_plant(manifest: &str) -> bool {
    manifest.lines().any(|line| line.trim() == "[package.metadata.fmu]")
}

fn add_dir(
    zip: &mut zip::ZipWriter<File>,
    dir: &Path,
    prefix: &str,
    opts: zip::write::SimpleFileOptions,
) -> Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)?.collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = format!("{prefix}/{}", e.file_name().to_string_lossy());
        if e.path().is_dir() {
            add_dir(zip, &e.path(), &name, opts)?;
        } else {
            zip.start_file(&name, opts)?;
            zip.write_all(&std::fs::read(e.path())?)?;
        }
    }
    Ok(())
}

/// Where the export builds go: a target directory per FMI version. A plant is a cdylib + rlib,
/// whose files cargo names without a hash, so an export build and a plain one (or the other
/// version's) in the same directory overwrite each other's `lib<plant>.{so,rlib}` while both
/// stay "fresh" to cargo.
fn export_target_dir(root: &Path, version: Version) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    target.join(match version {
        Version::Fmi2 => "fmu-export",
        Version::Fmi3 => "fmu-export3",
    })
}

fn pack(root: &Path, plant: &str, version: Version, out_dir: &Path, build: bool) -> Result<PathBuf> {
    let crate_dir = root.join("fmu").join(plant);
    let manifest = std::fs::read_to_string(crate_dir.join("Cargo.toml")).unwrap_or_default();
    if !is_plant(&manifest) {
        bail!("no plant crate fmu/{plant} (available: {})", all_plants(root)?.join(", "));
    }
    let export_target = export_target_dir(root, version);
    if build {
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(["build", "--release", "--lib", "-p", plant, "--features", version.feature(), "--target-dir"])
            .arg(&export_target)
            .current_dir(root)
            .status()
            .context("running cargo")?;
        if !status.success() {
            bail!("cargo build of {plant} failed");
        }
    }
    let lib_path = export_target.join("release").join(format!("lib{}.so", plant.replace('-', "_")));
    let xml = library::model_description(&lib_path)?;
    let id = version.model_identifier(&xml)?;

    std::fs::create_dir_all(out_dir)?;
    let fmu_path = out_dir.join(version.file_name(plant));
    let tmp = out_dir.join(format!(".{}.tmp", version.file_name(plant)));
    let mut zip = zip::ZipWriter::new(File::create(&tmp)?);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", opts)?;
    zip.write_all(xml.as_bytes())?;
    zip.start_file(version.binary_entry(&id), opts)?;
    zip.write_all(&std::fs::read(&lib_path)?)?;
    for folder in ["resources", "documentation"] {
        let dir = crate_dir.join(folder);
        if dir.is_dir() {
            add_dir(&mut zip, &dir, folder, opts)?;
        }
    }
    zip.finish()?;
    std::fs::rename(&tmp, &fmu_path)?;
    Ok(fmu_path)
}

fn main() -> Result<()> {
    let args = Args::parse();
    let root = workspace_root();
    let plants = if args.plants.is_empty() { all_plants(&root)? } else { args.plants.clone() };
    let out = if args.out.is_absolute() { args.out.clone() } else { std::env::current_dir()?.join(&args.out) };
    for p in &plants {
        for &version in args.fmi.list() {
            let path = pack(&root, p, version, &out, !args.no_build).with_context(|| format!("packaging {p}"))?;
            println!("wrote {}", path.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plants_are_the_crates_with_fmu_metadata() {
        let plants = all_plants(&workspace_root()).unwrap();
        assert_eq!(plants, ["bouc_wen", "duffing", "quarter_car", "scripted_rig", "two_actuator"]);
        assert!(!is_plant("[package]\nname = \"fmu-export\"\n# [package.metadata.fmu]\n"));
    }
}
