//! The iteration methods, one list for rigs of any channel count (the CLI's `--method` values
//! and rhai's names), and the one place a method without identification becomes a strategy.

use std::str::FromStr;

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::error::{Error, Result};
use runner_core::circulant_block::{BlockCirculant, IllConditionedBin, PseudoInverse};
use runner_core::iterate::{Broyden, Conventional, Strategy};

/// The Jacobian strategy of an iteration (paper sections 4–5, plus the direct inverse).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Constant C_h⁺ of the smoothed full-level FRF (matrix); 1/H on one channel.
    Conventional,
    /// C_h⁺ plus Broyden rank-one updates on the stacked vector.
    Broyden,
    /// C̃ from the low-level FRF plus the identified nonlinearity.
    Sysid,
    /// Sysid's identified inverse, its q refitted to every run and Broyden's good update on top
    /// (`iterate::Hybrid`); built from the same measurements as sysid.
    Hybrid,
    /// The inverse FRF estimated directly, G = Sxy Syy⁺ at the full level (no smoothing); on
    /// one channel 1/H2.
    Inverse,
}

impl Method {
    pub const ALL: [Method; 5] =
        [Method::Conventional, Method::Broyden, Method::Sysid, Method::Hybrid, Method::Inverse];

    pub fn name(self) -> &'static str {
        match self {
            Method::Conventional => "conventional",
            Method::Broyden => "broyden",
            Method::Sysid => "sysid",
            Method::Hybrid => "hybrid",
            Method::Inverse => "inverse",
        }
    }

    /// Whether the method is built from an identification (the low-level FRF and a
    /// high-level identification run): sysid and hybrid.
    pub fn identifies(self) -> bool {
        matches!(self, Method::Sysid | Method::Hybrid)
    }
}

impl Method {
    /// The strategy of a method built on an FRF alone (every method but sysid, which needs an
    /// identification: see `build_strategy`), with the bins its pseudo-inverse regularised.
    /// `frf_bins` (bins 0..=N/2): the smoothed FRF (matrix) for conventional and Broyden, the
    /// directly estimated inverse for inverse ([`Method::uses_inverse_estimate`]).
    pub fn frf_strategy(
        self,
        frf_bins: &[DMatrix<Complex64>],
        n: usize,
        pinv: PseudoInverse,
        settling_tail: Option<(BlockCirculant, usize)>,
    ) -> Result<(Box<dyn Strategy>, Vec<IllConditionedBin>)> {
        match self {
            Method::Conventional => {
                let mut s = Conventional::new(frf_bins, n, pinv)?;
                let warnings = s.warnings().to_vec();
                if let Some((inverse_2n, decay)) = settling_tail {
                    s = s.with_settling_tail(inverse_2n, decay)?;
                }
                Ok((Box::new(s), warnings))
            }
            Method::Broyden => {
                let mut s = Broyden::new(frf_bins, n, pinv)?;
                let warnings = s.warnings().to_vec();
                if let Some((inverse_2n, decay)) = settling_tail {
                    s = s.with_settling_tail(inverse_2n, decay)?;
                }
                Ok((Box::new(s), warnings))
            }
            Method::Inverse if settling_tail.is_some() => {
                Err(Error::invalid("the inverse method uses the raw FRF bins of the record; it takes no settling tail"))
            }
            Method::Inverse => Ok((Box::new(Conventional::from_inverse_bins(frf_bins, n)?), Vec::new())),
            Method::Sysid | Method::Hybrid => {
                Err(Error::invalid(format!("{} is built from an identification, not from an FRF alone", self.name())))
            }
        }
    }

    /// Whether [`Method::frf_strategy`] takes the inverse estimated directly (G = Sxy Syy⁺)
    /// rather than the smoothed FRF.
    pub fn uses_inverse_estimate(self) -> bool {
        self == Method::Inverse
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Method> {
        Method::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            Error::invalid(format!("unknown iteration method '{s}' (conventional, broyden, sysid, hybrid, inverse)"))
        })
    }
}
