//! Every strategy on every bundled rig, through the one engine: a new strategy or rig is one line
//! in [`MATRIX`] (or [`RIGS`]). Each cell builds the strategy the way `runner iterate` does
//! (measured FRF, identification for sysid), iterates 9 runs at λ = 0.5 and checks the outcome
//! the cell expects. Where a method fails, the cell states no single target's fate (one target
//! converging or not is luck of its realisation, README "Figs. 3 and 4 as populations"): either
//! a population statement over targets, or the mechanism (a model that is not the rig's inverse
//! to first order does not contract by 1 − λ). A toy strategy written here, outside the library,
//! runs through the same engine on every rig: implementing [`Strategy`] is all a new method
//! needs to iterate.

use crate::mimo_support;

use mimo_support::{QUARTER_CAR, Setup, TWO_ACTUATOR, quarter_car, target, two_actuator};
use nalgebra::DMatrix;
use runner_core::RunMode;
use runner_core::System;
use runner_core::circulant_block::{BlockCirculant, PseudoInverse};
use runner_core::frf::FitConfig;
use runner_core::ident::RecordSelection;
use runner_core::iterate::{Channels, IterationConfig, Strategy, iterate};
use runner_core::signal::Band;
use runner_native::NativeSystem;
use runner_study::study::{IdentExcitation, Method, StudySetup, build_strategy, measure_frf_matrix};

const PERIODIC: RunMode = RunMode::Periodic { lead_in: 2 };

/// A rig of the matrix: how to make it, its study setup and the orders of the rational fit
/// that smooths its FRF (numerator, denominator).
struct Rig {
    name: &'static str,
    make: fn() -> Box<dyn System>,
    setup: Setup,
    fit: (usize, usize),
}

fn duffing(kp: f64) -> Box<dyn System> {
    Box::new(NativeSystem::<duffing::Duffing>::new(64.0, &[("kp", kp)], &["drive"], &["y"]).unwrap())
}

const DUFFING: Setup = Setup { fs: 64.0, n: 2048, band: Band { lo: 0.1, hi: 5.0 }, level: 1.0 };

const RIGS: [Rig; 5] = [
    Rig { name: "linear duffing", make: || duffing(0.0), setup: DUFFING, fit: (1, 2) },
    Rig { name: "duffing k'=0.4", make: || duffing(0.4), setup: DUFFING, fit: (1, 2) },
    Rig {
        name: "two actuator",
        make: || Box::new(two_actuator(20.0)),
        setup: Setup { level: 0.03, ..TWO_ACTUATOR },
        fit: (3, 4),
    },
    Rig { name: "quarter car travel", make: || Box::new(quarter_car(&["travel"])), setup: QUARTER_CAR, fit: (4, 4) },
    Rig {
        name: "quarter car body_acc+travel",
        make: || Box::new(quarter_car(&["body_acc", "travel"])),
        setup: Setup { level: 0.005, ..QUARTER_CAR },
        fit: (4, 4),
    },
];

/// What a cell must show after 9 runs.
#[derive(Clone, Copy, Debug)]
enum Expect {
    /// The best error (target seed 1) below a bound.
    Below(f64),
    /// A population statement for a method the paper predicts to fail: over target seeds
    /// 1..=`POPULATION` at most `at_most` reach 1% within 9 runs (the campaign's "converged").
    FewConverge { at_most: usize },
    /// A model that is not the rig's inverse to first order: sysid with a first-order-exact model
    /// multiplies the error by 1 − λ ± 0.1 every run (`iterate_sysid`, measured 0.502–0.536), so
    /// some run-to-run ratio of target seed 1 lies outside 0.4–0.6. It states why the cell does
    /// not converge like sysid, not whether it diverges.
    NotFirstOrderInverse,
}
use Expect::{Below, FewConverge, NotFirstOrderInverse};

/// Target seeds of a population cell.
const POPULATION: u64 = 10;

/// (rig, method, expected outcome after 9 runs).
///
/// At k′ = 0.4 and drive rms 1.0 the full population (README, `runner campaign run
/// scripts/paper/population_full.yaml`) has conventional and Broyden converging to 1% for 0 of 90
/// studies: by the rule of three p ≤ 3.3% (95%), and then 3 or more of 10 converge with
/// probability 0.4%, so `at_most: 2`. The inverse estimate G at the full level is, like C_h, one
/// linearisation at the operating level; the campaign does not run it, so its cell is the
/// mechanism instead.
const MATRIX: [(&str, Method, Expect); 25] = [
    ("linear duffing", Method::Conventional, Below(1e-3)),
    ("linear duffing", Method::Broyden, Below(1e-3)),
    ("linear duffing", Method::Sysid, Below(1e-3)),
    ("linear duffing", Method::Inverse, Below(1e-3)),
    ("linear duffing", Method::Hybrid, Below(1e-3)),
    ("duffing k'=0.4", Method::Conventional, FewConverge { at_most: 2 }),
    ("duffing k'=0.4", Method::Broyden, FewConverge { at_most: 2 }),
    ("duffing k'=0.4", Method::Sysid, Below(0.01)),
    ("duffing k'=0.4", Method::Inverse, NotFirstOrderInverse),
    ("duffing k'=0.4", Method::Hybrid, Below(0.01)),
    ("two actuator", Method::Conventional, Below(0.05)),
    ("two actuator", Method::Broyden, Below(0.05)),
    ("two actuator", Method::Sysid, Below(0.01)),
    ("two actuator", Method::Inverse, Below(0.05)),
    ("two actuator", Method::Hybrid, Below(0.01)),
    // One channel at 10 mm road: conventional stalls near 7%, Broyden creeps on; static
    // polynomials of travel cannot model the damper's rate dependence (see
    // mimo_quarter_car.rs and mimo_quarter_car_transformed.rs), so sysid's model is not the
    // rig's inverse.
    ("quarter car travel", Method::Conventional, Below(0.1)),
    ("quarter car travel", Method::Broyden, Below(0.05)),
    ("quarter car travel", Method::Sysid, NotFirstOrderInverse),
    ("quarter car travel", Method::Inverse, Below(0.05)),
    // The hybrid refits the same static polynomials, and steps with the model's own drive
    // difference: with a model of the wrong structure it diverges (138%, 300%, 1345%, ...).
    ("quarter car travel", Method::Hybrid, NotFirstOrderInverse),
    ("quarter car body_acc+travel", Method::Conventional, Below(0.05)),
    ("quarter car body_acc+travel", Method::Broyden, Below(0.05)),
    ("quarter car body_acc+travel", Method::Sysid, NotFirstOrderInverse),
    ("quarter car body_acc+travel", Method::Inverse, Below(0.05)),
    // Where sysid's first step blows up (613% at run 2), the hybrid's refit and corrections
    // recover: 50.0, 32.8, 20.9, ..., 2.14% at run 9.
    ("quarter car body_acc+travel", Method::Hybrid, Below(0.05)),
];

/// The strategy `runner iterate` builds for `method` on this rig (the CLI's defaults): one
/// setup for every channel count, the paper's sine identification on one channel, periodic
/// noise on several.
fn build(system: &mut dyn System, rig: &Rig, method: Method) -> Box<dyn Strategy> {
    let s = rig.setup;
    let mut setup = StudySetup::paper(method, s.band, PERIODIC, s.level);
    setup.fit_orders = rig.fit;
    if method.identifies() {
        setup.frf_rms = 0.1 * s.level;
    }
    if system.n_inputs() == 1 && system.n_outputs() == 1 {
        setup.ident = IdentExcitation::Sine { amplitude: 2.0 * s.level, frequency_hz: 1.4 };
    } else {
        setup.ident = IdentExcitation::Random { rms: s.level, seed: 99 };
        setup.selection = RecordSelection::Full;
    }
    build_strategy(system, s.n, &setup).unwrap().strategy
}

fn nine_runs(s: Setup) -> IterationConfig {
    let mut cfg = IterationConfig::new(s.band, PERIODIC);
    cfg.tolerance = 0.0;
    cfg.divergence_runs = 9;
    cfg
}

fn best_error(system: &mut dyn System, s: Setup, strategy: &mut dyn Strategy) -> (f64, Vec<f64>) {
    best_error_for(system, s, strategy, 1)
}

fn best_error_for(system: &mut dyn System, s: Setup, strategy: &mut dyn Strategy, seed: u64) -> (f64, Vec<f64>) {
    let t = target(system, s, seed);
    let out = iterate(system, &t, strategy, &nine_runs(s)).unwrap();
    (out.runs[out.best_run - 1].error, out.error_percent())
}

/// Run-to-run error ratios (`percent` holds run 0, the zero drive, first).
fn ratios(percent: &[f64]) -> Vec<f64> {
    percent[1..].windows(2).map(|w| w[1] / w[0]).collect()
}

#[test]
fn every_strategy_on_every_rig() {
    let mut failures = Vec::new();
    for (rig_name, method, expect) in MATRIX {
        let rig = RIGS.iter().find(|r| r.name == rig_name).expect("a rig of the table");
        let mut system = (rig.make)();
        let mut strategy = build(system.as_mut(), rig, method);
        assert_eq!(strategy.name(), method.name(), "{rig_name}: the strategy reports its method");
        let (best, percent) = best_error(system.as_mut(), rig.setup, strategy.as_mut());
        let table: Vec<String> = percent.iter().map(|e| format!("{e:.3}")).collect();
        println!("{rig_name:28} {:12} best {:.4}%  [{}]", method.name(), 100.0 * best, table.join(" "));
        let verdict = match expect {
            Below(bound) => (best < bound).then_some(()).ok_or(format!("best {best:.4e}")),
            FewConverge { at_most } => {
                // A fresh strategy per target: Broyden's secant pairs belong to one iteration.
                let converged = (1..=POPULATION)
                    .filter(|&seed| {
                        let mut strategy = build(system.as_mut(), rig, method);
                        best_error_for(system.as_mut(), rig.setup, strategy.as_mut(), seed).0 < 0.01
                    })
                    .count();
                println!("{rig_name:28} {:12} {converged} of {POPULATION} targets below 1%", method.name());
                (converged <= at_most).then_some(()).ok_or(format!("{converged} of {POPULATION} converge"))
            }
            NotFirstOrderInverse => {
                let r = ratios(&percent);
                println!("{rig_name:28} {:12} run-to-run ratios {r:.3?}", method.name());
                // An iteration that stopped before run 9 (a refused drive) did not contract every
                // run; a non-finite ratio is outside the range too.
                let outside = r.len() < 8 || r.iter().any(|q| !(0.4..=0.6).contains(q));
                outside.then_some(()).ok_or(format!("contracts by 1 − λ every run: {r:.3?}"))
            }
        };
        if let Err(why) = verdict {
            failures.push(format!("{rig_name} / {}: {why}, expected {expect:?}", method.name()));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
    // Every rig and every method appears in the matrix.
    for rig in &RIGS {
        for method in Method::ALL {
            assert!(MATRIX.iter().any(|(r, m, _)| *r == rig.name && *m == method), "{} × {}", rig.name, method.name());
        }
    }
}

/// A strategy that exists only in this test: the conventional iteration on the diagonal of the
/// FRF matrix alone (each drive corrects its own response, coupling ignored). On one channel
/// it is the conventional iteration.
struct DiagonalConventional {
    inverse: BlockCirculant,
}

impl DiagonalConventional {
    fn new(system: &mut dyn System, rig: &Rig) -> DiagonalConventional {
        let s = rig.setup;
        let frf = measure_frf_matrix(system, s.n, s.band, s.level, 10, 1000, None).unwrap();
        let (num_order, den_order) = rig.fit;
        let fit = frf.fit_rational(&FitConfig { num_order, den_order, ..FitConfig::default() }).unwrap();
        let diagonal: Vec<DMatrix<_>> = fit
            .eval_bins(s.n, s.fs)
            .into_iter()
            .map(|h| DMatrix::from_fn(h.nrows(), h.ncols(), |i, j| if i == j { h[(i, j)] } else { Default::default() }))
            .collect();
        let inverse = BlockCirculant::new(&diagonal, s.n).unwrap().pseudo_inverse(PseudoInverse::default()).unwrap();
        DiagonalConventional { inverse: inverse.operator }
    }
}

impl Strategy for DiagonalConventional {
    fn name(&self) -> &'static str {
        "diagonal conventional"
    }
    fn record_len(&self) -> usize {
        self.inverse.len()
    }
    fn n_inputs(&self) -> usize {
        self.inverse.rows()
    }
    fn n_outputs(&self) -> usize {
        self.inverse.cols()
    }
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> runner_core::Result<Channels> {
        Ok(self.inverse.apply(target))
    }
    fn observe(&mut self, _drive: &[Vec<f64>], _response: &[Vec<f64>]) -> runner_core::Result<()> {
        Ok(())
    }
    fn direction(&mut self, error: &[Vec<f64>]) -> runner_core::Result<Channels> {
        Ok(self.inverse.apply(error))
    }
}

#[test]
fn a_strategy_written_outside_the_library_runs_on_every_rig() {
    for rig in RIGS.iter().filter(|r| r.name != "duffing k'=0.4") {
        let mut system = (rig.make)();
        let mut toy = DiagonalConventional::new(system.as_mut(), rig);
        let (best, percent) = best_error(system.as_mut(), rig.setup, &mut toy);
        println!("{:28} diagonal conventional best {:.4}%  run 1 {:.3}%", rig.name, 100.0 * best, percent[1]);
        // It improves on the zero drive everywhere (ignoring the coupling costs accuracy on the
        // two-actuator rig) and on the linear rig converges like the conventional iteration.
        assert!(best < 0.5, "{}: {best}", rig.name);
        if rig.name == "linear duffing" {
            assert!(best < 1e-3, "{best}");
        }
    }
}
