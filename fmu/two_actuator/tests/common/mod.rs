//! The two-actuator checks that `abi.rs` (FMI 2.0) and `abi3.rs` (FMI 3.0) run alike, through
//! either test importer ([`Fmu`]).
#![allow(dead_code)]

use std::f64::consts::PI;

use super::fmu::Fmu;

pub const FS: f64 = 64.0;
pub const DRIVES: [u32; 2] = [two_actuator::DRIVE_FRONT.vr, two_actuator::DRIVE_REAR.vr];
pub const OUTPUTS: [u32; 4] =
    [two_actuator::Y_FRONT.vr, two_actuator::Y_REAR.vr, two_actuator::HEAVE.vr, two_actuator::PITCH.vr];
pub const NAMES: [&str; 4] = ["y_front", "y_rear", "heave", "pitch"];
pub const SUBSTEPS: u32 = two_actuator::SUBSTEPS.vr;

/// The drive of [`symmetric_beam_decouples_into_heave_and_pitch`].
pub fn symmetric_drive(i: usize) -> f64 {
    0.1 * (2.0 * PI * 1.7 * i as f64 / FS).sin() + 0.05 * (2.0 * PI * 3.1 * i as f64 / FS).sin()
}

/// a = b, equal corners: in-phase drives give pure heave, anti-phase drives pure pitch, with the
/// nonlinear springs active (the symmetry holds for the full equations).
pub fn symmetric_beam_decouples_into_heave_and_pitch<F: Fmu>(instance: impl Fn() -> F) {
    let (a, k_f, c_f, p_f) = (1.2, 40_000.0, 1000.0, 1.6);
    let symmetric = [
        (two_actuator::B_REAR.vr, a),
        (two_actuator::K_REAR.vr, k_f),
        (two_actuator::KP_REAR.vr, 20.0),
        (two_actuator::C_REAR.vr, c_f),
        (two_actuator::P_REAR.vr, p_f),
    ];
    let x = symmetric_drive;
    // (sign of the rear drive, output that must stay silent: pitch, heave)
    for (sign, silent) in [(1.0, 3), (-1.0, 2)] {
        let mut fmu = instance();
        fmu.init(&symmetric);
        let mut moving: f64 = 0.0;
        for i in 0..1024 {
            let out = fmu.sample(&[x(i), sign * x(i)], &[x(i + 1), sign * x(i + 1)], &OUTPUTS);
            assert!(out[silent].abs() < 1e-15, "{} should stay zero, got {}", NAMES[silent], out[silent]);
            moving = moving.max(out[5 - silent].abs());
        }
        assert!(moving > 0.05, "{} should move", NAMES[5 - silent]);
    }
}
