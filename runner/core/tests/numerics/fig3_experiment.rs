//! Experiment (not a regression test): which FRF measurement makes conventional iteration behave
//! as DESIGN.md's reference computation says (converges at k′ = 0.3, λ = 0.5; fails at 0.4).
//! `cargo test --release -p runner --test fig3_experiment -- --nocapture --ignored --test-threads 1`

use crate::iterate_support;
use iterate_support::*;
use num_complex::Complex64;
use runner_core::System;
use runner_core::frf::{Estimator, FitConfig, FitWeighting, Frf, FrfConfig, FrfMode, fit_rational, measure};
use runner_core::iterate::*;
use runner_core::signal::RandomSpec;

#[derive(Clone, Copy, Debug)]
enum Smooth {
    Fit,
    /// Raw estimate in band, the fit elsewhere.
    Raw,
}

#[derive(Clone, Copy, Debug)]
struct Cfg {
    name: &'static str,
    mode: FrfMode,
    frame_len: usize,
    frames: usize,
    estimator: Estimator,
    smooth: Smooth,
    rms: f64,
    seed: u64,
    weighting: FitWeighting,
    /// Sanathanan–Koerner passes; 1 = plain Levy (MATLAB invfreqs without iteration).
    passes: usize,
    /// Upper edge of the FRF excitation (and fit) band, Hz.
    hi: f64,
}

const BASE: Cfg = Cfg {
    name: "periodic H1 fit",
    mode: FrfMode::PeriodicRandom { lead_in: 2 },
    frame_len: N,
    frames: 10,
    estimator: Estimator::H1,
    smooth: Smooth::Fit,
    rms: 1.0,
    seed: 1000,
    weighting: FitWeighting::Coherence,
    passes: 30,
    hi: 5.0,
};

fn frf_bins(kp: f64, c: &Cfg) -> (Vec<Complex64>, String) {
    let mut sys = rig(kp);
    let cfg = FrfConfig {
        excitation: RandomSpec::white(0.1, c.hi, c.rms),
        frame_len: c.frame_len,
        frames: c.frames,
        mode: c.mode,
        seed: c.seed,
        ..FrfConfig::default()
    };
    let frf: Frf = measure(&mut sys, &cfg).unwrap();
    let fit =
        FitConfig { estimator: c.estimator, weighting: c.weighting, iterations: c.passes, ..FitConfig::default() };
    let model = fit_rational(&frf, &fit).unwrap();
    let mut bins = model.eval_bins(N, FS);
    if let Smooth::Raw = c.smooth {
        assert_eq!(c.frame_len, N);
        let raw = frf.estimate(c.estimator);
        for l in band().bins(N, FS) {
            bins[l] = raw[l];
        }
    }
    let so = model.second_order().unwrap();
    let peak = bins.iter().map(|h| h.norm()).fold(0.0, f64::max);
    (bins, format!("f_n {:.3} ζ {:.3} peak {:.2}", so.natural_frequency_hz, so.damping_ratio, peak))
}

fn run(kp: f64, target: &[f64], bins: &[Complex64], gain: f64, broyden: bool, runs: usize) -> Vec<f64> {
    let mut cfg = IterationConfig::new(band(), PERIODIC);
    cfg.gain = gain;
    cfg.max_runs = runs;
    cfg.tolerance = 0.0;
    cfg.divergence_runs = usize::MAX;
    let mut sys = rig(kp);
    let out = if broyden {
        iterate(&mut sys, &[target.to_vec()], &mut Broyden::single_channel(bins, N).unwrap(), &cfg).unwrap()
    } else {
        iterate(&mut sys, &[target.to_vec()], &mut Conventional::single_channel(bins, N).unwrap(), &cfg).unwrap()
    };
    out.error_percent()
}

fn fmt(e: &[f64]) -> String {
    e.iter().skip(1).map(|v| format!("{v:7.2}")).collect::<Vec<_>>().join(" ")
}

fn targets(kp: f64, seeds: std::ops::RangeInclusive<u64>) -> Vec<Vec<f64>> {
    let mut sys = rig(kp);
    seeds.map(|s| sys.run(&[band_noise(1.0, s)], PERIODIC).unwrap().swap_remove(0)).collect()
}

fn report(c: &Cfg) {
    println!(
        "== {} ({:?}, frame {}, {} frames, {:?}, {:?}, rms {}, seed {})",
        c.name, c.mode, c.frame_len, c.frames, c.estimator, c.smooth, c.rms, c.seed
    );
    for kp in [0.3, 0.4] {
        let (bins, info) = frf_bins(kp, c);
        let ts = targets(kp, 1..=6);
        println!("  k'={kp}: {info}");
        for gain in [0.5, 0.2] {
            println!("    conv  λ={gain}: {}", fmt(&run(kp, &ts[0], &bins, gain, false, 9)));
        }
        let mut fates = Vec::new();
        for t in &ts {
            let e = run(kp, t, &bins, 0.5, false, 12);
            fates.push(format!("{:.1}", e[12]));
        }
        println!("    conv λ=0.5 run 12, target seeds 1-6: {}", fates.join(" "));
    }
}

fn cfgs() -> Vec<Cfg> {
    let welch = |overlap: f64, frame_len: usize| FrfMode::ContinuousRandom { overlap, settle: frame_len };
    vec![
        BASE,
        Cfg { name: "periodic H1 raw", smooth: Smooth::Raw, ..BASE },
        Cfg { name: "periodic H2 fit", estimator: Estimator::H2, ..BASE },
        Cfg { name: "periodic Hv fit", estimator: Estimator::Hv, ..BASE },
        Cfg { name: "periodic H1 fit 100 frames", frames: 100, ..BASE },
        Cfg { name: "welch hann 2048 ov0 H1 fit", mode: welch(0.0, N), ..BASE },
        Cfg { name: "welch hann 2048 ov0 H1 raw", mode: welch(0.0, N), smooth: Smooth::Raw, ..BASE },
        Cfg { name: "welch hann 2048 ov0.5 H1 fit", mode: welch(0.5, N), ..BASE },
        Cfg { name: "welch hann 512 ov0 H1 fit", mode: welch(0.0, 512), frame_len: 512, ..BASE },
        Cfg { name: "welch hann 256 ov0 H1 fit", mode: welch(0.0, 256), frame_len: 256, ..BASE },
        Cfg { name: "periodic 512 H1 fit", frame_len: 512, ..BASE },
        Cfg { name: "fit uniform SK", weighting: FitWeighting::Uniform, ..BASE },
        Cfg { name: "fit uniform Levy", weighting: FitWeighting::Uniform, passes: 1, ..BASE },
        Cfg { name: "fit coherence Levy", passes: 1, ..BASE },
        Cfg {
            name: "fit uniform Levy H2",
            weighting: FitWeighting::Uniform,
            passes: 1,
            estimator: Estimator::H2,
            ..BASE
        },
        Cfg { name: "band 0.1-10 rms 1", hi: 10.0, ..BASE },
        Cfg { name: "band 0.1-10 same PSD", hi: 10.0, rms: (9.9f64 / 4.9).sqrt(), ..BASE },
        Cfg { name: "band 0.1-16 same PSD", hi: 16.0, rms: (15.9f64 / 4.9).sqrt(), ..BASE },
        Cfg { name: "level 0.1", rms: 0.1, ..BASE },
        Cfg { name: "level 0.5", rms: 0.5, ..BASE },
        Cfg { name: "level 0.7", rms: 0.7, ..BASE },
        Cfg { name: "level 0.85", rms: 0.85, ..BASE },
        Cfg { name: "level 1.2", rms: 1.2, ..BASE },
    ]
}

#[test]
#[ignore]
fn fig3_frf_choices() {
    let only = std::env::var("FIG3_ONLY").ok();
    for c in cfgs() {
        if only.as_deref().is_none_or(|o| c.name.contains(o)) {
            report(&c);
        }
    }
}

#[test]
#[ignore]
fn fig3_frf_seeds() {
    for seed in 1000..1006 {
        report(&Cfg { seed, ..BASE });
    }
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Fraction of target seeds for which conventional λ = 0.5 converges, against the drive level
/// (the FRF measured at the same drive level, seed 1000), with the target response rms.
#[test]
#[ignore]
fn fig3_level_sweep() {
    let levels: Vec<f64> = std::env::var("FIG3_LEVELS")
        .map_or(vec![0.7, 0.8, 0.9, 1.0], |v| v.split(',').map(|x| x.parse().unwrap()).collect());
    let kps: Vec<f64> =
        std::env::var("FIG3_KPS").map_or(vec![0.3, 0.4], |v| v.split(',').map(|x| x.parse().unwrap()).collect());
    for &level in &levels {
        for &kp in &kps {
            let (bins, info) = frf_bins(kp, &Cfg { rms: level, ..BASE });
            let mut sys = rig(kp);
            let mut converged = 0;
            let mut yrms = Vec::new();
            let mut finals = Vec::new();
            for seed in 1..=20 {
                let t = sys.run(&[band_noise(level, seed)], PERIODIC).unwrap().swap_remove(0);
                yrms.push(rms(&t));
                let e = run(kp, &t, &bins, 0.5, false, 12);
                finals.push(e[12]);
                converged += usize::from(e[12] < 5.0);
            }
            let ymean = yrms.iter().sum::<f64>() / yrms.len() as f64;
            let f: Vec<String> = finals.iter().map(|v| format!("{v:.0}")).collect();
            println!(
                "level {level} k'={kp}: {info}; response rms mean {ymean:.3} (seed 1: {:.3}); {converged}/20 below 5% at run 12: {}",
                yrms[0],
                f.join(" ")
            );
        }
    }
}

/// Where the drive error x_n − x_true grows: its energy in frequency bands per run.
#[test]
#[ignore]
fn fig3_error_spectrum() {
    use runner_core::circulant::{BandLimiter, Circulant, Spectral};
    let level: f64 = std::env::var("FIG3_LEVEL").map_or(1.0, |v| v.parse().unwrap());
    let seed: u64 = std::env::var("FIG3_SEED").map_or(1, |v| v.parse().unwrap());
    let kp: f64 = std::env::var("FIG3_KP").map_or(0.3, |v| v.parse().unwrap());
    let (bins, info) = frf_bins(kp, &Cfg { rms: level, ..BASE });
    println!("level {level} seed {seed} k' {kp}: {info}");
    let mut sys = rig(kp);
    let x_true = band_noise(level, seed);
    let target = sys.run(std::slice::from_ref(&x_true), PERIODIC).unwrap().swap_remove(0);
    let mut ch = Circulant::new(&bins, N).unwrap();
    let mut bl = BandLimiter::new(band(), N, FS).unwrap();
    let mut sp = Spectral::new(N).unwrap();
    let edges = [0.0, 0.6, 0.9, 1.2, 1.6, 2.2, 3.0, 4.0, 5.01, 32.0];
    let energy = |sp: &mut Spectral, v: &[f64]| -> Vec<f64> {
        let s = sp.half_spectrum(v);
        (0..edges.len() - 1)
            .map(|b| {
                s.iter()
                    .enumerate()
                    .filter(|(l, _)| {
                        let f = *l as f64 * FS / N as f64;
                        f >= edges[b] && f < edges[b + 1]
                    })
                    .map(|(_, c)| c.norm_sqr())
                    .sum::<f64>()
                    .sqrt()
                    / (N as f64).sqrt()
            })
            .collect()
    };
    println!("bands {:?}", edges);
    println!(
        "x_true      {}",
        energy(&mut sp, &x_true).iter().map(|v| format!("{v:6.2}")).collect::<Vec<_>>().join(" ")
    );
    let mut x = bl.apply(&ch.apply_inverse(&target));
    for run in 1..=12 {
        let y = sys.run(std::slice::from_ref(&x), PERIODIC).unwrap().swap_remove(0);
        let e: Vec<f64> = target.iter().zip(&y).map(|(d, v)| d - v).collect();
        let dx: Vec<f64> = x.iter().zip(&x_true).map(|(a, b)| a - b).collect();
        let err = (e.iter().map(|v| v * v).sum::<f64>() / target.iter().map(|v| v * v).sum::<f64>()).sqrt();
        println!(
            "run {run:2} {:6.1}%  dx {}  | e {}",
            100.0 * err,
            energy(&mut sp, &dx).iter().map(|v| format!("{v:6.2}")).collect::<Vec<_>>().join(" "),
            energy(&mut sp, &e).iter().map(|v| format!("{v:5.2}")).collect::<Vec<_>>().join(" ")
        );
        let p = bl.apply(&ch.apply_inverse(&e));
        for (xi, pi) in x.iter_mut().zip(&p) {
            *xi += 0.5 * pi;
        }
    }
}

/// Variants outside `measure`: rectangular-window continuous random FRF, and Gaussian
/// (random-amplitude) band-limited targets instead of flat-amplitude multisines.
#[test]
#[ignore]
fn fig3_other_variants() {
    use rand_distr::{Distribution, StandardNormal};
    use runner_core::circulant::BandLimiter;
    use runner_core::frf::{WelchConfig, welch};
    use runner_core::signal::{PeriodicNoise, Window, signal_rng};
    for kp in [0.3, 0.4] {
        // Rectangular-window Welch on one record from rest (settle one frame), 10 frames of N.
        let len = 11 * N;
        let x = PeriodicNoise::new(len, FS, &RandomSpec::white(0.1, 5.0, 1.0)).unwrap().generate(&mut signal_rng(1000));
        let mut sys = rig(kp);
        let y = sys.run(std::slice::from_ref(&x), runner_core::RunMode::Transient).unwrap().swap_remove(0);
        let wc = WelchConfig { frame_len: N, overlap: 0.0, window: Window::Rectangular };
        let frf = welch(&x[N..], &y[N..], FS, &wc, Some(band())).unwrap();
        let model = fit_rational(&frf, &FitConfig::default()).unwrap();
        let bins = model.eval_bins(N, FS);
        let so = model.second_order().unwrap();
        let ts = targets(kp, 1..=6);
        let fates: Vec<String> = ts.iter().map(|t| format!("{:.1}", run(kp, t, &bins, 0.5, false, 12)[12])).collect();
        println!(
            "k'={kp} welch rect: f_n {:.3} ζ {:.3}; conv λ=0.5 seed 1: {}; run 12 seeds 1-6: {}",
            so.natural_frequency_hz,
            so.damping_ratio,
            fmt(&run(kp, &ts[0], &bins, 0.5, false, 9)),
            fates.join(" ")
        );
        // Gaussian targets with the baseline FRF.
        let (bins, _) = frf_bins(kp, &BASE);
        let mut bl = BandLimiter::new(band(), N, FS).unwrap();
        let mut conv = 0;
        let mut finals = Vec::new();
        for seed in 1..=20u64 {
            let mut rng = signal_rng(seed);
            let w: Vec<f64> = (0..N).map(|_| StandardNormal.sample(&mut rng)).collect();
            let mut g = bl.apply(&w);
            let s = 1.0 / rms(&g);
            g.iter_mut().for_each(|v| *v *= s);
            let t = sys.run(std::slice::from_ref(&g), PERIODIC).unwrap().swap_remove(0);
            let e = run(kp, &t, &bins, 0.5, false, 12);
            conv += usize::from(e[12] < 5.0);
            finals.push(format!("{:.0}", e[12]));
        }
        println!("k'={kp} gaussian targets, baseline FRF: {conv}/20 below 5% at run 12: {}", finals.join(" "));
    }
}
