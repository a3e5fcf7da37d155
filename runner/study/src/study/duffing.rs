//! What the runner knows about the bundled Duffing rig (paper eq. 9): its linear FRF H_lin.

use num_complex::Complex64;

use runner_core::frf::sampled_mass_spring_damper;
use runner_rig::fmu::ModelDescription;
use runner_rig::rig::Rig;

use runner_rig::rig::{parameter, rig_mass};

/// The model name the bundled Duffing FMU declares.
pub const DUFFING_MODEL_NAME: &str = "Duffing";

/// The linear part m y'' + c y' + k y = k x of a Duffing rig, from its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DuffingLinear {
    pub m: f64,
    pub c: f64,
    pub k: f64,
}

impl DuffingLinear {
    /// For an FMU whose model name is "Duffing": m, f_n and ζ from the rig's parameters or the
    /// FMU's start values, k = m (2π f_n)², c = 2ζ√(km). `None` for any other FMU.
    pub fn of_rig(rig: &Rig, md: &ModelDescription) -> Option<DuffingLinear> {
        if md.model_name != DUFFING_MODEL_NAME {
            return None;
        }
        let (m, fn_hz, zeta) = (rig_mass(rig, md)?, parameter(rig, md, "fn")?, parameter(rig, md, "zeta")?);
        let k = m * (2.0 * std::f64::consts::PI * fn_hz).powi(2);
        Some(DuffingLinear { m, c: 2.0 * zeta * (k * m).sqrt(), k })
    }

    pub fn natural_frequency_hz(&self) -> f64 {
        (self.k / self.m).sqrt() / (2.0 * std::f64::consts::PI)
    }

    pub fn damping_ratio(&self) -> f64 {
        self.c / (2.0 * (self.k * self.m).sqrt())
    }

    /// H_lin(f)·sinc²(f/fs): what an exact measurement of the sampled linear rig returns.
    pub fn sampled_frf(&self, fs: f64) -> impl Fn(f64) -> Complex64 + use<> {
        sampled_mass_spring_damper(self.m, self.c, self.k, fs)
    }
}
