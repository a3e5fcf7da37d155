//! Checks of real parameter values at initialisation. Each message names the parameter, so the
//! importer's log says which value to fix.

use crate::{Io, Var};

/// The values of `vars`, refusing the first that is not finite.
pub fn finite<const N: usize>(io: &Io, vars: [Var; N]) -> Result<[f64; N], String> {
    let values = vars.map(|v| io.get(v));
    match vars.iter().zip(values).find(|(_, x)| !x.is_finite()) {
        Some((v, x)) => Err(format!("parameter {} must be finite, got {x}", v.name)),
        None => Ok(values),
    }
}

/// Refuses the first of the named values that is not positive.
pub fn positive(named: &[(&str, f64)]) -> Result<(), String> {
    match named.iter().find(|(_, x)| x.is_nan() || *x <= 0.0) {
        Some((name, x)) => Err(format!("parameter {name} must be positive, got {x}")),
        None => Ok(()),
    }
}

/// Refuses the first of the named values that is negative.
pub fn non_negative(named: &[(&str, f64)]) -> Result<(), String> {
    match named.iter().find(|(_, x)| x.is_nan() || *x < 0.0) {
        Some((name, x)) => Err(format!("parameter {name} must be non-negative, got {x}")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const A: Var = Var::parameter("a", 0, 1.0);
    const B: Var = Var::parameter("b", 1, 2.0);

    #[test]
    fn messages_name_the_first_offending_parameter() {
        let mut io = Io::new(&[A, B]);
        assert_eq!(finite(&io, [A, B]), Ok([1.0, 2.0]));
        io.set(B, f64::NAN);
        assert_eq!(finite(&io, [A, B]).unwrap_err(), "parameter b must be finite, got NaN");
        assert_eq!(positive(&[("a", 1.0), ("b", 2.0)]), Ok(()));
        assert_eq!(positive(&[("a", 1.0), ("b", 0.0)]).unwrap_err(), "parameter b must be positive, got 0");
        assert_eq!(non_negative(&[("a", 0.0)]), Ok(()));
        assert_eq!(non_negative(&[("a", 0.0), ("b", -0.5)]).unwrap_err(), "parameter b must be non-negative, got -0.5");
    }
}
