//! The custom types scripts hold: records, rigs, FRFs and FRF matrices, identified
//! nonlinearities, strategies.

use std::sync::{Arc, Mutex};

use super::records::Held;
use crate::nonlinearity::FittedModel;
use runner_core::AppliedHold;
use runner_core::circulant_block::PseudoInverse;
use runner_core::frf::{Frf, FrfMatrix, RationalMatrix, RationalModel};
use runner_core::ident::Polynomial;
use runner_core::ident::Restoring;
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

impl RigHandle {
    /// Several drive or several response channels: the MIMO API applies (as in the CLI).
    pub fn is_multichannel(&self) -> bool {
        self.drives.len() > 1 || self.responses.len() > 1
    }
}

/// A measured FRF with its rational smoothing (what the strategies are built from).
#[derive(Clone)]
pub struct FrfHandle {
    pub raw: Arc<Frf>,
    /// The rational fit of H1: the sampled rig as the iteration sees it (conventional, Broyden).
    pub model: Arc<RationalModel>,
    /// The rig's hold S and the fit of H1/S, the plant without it: what `identify` and `sysid`
    /// model, x = S⁻¹(C̃y + q(y)).
    pub hold: AppliedHold,
    pub unheld: Arc<RationalModel>,
}

/// A measured FRF matrix (outputs × inputs, named by the rig's channels) with every entry
/// smoothed by a rational fit.
#[derive(Clone)]
pub struct FrfMatrixHandle {
    pub raw: Arc<FrfMatrix>,
    pub model: Arc<RationalMatrix>,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
}

/// An identified MIMO q: static polynomials of the responses, or curves of transformed
/// coordinates (a response and its rate).
#[derive(Clone)]
pub enum MimoQ {
    Static(Arc<ResponseNonlinearity>),
    Transformed(Arc<TransformedNonlinearity>),
    /// One rhai restoring model per channel of a square rig, q_i(y_i).
    PerChannel(Arc<PerChannel<FittedModel>>),
}

/// An identified MIMO nonlinearity and the pseudo-inverse its C̃ was formed with, so `sysid`
/// rebuilds the same C̃.
#[derive(Clone)]
pub struct MimoNonlinearityHandle {
    pub q: MimoQ,
    pub pseudo_inverse: PseudoInverse,
    pub inputs: Vec<String>,
    pub outputs: Vec<String>,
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
            NonlinearityHandle::Polynomial(p) => Ok(p.q(y)?),
            NonlinearityHandle::Model(m) => Ok(m.q(y)?),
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
    /// 1/H2 of the measured spectra, the one-channel G = Sxy Syy⁺.
    Inverse(FrfHandle),
    Mimo(MimoStrategyHandle),
}

/// The strategies on FRF matrices, for rigs with several channels.
#[derive(Clone)]
pub enum MimoStrategyHandle {
    Conventional(FrfMatrixHandle, PseudoInverse),
    Broyden(FrfMatrixHandle, PseudoInverse),
    Sysid(FrfMatrixHandle, MimoNonlinearityHandle),
    /// G = Sxy Syy⁺ with this relative cutoff.
    Inverse(FrfMatrixHandle, f64),
}

impl MimoStrategyHandle {
    pub fn frf(&self) -> &FrfMatrixHandle {
        match self {
            MimoStrategyHandle::Conventional(f, _)
            | MimoStrategyHandle::Broyden(f, _)
            | MimoStrategyHandle::Sysid(f, _)
            | MimoStrategyHandle::Inverse(f, _) => f,
        }
    }
}

impl StrategyHandle {
    pub fn name(&self) -> &'static str {
        match self {
            StrategyHandle::Conventional(_) => "conventional",
            StrategyHandle::Broyden(_) => "broyden",
            StrategyHandle::Sysid(..) => "sysid",
            StrategyHandle::Inverse(_) => "inverse",
            StrategyHandle::Mimo(MimoStrategyHandle::Conventional(..)) => "conventional",
            StrategyHandle::Mimo(MimoStrategyHandle::Broyden(..)) => "broyden",
            StrategyHandle::Mimo(MimoStrategyHandle::Sysid(..)) => "sysid",
            StrategyHandle::Mimo(MimoStrategyHandle::Inverse(..)) => "inverse",
        }
    }
}
