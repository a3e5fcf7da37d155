//! `runner run`: an experiment script with `--set` constants, writing into `--out`, within the
//! limits given (operations, record size, memory held in records).

use std::path::{Path, PathBuf};

use runner_study::error::Result;
use runner_study::script::{DEFAULT_OPERATIONS, DEFAULT_SAMPLES, Limits, RunOptions, parse_setting, run_file};

/// What a script may use; 0 lifts a limit.
#[derive(Debug, clap::Args)]
pub struct LimitArgs {
    /// Script operations between two API calls before the script is stopped as an endless loop
    /// (0 = no limit).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_OPERATIONS)]
    pub max_operations: u64,
    /// Script operations of one script file in all (0 = no limit).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub max_total_operations: u64,
    /// Samples per channel of a record an API function makes or reads (0 = no limit).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_SAMPLES)]
    pub max_samples: usize,
    /// Memory the records a script holds may take: bytes, or with K, M or G (powers of 1024)
    /// (0 = no limit).
    #[arg(long, value_name = "SIZE", default_value = "4G", value_parser = parse_size)]
    pub max_memory: usize,
}

impl LimitArgs {
    fn limits(&self) -> Limits {
        Limits {
            operations: self.max_operations,
            total_operations: self.max_total_operations,
            samples: self.max_samples,
            memory: self.max_memory,
        }
    }
}

/// A size as the FMU archive caps are written (`4G`, `512M`, `64K`, powers of 1024, or bytes),
/// or 0 for no limit.
fn parse_size(s: &str) -> Result<usize, String> {
    if s.trim() == "0" {
        return Ok(0);
    }
    runner_rig::fmu::parse_size(s)
        .and_then(|n| usize::try_from(n).ok())
        .ok_or_else(|| format!("expected a size such as 4G, 512M or 1000000 (0 = no limit), got '{s}'"))
}

/// The default output directory: `out/<script name>`.
fn default_out(script: &Path) -> PathBuf {
    let stem = script.file_stem().map_or_else(|| "script".into(), |s| s.to_string_lossy().into_owned());
    Path::new("out").join(stem)
}

pub fn run(
    script: &Path,
    set: &[String],
    out: Option<&Path>,
    jobs: usize,
    limits: &LimitArgs,
    quiet: bool,
) -> Result<()> {
    let settings = set.iter().map(|s| parse_setting(s)).collect::<Result<Vec<_>>>()?;
    let out_dir = out.map_or_else(|| default_out(script), Path::to_path_buf);
    let started = std::time::Instant::now();
    let options = RunOptions { settings, out_dir: out_dir.clone(), progress: !quiet, limits: limits.limits(), jobs };
    // The script's final value is not output: scripts print what they report.
    let _value = run_file(script, options)?;
    // A script that caught its study's interruption and then ended still ends interrupted.
    runner_core::stop::check()?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use runner_study::script::DEFAULT_MEMORY;

    #[test]
    fn sizes_parse_in_powers_of_1024_and_the_default_is_the_library_s() {
        assert_eq!(parse_size("4G").unwrap(), DEFAULT_MEMORY);
        assert_eq!(parse_size("512m").unwrap(), 512 << 20);
        assert_eq!(parse_size("64K").unwrap(), 65_536);
        assert_eq!(parse_size("1000").unwrap(), 1000);
        assert_eq!(parse_size("0").unwrap(), 0);
        assert!(parse_size("lots").unwrap_err().contains("expected a size such as 4G"));
        assert!(parse_size("-1G").is_err());
        assert!(parse_size("99999999999999G").is_err());
    }
}
