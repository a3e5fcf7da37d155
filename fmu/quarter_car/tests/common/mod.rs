//! The quarter-car checks that `abi.rs` (FMI 2.0) and `abi3.rs` (FMI 3.0) run alike, through
//! either test importer ([`Fmu`]).
#![allow(dead_code)]

use super::fmu::Fmu;

pub const FS: f64 = 64.0;
pub const ROAD: u32 = quarter_car::ROAD.vr;
pub const OUTPUTS: [u32; 5] = [
    quarter_car::BODY_ACC.vr,
    quarter_car::TRAVEL.vr,
    quarter_car::BODY_DISP.vr,
    quarter_car::WHEEL_DISP.vr,
    quarter_car::WHEEL_ACC.vr,
];
// Defaults of the plant.
pub const M_U: f64 = 40.0;
pub const K_T: f64 = 200_000.0;

/// A 0.1 m road step from rest with the default nonlinear damper and bump stop: the step
/// compresses the suspension into the bump stop, and without gravity the only equilibrium is
/// both masses on the road offset (all spring forces zero).
pub fn a_road_step_hits_the_bump_stop_and_settles_on_the_offset(mut fmu: impl Fmu) {
    fmu.init(&[]);
    let offset = [0.1];
    let mut max_compression: f64 = 0.0;
    let mut last = Vec::new();
    for _ in 0..(60.0 * FS) as usize {
        last = fmu.sample(&offset, &offset, &OUTPUTS);
        max_compression = max_compression.max(-last[1]);
    }
    println!("max compression {max_compression:.4} m; final {last:?}");
    assert!(max_compression > 0.05, "the step should reach the bump stop (gap 0.05 m): {max_compression}");
    assert!((last[2] - 0.1).abs() < 1e-9, "body settles at {}", last[2]);
    assert!((last[3] - 0.1).abs() < 1e-9, "wheel settles at {}", last[3]);
    assert!(last[1].abs() < 1e-9 && last[0].abs() < 1e-6 && last[4].abs() < 1e-6, "{last:?}");
}

/// wheel_acc depends on road directly (the tyre force), body_acc on the state only (declared
/// without dependencies): setting the road between steps, after 200 samples of road `x`, moves
/// wheel_acc by k_t Δr / m_u and leaves body_acc and the displacements unchanged.
pub fn the_wheel_acceleration_feeds_the_road_through_and_the_body_acceleration_does_not<F: Fmu>(
    mut fmu: F,
    x: impl Fn(usize) -> f64,
) {
    fmu.init(&[]);
    for i in 0..200 {
        fmu.sample(&[x(i)], &[x(i + 1)], &OUTPUTS);
    }
    let before: Vec<f64> = OUTPUTS.iter().map(|&vr| fmu.get_real(vr)).collect();
    assert_eq!(fmu.set_real(ROAD, 0.02), F::OK);
    let after: Vec<f64> = OUTPUTS.iter().map(|&vr| fmu.get_real(vr)).collect();
    assert_eq!(before[0].to_bits(), after[0].to_bits());
    assert_eq!(&before[1..4], &after[1..4]);
    let expected = K_T * (0.02 - x(200)) / M_U;
    assert!(
        ((after[4] - before[4]) - expected).abs() < 1e-9 * expected.abs(),
        "{} vs {expected}",
        after[4] - before[4]
    );
}
