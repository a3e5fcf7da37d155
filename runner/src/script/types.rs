//! The custom types scripts hold: records, rigs, FRFs, identified nonlinearities, strategies.

use std::sync::{Arc, Mutex};

use crate::frf::{Frf, RationalModel};
use crate::ident::Polynomial;
use crate::iterate::{FittedModel, Restoring};
use crate::signal::Band;
use crate::simulate::FmuSystem;

/// A sampled record: one channel at `fs`, with the band it was made in when known (a target
/// inherits its drive's band, which the iteration then limits every drive update to).
#[derive(Clone, Debug)]
pub struct Signal {
    pub data: Arc<Vec<f64>>,
    pub fs: f64,
    pub band: Option<Band>,
}

impl Signal {
    pub fn new(data: Vec<f64>, fs: f64, band: Option<Band>) -> Signal {
        Signal { data: Arc::new(data), fs, band }
    }
}

/// A rig loaded from its YAML: the FMU simulation service behind a lock (scripts may copy the
/// handle; all copies drive the same instance).
#[derive(Clone)]
pub struct RigHandle {
    pub system: Arc<Mutex<FmuSystem>>,
    pub path: String,
    pub fs: f64,
    pub n: usize,
    pub drives: Vec<String>,
    pub responses: Vec<String>,
    pub units: Vec<Option<String>>,
}

/// A measured FRF with its rational smoothing (what the strategies are built from).
#[derive(Clone)]
pub struct FrfHandle {
    pub raw: Arc<Frf>,
    pub model: Arc<RationalModel>,
}

/// An identified restoring law q(y).
#[derive(Clone)]
pub enum NonlinearityHandle {
    Polynomial(Polynomial),
    Model(FittedModel),
}

impl NonlinearityHandle {
    pub fn eval(&self, y: &[f64]) -> crate::Result<Vec<f64>> {
        match self {
            NonlinearityHandle::Polynomial(p) => p.q(y),
            NonlinearityHandle::Model(m) => m.q(y),
        }
    }
}

/// A strategy and what it is built from; a fresh strategy is built for every `iterate` call, so
/// one handle can be used for several iterations.
#[derive(Clone)]
pub enum StrategyHandle {
    Conventional(FrfHandle),
    Broyden(FrfHandle),
    Sysid(FrfHandle, NonlinearityHandle),
}

impl StrategyHandle {
    pub fn name(&self) -> &'static str {
        match self {
            StrategyHandle::Conventional(_) => "conventional",
            StrategyHandle::Broyden(_) => "broyden",
            StrategyHandle::Sysid(..) => "sysid",
        }
    }
}
