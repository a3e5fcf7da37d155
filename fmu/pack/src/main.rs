//! `fmu-pack <plant>...`: builds each plant crate under `fmu/` in release mode and writes
//! `models/<plant>.fmu`. The `modelDescription.xml` in the archive is read from the built
//! library itself (symbol `fmu_export_model_description`), so code and XML cannot drift apart.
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
#[command(about = "Build plant crates and package them as FMI 2.0 co-simulation FMUs")]
struct Args {
    /// Plant crates (directory names under fmu/); empty means every plant.
    plants: Vec<String>,
    /// Output directory for the .fmu files.
    #[arg(long, default_value = "models")]
    out: PathBuf,
    /// Use an already built library instead of running cargo (for tests).
    #[arg(long)]
    no_build: bool,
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

/// Where the `export` builds go: a target directory of their own. A plant is a cdylib + rlib,
/// whose files cargo names without a hash, so an export build and a plain one in the same
/// directory overwrite each other's `lib<plant>.{so,rlib}` while both stay "fresh" to cargo.
fn export_target_dir(root: &Path) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    target.join("fmu-export")
}

fn pack(root: &Path, plant: &str, out_dir: &Path, build: bool) -> Result<PathBuf> {
    let crate_dir = root.join("fmu").join(plant);
    let manifest = std::fs::read_to_string(crate_dir.join("Cargo.toml")).unwrap_or_default();
    if !is_plant(&manifest) {
        bail!("no plant crate fmu/{plant} (available: {})", all_plants(root)?.join(", "));
    }
    let export_target = export_target_dir(root);
    if build {
        let status = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args(["build", "--release", "--lib", "-p", plant, "--features", "export", "--target-dir"])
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
    let md = fmi_schema::fmi2::Fmi2ModelDescription::from_str(&xml)
        .map_err(|e| anyhow::anyhow!("generated modelDescription.xml does not parse: {e:?}"))?;
    let cs = md.co_simulation.as_ref().context("generated description has no CoSimulation element")?;
    let id = &cs.model_identifier;

    std::fs::create_dir_all(out_dir)?;
    let fmu_path = out_dir.join(format!("{plant}.fmu"));
    let tmp = out_dir.join(format!(".{plant}.fmu.tmp"));
    let mut zip = zip::ZipWriter::new(File::create(&tmp)?);
    let opts = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    zip.start_file("modelDescription.xml", opts)?;
    zip.write_all(xml.as_bytes())?;
    zip.start_file(format!("binaries/linux64/{id}.so"), opts)?;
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
        let path = pack(&root, p, &out, !args.no_build).with_context(|| format!("packaging {p}"))?;
        println!("wrote {}", path.display());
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
