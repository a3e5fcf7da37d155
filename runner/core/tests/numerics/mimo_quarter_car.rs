//! The quarter car (base excitation, one drive: the road) with one response (suspension travel)
//! and with two (body acceleration and travel, inverted in least squares per bin: the 1 × 2
//! pseudo-inverse H⁺ = Hᴴ/|H|², in raw units, so body acceleration dominates the fit).
//!
//! Measured: conventional and Broyden converge at road rms 5 mm; at 10 mm conventional stalls
//! and Broyden creeps down. Sysid with a static polynomial of the responses diverges at every
//! level: the rig's dominant nonlinearity is the asymmetric damper, a function of the travel
//! *rate* (nonlinear at any amplitude, since bump and rebound slopes differ), which no static
//! q(travel) or q(body_acc) represents; the fitted cubic's q′ then corrupts the Jacobian.
//! Sysid in travel and travel-rate coordinates converges: mimo_quarter_car_transformed.rs.

use crate::mimo_support;
use mimo_support::*;
use runner_core::circulant_block::PseudoInverse;
use runner_core::ident::*;
use runner_core::iterate::*;

fn study(outputs: &[&str], level: f64) -> Vec<(String, Vec<f64>)> {
    let s = Setup { level, ..QUARTER_CAR };
    let mut sys = quarter_car(outputs);
    let t = target(&mut sys, s, 1);
    let full = smoothed(&mut sys, s, s.level, 4, 4);
    let low = smoothed(&mut sys, s, 0.1 * s.level, 4, 4);
    let cfg = nine_runs(s);
    let mut rows = Vec::new();
    let mut conv = Conventional::new(&full, s.n, PseudoInverse::default()).unwrap();
    rows.push(("conventional".to_string(), iterate(&mut sys, &t, &mut conv, &cfg).unwrap().error_percent()));
    let mut broyden = Broyden::new(&full, s.n, PseudoInverse::default()).unwrap();
    rows.push(("broyden".to_string(), iterate(&mut sys, &t, &mut broyden, &cfg).unwrap().error_percent()));
    let g = frf_matrix(&mut sys, s, s.level).inverse_estimate_bins(1e-6);
    let mut direct = Conventional::from_inverse_bins(&g, s.n).unwrap();
    rows.push((
        "conventional, inverse FRF x on y".to_string(),
        iterate(&mut sys, &t, &mut direct, &cfg).unwrap().error_percent(),
    ));
    let mut sysid_s = sysid(&mut sys, s, &low, Coupling::Full);
    let out = iterate(&mut sys, &t, &mut sysid_s, &cfg).unwrap();
    for (c, name) in outputs.iter().enumerate() {
        println!("{}", table(&format!("  sysid {name}"), &out.channel_error_percent(c)));
    }
    rows.push(("sysid".to_string(), out.error_percent()));
    for (label, e) in &rows {
        println!("{}", table(&format!("{outputs:?} level {level} {label}"), e));
    }
    rows
}

/// Error in percent after run 9 of the row `label` (NaN if the iteration stopped earlier).
fn run9(rows: &[(String, Vec<f64>)], label: &str) -> f64 {
    rows.iter().find(|r| r.0 == label).expect("row").1.get(9).copied().unwrap_or(f64::NAN)
}

#[test]
fn travel_only() {
    let rows = study(&["travel"], 0.005);
    assert!(run9(&rows, "conventional") < 1.0 && run9(&rows, "broyden") < 0.5);
    study(&["travel"], 0.01);
}

#[test]
fn body_acceleration_and_travel_in_least_squares() {
    let rows = study(&["body_acc", "travel"], 0.005);
    assert!(run9(&rows, "conventional") < 1.0 && run9(&rows, "broyden") < 0.5);
    let rows = study(&["body_acc", "travel"], 0.01);
    assert!(run9(&rows, "conventional, inverse FRF x on y") < 0.2, "{rows:?}");
    assert!(run9(&rows, "conventional") > 10.0, "measured: C_h⁺ stalls at 10 mm");
}
