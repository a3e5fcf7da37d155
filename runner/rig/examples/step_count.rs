//! Runs the bench's Duffing rig (k′ = 0.4, fs = 64 Hz, 2048 samples, transient) `RUNS` times,
//! natively or through models/duffing.fmu in-process, for an instruction count that the
//! machine's load cannot change (README, "Speed"):
//!
//! ```text
//! valgrind --tool=callgrind target/release/examples/step_count fmu 30
//! ```
//! The count of 30 runs less that of 10, over 20 × 2048, is the cost of one step.

use std::path::Path;

use runner_core::RunMode;
use runner_core::System;
use runner_native::NativeSystem;
use runner_rig::rig::{Isolation, Rig};
use runner_rig::simulate::FmuSystem;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(way), Some(runs)) = (args.get(1), args.get(2)) else {
        return Err("usage: step_count native|fmu RUNS".into());
    };
    let runs: usize = runs.parse()?;
    let n = 2048;
    let x = vec![(0..n).map(|i| (i as f64 * 0.05).sin() + 0.3 * (i as f64 * 0.17).cos()).collect::<Vec<f64>>()];
    let mut system: Box<dyn System> = match way.as_str() {
        "native" => Box::new(NativeSystem::<duffing::Duffing>::new(64.0, &[("kp", 0.4)], &["drive"], &["y"])?),
        "fmu" => {
            let mut rig = Rig::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../../models/duffing.yaml"))?;
            rig.config.isolation = Some(Isolation::InProcess);
            Box::new(FmuSystem::new(rig)?)
        }
        other => return Err(format!("unknown way {other:?}: native or fmu").into()),
    };
    let mut sum = 0.0;
    for _ in 0..runs {
        sum += std::hint::black_box(system.run(&x, RunMode::Transient)?)[0][7];
    }
    println!("{sum}");
    Ok(())
}
