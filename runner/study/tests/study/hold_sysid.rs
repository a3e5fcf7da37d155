//! System identification with the rig's hold modelled (`StudySetup.hold`), on the bundled Duffing
//! FMU (models/duffing.fmu, built by `cargo run --release -p fmu-pack -- duffing`) under each hold.
//!
//! The plain zero-order hold (`hold: zoh`) puts drive and response half a sample apart (DESIGN.md
//! note 1): sysid then stalls and diverges. Modelled — the FRF fitted as H1/S, q fitted to
//! S·x − C̃y, the iteration model x = S⁻¹(C̃y + q(y)) with S = sinc·e^{−jπf/fs} — it converges
//! like the first-order hold, and both holds identify the same plant.

use crate::skip_support;

use std::path::{Path, PathBuf};

use runner_core::AppliedHold;
use runner_core::RunMode;
use runner_core::iterate::{IterationConfig, iterate};
use runner_core::signal::Band;
use runner_rig::simulate::FmuSystem;
use runner_study::study::{Method, StudySetup, build_strategy, make_target};

const N: usize = 2048;
const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

fn fmu() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).ancestors().nth(2).unwrap().join("models/duffing.fmu")
}

/// The paper rig at k′ = 0.4 with the given `hold:` setting.
fn rig(dir: &Path, hold: &str) -> FmuSystem {
    let path = dir.join(format!("duffing_{hold}.yaml"));
    let yaml = format!(
        "fmu: {}\nsample_rate: 64\nrecord_length: 2048\nhold: {hold}\ndrive:\n  - {{ name: drive, variable: drive, unit: m, limits: {{ peak: 10.0, rate: 200.0 }} }}\nresponse:\n  - {{ name: y, variable: y, unit: m }}\nparameters:\n  kp: 0.4\n",
        fmu().display()
    );
    std::fs::write(&path, yaml).unwrap();
    FmuSystem::from_rig_file(&path).unwrap()
}

/// Error % per run of sysid λ = 0.5 for 9 runs, and the identified coefficients.
fn sysid(system: &mut FmuSystem, hold: Option<AppliedHold>) -> (Vec<f64>, Vec<f64>) {
    let band = Band::new(0.1, 5.0).unwrap();
    let target = make_target(system, N, band, 1.0, 1, PERIODIC).unwrap().response.swap_remove(0);
    let mut setup = StudySetup::paper(Method::Sysid, band, PERIODIC, 1.0);
    setup.hold = hold;
    let mut built = build_strategy(system, N, &setup).unwrap();
    let a = built.identification.as_ref().unwrap().polynomial(0, 0).unwrap().coefficients.clone();
    let mut cfg = IterationConfig::new(band, PERIODIC);
    cfg.tolerance = 0.0;
    cfg.divergence_runs = usize::MAX;
    let e = iterate(system, std::slice::from_ref(&target), built.strategy.as_mut(), &cfg).unwrap().error_percent();
    let cells: Vec<String> = e.iter().map(|v| format!("{v:.4}")).collect();
    println!("hold {hold:?}: a = {a:.4?}; error % {}", cells.join(" "));
    (e, a)
}

#[test]
fn modelled_hold_makes_sysid_converge_on_a_zero_order_hold_rig() {
    if !skip_support::available(
        fmu().exists(),
        "models/duffing.fmu not built",
        "run `cargo run --release -p fmu-pack -- duffing`",
    ) {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut zoh = rig(dir.path(), "zoh");
    assert_eq!(zoh.hold(), AppliedHold::ZeroOrder);
    let (plain, _) = sysid(&mut zoh, None);
    assert!(plain[1..].iter().all(|&e| e > 10.0), "unmodelled ZOH: {plain:?}");
    let (modelled, a_zoh) = sysid(&mut zoh, Some(AppliedHold::ZeroOrder));
    assert!(modelled[9] < 0.01 && modelled.windows(2).all(|w| w[1] < w[0]), "{modelled:?}");

    let mut foh = rig(dir.path(), "foh");
    assert_eq!(foh.hold(), AppliedHold::FirstOrder);
    let (before, _) = sysid(&mut foh, None);
    let (after, a_foh) = sysid(&mut foh, Some(AppliedHold::FirstOrder));
    assert!(after[1] < before[1] && after[9] < before[9], "{before:?} vs {after:?}");
    // Without the hold both rigs identify the same plant: the same q to 1e-3.
    for (z, f) in a_zoh.iter().zip(&a_foh) {
        assert!((z - f).abs() < 1e-3, "{a_zoh:?} vs {a_foh:?}");
    }
    assert!((a_foh[3] - 0.4).abs() < 0.002, "{a_foh:?}");
}
