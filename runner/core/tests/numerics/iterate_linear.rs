//! Linear rig (k′ = 0): every strategy must converge, and sysid must coincide with conventional.

use crate::iterate_support;
use iterate_support::*;
use num_complex::Complex64;
use runner_core::ident::{IdentOptions, averaged_response, identify_nonlinearity};
use runner_core::iterate::*;

fn config() -> IterationConfig {
    IterationConfig::new(band(), PERIODIC)
}

/// A deliberately wrong linear model: stiffness 5% high and damping 20% low, so the iteration
/// has real work to do on a linear rig.
fn mismatched_bins() -> Vec<Complex64> {
    let c = duffing::Coefficients::from_parameters(100.0, 1.0, 0.1, 0.0);
    let (k, m, damp) = (1.05 * c.k, c.m, 0.8 * c.c);
    analytic_bins(N)
        .iter()
        .enumerate()
        .map(|(l, h_true)| {
            let w = 2.0 * std::f64::consts::PI * l as f64 * FS / N as f64;
            let h_lin = Complex64::new(c.k, 0.0) / Complex64::new(c.k - c.m * w * w, c.c * w);
            let h_wrong = Complex64::new(k, 0.0) / Complex64::new(k - m * w * w, damp * w);
            h_true / h_lin * h_wrong
        })
        .collect()
}

#[test]
fn exact_frf_gets_run_1_to_the_discretisation_error_for_every_strategy() {
    let mut sys = rig(0.0);
    let t = target(&mut sys, PERIODIC, 1);
    let h = analytic_bins(N);
    let x = band_noise(1.0, 99);
    let y = averaged_response(&mut sys, &x, PERIODIC, 5, None).unwrap();
    let q = identify_nonlinearity(&x, &y, &h, &IdentOptions::new(FS)).unwrap().polynomial;
    // On a linear rig the identified nonlinearity vanishes: measured |a_k| ≤ 9.0e-7 (the
    // discretised rig against the analytic FRF); 5e-6 allows 5×.
    assert!(q.coefficients.iter().all(|a| a.abs() < 5e-6), "{:?}", q.coefficients);
    let mut strategies: Vec<Box<dyn Strategy>> = vec![
        Box::new(Conventional::single_channel(&h, N).unwrap()),
        Box::new(Broyden::single_channel(&h, N).unwrap()),
        Box::new(SystemIdentification::single_channel(&h, q, N).unwrap()),
    ];
    for s in strategies.iter_mut() {
        let out = iterate(&mut sys, std::slice::from_ref(&t), s.as_mut(), &config()).unwrap();
        println!("{}", table(&format!("linear exact FRF {}", out.strategy), &out.error_percent()));
        println!("  run 1 error {:.2e}", out.runs[0].error);
        // The analytic FRF misses the discretised rig only by its integration error: measured
        // run 1 error 1.2e-6 (conventional, Broyden) and 2.9e-6 (sysid, whose q is not quite 0);
        // 1e-5 is 3.4× the worst. A Jacobian off by even 0.1% would leave ~1e-3.
        assert!(out.runs[0].error < 1e-5, "{} run 1 error {:e}", out.strategy, out.runs[0].error);
        assert_eq!(out.stop, StopReason::Converged);
    }
}

#[test]
fn all_strategies_converge_with_a_mismatched_linear_model_and_sysid_coincides_with_conventional() {
    let mut sys = rig(0.0);
    let t = target(&mut sys, PERIODIC, 1);
    let h = mismatched_bins();
    let mut cfg = config();
    cfg.max_runs = 20;
    cfg.tolerance = 1e-4;
    let conventional =
        iterate(&mut sys, std::slice::from_ref(&t), &mut Conventional::single_channel(&h, N).unwrap(), &cfg).unwrap();
    let broyden =
        iterate(&mut sys, std::slice::from_ref(&t), &mut Broyden::single_channel(&h, N).unwrap(), &cfg).unwrap();
    // With q ≡ 0 the identified Jacobian is C̃ alone: the same operator as the conventional C_h.
    let zero_q = runner_core::ident::Polynomial::new(vec![0.0; 4]);
    let sysid = iterate(
        &mut sys,
        std::slice::from_ref(&t),
        &mut SystemIdentification::single_channel(&h, zero_q, N).unwrap(),
        &cfg,
    )
    .unwrap();
    for out in [&conventional, &broyden, &sysid] {
        println!("{}", table(&format!("linear mismatched FRF {}", out.strategy), &out.error_percent()));
        assert_eq!(out.stop, StopReason::Converged, "{}", out.strategy);
    }
    assert_eq!(conventional.runs.len(), sysid.runs.len());
    for (a, b) in conventional.runs.iter().zip(&sysid.runs) {
        assert!((a.error - b.error).abs() < 1e-12, "run {}: {} vs {}", a.run, a.error, b.error);
    }
    // Broyden learns the secant and needs no more runs than the fixed Jacobian.
    assert!(broyden.runs.len() <= conventional.runs.len());
}
