mod iterate_support;
use iterate_support::*;
use runner::ident::*;
use runner::iterate::*;

#[test]
fn explore2() {
    for kp in [0.3, 0.4] {
        let mut sys = rig(kp);
        let h1 = rational_fit_bins(&measured_h1(&mut sys, 1.0, 10, 1000));
        let raw = measured_h1(&mut sys, 1.0, 10, 1000);
        for l in [8usize, 32, 48, 96, 160] { println!("bin {l}: raw {:.4} fit {:.4}", raw[l], h1[l]); }
        let an = analytic_bins(N);
        let l = 32; // 1 Hz
        println!("kp {kp}: H1(1Hz) {:.4} analytic {:.4}; H1(3Hz) {:.4} an {:.4}", h1[l], an[l], h1[96], an[96]);
        let t = target(&mut sys, PERIODIC, 1);
        for gain in [0.5, 0.2] {
            let mut cfg = IterationConfig::new(band(), PERIODIC);
            cfg.gain = gain;
            cfg.max_runs = 15;
            cfg.divergence_runs = 100;
            cfg.tolerance = 0.0;
            let mut c = Conventional::new(&h1, N).unwrap();
            let out = iterate(&mut sys, &t, &mut c, &cfg).unwrap();
            println!("{}", table(&format!("conv kp {kp} gain {gain}"), &out.error_percent()));
            let mut b = Broyden::new(&h1, N).unwrap();
            let out = iterate(&mut sys, &t, &mut b, &cfg).unwrap();
            println!("{} skipped {}", table(&format!("broyden kp {kp} gain {gain}"), &out.error_percent()), b.skipped_updates());
        }
    }
    // linear
    let mut sys = rig(0.0);
    let t = target(&mut sys, PERIODIC, 1);
    let an = analytic_bins(N);
    let cfg = IterationConfig::new(band(), PERIODIC);
    let mut c = Conventional::new(&an, N).unwrap();
    println!("{}", table("lin conv", &iterate(&mut sys, &t, &mut c, &cfg).unwrap().error_percent()));
    let mut b = Broyden::new(&an, N).unwrap();
    println!("{}", table("lin broyden", &iterate(&mut sys, &t, &mut b, &cfg).unwrap().error_percent()));
    // noise sysid
    let mut sys = rig(0.4);
    let t = target(&mut sys, PERIODIC, 1);
    for random in [true, false] {
        let noise = MeasurementNoise::relative_to(0.05, &t, 5).unwrap();
        let x = if random { band_noise(N, band(), 1.0, 99) } else { identification_sine() };
        let y = averaged_response(&mut sys, &x, PERIODIC, 5, Some(noise)).unwrap();
        let mut o = IdentOptions::new(FS);
        o.lowpass_hz = Some(15.0);
        let nl = identify_nonlinearity(&x, &y, &an, &o).unwrap();
        println!("noise ident random={random}: {:?}", nl.polynomial.coefficients);
        let mut s = SystemIdentification::new(&an, nl.polynomial, N).unwrap();
        let mut cfg = IterationConfig::new(band(), PERIODIC);
        cfg.noise = Some(noise);
        cfg.max_runs = 12;
        let out = iterate(&mut sys, &t, &mut s, &cfg).unwrap();
        println!("{} {:?}", table("noise sysid meas", &out.error_percent()), out.stop);
        println!("{}", table("noise sysid true", &out.true_error_percent().unwrap()));
        let mut cfg2 = cfg.clone();
        cfg2.noise = Some(noise);
        let h1 = measured_h1(&mut sys, 1.0, 10, 1000);
        let mut c = Conventional::new(&h1, N).unwrap();
        let out = iterate(&mut sys, &t, &mut c, &cfg2).unwrap();
        println!("{} {:?}", table("noise conv meas", &out.error_percent()), out.stop);
    }
}
