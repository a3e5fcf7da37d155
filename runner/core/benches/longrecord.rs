//! A 10-minute road record: 307,200 samples at 512 Hz on 2 channels (the two-actuator rig).
//!
//! Runner time of one full sysid iteration, FMU (here native) simulation excluded: the update
//! e = y^D − y, p = P (C̃ + [diag q′(y)]) e, x₊ = x + λ p, with C̃ on the whole record (one FFT
//! per channel) or frame by frame (8192-sample Hann frames, overlap-add); and the one-off work
//! before the first run: C̃ (rational model at 153,601 bins, per-bin SVD pseudo-inverse) and the
//! nonlinearity fit on the whole record. The same for the transformed-coordinate nonlinearity
//! (y_front and its rate, shaped by identity and ∬: 6 FFTs more per update). Peak memory (VmHWM,
//! whole process) is printed at the end.

use criterion::{Criterion, criterion_group, criterion_main};
use runner_core::RunMode;
use runner_core::System;
use runner_core::circulant::BandLimiter;
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::frf::{FitConfig, FrfMatrixConfig, measure_matrix};
use runner_core::ident::{
    Coupling, ResponseNonlinearity, displacement_and_rate, identify_response_nonlinearity,
    identify_transformed_nonlinearity,
};
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::{Channels, Strategy, SystemIdentification};
use runner_core::longrecord::{LongRecordMethod, RecordOperator};
use runner_core::signal::{Band, PeriodicNoise, RandomSpec, signal_rng};
use runner_native::NativeSystem;

const FS: f64 = 512.0;
const N: usize = 307_200;
const FRAME: usize = 8192;

fn peak_memory_mib() -> f64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
    status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|kb| kb.parse::<f64>().ok())
        .map_or(f64::NAN, |kb| kb / 1024.0)
}

fn noise(n: usize, rms: f64, seed: u64, band: Band) -> Channels {
    let mut g =
        PeriodicNoise::new(n, FS, &RandomSpec { band, rms, spectrum: runner_core::signal::Spectrum::White }).unwrap();
    (0..2)
        .map(|c| {
            let mut rng = signal_rng(seed);
            rng.set_stream(c);
            g.generate(&mut rng)
        })
        .collect()
}

fn update(
    s: &mut SystemIdentification<ResponseNonlinearity>,
    band: &mut BandLimiter,
    x: &Channels,
    y: &Channels,
    t: &Channels,
) -> Channels {
    let e: Channels = t.iter().zip(y).map(|(a, b)| a.iter().zip(b).map(|(p, q)| p - q).collect()).collect();
    let p = s.direction(&e).unwrap();
    x.iter().zip(&p).map(|(xc, pc)| xc.iter().zip(band.apply(pc)).map(|(a, b)| a + 0.5 * b).collect()).collect()
}

fn benches(c: &mut Criterion) {
    let band = Band::new(0.1, 20.0).unwrap();
    let mut rig =
        NativeSystem::<two_actuator::TwoActuator>::new(FS, &[], &["drive_front", "drive_rear"], &["y_front", "y_rear"])
            .unwrap();
    let frf_cfg = FrfMatrixConfig {
        excitation: RandomSpec { band, rms: 0.001, spectrum: runner_core::signal::Spectrum::White },
        frame_len: 4096,
        frames: 10,
        lead_in: 2,
        seed: 1000,
        noise: None,
    };
    let model = measure_matrix(&mut rig, &frf_cfg)
        .unwrap()
        .fit_rational(&FitConfig { num_order: 3, den_order: 4, ..FitConfig::default() })
        .unwrap();
    let periodic = RunMode::Periodic { lead_in: 1 };
    let t = rig.run(&noise(N, 0.01, 1, band), periodic).unwrap();
    let x_id = noise(N, 0.01, 99, band);
    let y_id = rig.run(&x_id, periodic).unwrap();
    let opts = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: FS,
    };
    let build_c_tilde = || {
        BlockCirculant::new(&model.eval_bins(N, FS), N)
            .unwrap()
            .pseudo_inverse(PseudoInverse::default())
            .unwrap()
            .operator
    };
    let mut c_tilde = build_c_tilde();
    let q = identify_response_nonlinearity(&x_id, &y_id, &mut c_tilde, &opts, Coupling::Full).unwrap();
    let mut whole = SystemIdentification::new(
        RecordOperator::pseudo_inverse_of(&model, N, FS, LongRecordMethod::WholeRecord, PseudoInverse::default())
            .unwrap()
            .0,
        q.clone(),
    )
    .unwrap();
    let mut framed = SystemIdentification::new(
        RecordOperator::pseudo_inverse_of(
            &model,
            N,
            FS,
            LongRecordMethod::Framed { frame_len: FRAME },
            PseudoInverse::default(),
        )
        .unwrap()
        .0,
        q.clone(),
    )
    .unwrap();
    let x0 = whole.initial_drive(&t).unwrap();
    let y0 = rig.run(&x0, periodic).unwrap();
    whole.observe(&x0, &y0).unwrap();
    framed.observe(&x0, &y0).unwrap();
    let structure = displacement_and_rate(0, 2, 3, band, FS).unwrap();
    let transformed = identify_transformed_nonlinearity(&x_id, &y_id, &mut c_tilde, &opts, &structure).unwrap();
    let mut transformed = SystemIdentification::new(build_c_tilde(), transformed).unwrap();
    transformed.observe(&x0, &y0).unwrap();
    let mut limiter = BandLimiter::new(band, N, FS).unwrap();
    println!("peak memory after setup (simulations included): {:.0} MiB", peak_memory_mib());

    let mut group = c.benchmark_group("10 min at 512 Hz, 2 channels");
    group.sample_size(10);
    group.bench_function("sysid update, whole-record FFT", |b| {
        b.iter(|| update(&mut whole, &mut limiter, &x0, &y0, &t))
    });
    group.bench_function("sysid update, overlap-add 8192", |b| {
        b.iter(|| update(&mut framed, &mut limiter, &x0, &y0, &t))
    });
    group.bench_function("sysid update, transformed coordinates, whole-record FFT", |b| {
        b.iter(|| {
            let e: Channels = t.iter().zip(&y0).map(|(a, b)| a.iter().zip(b).map(|(p, q)| p - q).collect()).collect();
            let p = transformed.direction(&e).unwrap();
            let x: Channels = x0
                .iter()
                .zip(&p)
                .map(|(xc, pc)| xc.iter().zip(limiter.apply(pc)).map(|(a, b)| a + 0.5 * b).collect())
                .collect();
            x
        })
    });
    group.bench_function("build C̃ (153,601 bins, SVD pseudo-inverse)", |b| b.iter(build_c_tilde));
    group.bench_function("fit q (additive cubic, whole record)", |b| {
        b.iter(|| identify_response_nonlinearity(&x_id, &y_id, &mut c_tilde, &opts, Coupling::Full).unwrap())
    });
    group.bench_function("fit q (transformed coordinates, whole record)", |b| {
        b.iter(|| identify_transformed_nonlinearity(&x_id, &y_id, &mut c_tilde, &opts, &structure).unwrap())
    });
    group.finish();
    let peak = peak_memory_mib();
    println!("peak memory (VmHWM, whole bench process): {peak:.0} MiB");
    assert!(peak < 2048.0, "peak memory {peak} MiB");
}

criterion_group!(longrecord, benches);
criterion_main!(longrecord);
