//! The crates' layers as Cargo resolves them: the numerics know no files, FMUs, scripts, plots or
//! command lines, and no runner crate depends on one above it. Read from `cargo metadata`, so a
//! dependency added in the wrong place fails here, not in review.

use std::collections::{BTreeMap, BTreeSet};
use std::process::Command;

use serde_json::Value;

/// Each runner crate with the runner crates it may depend on (normal dependencies).
const LAYERS: &[(&str, &[&str])] = &[
    ("runner-core", &[]),
    ("runner-native", &["runner-core"]),
    ("runner-rig", &["runner-core"]),
    ("runner-study", &["runner-core", "runner-rig"]),
    ("runner", &["runner-core", "runner-rig", "runner-study"]),
];

/// What the numerics core must not reach, directly or through any dependency.
const NOT_IN_CORE: &[&str] =
    &["rhai", "libloading", "zip", "roxmltree", "plotters", "csv", "serde_yaml", "clap", "indicatif"];

/// Every package's normal (non-dev, non-build) dependencies, by name.
fn normal_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let out = Command::new(env!("CARGO"))
        .args(["metadata", "--format-version", "1", "--offline", "--manifest-path"])
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .output()
        .expect("cargo metadata runs");
    assert!(out.status.success(), "cargo metadata: {}", String::from_utf8_lossy(&out.stderr));
    let metadata: Value = serde_json::from_slice(&out.stdout).expect("cargo metadata prints JSON");
    let names: BTreeMap<&str, &str> = metadata["packages"]
        .as_array()
        .expect("packages")
        .iter()
        .map(|p| (p["id"].as_str().expect("id"), p["name"].as_str().expect("name")))
        .collect();
    let mut deps = BTreeMap::new();
    for node in metadata["resolve"]["nodes"].as_array().expect("a resolve graph") {
        let normal = node["deps"]
            .as_array()
            .expect("deps")
            .iter()
            .filter(|d| d["dep_kinds"].as_array().expect("dep kinds").iter().any(|k| k["kind"].is_null()));
        let set = normal.map(|d| names[d["pkg"].as_str().expect("pkg")].to_owned()).collect();
        deps.insert(names[node["id"].as_str().expect("id")].to_owned(), set);
    }
    deps
}

/// `name` and everything it depends on, transitively.
fn closure(deps: &BTreeMap<String, BTreeSet<String>>, name: &str) -> BTreeSet<String> {
    let mut seen = BTreeSet::new();
    let mut todo = vec![name.to_owned()];
    while let Some(next) = todo.pop() {
        if seen.insert(next.clone()) {
            todo.extend(deps.get(&next).into_iter().flatten().cloned());
        }
    }
    seen
}

#[test]
fn the_numerics_core_reaches_no_files_fmus_scripts_plots_or_command_line() {
    let deps = normal_dependencies();
    let reached = closure(&deps, "runner-core");
    let forbidden: Vec<&&str> = NOT_IN_CORE.iter().filter(|d| reached.contains(**d)).collect();
    assert!(forbidden.is_empty(), "runner-core reaches {forbidden:?} (all it reaches: {reached:?})");
    // the closure sees real dependencies: the study reaches rhai directly and zip through the rig
    let study = closure(&deps, "runner-study");
    assert!(study.contains("rhai") && study.contains("zip"), "runner-study reaches {study:?}");
}

#[test]
fn no_runner_crate_depends_on_a_layer_above_its_own() {
    let deps = normal_dependencies();
    let runner_crates: BTreeSet<&str> = LAYERS.iter().map(|(c, _)| *c).collect();
    for (name, allowed) in LAYERS {
        let own = deps.get(*name).unwrap_or_else(|| panic!("{name} is not in the workspace"));
        let above: Vec<&String> =
            own.iter().filter(|d| runner_crates.contains(d.as_str()) && !allowed.contains(&d.as_str())).collect();
        assert!(above.is_empty(), "{name} depends on {above:?}; its layer allows {allowed:?}");
    }
    assert!(LAYERS.len() >= 4, "at least four runner crates");
}
