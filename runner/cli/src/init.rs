//! `runner init <fmu>`: a commented rig file from the FMU's model description (see
//! `rig::skeleton`), without extracting or loading the binary.

use std::path::{Component, Path, PathBuf};

use clap::Args;

use runner_rig::fmu;
use runner_rig::rig::skeleton;
use runner_study::error::{Error, Result};

#[derive(Debug, Args)]
pub struct InitArgs {
    /// The .fmu archive.
    pub fmu: PathBuf,
    /// Rig YAML to write (default: beside the FMU, with the extension .yaml).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Overwrite the output file if it exists.
    #[arg(long)]
    pub force: bool,
}

pub fn run(args: &InitArgs, quiet: bool) -> Result<()> {
    let inspection = fmu::inspect(&args.fmu)?;
    let md = &inspection.description;
    let out = args.out.clone().unwrap_or_else(|| args.fmu.with_extension("yaml"));
    if out.exists() && !args.force {
        return Err(Error::invalid(format!("{} exists; pass --force to overwrite it", out.display())));
    }
    let text = skeleton(md, &relative_to_file(&args.fmu, &out));
    std::fs::write(&out, text).map_err(|e| Error::io(&out, e))?;
    if !quiet {
        for w in &md.warnings {
            eprintln!("warning: FMU '{}': {w}", args.fmu.display());
        }
        println!(
            "wrote {}: the rig file for {} with its Real inputs as drive and Real outputs as response candidates; \
             fill in every FILL_IN (the drive limits) before use",
            out.display(),
            md.model_name
        );
    }
    Ok(())
}

/// How a rig file at `file` refers to `target`: relative to the file's directory when both
/// resolve, else absolute (the rig loader resolves relative paths against the file).
fn relative_to_file(target: &Path, file: &Path) -> String {
    let absolute = |p: &Path| std::path::absolute(p).ok().map(|p| normalise(&p));
    let dir = file.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let (Some(target), Some(dir)) = (absolute(target), absolute(dir)) else {
        return target.display().to_string();
    };
    let (t, d): (Vec<Component>, Vec<Component>) = (target.components().collect(), dir.components().collect());
    let common = t.iter().zip(&d).take_while(|(a, b)| a == b).count();
    let mut rel = PathBuf::new();
    for _ in common..d.len() {
        rel.push("..");
    }
    rel.extend(&t[common..]);
    rel.display().to_string()
}

/// `a/./b/../c` → `a/c`, without touching the file system.
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmu_path_is_relative_to_the_rig_file() {
        assert_eq!(relative_to_file(Path::new("/a/models/x.fmu"), Path::new("/a/rigs/x.yaml")), "../models/x.fmu");
        assert_eq!(relative_to_file(Path::new("/a/x.fmu"), Path::new("/a/x.yaml")), "x.fmu");
        assert_eq!(relative_to_file(Path::new("/a/b/./x.fmu"), Path::new("/a/r.yaml")), "b/x.fmu");
    }
}
