//! The abstraction every analysis stage runs drives through.

use crate::error::Result;

/// Samples of several channels, channel-major: `channels[channel][sample]`.
pub type Channels = Vec<Vec<f64>>;

/// How a drive record is run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunMode {
    /// From rest; the response to the record as given.
    Transient,
    /// The record is repeated `lead_in + 1` times and only the last period is returned,
    /// so the response is the periodic steady state (DESIGN.md note 4).
    Periodic { lead_in: usize },
}

/// A rig seen from the controller: drive samples in, response samples out.
///
/// Records are channel-major: `drive[channel][sample]`, all channels the same length, at
/// [`System::sample_rate`]. Implemented by the FMU simulation service and by native plants in tests.
pub trait System {
    fn sample_rate(&self) -> f64;
    fn n_inputs(&self) -> usize;
    fn n_outputs(&self) -> usize;
    /// Runs one record. Sample alignment: at t_i the drive sample x_i is applied and y_i read.
    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> Result<Vec<Vec<f64>>>;
}
