//! The [`Plant::save`](crate::Plant::save) layout the rig plants share: the integrated state, then
//! the physical parameters, then the RK4 substep count. A snapshot carries the parameters because
//! `fmi2SetFMUstate` may restore a state taken before they were changed.

/// Flattens state, parameters and substep count for [`Plant::save`](crate::Plant::save).
pub fn save<const S: usize, const P: usize>(state: &[f64; S], parameters: &[f64; P], substeps: u32) -> Vec<f64> {
    let mut v = Vec::with_capacity(S + P + 1);
    v.extend_from_slice(state);
    v.extend_from_slice(parameters);
    v.push(substeps as f64);
    v
}

/// Splits a [`save`]d snapshot back into state, parameters and substep count; a snapshot of the
/// wrong length (another model's, or truncated) is refused with a message naming `plant`.
pub fn restore<const S: usize, const P: usize>(plant: &str, v: &[f64]) -> Result<([f64; S], [f64; P], u32), String> {
    if v.len() != S + P + 1 {
        return Err(format!("{plant} state has {} numbers, got {}", S + P + 1, v.len()));
    }
    let state = std::array::from_fn(|i| v[i]);
    let parameters = std::array::from_fn(|i| v[S + i]);
    Ok((state, parameters, v[S + P] as u32))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_bit_for_bit_and_refuses_other_lengths() {
        let state = [0.1, -f64::MIN_POSITIVE, 3.0e300];
        let parameters = [1.0 / 3.0, -0.0];
        let v = save(&state, &parameters, 17);
        assert_eq!(v.len(), 6);
        let (s, p, n) = restore::<3, 2>("Rig", &v).unwrap();
        assert_eq!(s.map(f64::to_bits), state.map(f64::to_bits));
        assert_eq!(p.map(f64::to_bits), parameters.map(f64::to_bits));
        assert_eq!(n, 17);
        assert_eq!(restore::<3, 2>("Rig", &v[..5]).unwrap_err(), "Rig state has 6 numbers, got 5");
        assert_eq!(restore::<2, 2>("Rig", &v).unwrap_err(), "Rig state has 5 numbers, got 6");
    }
}
