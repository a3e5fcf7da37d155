mod iterate_support;
use iterate_support::*;
use runner::ident::*;
use runner::iterate::*;
use runner::RunMode;

fn ident(kp: f64, mode: RunMode, sel: RecordSelection, random: bool, noise: Option<f64>, lp: Option<f64>) -> Polynomial {
    let mut sys = rig(kp);
    let x = if random { band_noise(N, band(), 1.0, 99) } else { identification_sine() };
    let tgt_rms_noise = noise.map(|lvl| {
        let t = target(&mut rig(kp), PERIODIC, 1);
        MeasurementNoise::relative_to(lvl, &t, 5).unwrap()
    });
    let y = averaged_response(&mut sys, &x, mode, 5, tgt_rms_noise).unwrap();
    let mut o = IdentOptions::new(FS);
    o.selection = sel;
    o.lowpass_hz = lp;
    let nl = identify_nonlinearity(&x, &y, &analytic_bins(N), &o).unwrap();
    println!("kp {kp} {mode:?} {sel:?} random={random} noise={noise:?} lp={lp:?}: {:?} rms {:.2e}", nl.polynomial.coefficients, nl.residual_rms);
    nl.polynomial
}

#[test]
fn explore() {
    for mode in [PERIODIC, RunMode::Transient] {
        for sel in [RecordSelection::Full, RecordSelection::Trim { fraction: 0.1 }, RecordSelection::Window { taper: 0.1 }] {
            ident(0.4, mode, sel, false, None, None);
            ident(0.4, mode, sel, true, None, None);
        }
    }
    ident(0.4, PERIODIC, RecordSelection::Full, false, Some(0.05), None);
    ident(0.4, PERIODIC, RecordSelection::Full, false, Some(0.05), Some(15.0));
    ident(0.4, PERIODIC, RecordSelection::Full, true, Some(0.05), None);
    ident(0.4, PERIODIC, RecordSelection::Full, true, Some(0.05), Some(15.0));
    ident(0.0, PERIODIC, RecordSelection::Full, true, None, None);

    for (random, mode) in [(true, PERIODIC), (false, PERIODIC), (true, RunMode::Transient), (false, RunMode::Transient)] {
        let q = ident(0.4, mode, RecordSelection::Trim { fraction: 0.1 }, random, None, None);
        let mut sys = rig(0.4);
        let t = target(&mut sys, mode, 1);
        let mut s = SystemIdentification::new(&analytic_bins(N), q, N).unwrap();
        let cfg = IterationConfig::new(band(), mode);
        let out = iterate(&mut sys, &t, &mut s, &cfg).unwrap();
        println!("{}", table(&format!("sysid random={random} {mode:?}"), &out.error_percent()));
    }
}
