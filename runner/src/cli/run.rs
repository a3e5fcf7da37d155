//! `runner run`: an experiment script with `--set` constants, writing into `--out`.

use std::path::{Path, PathBuf};

use crate::error::Result;
use crate::script::{RunOptions, parse_setting, run_file};

/// The default output directory: `out/<script name>`.
fn default_out(script: &Path) -> PathBuf {
    let stem = script.file_stem().map_or_else(|| "script".into(), |s| s.to_string_lossy().into_owned());
    Path::new("out").join(stem)
}

pub fn run(script: &Path, set: &[String], out: Option<&Path>, quiet: bool) -> Result<()> {
    let settings = set.iter().map(|s| parse_setting(s)).collect::<Result<Vec<_>>>()?;
    let out_dir = out.map_or_else(|| default_out(script), Path::to_path_buf);
    let started = std::time::Instant::now();
    // The script's final value is not output: scripts print what they report.
    let _value = run_file(script, RunOptions { settings, out_dir: out_dir.clone(), progress: !quiet })?;
    // A script that caught its study's interruption and then ended still ends interrupted.
    crate::stop::check()?;
    if !quiet {
        eprintln!(
            "{}: done in {:.1} s, output in {}",
            script.display(),
            started.elapsed().as_secs_f64(),
            out_dir.display()
        );
    }
    Ok(())
}
