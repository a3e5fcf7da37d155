//! The interface the engine drives: a Jacobian strategy on channel-major records of any number
//! of channels. A single-channel rig is the 1 × 1 case of the same strategies.

use crate::error::Result;
use crate::ident::ResponseNonlinearity;
pub use crate::system::Channels;

/// A Jacobian strategy (paper eqs. 4–5 on the stacked vector of all channels): it supplies x⁽⁰⁾,
/// applies Bₙ⁻¹ to an error and learns from each completed run. The engine owns the loop, gain,
/// band limits, drive limits, stopping and records; a strategy only does linear algebra.
pub trait Strategy {
    /// A short name for records and reports ("conventional", "broyden", "sysid", "inverse").
    fn name(&self) -> &'static str;
    fn record_len(&self) -> usize;
    fn n_inputs(&self) -> usize;
    fn n_outputs(&self) -> usize;
    /// x⁽⁰⁾ for the target y^D (`n_outputs` channels), before band-limiting and clipping.
    fn initial_drive(&mut self, target: &[Vec<f64>]) -> Result<Channels>;
    /// Called after every completed run with the applied drive and the measured response.
    fn observe(&mut self, drive: &[Vec<f64>], response: &[Vec<f64>]) -> Result<()>;
    /// p = Bₙ⁻¹ e at the most recently observed run (`n_inputs` channels).
    fn direction(&mut self, error: &[Vec<f64>]) -> Result<Channels>;
    /// The static nonlinearity the strategy's model holds now, when it refits it from the runs
    /// (the hybrid method), with the number of runs it was fitted to; `None` when the strategy
    /// keeps the identified one or has none.
    fn refitted_nonlinearity(&self) -> Option<(&ResponseNonlinearity, usize)> {
        None
    }
}

/// One-channel FRF bins as the 1 × 1 matrices the strategies take.
pub fn one_by_one(bins: &[num_complex::Complex64]) -> Vec<nalgebra::DMatrix<num_complex::Complex64>> {
    bins.iter().map(|&h| nalgebra::DMatrix::from_element(1, 1, h)).collect()
}
