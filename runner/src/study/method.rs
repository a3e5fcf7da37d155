//! The iteration methods, one list for rigs of any channel count.

use std::str::FromStr;

use crate::error::{Error, Result};

/// The Jacobian strategy of an iteration (paper sections 4–5, plus the direct inverse).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Constant C_h⁺ of the smoothed full-level FRF (matrix); 1/H on one channel.
    Conventional,
    /// C_h⁺ plus Broyden rank-one updates on the stacked vector.
    Broyden,
    /// C̃ from the low-level FRF plus the identified nonlinearity.
    Sysid,
    /// The inverse FRF estimated directly, G = Sxy Syy⁺ at the full level (no smoothing); on
    /// one channel 1/H2.
    Inverse,
}

impl Method {
    pub const ALL: [Method; 4] = [Method::Conventional, Method::Broyden, Method::Sysid, Method::Inverse];

    pub fn name(self) -> &'static str {
        match self {
            Method::Conventional => "conventional",
            Method::Broyden => "broyden",
            Method::Sysid => "sysid",
            Method::Inverse => "inverse",
        }
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Method> {
        Method::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| {
            Error::invalid(format!("unknown iteration method '{s}' (conventional, broyden, sysid, inverse)"))
        })
    }
}
