//! The interface the engine drives: a Jacobian strategy on stacked records of any number of
//! channels. [`crate::iterate::Strategy`] is its one-channel form, adapted to it by the engine.

use crate::error::Result;

/// A multichannel record, channel-major: `record[channel][sample]`.
pub type Record = Vec<Vec<f64>>;

/// A MIMO Jacobian strategy (paper eqs. 4–5 on the stacked vector of all channels).
pub trait MimoStrategy {
    fn name(&self) -> &'static str;
    fn record_len(&self) -> usize;
    fn n_inputs(&self) -> usize;
    fn n_outputs(&self) -> usize;
    /// x⁽⁰⁾ for the target y^D (`n_outputs` channels), before band-limiting and clipping.
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Record>;
    /// Called after every completed run with the applied drive and the measured response.
    fn observe(&mut self, drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()>;
    /// p = Bₙ⁻¹ e at the most recently observed run (`n_inputs` channels).
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Record>;
}
