//! Nonlinearity models q(y; θ) as rhai scripts, and fitting θ to x − C̃y against y.
//!
//! A model is compiled once ([`Model::load`]) in a sandboxed engine and evaluated over whole
//! vectors ([`Model::q_vec`], [`Model::dq_vec`]). [`fit`] chooses linear least squares for models
//! with basis functions and Levenberg–Marquardt otherwise. Shipped models live in
//! `scripts/nonlinearity/`; their convention is in `scripts/nonlinearity/README.md`.

mod fit;
mod fitted;
mod model;
pub(crate) mod sandbox;

pub use fit::{Fit, FitMethod, FitOptions, fit, fit_with};
pub use fitted::FittedModel;
pub use model::{Derivative, Model};
pub use sandbox::MAX_OPERATIONS;
