//! Running experiment scripts in-process for the script tests: a script from source in a
//! temporary directory, with the bundled rig's absolute path as the constant `RIG`.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use rhai::{Dynamic, Map};
use runner_study::script::{Limits, RunOptions, parse_setting, run_file};

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().to_path_buf()
}

pub fn rig_path() -> String {
    root().join("models/duffing.yaml").display().to_string()
}

use crate::skip_support;

/// Whether models/duffing.fmu is packed; when not, the test fails under CI and is skipped
/// visibly elsewhere (`skip_support`).
pub fn fmu_built() -> bool {
    skip_support::available(
        root().join("models/duffing.fmu").exists(),
        "models/duffing.fmu not built",
        "run `cargo run --release -p fmu-pack -- duffing`",
    )
}

pub struct Run {
    pub dir: tempfile::TempDir,
    pub result: runner_study::Result<Dynamic>,
}

impl Run {
    pub fn out(&self) -> PathBuf {
        self.dir.path().join("out")
    }
    pub fn ok(&self) -> Map {
        match &self.result {
            Ok(v) => v.clone().try_cast::<Map>().expect("the script returns a map"),
            Err(e) => panic!("script failed: {e}"),
        }
    }
    pub fn error(&self) -> String {
        match &self.result {
            Ok(v) => panic!("script succeeded with {v}"),
            Err(e) => e.to_string(),
        }
    }
}

/// Writes `source` as `<dir>/name` and runs it with `RIG` and `settings`, output in `<dir>/out`.
pub fn run_named(name: &str, source: &str, settings: &[&str]) -> Run {
    run_limited(name, source, settings, Limits::default())
}

/// [`run_named`] within `limits`.
pub fn run_limited(name: &str, source: &str, settings: &[&str], limits: Limits) -> Run {
    run_in(tempfile::tempdir().unwrap(), name, source, settings, limits)
}

/// [`run_limited`] in `dir`, which the test may have prepared (`<dir>/out` with links in it).
pub fn run_in(dir: tempfile::TempDir, name: &str, source: &str, settings: &[&str], limits: Limits) -> Run {
    let path = dir.path().join(name);
    std::fs::write(&path, source).unwrap();
    let mut parsed = vec![("RIG".to_owned(), Dynamic::from(rig_path()))];
    parsed.extend(settings.iter().map(|s| parse_setting(s).unwrap()));
    let options = RunOptions { settings: parsed, out_dir: dir.path().join("out"), progress: false, limits, jobs: 1 };
    Run { dir, result: run_file(&path, options) }
}

pub fn run_src(source: &str) -> Run {
    run_named("test.rhai", source, &[])
}

pub fn float(m: &Map, key: &str) -> f64 {
    m.get(key)
        .unwrap_or_else(|| panic!("no '{key}' in {m:?}"))
        .as_float()
        .unwrap_or_else(|_| panic!("'{key}' is not a float"))
}

pub fn floats(m: &Map, key: &str) -> Vec<f64> {
    m.get(key)
        .unwrap_or_else(|| panic!("no '{key}'"))
        .clone()
        .into_array()
        .unwrap()
        .iter()
        .map(|d| d.as_float().unwrap())
        .collect()
}
