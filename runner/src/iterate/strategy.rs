//! How a method models the rig's Jacobian on one channel (the paper's case); the engine drives it
//! through its multichannel form, [`crate::iterate::mimo::MimoStrategy`].

use crate::error::Result;

/// A Jacobian strategy (paper eqs. 4–5): it supplies x⁽⁰⁾, applies Bₙ⁻¹ to an error vector and
/// learns from each completed run. The engine owns the loop, gain, band limits, drive limits,
/// stopping and records; a strategy only does linear algebra on records of one length.
pub trait Strategy {
    /// A short name for records and reports ("conventional", "broyden", "sysid").
    fn name(&self) -> &'static str;
    /// The record length the strategy was built for.
    fn record_len(&self) -> usize;
    /// The initial drive x⁽⁰⁾ for the target y^D, before the engine band-limits and clips it.
    fn initial_drive(&mut self, target: &[f64]) -> Result<Vec<f64>>;
    /// Called after every completed run with the drive actually applied and the measured response.
    fn observe(&mut self, drive: &[f64], response: &[f64]) -> Result<()>;
    /// p = Bₙ⁻¹ e at the most recently observed run (e = y^D − y⁽ⁿ⁾).
    fn direction(&mut self, error: &[f64]) -> Result<Vec<f64>>;
}
