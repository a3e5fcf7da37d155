//! The scripted-rig checks that `abi.rs` (FMI 2.0) and `abi3.rs` (FMI 3.0) run alike, through
//! either test importer ([`Fmu`]).
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use super::fmu::Fmu;

pub const FS: f64 = 64.0;
pub const SUBSTEPS: u32 = scripted_rig::SUBSTEPS.vr;
pub const P1: u32 = scripted_rig::P1.vr;
pub const P2: u32 = scripted_rig::P2.vr;
pub const P3: u32 = scripted_rig::P3.vr;
pub const P4: u32 = scripted_rig::P4.vr;
pub const DRIVE: u32 = scripted_rig::DRIVE.vr;
pub const OUTPUTS: [u32; 3] = [scripted_rig::Y.vr, scripted_rig::V.vr, scripted_rig::A.vr];
pub const Y: u32 = OUTPUTS[0];

pub fn shipped_resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("resources")
}

/// A `resources/` directory holding `restoring.rhai` with the given source.
pub fn resources_with(law: &str) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("restoring.rhai"), law).unwrap();
    dir
}

/// Root of y + g(y) = x for the cubic g by Newton's method (the static equilibrium).
pub fn static_root(x: f64, p: [f64; 4]) -> f64 {
    let mut y = x;
    for _ in 0..100 {
        let f = y + p[0] + y * (p[1] + y * (p[2] + y * p[3])) - x;
        let d = 1.0 + p[1] + y * (2.0 * p[2] + 3.0 * y * p[3]);
        y -= f / d;
    }
    y
}

/// Under a constant drive, instances of the shipped (cubic) law settle at the static deflection
/// of the script, at rest.
pub fn constant_drive_settles_at_the_static_deflection<F: Fmu>(instance: impl Fn() -> F) {
    let p = [0.05, 0.1, 0.02, 0.4];
    for x in [1.5, -0.8] {
        let mut fmu = instance();
        fmu.init(&[(P1, p[0]), (P2, p[1]), (P3, p[2]), (P4, p[3])]);
        let mut y = 0.0;
        for _ in 0..(50.0 * FS) as usize {
            y = fmu.sample1(x, x, Y);
        }
        let expected = static_root(x, p);
        assert!((y - expected).abs() < 1e-9, "x = {x}: y = {y}, static solution {expected}");
        // The state is at rest: velocity and acceleration vanish.
        assert!(fmu.get_real(OUTPUTS[1]).abs() < 1e-9 && fmu.get_real(OUTPUTS[2]).abs() < 1e-7);
    }
}
