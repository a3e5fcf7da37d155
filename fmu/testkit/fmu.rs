//! What the FMI 2.0 and 3.0 test importers (`importer.rs`, `importer3.rs`) have in common, so
//! that a plant's check is written once and runs through either version's C functions.
//!
//! Included with `#[path]` as `mod fmu;` next to the importer (which implements [`Fmu`]); the
//! version-specific parts are the trait's required methods.
#![allow(dead_code)]

use std::fmt::Debug;

/// One co-simulation instance of a plant, driven as the runner drives it.
pub trait Fmu {
    /// `fmi2Status` or `fmi3Status`.
    type Status: PartialEq + Debug;
    const OK: Self::Status;

    /// Sets one Real (FMI 3.0: Float64) variable.
    fn set_real(&mut self, vr: u32, v: f64) -> Self::Status;

    /// Gets one Real variable; the call must succeed.
    fn get_real(&mut self, vr: u32) -> f64;

    /// From time 0: sets up the experiment, enters initialization mode and returns the status
    /// of leaving it.
    fn initialize(&mut self) -> Self::Status;

    /// One sample: set the inputs to `x` with first-order-hold slopes towards `x_next`, read
    /// `outputs`, then step by 1/fs.
    fn sample(&mut self, x: &[f64], x_next: &[f64], outputs: &[u32]) -> Vec<f64>;

    /// Sets real parameters, then runs initialisation; returns the status of leaving it.
    fn try_init(&mut self, params: &[(u32, f64)]) -> Self::Status {
        for &(vr, v) in params {
            assert_eq!(self.set_real(vr, v), Self::OK, "setting parameter {vr}");
        }
        self.initialize()
    }

    fn init(&mut self, params: &[(u32, f64)]) {
        assert_eq!(self.try_init(params), Self::OK, "initialisation failed");
    }

    /// [`Fmu::sample`] for a single-input plant, reading one output.
    fn sample1(&mut self, x: f64, x_next: f64, output: u32) -> f64 {
        self.sample(&[x], &[x_next], &[output])[0]
    }
}
