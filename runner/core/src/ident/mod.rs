//! Nonlinearity identification (paper section 5): fit q(y) to x − C̃y against y (eq. 18), on
//! channel-major records: static polynomials of the response channels ([`ResponseNonlinearity`])
//! or of linearly transformed coordinates ([`TransformedNonlinearity`]), and the restoring law
//! q(y) the system-identification strategy applies ([`Restoring`]).

mod identify;
mod polynomial;
mod response;
mod restoring;
mod selection;
mod tall_least_squares;
mod transform;
mod transformed;

pub use identify::{
    DegreeChoice, DegreeScore, IdentOptions, Nonlinearity, averaged_response, held_drive, identify_nonlinearity,
    linear_inverse_residual,
};
pub use polynomial::{Polynomial, PolynomialFit, fit_polynomial};
pub use response::{
    Coupling, ResponseNonlinearity, averaged_response_mimo, fit_points, fit_response_nonlinearity,
    identify_response_nonlinearity,
};
pub use restoring::Restoring;
pub use selection::RecordSelection;
pub use tall_least_squares::TallLeastSquares;
pub use transform::{Coordinate, Operator, OperatorBank, TermSpec};
pub use transformed::{
    Curve, SysidStructure, TransformedNonlinearity, TransformedStructure, displacement_and_rate,
    identify_transformed_nonlinearity,
};
