//! FRF measurement (H1/H2/Hv, coherence), rational smoothing and its evaluation at DFT bins.

mod analytic;
mod cross_spectra;
mod fit;
mod matrix;
mod measure;
mod physical;
mod rational;
mod spectra;
mod welch;

pub use analytic::{first_order_hold_factor, mass_spring_damper, sampled_mass_spring_damper};
pub use cross_spectra::CrossSpectra;
pub use fit::{FitConfig, FitWeighting, fit_rational, fit_rational_divided, fit_rational_points};
pub use matrix::{FrfMatrix, FrfMatrixConfig, RationalMatrix, measure_matrix};
pub use measure::{FrfConfig, FrfMode, measure};
pub use physical::{RESONANCE_DAMPING, unphysical};
pub use rational::{MassSpringDamper, RationalModel, SecondOrder};
pub use spectra::{Estimator, Frf};
pub use welch::{WelchConfig, welch};
