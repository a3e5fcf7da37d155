//! Analytic FRFs to check measurements against.

use std::f64::consts::PI;

use num_complex::Complex64;

/// H(f) = k / (k − m ω² + j c ω): displacement response to a displacement-equivalent drive
/// (force k·x), the linear Duffing rig's H_lin (paper eq. 16).
pub fn mass_spring_damper(m: f64, c: f64, k: f64, f_hz: f64) -> Complex64 {
    let w = 2.0 * PI * f_hz;
    Complex64::new(k, 0.0) / Complex64::new(k - m * w * w, c * w)
}

/// sinc²(f/fs): the transfer of first-order-hold (linear) interpolation between samples.
/// A sampled system driven through a first-order hold responds at the samples with
/// H(ω)·sinc²(f/fs) (plus negligible aliases), not bare H(ω); about 2% at 5 Hz for fs = 64 Hz.
pub fn first_order_hold_factor(f_hz: f64, fs: f64) -> f64 {
    let x = PI * f_hz / fs;
    if x.abs() < 1e-12 { 1.0 } else { (x.sin() / x).powi(2) }
}

/// H_lin(f)·sinc²(f/fs): what an exact FRF measurement of the sampled linear rig returns.
pub fn sampled_mass_spring_damper(m: f64, c: f64, k: f64, fs: f64) -> impl Fn(f64) -> Complex64 {
    move |f| mass_spring_damper(m, c, k, f) * first_order_hold_factor(f, fs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn static_gain_resonance_and_hold() {
        let (m, k) = (100.0, 100.0 * (2.0 * PI).powi(2));
        let c = 2.0 * 0.1 * (k * m).sqrt();
        assert!((mass_spring_damper(m, c, k, 0.0) - 1.0).norm() < 1e-15);
        // At f_n the response is −j/(2ζ).
        assert!((mass_spring_damper(m, c, k, 1.0) - Complex64::new(0.0, -5.0)).norm() < 1e-12);
        assert!((first_order_hold_factor(5.0, 64.0) - 0.98).abs() < 0.001);
        assert_eq!(first_order_hold_factor(0.0, 64.0), 1.0);
        assert!(first_order_hold_factor(64.0, 64.0).abs() < 1e-30);
    }
}
