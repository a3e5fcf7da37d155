mod iterate_support;
use iterate_support::*;
use runner::iterate::*;
use runner::circulant::Band;
use runner::System;

#[test]
fn explore3() {
    for hi in [5.0, 4.0] {
    for level in [0.5, 0.7, 1.0] {
        for kp in [0.3, 0.4] {
            let mut sys = rig(kp);
            let b = Band::new(0.1, hi).unwrap();
            let drive = band_noise(N, b, level, 1);
            let t = sys.run(&[drive.clone()], PERIODIC).unwrap().swap_remove(0);
            // H1 at the same level
            let mut sp = runner::circulant::Spectral::new(N).unwrap();
            let mut sxy = vec![num_complex::Complex64::default(); N/2+1];
            let mut sxx = vec![0.0; N/2+1];
            for f in 0..10 {
                let x = band_noise(N, b, level, 1000 + f);
                let y = sys.run(&[x.clone()], PERIODIC).unwrap().swap_remove(0);
                let xs = sp.half_spectrum(&x); let ys = sp.half_spectrum(&y);
                for l in 0..=N/2 { sxy[l] += ys[l]*xs[l].conj(); sxx[l] += xs[l].norm_sqr(); }
            }
            let an = analytic_bins(N);
            let raw: Vec<_> = (0..=N/2).map(|l| if b.contains_bin(l, N, FS) { sxy[l]/sxx[l] } else { an[l] }).collect();
            let h = rational_fit_bins(&raw);
            let mut cfg = IterationConfig::new(b, PERIODIC);
            cfg.max_runs = 12; cfg.divergence_runs = 100; cfg.tolerance = 0.0;
            let mut c = Conventional::new(&h, N).unwrap();
            let out = iterate(&mut sys, &t, &mut c, &cfg).unwrap();
            println!("{} (target rms {:.3})", table(&format!("hi {hi} lvl {level} kp {kp} conv"), &out.error_percent()), rms(&t));
        }
    }
    }
}
