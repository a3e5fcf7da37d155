//! The Duffing checks that `abi.rs` (FMI 2.0) and `abi3.rs` (FMI 3.0) run alike, through either
//! test importer ([`Fmu`]).
#![allow(dead_code)]

use super::fmu::Fmu;

pub const FS: f64 = 64.0;
pub const DRIVE: u32 = duffing::DRIVE.vr;
pub const KP: u32 = duffing::KP.vr;
pub const SUBSTEPS: u32 = duffing::SUBSTEPS.vr;
pub const Y: u32 = duffing::Y.vr;
pub const V: u32 = duffing::V.vr;
pub const A: u32 = duffing::A.vr;

/// Two instances driven side by side, with different drives and cubic stiffness, give each the
/// response it gives alone.
pub fn two_instances_do_not_interfere<F: Fmu>(instance: impl Fn() -> F) {
    let xa = |i: usize| (0.3 * i as f64).sin();
    let xb = |i: usize| 2.0 * (0.05 * i as f64).cos();
    let alone = |x: &dyn Fn(usize) -> f64, kp: f64| {
        let mut f = instance();
        f.init(&[(KP, kp)]);
        (0..800).map(|i| f.sample1(x(i), x(i + 1), Y)).collect::<Vec<_>>()
    };
    let (ra, rb) = (alone(&xa, 0.0), alone(&xb, 0.4));
    let (mut a, mut b) = (instance(), instance());
    a.init(&[(KP, 0.0)]);
    b.init(&[(KP, 0.4)]);
    let (mut ia, mut ib) = (Vec::new(), Vec::new());
    for i in 0..800 {
        ia.push(a.sample1(xa(i), xa(i + 1), Y));
        ib.push(b.sample1(xb(i), xb(i + 1), Y));
    }
    assert_eq!(ia, ra);
    assert_eq!(ib, rb);
    assert_ne!(ia, ib);
}
