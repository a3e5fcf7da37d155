//! Whether a rational fit describes a physical rig: every pole stable (positive damping), and
//! no lightly damped resonance outside the fitted band, where no measurement constrains it
//! and the fit only extrapolates.

use std::f64::consts::PI;

use super::RationalModel;
use crate::signal::Band;

/// A complex pole pair below this damping ratio is a resonance worth naming.
pub const RESONANCE_DAMPING: f64 = 0.3;

/// What is unphysical about `model` fitted over `band`, one sentence per finding (empty when
/// nothing is); `entry` names the FRF entry (`y/x`).
pub fn unphysical(model: &RationalModel, band: Band, entry: &str) -> Vec<String> {
    let mut found = Vec::new();
    for pole in model.poles() {
        // each complex pair once
        if pole.im < 0.0 {
            continue;
        }
        let natural_hz = pole.norm() / (2.0 * PI);
        let damping = if pole.norm() > 0.0 { -pole.re / pole.norm() } else { 0.0 };
        let fit = format!("the rational fit of FRF entry {entry}");
        if pole.re >= 0.0 {
            found.push(format!(
                "{fit} is unstable: a pole at {natural_hz:.3} Hz has damping ratio {damping:.3} (negative \
                 damping); a rig does not gain energy, so the fit misreads the FRF (try other fit orders or more \
                 FRF frames)"
            ));
        } else if pole.im > 0.0 && damping < RESONANCE_DAMPING && !band.contains(natural_hz) {
            found.push(format!(
                "{fit} places a resonance at {natural_hz:.3} Hz (damping ratio {damping:.3}) outside the fitted band \
                 {}–{} Hz, where no measurement constrains it",
                band.lo, band.hi
            ));
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    fn second_order(fn_hz: f64, zeta: f64) -> RationalModel {
        let w = 2.0 * PI * fn_hz;
        RationalModel::from_coefficients(&[w * w], &[w * w, 2.0 * zeta * w, 1.0]).unwrap()
    }

    #[test]
    fn stable_in_band_resonance_is_physical() {
        assert!(unphysical(&second_order(1.0, 0.05), Band { lo: 0.1, hi: 5.0 }, "y/x").is_empty());
        // well damped outside the band: no resonance to speak of
        assert!(unphysical(&second_order(9.0, 0.8), Band { lo: 0.1, hi: 5.0 }, "y/x").is_empty());
    }

    #[test]
    fn negative_damping_and_resonance_outside_band_are_named() {
        let unstable = unphysical(&second_order(1.0, -0.02), Band { lo: 0.1, hi: 5.0 }, "y/x");
        assert_eq!(unstable.len(), 1, "{unstable:?}");
        assert!(
            unstable[0].contains("FRF entry y/x is unstable: a pole at 1.000 Hz has damping ratio -0.020"),
            "{unstable:?}"
        );
        let outside = unphysical(&second_order(9.0, 0.05), Band { lo: 0.1, hi: 5.0 }, "y/x");
        assert_eq!(outside.len(), 1, "{outside:?}");
        assert!(outside[0].contains("resonance at 9.000 Hz (damping ratio 0.050) outside the fitted band 0.1–5 Hz"));
    }
}
