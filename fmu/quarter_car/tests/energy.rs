//! Energy balance of the nonlinear quarter car, run natively through the plant API: the work
//! the road does through the tyre equals the stored energy (kinetic, springs, tyre, bump stop)
//! plus the energy the damper dissipated. Checks that every force law is consistent with its
//! potential (the bump stop's ¼ k e⁴) and that the damper only dissipates.

use std::f64::consts::PI;

use fmu_export::{Io, Plant};
use quarter_car::QuarterCar;

#[test]
fn road_work_equals_stored_plus_dissipated_energy() {
    // Trapezoidal quadrature of the power is second order: at 16384 Hz its error is ≈ 1e-6 of
    // the work (4 times coarser gives 1.4e-5). RK4 at 4 substeps is far more accurate than that.
    let fs = 16384.0;
    let h = 1.0 / fs;
    let mut io = Io::new(QuarterCar::VARIABLES);
    io.set(quarter_car::SUBSTEPS, 4.0);
    let mut car = QuarterCar::new();
    car.initialize(&io).unwrap();
    let p = car.parameters();
    let road = |t: f64| {
        0.05 * (2.0 * PI * 1.3 * t).sin() + 0.02 * (2.0 * PI * 9.0 * t).sin() + 0.03 * (2.0 * PI * 0.4 * t).sin()
    };
    let stored = |s: [f64; 4], r: f64| {
        let travel = s[0] - s[2];
        let e = (-travel - p.bump_gap).max(0.0);
        0.5 * p.m_s * s[1] * s[1]
            + 0.5 * p.m_u * s[3] * s[3]
            + 0.5 * p.k_s * travel * travel
            + 0.5 * p.k_t * (r - s[2]).powi(2)
            + 0.25 * p.k_bump * e.powi(4)
    };
    let dissipation = |s: [f64; 4]| p.damper_force(s[1] - s[3]) * (s[1] - s[3]);
    let (mut work, mut dissipated) = (0.0, 0.0);
    let (mut max_compression, mut max_rate): (f64, f64) = (0.0, 0.0);
    let e0 = stored(car.state(), road(0.0));
    let n = (20.0 * fs) as usize;
    for i in 0..n {
        let (r0, r1) = (road(i as f64 * h), road((i + 1) as f64 * h));
        let slope = (r1 - r0) * fs;
        let s0 = car.state();
        car.advance(r0, slope, h);
        let s1 = car.state();
        // The road is linear over the step (first-order hold): power k_t (r − z_u) r', trapezoidal.
        work += 0.5 * h * slope * p.k_t * ((r0 - s0[2]) + (r1 - s1[2]));
        dissipated += 0.5 * h * (dissipation(s0) + dissipation(s1));
        max_compression = max_compression.max(s1[2] - s1[0]);
        max_rate = max_rate.max((s1[1] - s1[3]).abs());
    }
    let e1 = stored(car.state(), road(n as f64 * h));
    let residual = work - (e1 - e0) - dissipated;
    println!(
        "road work {work:.6} J, stored {:.6} J, dissipated {dissipated:.6} J, residual {residual:.3e} J; max compression {max_compression:.4} m, max travel rate {max_rate:.3} m/s",
        e1 - e0
    );
    assert!(
        max_compression > p.bump_gap + 0.01 && max_rate > p.v_knee,
        "the run must work the bump stop and the damper knee"
    );
    assert!(dissipated > 0.0);
    assert!(residual.abs() < 2e-6 * work, "energy residual {residual:e} J of {work} J");
}
