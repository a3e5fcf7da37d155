//! MIMO drive-file iteration: the engine and the three Jacobian strategies on stacked,
//! channel-major records (`record[channel][sample]`).
//!
//! The engine is the one in [`crate::iterate`] (re-exported here). The block-circulant C_h
//! ([`crate::circulant_block`]) replaces the circulant, the per-bin pseudo-inverse replaces 1/H,
//! and sysid's nonlinearity becomes a set of static polynomials of the response channels (see
//! [`ResponseNonlinearity`]) or of linearly transformed coordinates (see
//! [`TransformedNonlinearity`]).

mod broyden;
mod conventional;
mod identify;
mod strategy;
mod sysid;
mod transform;
mod transformed;

pub use super::engine::{MimoOutcome, MimoRunRecord, iterate_mimo, resume_mimo};
pub use broyden::MimoBroyden;
pub use conventional::MimoConventional;
pub use identify::{Coupling, ResponseNonlinearity, averaged_response_mimo, identify_response_nonlinearity};
pub use strategy::{MimoStrategy, Record};
pub use sysid::{InverseNonlinearity, MimoSystemIdentification};
pub use transform::{Coordinate, Operator, OperatorBank, TermSpec};
pub use transformed::{
    Curve, SysidStructure, TransformedNonlinearity, TransformedStructure, displacement_and_rate,
    identify_transformed_nonlinearity,
};
