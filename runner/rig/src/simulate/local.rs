//! The simulation loop on a loaded FMU: in the runner's process (`isolation: in-process`) or
//! in the isolated host process, which runs exactly this code for each record it is sent.
//!
//! Sample alignment (DESIGN.md note 1): at each t_i the drive sample x_i is set (with the
//! first-order-hold slope (x_{i+1} − x_i)·fs when the FMU interpolates inputs: FMI 2.0 through
//! fmi2SetRealInputDerivatives, FMI 3.0 through the drive's `derivative` input), the response y_i
//! is read, then the FMU steps to t_{i+1}. The instance is created once and reused between runs
//! via fmi2Reset; if fmi2Reset fails the instance is freed and instantiated again, and that is
//! done before every later run (a warning says so once). Start values are set in the
//! instantiated state before fmi2SetupExperiment.

use crate::error::{Error, Result};
use crate::fmu::{Fmu, Instance, LogVerbosity, log_verbosity};
use crate::rig::Start;

/// Everything the loop needs, resolved from the rig and the model description by the caller.
#[derive(Clone, Debug, PartialEq)]
pub struct RunPlan {
    pub sample_rate: f64,
    /// fmi2SetRealInputDerivatives with the slope to the next sample at every step.
    pub first_order: bool,
    /// The FMU interpolates inputs but the rig holds them: send a zero slope.
    pub zero_slope: bool,
    pub drive_vrs: Vec<u32>,
    /// FMI 3.0: the slope input of each drive channel (empty for FMI 2.0, or without a hold).
    pub slope_vrs: Vec<u32>,
    pub response_vrs: Vec<u32>,
    /// (channel name, FMU variable) of each response, for messages.
    pub responses: Vec<(String, String)>,
    pub starts: Vec<Start>,
    pub instance_name: String,
    /// Echo the FMU's warnings and errors to stderr as they are logged.
    pub echo_log: bool,
}

/// How an instance gets back to its start values between runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Restart {
    Reset,
    /// fmi2Reset failed once; free and instantiate from then on.
    Reinstantiate,
}

pub struct LocalSimulator {
    fmu: Fmu,
    plan: RunPlan,
    /// `None` only between freeing an instance and creating its replacement.
    instance: Option<Instance>,
    /// True until the first run: a fresh instance needs no restart.
    fresh: bool,
    restart: Restart,
    // per-step buffers, allocated once
    x: Vec<f64>,
    dx: Vec<f64>,
    y: Vec<f64>,
    orders: Vec<i32>,
}

impl LocalSimulator {
    pub fn new(fmu: Fmu, plan: RunPlan) -> Result<LocalSimulator> {
        let instance = fmu.instantiate(&plan.instance_name, plan.echo_log)?;
        let (nx, ny) = (plan.drive_vrs.len(), plan.response_vrs.len());
        Ok(LocalSimulator {
            fmu,
            plan,
            instance: Some(instance),
            fresh: true,
            restart: Restart::Reset,
            x: vec![0.0; nx],
            dx: vec![0.0; nx],
            y: vec![0.0; ny],
            orders: vec![1; nx],
        })
    }

    /// Runs a discarded lead-in of `lead_in` samples and one recorded pass over an already
    /// limited drive. The lead-in is the drive's periodic continuation that ends where the record
    /// starts: its last `lead_in % n` samples, then `lead_in / n` whole records.
    pub fn run(&mut self, drive: &[Vec<f64>], wrap_slope: &[f64], lead_in: usize) -> Result<Vec<Vec<f64>>> {
        self.initialize()?;
        let n = drive[0].len();
        let mut out = vec![vec![0.0; n]; self.plan.response_vrs.len()];
        let part = lead_in % n;
        self.pass(drive, wrap_slope, n - part..n, 0, None)?;
        for p in 0..lead_in / n {
            self.pass(drive, wrap_slope, 0..n, part + p * n, None)?;
        }
        self.pass(drive, wrap_slope, 0..n, lead_in, Some(&mut out))?;
        Ok(out)
    }

    fn instance(&mut self) -> &mut Instance {
        self.instance.as_mut().expect("an instance exists outside `reinstantiate`")
    }

    /// Frees the instance, then creates a new one (FMUs that allow one instance per process
    /// need the old one gone first). The library stays loaded.
    fn reinstantiate(&mut self) -> Result<()> {
        drop(self.instance.take());
        self.instance = Some(self.fmu.instantiate(&self.plan.instance_name, self.plan.echo_log)?);
        Ok(())
    }

    /// Back to the start values and through initialisation, at t = 0.
    fn initialize(&mut self) -> Result<()> {
        if self.instance.is_none() || self.instance().is_fatal() {
            // fmi2Fatal forbids fmi2Reset: replace the instance
            self.reinstantiate()?;
        } else if !self.fresh {
            match self.restart {
                Restart::Reinstantiate => self.reinstantiate()?,
                Restart::Reset => {
                    if let Err(e) = self.instance().reset() {
                        if log_verbosity() > LogVerbosity::Quiet {
                            eprintln!(
                                "warning: {e}; freeing and instantiating FMU '{}' again instead, before every run from now on",
                                self.fmu.name()
                            );
                        }
                        self.restart = Restart::Reinstantiate;
                        self.reinstantiate()?;
                    }
                }
            }
        }
        self.fresh = false;
        let starts = self.plan.starts.clone();
        let instance = self.instance();
        for start in &starts {
            match *start {
                Start::Real(vr, v) => instance.set_real(&[vr], &[v])?,
                Start::Integer(vr, v) => instance.set_integer(&[vr], &[v])?,
                Start::Boolean(vr, v) => instance.set_boolean(&[vr], &[v])?,
            }
        }
        instance.setup_experiment(None, 0.0)?;
        instance.enter_initialization_mode()?;
        instance.exit_initialization_mode()
    }

    /// One pass over the samples `range` of the record, the first at global sample index `k0`;
    /// `out` receives the responses (indexed as the record).
    /// A stop request (`runner_core::stop`) abandons it within 1024 steps: a long record may take
    /// minutes, and an abandoned run is never recorded.
    fn pass(
        &mut self,
        drive: &[Vec<f64>],
        wrap_slope: &[f64],
        range: std::ops::Range<usize>,
        k0: usize,
        mut out: Option<&mut [Vec<f64>]>,
    ) -> Result<()> {
        let n = drive[0].len();
        let fs = self.plan.sample_rate;
        let h = 1.0 / fs;
        let (first_order, zero_slope) = (self.plan.first_order, self.plan.zero_slope);
        let instance = self.instance.as_mut().expect("initialize made an instance");
        let start = range.start;
        for i in range {
            if (i - start).is_multiple_of(1024) {
                runner_core::stop::check()?;
            }
            for (c, d) in drive.iter().enumerate() {
                self.x[c] = d[i];
                self.dx[c] = if i + 1 < n { (d[i + 1] - d[i]) * fs } else { wrap_slope[c] };
            }
            instance.set_real(&self.plan.drive_vrs, &self.x)?;
            if first_order {
                instance.set_input_slopes(&self.plan.drive_vrs, &self.plan.slope_vrs, &self.orders, &self.dx)?;
            } else if zero_slope {
                self.dx.fill(0.0);
                instance.set_input_slopes(&self.plan.drive_vrs, &self.plan.slope_vrs, &self.orders, &self.dx)?;
            }
            instance.get_real(&self.plan.response_vrs, &mut self.y)?;
            if let Some(c) = self.y.iter().position(|v| !v.is_finite()) {
                let (name, variable) = &self.plan.responses[c];
                return Err(instance.error(
                    instance.get_real_function(),
                    format!("response channel '{name}' (FMU variable '{variable}') is {}", self.y[c]),
                ));
            }
            if let Some(out) = out.as_deref_mut() {
                for (c, v) in self.y.iter().enumerate() {
                    out[c][i] = *v;
                }
            }
            instance.do_step((k0 + i - start) as i64 as f64 * h, h)?;
        }
        Ok(())
    }
}

// The engine may move the service to another thread (one caller at a time, as FMI 2.0 allows).
const _: fn() = || {
    fn assert_send<T: Send>() {}
    assert_send::<LocalSimulator>();
};

/// A drive that does not fit the plan, named in terms of the rig's channels.
pub fn check_drive(drive: &[Vec<f64>], names: &[String]) -> Result<()> {
    if drive.len() != names.len() || drive.iter().any(|d| d.len() != drive[0].len()) || drive[0].len() < 2 {
        return Err(Error::invalid(format!(
            "drive must have {} channels ({}) of equal length, at least 2 samples",
            names.len(),
            names.join(", ")
        )));
    }
    Ok(())
}
