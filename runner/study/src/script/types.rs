//! The custom types scripts hold: records, rigs, FRFs, identified nonlinearities, strategies;
//! one of each for every rig, channel-major (a one-channel rig is the 1 × 1 case).

use std::sync::{Arc, Mutex};

use super::records::Held;
use crate::nonlinearity::FittedModel;
use runner_core::AppliedHold;
use runner_core::circulant_block::PseudoInverse;
use runner_core::frf::{FrfMatrix, RationalMatrix};
use runner_core::ident::{ResponseNonlinearity, TransformedNonlinearity};
use runner_core::iterate::PerChannel;
use runner_core::signal::Band;
use runner_rig::simulate::FmuSystem;

/// A sampled record: one channel at `fs`, with the band it was made in when known (a target
/// inherits its drive's band, which the iteration then limits every drive update to). Made by
/// [`Records::signal`](super::records::Records::signal), which counts it as held.
#[derive(Clone, Debug)]
pub struct Signal {
    pub data: Arc<Vec<f64>>,
    pub fs: f64,
    pub band: Option<Band>,
    /// Its share of the records held, given back with the last copy.
    _held: Arc<Held>,
}

impl Signal {
    pub(super) fn new(data: Vec<f64>, fs: f64, band: Option<Band>, held: Held) -> Signal {
        Signal { data: Arc::new(data), fs, band, _held: Arc::new(held) }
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
    pub drive_units: Vec<Option<String>>,
    pub response_units: Vec<Option<String>>,
}

/// A measured FRF: outputs × inputs named by the rig's channels (1 × 1 on a one-channel rig),
/// every entry smoothed by a rational fit, twice: of H1 (the sampled rig, which conventional and
/// Broyden invert) and of H1/S, the plant without the rig's hold S (what `identify` and `sysid`
/// model, x = S⁻¹(C̃y + q(y)), as `runner iterate` does).
#[derive(Clone)]
pub struct FrfHandle {
    pub raw: Arc<FrfMatrix>,
    pub model: Arc<RationalMatrix>,
    pub hold: AppliedHold,
    pub unheld: Arc<RationalMatrix>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
}

/// An identified q: static polynomials of the responses, curves of transformed coordinates (a
/// response and its rate), or one rhai restoring model per channel of a square rig, q_i(y_i).
#[derive(Clone)]
pub enum Q {
    Static(Arc<ResponseNonlinearity>),
    Transformed(Arc<TransformedNonlinearity>),
    PerChannel(Arc<PerChannel<FittedModel>>),
}

/// An identified nonlinearity and the pseudo-inverse its C̃ was formed with, so `sysid`
/// rebuilds the same C̃.
#[derive(Clone)]
pub struct NonlinearityHandle {
    pub q: Q,
    pub pseudo_inverse: PseudoInverse,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
}

/// A strategy and what it is built from; a fresh strategy is built for every `iterate` call, so
/// one handle can be used for several iterations.
#[derive(Clone)]
pub enum StrategyHandle {
    Conventional(FrfHandle, PseudoInverse),
    Broyden(FrfHandle, PseudoInverse),
    Sysid(FrfHandle, NonlinearityHandle),
    /// G = Sxy Syy⁺ of the measured spectra with this relative cutoff (1/H2 on one channel).
    Inverse(FrfHandle, f64),
}

impl StrategyHandle {
    pub fn name(&self) -> &'static str {
        match self {
            StrategyHandle::Conventional(..) => "conventional",
            StrategyHandle::Broyden(..) => "broyden",
            StrategyHandle::Sysid(..) => "sysid",
            StrategyHandle::Inverse(..) => "inverse",
        }
    }

    pub fn frf(&self) -> &FrfHandle {
        match self {
            StrategyHandle::Conventional(f, _)
            | StrategyHandle::Broyden(f, _)
            | StrategyHandle::Sysid(f, _)
            | StrategyHandle::Inverse(f, _) => f,
        }
    }
}
