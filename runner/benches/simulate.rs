//! The same drive through the Duffing rig: (a) the runner on models/duffing.fmu, in an isolated
//! host process and in-process, (c) NativeSystem<Duffing> without FMI. (b), fmpy, is
//! tests/python/bench_fmpy.py.
//! Throughput is in communication steps; µs per step = time per iteration / N.
//!
//! `cargo bench -p runner --bench simulate` (needs `cargo run --release -p fmu-pack -- duffing`).

use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use runner::native::NativeSystem;
use runner::rig::{Isolation, Rig};
use runner::simulate::FmuSystem;
use runner::{RunMode, System};

const N: usize = 2048;
const FS: f64 = 64.0;

/// The drive used by all three: a deterministic multi-sine, rms about 1.
fn drive() -> Vec<f64> {
    (0..N)
        .map(|i| {
            let t = i as f64 / FS;
            [0.3, 0.9, 1.7, 2.6, 4.1].iter().enumerate().map(|(j, f)| 0.63 * (2.0 * PI * f * t + j as f64).sin()).sum()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let x = vec![drive()];
    let mut group = c.benchmark_group("duffing_2048_steps");
    group.throughput(Throughput::Elements(N as u64));
    group.sample_size(30);

    let rig = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/duffing.yaml");
    if Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/duffing.fmu").exists() {
        runner::simulate::host::set_host_program(env!("CARGO_BIN_EXE_runner"));
        for (name, isolation) in
            [("a_runner_fmu_isolated", Isolation::Process), ("a_runner_fmu_in_process", Isolation::InProcess)]
        {
            let mut config = Rig::load(&rig).expect("models/duffing.yaml loads");
            config.config.isolation = Some(isolation);
            let mut fmu = FmuSystem::new(config).expect("the Duffing FMU instantiates");
            group.bench_function(name, |b| b.iter(|| black_box(fmu.run(black_box(&x), RunMode::Transient).unwrap())));
        }
    } else {
        eprintln!("models/duffing.fmu not built: skipping (a); run `cargo run --release -p fmu-pack -- duffing`");
    }

    let mut native = NativeSystem::<duffing::Duffing>::new(FS, &[("kp", 0.4)], &["drive"], &["y"]).unwrap();
    group.bench_function("c_native", |b| b.iter(|| black_box(native.run(black_box(&x), RunMode::Transient).unwrap())));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
