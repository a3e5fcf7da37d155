//! The plant of `plant_contract.rs` (FMI 2.0) and `plant_contract3.rs` (FMI 3.0), on the variables
//! `GAIN`, `U` and `Y` each of them declares.

use std::ffi::c_char;
use std::fmt::Debug;

use fmu_export::{DefaultExperiment, Io, ModelInfo, Plant, Var};

use super::{GAIN, U, Y};

/// An integrator y' = gain·u that panics when u exceeds 100, to exercise catch_unwind.
pub struct Fragile {
    y: f64,
}

impl Plant for Fragile {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Fragile",
        model_identifier: "fragile",
        description: "test plant",
        version: "1",
        author: "tests",
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: 1e-6 },
        log_categories: &[("logPhysics", "plant messages")],
    };
    const VARIABLES: &'static [Var] = &[GAIN, U, Y];
    fn new() -> Self {
        Fragile { y: 0.0 }
    }
    fn initialize(&mut self, _io: &Io) -> Result<(), String> {
        self.y = 0.0;
        Ok(())
    }
    fn do_step(&mut self, io: &Io, _t: f64, h: f64) -> Result<(), String> {
        let u = io.get(U);
        if u > 100.0 {
            panic!("input too large");
        }
        // Exact integral of a linear input over the step.
        self.y += io.get(GAIN) * (u * h + 0.5 * io.input_derivative(U) * h * h);
        Ok(())
    }
    fn outputs(&self, io: &mut Io) {
        io.set(Y, self.y);
    }
    fn save(&self) -> Vec<f64> {
        vec![self.y]
    }
    fn restore(&mut self, s: &[f64]) -> Result<(), String> {
        self.y = *s.first().ok_or("empty state")?;
        Ok(())
    }
}

/// Through `set_debug_logging(n, categories)`, either version's `fmi2SetDebugLogging` or
/// `fmi3SetDebugLogging` on an instance, and that version's OK and error
/// statuses: the declared categories are accepted, all of them when none is named, an undeclared
/// one is refused.
pub fn check_debug_logging<S: PartialEq + Debug>(
    set_debug_logging: impl Fn(usize, *const *const c_char) -> S,
    (ok, error): (S, S),
) {
    let good = [c"logPhysics".as_ptr(), c"logCalls".as_ptr()];
    let bad = [c"logNonsense".as_ptr()];
    assert_eq!(set_debug_logging(2, good.as_ptr()), ok);
    assert_eq!(set_debug_logging(0, std::ptr::null()), ok);
    assert_eq!(set_debug_logging(1, bad.as_ptr()), error);
}
