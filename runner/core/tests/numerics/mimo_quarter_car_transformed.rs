//! Sysid on the quarter car (road → travel, and road → body_acc + travel) with the nonlinearity
//! in transformed coordinates — travel and travel rate, each term shaped by the identity and a
//! double integral, |rate| in the rate basis ([`displacement_and_rate`]) — against the static
//! polynomials of the responses, with everything else the same: target (seed 1), C̃ (pinv of the
//! 4/4-smoothed FRF matrix at 0.1 × the level), identification data (seed 99, 5 averaged runs at
//! the level), λ = 0.5, 9 runs.
//!
//! Why it works: with the travel measured, road = C_lin δ + (∬/m_s + (m_s + m_u)/(m_s k_t)) F_nl
//! where F_nl = f_b(−δ) − (f_d(δ') − c δ') is the suspension's nonlinear force (see
//! fmu/quarter_car): a static function of travel and its rate, reaching the road through a
//! double integral plus a constant. Static polynomials of the responses miss both the rate and
//! the filter, fit x − C̃y badly and their q′ corrupts the Jacobian: that iteration diverges.

use crate::mimo_support;
use fmu_export::Plant;
use mimo_support::*;
use runner_core::System;
use runner_core::ident::*;
use runner_core::ident::{DegreeChoice, IdentOptions, RecordSelection};
use runner_core::iterate::*;

/// Variants of the preset [`displacement_and_rate`] structure.
#[derive(Clone, Copy, PartialEq)]
enum Variant {
    Preset,
    /// The rate polynomial replaced by a line, |rate| and 4 ramps (a linear spline).
    Ramps,
    /// Plus the linear terms of the rig's exact inverse, road = (∬/m_s + κ) m_s body_acc − travel
    /// − (m_u/k_t) travel'': body_acc shaped by identity and ∬, travel''. They let the fit move
    /// C̃ = H⁺ (one left inverse of many) towards the physical one.
    LinearInverse,
}

/// Error % per run (static, transformed), the transformed model and its identification response.
fn study(
    outputs: &[&str],
    level: f64,
    variant: Variant,
) -> (Vec<f64>, Vec<f64>, TransformedNonlinearity, Vec<Vec<f64>>) {
    let s = Setup { level, ..QUARTER_CAR };
    let mut sys = quarter_car(outputs);
    let t = target(&mut sys, s, 1);
    let low = smoothed(&mut sys, s, 0.1 * s.level, 4, 4);
    let cfg = nine_runs(s);
    let mut c_tilde = inverse(&low, s.n);
    let x = drive_noise(s, sys.n_inputs(), s.level, 99);
    let y = averaged_response_mimo(&mut sys, &x, PERIODIC, 5, None).unwrap();
    let opts = IdentOptions {
        degree: DegreeChoice::Fixed(3),
        selection: RecordSelection::Full,
        lowpass_hz: None,
        sample_rate: s.fs,
    };
    let q = identify_response_nonlinearity(&x, &y, &mut c_tilde, &opts, Coupling::Full).unwrap();
    let mut stat = SystemIdentification::new(c_tilde.clone(), q).unwrap();
    let stat = iterate(&mut sys, &t, &mut stat, &cfg).unwrap().error_percent();
    let travel = outputs.iter().position(|o| *o == "travel").unwrap();
    let mut structure = displacement_and_rate(travel, outputs.len(), 3, s.band, s.fs).unwrap();
    let linear = |coordinate, shaping| TermSpec { coordinate, degree: 1, abs: false, hinges: 0, shaping };
    match variant {
        Variant::Preset => {}
        Variant::Ramps => {
            structure.terms[1].degree = 1;
            structure.terms[1].hinges = 4;
        }
        Variant::LinearInverse => {
            let n = outputs.len();
            if let Some(acc) = outputs.iter().position(|o| *o == "body_acc") {
                let both = vec![Operator::Identity, Operator::DoubleIntegral];
                structure.terms.push(linear(Coordinate::channel(acc, n, Operator::Identity), both));
            }
            let travel_acc = Coordinate::channel(travel, n, Operator::SecondDerivative);
            structure.terms.push(linear(travel_acc, vec![Operator::Identity]));
        }
    }
    let q = identify_transformed_nonlinearity(&x, &y, &mut c_tilde, &opts, &structure).unwrap();
    println!("{outputs:?} level {level}: residual rms {:.3e}, offset {:.3e}", q.residual_rms[0], q.offset[0]);
    for (k, name) in ["travel", "travel rate"].iter().enumerate() {
        for (m, op) in structure.terms[k].shaping.iter().enumerate() {
            println!("  {name}, {}: {:?}", op.name(), q.curves[0][k][m]);
        }
    }
    let mut tr = SystemIdentification::new(c_tilde, q.clone()).unwrap();
    let tr = iterate(&mut sys, &t, &mut tr, &cfg).unwrap().error_percent();
    println!("{}", table(&format!("{outputs:?} level {level} sysid static     "), &stat));
    println!("{}", table(&format!("{outputs:?} level {level} sysid transformed, {}", variant.name()), &tr));
    (stat, tr, q, y)
}

impl Variant {
    fn name(self) -> &'static str {
        match self {
            Variant::Preset => "preset",
            Variant::Ramps => "4 ramps in the rate",
            Variant::LinearInverse => "plus linear inverse terms",
        }
    }
}

fn run9(e: &[f64]) -> f64 {
    e.get(9).copied().unwrap_or(f64::NAN)
}

/// Why the static polynomials fail, stated as the mechanism instead of one target's fate: a
/// model that is the rig's inverse to first order multiplies the error by 1 − λ ± 0.1 every run
/// (`iterate_sysid`: 0.502–0.536 at λ = 0.5); one that misses the rate and the filter does not,
/// so some run-to-run ratio of `e` (error % per run, run 0 first) lies outside 0.4–0.6, or the
/// iteration stopped before run 9 (a drive the rig refused). Whether it then diverges (it does
/// here, README table) is that target's luck, not asserted.
fn assert_not_first_order_inverse(label: &str, e: &[f64]) {
    let ratios: Vec<f64> = e[1..].windows(2).map(|w| w[1] / w[0]).collect();
    assert!(
        ratios.len() < 8 || ratios.iter().any(|r| !(0.4..=0.6).contains(r)),
        "{label}: static polynomials contract by 1 − λ every run, as if they were the rig's inverse: {ratios:.3?}"
    );
}

#[test]
fn travel_and_rate_converge_where_static_polynomials_diverge_body_acc_and_travel() {
    for (level, bound) in [(0.005, 3.0), (0.01, 6.0)] {
        let (stat, tr, _, _) = study(&["body_acc", "travel"], level, Variant::Preset);
        assert!(run9(&tr) < bound, "level {level}: transformed run 9 {}", run9(&tr));
        assert_not_first_order_inverse(&format!("body_acc + travel, level {level}"), &stat);
    }
}

/// `g` minus its least-squares line over the samples `v`: the part no linear model holds.
fn detrended(v: &[f64], g: impl Fn(f64) -> f64) -> Vec<f64> {
    let n = v.len() as f64;
    let (mv, mg) = (v.iter().sum::<f64>() / n, v.iter().map(|&x| g(x)).sum::<f64>() / n);
    let cov: f64 = v.iter().map(|&x| (x - mv) * (g(x) - mg)).sum();
    let var: f64 = v.iter().map(|&x| (x - mv).powi(2)).sum();
    v.iter().map(|&x| g(x) - mg - cov / var * (x - mv)).collect()
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// Travel only: also compares the identified damper law with the plant's. Road = … + A F_nl with
/// A = ∬/m_s + κ, κ = (m_s + m_u)/(m_s k_t), F_nl ∋ −f_d(δ'), so the rate curves should be
/// q_∬ = −f_d/m_s and q_I = −κ f_d up to a line (the linear damping sits in C̃). Measured over
/// the identification data's travel rates, after removing the best line from each.
#[test]
fn travel_and_rate_converge_where_static_polynomials_diverge_travel_only() {
    let p = quarter_car::QuarterCar::new().parameters();
    let kappa = (p.m_s + p.m_u) / (p.m_s * p.k_t);
    for (level, bound) in [(0.005, 0.5), (0.01, 8.0)] {
        let (stat, tr, mut q, y) = study(&["travel"], level, Variant::Preset);
        assert!(run9(&tr) < bound, "level {level}: transformed run 9 {}", run9(&tr));
        assert_not_first_order_inverse(&format!("travel, level {level}"), &stat);
        let z = q.coordinates(&y).unwrap();
        let (travel, rate) = (&z[0], &z[1]);
        let curves = &q.curves[0][1];
        let truth = detrended(rate, |v| p.damper_force(v));
        let from_dd = detrended(rate, |v| -p.m_s * curves[1].eval(v));
        let from_id = detrended(rate, |v| -curves[0].eval(v) / kappa);
        let err = |f: &[f64]| rms(&f.iter().zip(&truth).map(|(a, b)| a - b).collect::<Vec<_>>()) / rms(&truth);
        let min_travel = travel.iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "level {level}: travel rate rms {:.4} m/s, min travel {min_travel:.4} m (bump stop at −{}); damper \
             force beyond a line: plant rms {:.1} N, relative error of −m_s q_∬ {:.2}, of −q_I/κ {:.2}",
            rms(rate),
            p.bump_gap,
            rms(&truth),
            err(&from_dd),
            err(&from_id)
        );
        // What the comparison rests on, from the plant's parameters: the identification data
        // reach past the damper's blow-off knee (rate rms above v_knee), so the rate curve has a
        // nonlinearity to fit, and at 10 mm the bump stop engages (travel below −bump_gap).
        // How close the fitted curves come to the plant's law is printed, not asserted: they are
        // an effective model (README: 65% and 126% rms off beyond the best line), C̃'s
        // rational-fit errors and the identity shaping share the work.
        assert!(rms(rate) > p.v_knee, "level {level}: travel rate rms {} below the knee {}", rms(rate), p.v_knee);
        if level >= 0.01 {
            assert!(min_travel < -p.bump_gap, "level {level}: the bump stop never engages (min travel {min_travel})");
        }
    }
}

/// Travel only, the rate curve as a linear spline (a line, |rate| and 4 ramps at the quintiles):
/// the damper's blow-off knee and linear growth beyond the data, where a cubic's q′ keeps rising.
#[test]
fn ramps_in_the_rate_basis_travel_only() {
    for (level, bound) in [(0.005, 0.3), (0.01, 4.0)] {
        let (_, tr, _, _) = study(&["travel"], level, Variant::Ramps);
        assert!(run9(&tr) < bound, "level {level}: transformed with ramps, run 9 {}", run9(&tr));
    }
}

/// With the linear terms of the exact inverse the two-output rig converges like the inverse FRF
/// estimate G (which regresses that inverse directly): measured run 9 0.316% at 5 mm, 0.618% at
/// 10 mm (G 0.095 and 0.078; conventional 0.353 and 49.9).
#[test]
fn linear_inverse_terms_body_acc_and_travel() {
    for (level, bound) in [(0.005, 0.5), (0.01, 1.0)] {
        let (_, tr, _, _) = study(&["body_acc", "travel"], level, Variant::LinearInverse);
        assert!(run9(&tr) < bound, "level {level}: with linear inverse terms, run 9 {}", run9(&tr));
    }
    for (level, bound) in [(0.005, 0.5), (0.01, 8.0)] {
        let (_, tr, _, _) = study(&["travel"], level, Variant::LinearInverse);
        println!("travel only, level {level}, with travel'': run 9 {}", run9(&tr));
        assert!(run9(&tr) < bound, "level {level}: travel only with travel'', run 9 {}", run9(&tr));
    }
}
