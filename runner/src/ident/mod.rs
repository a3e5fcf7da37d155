//! Nonlinearity identification (paper section 5): fit q(y) to x − C̃y against y (eq. 18).

mod identify;
mod polynomial;
mod selection;
mod tall_least_squares;

pub use identify::{
    DegreeChoice, DegreeScore, IdentOptions, Nonlinearity, averaged_response, held_drive, identify_nonlinearity,
    linear_inverse_residual,
};
pub use polynomial::{Polynomial, PolynomialFit, fit_polynomial};
pub use selection::RecordSelection;
pub use tall_least_squares::TallLeastSquares;
