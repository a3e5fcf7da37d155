//! The simulation service: runs drive records through an FMI 2.0 co-simulation FMU.
//!
//! Sample alignment (DESIGN.md note 1): at each t_i the drive sample x_i is set (with the
//! first-order-hold slope (x_{i+1} − x_i)·fs when the FMU interpolates inputs), the response y_i
//! is read, then the FMU steps to t_{i+1}. The instance is created once and reused between runs
//! via fmi2Reset; start values from the rig are set in the instantiated state before
//! fmi2SetupExperiment. Drive limits are enforced here (see `rig::limits`): clipped and reported.

mod half_sample;
mod hold_transfer;

use std::path::Path;

pub use half_sample::{HalfSampleAdvance, advance_transient};

use crate::error::{Error, Result};
use crate::fmu::{Fmu, Instance};
use crate::rig::{Hold, LimitReport, ResolvedRig, Rig, Start, enforce_limits};
use crate::system::{RunMode, System};

/// How the drive actually reaches the FMU, after resolving [`Hold::Auto`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AppliedHold {
    /// fmi2SetRealInputDerivatives with order 1 at every step.
    FirstOrder,
    /// Inputs held constant, drive advanced by half a sample (FFT for periodic records, Lagrange
    /// interpolation for transient ones) to keep x_i and y_i aligned.
    ZeroOrderCompensated,
    /// Inputs held constant, uncompensated (explicit `hold: zoh`).
    ZeroOrder,
}

/// An FMU rig behind the [`System`] trait.
pub struct FmuSystem {
    rig: Rig,
    resolved: ResolvedRig,
    hold: AppliedHold,
    can_interpolate: bool,
    instance: Instance,
    fmu: Fmu,
    /// True until the first run: a fresh instance needs no fmi2Reset.
    fresh: bool,
    half_sample: HalfSampleAdvance,
    last_limits: LimitReport,
    /// Runs whose drive had to be clipped, for rate-limited warnings.
    clipped_runs: usize,
    // per-step buffers, allocated once
    x: Vec<f64>,
    dx: Vec<f64>,
    y: Vec<f64>,
    orders: Vec<i32>,
}

impl FmuSystem {
    /// Reads the rig YAML, imports its FMU and instantiates it.
    pub fn from_rig_file(path: &Path) -> Result<FmuSystem> {
        FmuSystem::new(Rig::load(path)?)
    }

    pub fn new(rig: Rig) -> Result<FmuSystem> {
        let fmu = Fmu::open(&rig.fmu_path)?;
        let md = fmu.description();
        let resolved = ResolvedRig::new(&rig, md)?;
        let can_interpolate = md.capabilities.can_interpolate_inputs;
        let hold = match (rig.config.hold, can_interpolate) {
            (Hold::Auto | Hold::Foh, true) => AppliedHold::FirstOrder,
            (Hold::Foh, false) => {
                return Err(Error::Config {
                    path: rig.path.clone(),
                    line: None,
                    column: None,
                    message: format!(
                        "hold: foh needs an FMU that can interpolate inputs, and {} does not declare canInterpolateInputs; use hold: auto or zoh",
                        rig.fmu_path.display()
                    ),
                });
            }
            (Hold::Auto, false) => {
                eprintln!(
                    "warning: FMU '{}' cannot interpolate inputs; using a zero-order hold with the drive advanced by half a sample to keep drive and response aligned",
                    fmu.name()
                );
                AppliedHold::ZeroOrderCompensated
            }
            (Hold::Zoh, _) => AppliedHold::ZeroOrder,
        };
        let instance = fmu.instantiate(&md.model_identifier, true)?;
        let (nx, ny) = (resolved.drive_vrs.len(), resolved.response_vrs.len());
        Ok(FmuSystem {
            rig,
            resolved,
            hold,
            can_interpolate,
            instance,
            fmu,
            fresh: true,
            half_sample: HalfSampleAdvance::default(),
            last_limits: LimitReport::default(),
            clipped_runs: 0,
            x: vec![0.0; nx],
            dx: vec![0.0; nx],
            y: vec![0.0; ny],
            orders: vec![1; nx],
        })
    }

    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    pub fn hold(&self) -> AppliedHold {
        self.hold
    }

    /// What the drive limits changed in the last run.
    pub fn last_limit_report(&self) -> &LimitReport {
        &self.last_limits
    }

    /// Back to the start values and through initialisation, at t = 0.
    fn initialize(&mut self) -> Result<()> {
        if self.instance.is_fatal() {
            // fmi2Fatal forbids fmi2Reset: replace the instance (the library stays loaded)
            self.instance = self.fmu.instantiate(&self.fmu.description().model_identifier, true)?;
        } else if !self.fresh {
            self.instance.reset()?;
        }
        self.fresh = false;
        for start in &self.resolved.starts {
            match *start {
                Start::Real(vr, v) => self.instance.set_real(&[vr], &[v])?,
                Start::Integer(vr, v) => self.instance.set_integer(&[vr], &[v])?,
                Start::Boolean(vr, v) => self.instance.set_boolean(&[vr], &[v])?,
            }
        }
        self.instance.setup_experiment(None, 0.0)?;
        self.instance.enter_initialization_mode()?;
        self.instance.exit_initialization_mode()
    }

    /// One pass over the record starting at sample index `k0`; `out` receives the responses.
    fn pass(
        &mut self,
        drive: &[Vec<f64>],
        wrap_slope: &[f64],
        k0: usize,
        mut out: Option<&mut [Vec<f64>]>,
    ) -> Result<()> {
        let n = drive[0].len();
        let fs = self.rig.config.sample_rate;
        let h = 1.0 / fs;
        let first_order = self.hold == AppliedHold::FirstOrder;
        let zero_slope = !first_order && self.can_interpolate;
        for i in 0..n {
            for (c, d) in drive.iter().enumerate() {
                self.x[c] = d[i];
                self.dx[c] = if i + 1 < n { (d[i + 1] - d[i]) * fs } else { wrap_slope[c] };
            }
            self.instance.set_real(&self.resolved.drive_vrs, &self.x)?;
            if first_order {
                self.instance.set_real_input_derivatives(&self.resolved.drive_vrs, &self.orders, &self.dx)?;
            } else if zero_slope {
                self.dx.fill(0.0);
                self.instance.set_real_input_derivatives(&self.resolved.drive_vrs, &self.orders, &self.dx)?;
            }
            self.instance.get_real(&self.resolved.response_vrs, &mut self.y)?;
            if let Some(c) = self.y.iter().position(|v| !v.is_finite()) {
                let ch = &self.rig.config.response[c];
                return Err(self.instance.error(
                    "fmi2GetReal",
                    format!("response channel '{}' (FMU variable '{}') is {}", ch.name, ch.variable, self.y[c]),
                ));
            }
            if let Some(out) = out.as_deref_mut() {
                for (c, v) in self.y.iter().enumerate() {
                    out[c][i] = *v;
                }
            }
            self.instance.do_step((k0 + i) as f64 * h, h)?;
        }
        Ok(())
    }
}

impl System for FmuSystem {
    fn sample_rate(&self) -> f64 {
        self.rig.config.sample_rate
    }

    fn n_inputs(&self) -> usize {
        self.resolved.drive_vrs.len()
    }

    fn n_outputs(&self) -> usize {
        self.resolved.response_vrs.len()
    }

    /// Runs one record of any length (the rig's `record_length` is the default for callers).
    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> Result<Vec<Vec<f64>>> {
        let names = self.rig.drive_names().iter().map(|s| s.to_string()).collect::<Vec<_>>();
        if drive.len() != names.len() || drive.iter().any(|d| d.len() != drive[0].len()) || drive[0].len() < 2 {
            return Err(Error::invalid(format!(
                "drive must have {} channels ({}) of equal length, at least 2 samples",
                names.len(),
                names.join(", ")
            )));
        }
        let periodic = matches!(mode, RunMode::Periodic { .. });
        let compensated: Vec<Vec<f64>>;
        let to_limit = match (self.hold, periodic) {
            (AppliedHold::ZeroOrderCompensated, true) => {
                compensated = drive.iter().map(|d| self.half_sample.apply(d)).collect();
                &compensated
            }
            (AppliedHold::ZeroOrderCompensated, false) => {
                compensated = drive.iter().map(|d| advance_transient(d)).collect();
                &compensated
            }
            _ => drive,
        };
        let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
        let limited = enforce_limits(to_limit, &self.resolved.limits, &name_refs, self.sample_rate(), periodic)?;
        if limited.report.any() {
            self.clipped_runs += 1;
            // Every clipped run is in `last_limit_report()` (and the iteration records); the
            // terminal gets the first one and then every tenfold count, not a line per run.
            let shown = matches!(self.clipped_runs, 1 | 10 | 100 | 1000 | 10_000);
            if shown && crate::fmu::log_verbosity() > crate::fmu::LogVerbosity::Quiet {
                eprintln!(
                    "warning: rig '{}': drive limits clipped samples in {} run(s) so far; this run per channel {}: peak {:?}, rate {:?}",
                    self.rig.path.display(),
                    self.clipped_runs,
                    names.join(", "),
                    limited.report.peak_clipped,
                    limited.report.rate_clipped
                );
            }
        }
        self.last_limits = limited.report;
        self.initialize()?;
        let n = drive[0].len();
        let mut out = vec![vec![0.0; n]; self.n_outputs()];
        let lead_in = match mode {
            RunMode::Transient => 0,
            RunMode::Periodic { lead_in } => lead_in,
        };
        for p in 0..lead_in {
            self.pass(&limited.drive, &limited.wrap_slope, p * n, None)?;
        }
        self.pass(&limited.drive, &limited.wrap_slope, lead_in * n, Some(&mut out))?;
        Ok(out)
    }
}

// Later stages may move the service to another thread (one caller at a time, as FMI 2.0 allows).
const _: fn() = || {
    fn assert_send<T: Send>() {}
    assert_send::<FmuSystem>();
};
