//! Long records (N = 2²⁰): one sysid step and one Broyden update after 10 runs, matrix-free.
//!
//! Memory: every operator is O(N). Broyden after 10 runs holds 9 pairs (u, v) of N f64
//! (2 × 9 × 8 MiB = 144 MiB) plus its last drive/response and FFT buffers; nothing is N×N
//! (an N×N f64 matrix at this N would be 8 TiB).

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use num_complex::Complex64;
use runner_core::RunMode;
use runner_core::System;
use runner_core::circulant::BandLimiter;
use runner_core::ident::Polynomial;
use runner_core::iterate::{Broyden, IterationConfig, Strategy, SystemIdentification, iterate};
use runner_core::signal::{Band, PeriodicNoise, RandomSpec, signal_rng};
use runner_native::NativeSystem;

const N: usize = 1 << 20;
const FS: f64 = 64.0;

/// Sampled linear Duffing FRF H_lin·sinc²(f/fs) (first-order hold) at bins 0..=N/2.
fn analytic_bins() -> Vec<Complex64> {
    let c = duffing::Coefficients::from_parameters(100.0, 1.0, 0.1, 0.0);
    (0..=N / 2)
        .map(|l| {
            let f = l as f64 * FS / N as f64;
            let w = 2.0 * std::f64::consts::PI * f;
            let u = std::f64::consts::PI * f / FS;
            let sinc = if u == 0.0 { 1.0 } else { u.sin() / u };
            Complex64::new(c.k, 0.0) / Complex64::new(c.k - c.m * w * w, c.c * w) * sinc * sinc
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let band = Band::new(0.1, 5.0).unwrap();
    let h = analytic_bins();
    let mut rig = NativeSystem::<duffing::Duffing>::new(FS, &[("kp", 0.1)], &["drive"], &["y"]).unwrap();
    let drive = PeriodicNoise::new(N, FS, &RandomSpec::white(0.1, 5.0, 1.0)).unwrap().generate(&mut signal_rng(1));
    let target = rig.run(&[drive], RunMode::Transient).unwrap().swap_remove(0);
    let mut limiter = BandLimiter::new(band, N, FS).unwrap();

    // One sysid step: p = P (C̃ + diag q′(y)) e.
    let q = Polynomial::new(vec![0.0, 0.0, 0.0, 0.1]);
    let mut sysid = SystemIdentification::single_channel(&h, q, N).unwrap();
    let t = [target.clone()];
    let y = rig.run(&sysid.initial_drive(&t).unwrap(), RunMode::Transient).unwrap().swap_remove(0);
    sysid.observe(&t, std::slice::from_ref(&y)).unwrap();
    let e: Vec<f64> = target.iter().zip(&y).map(|(a, b)| a - b).collect();
    let e_record = [e.clone()];
    let mut group = c.benchmark_group("N=2^20");
    group.sample_size(10);
    group.bench_function("sysid step", |b| b.iter(|| limiter.apply(&sysid.direction(&e_record).unwrap()[0])));

    // Broyden after 10 real runs of the rig, then one more run's rank-one update and step.
    let mut broyden = Broyden::single_channel(&h, N).unwrap();
    let mut cfg = IterationConfig::new(band, RunMode::Transient);
    cfg.max_runs = 10;
    cfg.tolerance = 0.0;
    cfg.divergence_runs = usize::MAX;
    let out = iterate(&mut rig, std::slice::from_ref(&target), &mut broyden, &cfg).unwrap();
    assert_eq!(broyden.rank(), 9, "{:?}", out.stop);
    let x11: Vec<f64> = out.best_drive[0].iter().zip(&limiter.apply(&e)).map(|(a, b)| a + 0.01 * b).collect();
    let y11 = rig.run(std::slice::from_ref(&x11), RunMode::Transient).unwrap().swap_remove(0);
    let e11 = [target.iter().zip(&y11).map(|(a, b)| a - b).collect::<Vec<f64>>()];
    let (x11, y11) = ([x11], [y11]);
    group.bench_function("broyden update + step after 10 runs", |b| {
        b.iter_batched(
            || broyden.clone(),
            |mut s| {
                s.observe(&x11, &y11).unwrap();
                limiter.apply(&s.direction(&e11).unwrap()[0])
            },
            BatchSize::LargeInput,
        )
    });
    group.finish();
}

criterion_group!(iteration, benches);
criterion_main!(iteration);
