//! FMI 3.0 import: every plant's `.fmi3.fmu` (built by `fmu-pack`) against its `.fmu` (FMI 2.0)
//! through the same rig YAML, in-process and in the isolated host; `runner info` on a 3.0 FMU.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use runner_core::AppliedHold;
use runner_core::RunMode;
use runner_core::System;
use runner_rig::fmu::{Causality, Value, inspect};
use runner_rig::simulate::FmuSystem;

fn models() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().join("models")
}

/// The plants with both versions built: every `models/<plant>.fmi3.fmu` and its `<plant>.fmu`.
fn plants() -> Vec<String> {
    let mut plants: Vec<String> = std::fs::read_dir(models())
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.strip_suffix(".fmi3.fmu").map(str::to_owned))
        .collect();
    plants.sort();
    plants
}

/// Drive level and parameters that take each plant into its nonlinear range (as the fmpy tests).
fn settings(plant: &str) -> (f64, &'static str) {
    match plant {
        "duffing" => (1.0, "parameters:\n  kp: 0.4\n"),
        "quarter_car" => (0.02, ""),
        "two_actuator" => (0.05, ""),
        _ => (1.0, ""),
    }
}

/// A deterministic multi-sine per input channel, rms about `rms`.
fn drive(channel: usize, n: usize, fs: f64, rms: f64) -> Vec<f64> {
    let freqs = [0.37, 0.91, 1.43, 2.2, 3.1, 4.7];
    (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            freqs
                .iter()
                .enumerate()
                .map(|(j, f)| (2.0 * PI * f * t + 0.7 * (j + 3 * channel) as f64).sin())
                .sum::<f64>()
                * rms
                / (freqs.len() as f64 / 2.0).sqrt()
        })
        .collect()
}

/// A rig YAML for `fmu` with every Real input as a drive and every Real output as a response.
fn rig(dir: &Path, fmu: &Path, hold: &str, isolation: &str, extra: &str) -> (PathBuf, usize) {
    let md = inspect(fmu).unwrap().description;
    let real = |c: Causality| {
        md.variables
            .iter()
            .filter(move |v| v.causality == c && matches!(v.value, Value::Real(_)))
            .map(|v| v.name.clone())
    };
    // an FMI 3.0 FMU's slope inputs are not drive channels
    let slopes: Vec<u32> = md.input_derivatives.iter().map(|&(_, s)| s).collect();
    let inputs: Vec<String> =
        real(Causality::Input).filter(|n| !slopes.contains(&md.variable(n).unwrap().value_reference)).collect();
    let mut yaml = format!(
        "fmu: {}\nsample_rate: 64.0\nrecord_length: 512\nhold: {hold}\nisolation: {isolation}\ndrive:\n",
        fmu.display()
    );
    for i in &inputs {
        yaml += &format!("  - {{ name: {i}, variable: {i}, limits: {{ peak: 1.0e6 }} }}\n");
    }
    yaml += "response:\n";
    for o in real(Causality::Output) {
        yaml += &format!("  - {{ name: {o}, variable: {o} }}\n");
    }
    yaml += extra;
    let name = format!("{}_{hold}_{isolation}.yaml", fmu.file_name().unwrap().to_string_lossy());
    let path = dir.join(name);
    std::fs::write(&path, yaml).unwrap();
    (path, inputs.len())
}

fn run(rig_path: &Path, n_inputs: usize, rms: f64) -> (Vec<Vec<f64>>, AppliedHold) {
    let mut system = FmuSystem::from_rig_file(rig_path).unwrap();
    let drives: Vec<Vec<f64>> = (0..n_inputs).map(|c| drive(c, 512, 64.0, rms)).collect();
    (system.run(&drives, RunMode::Transient).unwrap(), system.hold())
}

fn max_abs_diff(a: &[Vec<f64>], b: &[Vec<f64>]) -> (f64, f64) {
    let diff = a.iter().flatten().zip(b.iter().flatten()).fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    let peak = b.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    (diff, peak)
}

#[test]
fn every_plant_responds_alike_as_fmi_2_and_3_in_process_and_isolated() {
    runner_rig::simulate::host::set_host_program(env!("CARGO_BIN_EXE_runner"));
    let plants = plants();
    assert!(plants.len() >= 5, "models/*.fmi3.fmu not built (run `cargo run --release -p fmu-pack`): {plants:?}");
    let dir = tempfile::tempdir().unwrap();
    for plant in &plants {
        let (rms, extra) = settings(plant);
        let v2 = models().join(format!("{plant}.fmu"));
        let v3 = models().join(format!("{plant}.fmi3.fmu"));
        for hold in ["foh", "zoh"] {
            let (rig2, n) = rig(dir.path(), &v2, hold, "in-process", extra);
            let (reference, hold2) = run(&rig2, n, rms);
            for isolation in ["in-process", "process"] {
                let (rig3, n3) = rig(dir.path(), &v3, hold, isolation, extra);
                assert_eq!(n3, n, "{plant}: the same drive channels in both versions");
                let (response, hold3) = run(&rig3, n, rms);
                assert_eq!(hold3, hold2, "{plant} {hold}");
                let (diff, peak) = max_abs_diff(&response, &reference);
                println!("{plant} {hold} {isolation}: max |y3 - y2| = {diff:e} (peak {peak:e})");
                assert!(peak > 0.0, "{plant}: the response stayed zero, the comparison would prove nothing");
                assert!(diff <= 1e-12 * peak.max(1.0), "{plant} {hold} {isolation}: 2.0 and 3.0 differ by {diff:e}");
            }
        }
    }
}

#[test]
fn the_first_order_hold_reaches_a_3_0_fmu_through_its_derivative_inputs() {
    let v3 = models().join("duffing.fmi3.fmu");
    let md = inspect(&v3).unwrap().description;
    assert!(md.is_fmi3() && md.capabilities.can_interpolate_inputs);
    let drive = md.variable("drive").unwrap().value_reference;
    let slope = md.variable("der(drive)").unwrap().value_reference;
    assert_eq!(md.input_derivatives, [(drive, slope)]);
    // the hold matters: with it the response differs from the zero-order hold's
    let dir = tempfile::tempdir().unwrap();
    let (foh, _) = rig(dir.path(), &v3, "foh", "in-process", "parameters:\n  kp: 0.4\n");
    let (zoh, _) = rig(dir.path(), &v3, "zoh", "in-process", "parameters:\n  kp: 0.4\n");
    let (a, hold) = run(&foh, 1, 1.0);
    assert_eq!(hold, AppliedHold::FirstOrder);
    let (b, _) = run(&zoh, 1, 1.0);
    let (diff, peak) = max_abs_diff(&a, &b);
    assert!(diff > 1e-3 * peak, "first- and zero-order hold gave the same response ({diff:e})");
}

#[test]
fn runner_info_shows_a_3_0_description_with_the_2_0_fields() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("info")
        .arg(models().join("duffing.fmi3.fmu"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    for expected in [
        "FMI version:        3.0",
        "Model identifier:   duffing",
        "Platform binary:    binaries/x86_64-linux/duffing.so (present)",
        "canInterpolateInputs                    yes",
        "canGetAndSetFMUstate                    yes",
        "Input derivatives:  der(drive) = d(drive)/dt",
        "Default experiment: start 0 s, stop 32 s, step 0.015625 s",
        "Variables (11):",
    ] {
        assert!(text.contains(expected), "missing {expected:?} in:\n{text}");
    }
    let row = |name: &str| text.lines().find(|l| l.split_whitespace().next() == Some(name)).map(str::to_owned);
    let kp = row("kp").unwrap();
    assert!(kp.contains("parameter") && kp.contains("Float64") && kp.contains("1/m2"), "{kp}");
    assert!(row("substeps").unwrap().contains("Int32"));
    assert!(row("time").unwrap().contains("independent"));
}

#[test]
fn runner_init_offers_the_drives_of_a_3_0_fmu_but_not_their_slope_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let rig = dir.path().join("rig.yaml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_runner"))
        .arg("init")
        .arg(models().join("duffing.fmi3.fmu"))
        .arg("--out")
        .arg(&rig)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = std::fs::read_to_string(&rig).unwrap();
    assert!(text.contains("    variable: drive\n") && text.contains("(this one can)"), "{text}");
    assert!(!text.contains("der(drive)"), "a slope input offered as a drive:\n{text}");
}
