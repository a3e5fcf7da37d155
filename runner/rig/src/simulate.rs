//! The simulation service: runs drive records through an FMI 2.0 or 3.0 co-simulation FMU.
//!
//! The rig is resolved against the model description, the hold chosen and the drive limits
//! enforced here (see `rig::limits`: clipped and reported); the FMI calls themselves run in
//! [`local::LocalSimulator`], either in this process or in an isolated host process
//! ([`host`], the default: an FMU that crashes or hangs cannot take the runner with it).

mod half_sample;
pub mod host;
pub mod local;

use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

pub use half_sample::{HalfSampleAdvance, advance_transient};

use crate::error::{Error, Result};
use crate::fmu::{Fmu, FmuFile};
use crate::rig::{Hold, Isolation, LimitReport, ResolvedRig, Rig, enforce_limits};
use host::HostProxy;
use local::{LocalSimulator, RunPlan, check_drive};
use runner_core::AppliedHold;
use runner_core::system::{RunMode, System};

/// FMI 3.0: the slope input of each drive channel, from the description's input derivatives.
fn slope_vrs(md: &crate::fmu::ModelDescription, drive_vrs: &[u32]) -> Result<Vec<u32>> {
    drive_vrs
        .iter()
        .map(|&vr| {
            md.input_derivatives.iter().find(|&&(u, _)| u == vr).map(|&(_, s)| s).ok_or_else(|| {
                let name = md.variables.iter().find(|v| v.value_reference == vr).map_or("?", |v| v.name.as_str());
                Error::invalid(format!(
                    "drive variable '{name}' has no derivative input in the FMI 3.0 description, so it cannot be interpolated"
                ))
            })
        })
        .collect()
}

/// Where the FMU's code runs.
enum Backend {
    InProcess(Box<LocalSimulator>),
    Isolated(Box<HostProxy>),
}

/// An FMU rig behind the [`System`] trait.
pub struct FmuSystem {
    rig: Rig,
    resolved: ResolvedRig,
    hold: AppliedHold,
    fmu: FmuFile,
    backend: Backend,
    half_sample: HalfSampleAdvance,
    last_limits: LimitReport,
    /// Runs whose drive had to be clipped, for rate-limited warnings.
    clipped_runs: usize,
}

impl FmuSystem {
    /// Reads the rig YAML, imports its FMU and instantiates it.
    pub fn from_rig_file(path: &Path) -> Result<FmuSystem> {
        FmuSystem::new(Rig::load(path)?)
    }

    pub fn new(rig: Rig) -> Result<FmuSystem> {
        let fmu = FmuFile::open(&rig.fmu_path)?;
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
                    message: if md.is_fmi3() {
                        format!(
                            "hold: foh needs an FMU that can interpolate inputs, and the FMI 3.0 FMU {} declares no derivative input (derivative=\"<vr>\") for every continuous Float64 input; use hold: auto or zoh",
                            rig.fmu_path.display()
                        )
                    } else {
                        format!(
                            "hold: foh needs an FMU that can interpolate inputs, and {} does not declare canInterpolateInputs; use hold: auto or zoh",
                            rig.fmu_path.display()
                        )
                    },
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
        let first_order = hold == AppliedHold::FirstOrder;
        let slope_vrs = if md.is_fmi3() && can_interpolate { slope_vrs(md, &resolved.drive_vrs)? } else { Vec::new() };
        let plan = RunPlan {
            sample_rate: rig.config.sample_rate,
            first_order,
            zero_slope: !first_order && can_interpolate,
            drive_vrs: resolved.drive_vrs.clone(),
            slope_vrs,
            response_vrs: resolved.response_vrs.clone(),
            responses: rig.config.response.iter().map(|c| (c.name.clone(), c.variable.clone())).collect(),
            starts: resolved.starts.clone(),
            instance_name: md.model_identifier.clone(),
            echo_log: true,
        };
        let backend = match host_for(&rig, &fmu)? {
            Some(program) => {
                Backend::Isolated(Box::new(HostProxy::spawn(&program, fmu.clone(), plan, rig.watchdog_s())?))
            }
            None => Backend::InProcess(Box::new(LocalSimulator::new(Fmu::load(fmu.clone())?, plan)?)),
        };
        Ok(FmuSystem {
            rig,
            resolved,
            hold,
            fmu,
            backend,
            half_sample: HalfSampleAdvance::default(),
            last_limits: LimitReport::default(),
            clipped_runs: 0,
        })
    }

    pub fn rig(&self) -> &Rig {
        &self.rig
    }

    /// The FMU archive and its model description.
    pub fn fmu(&self) -> &FmuFile {
        &self.fmu
    }

    pub fn hold(&self) -> AppliedHold {
        self.hold
    }

    /// True when the FMU runs in an isolated host process.
    pub fn is_isolated(&self) -> bool {
        matches!(self.backend, Backend::Isolated(_))
    }

    /// What the drive limits changed in the last run.
    pub fn last_limit_report(&self) -> &LimitReport {
        &self.last_limits
    }
}

/// The host program to isolate this rig's FMU with, or `None` to run it in-process.
fn host_for(rig: &Rig, fmu: &FmuFile) -> Result<Option<std::path::PathBuf>> {
    match (rig.config.isolation, host::host_program()) {
        (Some(Isolation::InProcess), _) => Ok(None),
        (_, Some(program)) => Ok(Some(program)),
        (Some(Isolation::Process), None) => Err(Error::Config {
            path: rig.path.clone(),
            line: None,
            column: None,
            message: format!(
                "isolation: process, but this program is not the runner and no FMU host program is known; \
                 set {} to a runner binary (or call runner::simulate::host::set_host_program)",
                host::HOST_ENV
            ),
        }),
        (None, None) => {
            static WARNED: AtomicBool = AtomicBool::new(false);
            if !WARNED.swap(true, Ordering::Relaxed) {
                eprintln!(
                    "warning: no FMU host program is known to this process (set {} to a runner binary); FMU '{}' \
                     and any later one run in-process, where a crash or a hang of the FMU ends this program",
                    host::HOST_ENV,
                    fmu.name()
                );
            }
            Ok(None)
        }
    }
}

impl FmuSystem {
    /// Runs one record of any length (the rig's `record_length` is the default for callers).
    /// After a stop request (`runner_core::stop`) it runs nothing and returns `Error::Interrupted`.
    pub fn play(&mut self, drive: &[Vec<f64>], mode: RunMode) -> Result<Vec<Vec<f64>>> {
        runner_core::stop::check()?;
        let names = self.rig.drive_names().iter().map(|s| s.to_string()).collect::<Vec<_>>();
        check_drive(drive, &names)?;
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
        let lead_in = match mode {
            RunMode::Transient => 0,
            RunMode::Periodic { lead_in } => self.rig.lead_in_samples(lead_in, limited.drive[0].len()),
        };
        match &mut self.backend {
            Backend::InProcess(sim) => sim.run(&limited.drive, &limited.wrap_slope, lead_in),
            Backend::Isolated(proxy) => proxy.run(&limited.drive, &limited.wrap_slope, lead_in),
        }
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

    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> runner_core::Result<Vec<Vec<f64>>> {
        self.play(drive, mode).map_err(Into::into)
    }
}

// Later stages may move the service to another thread (one caller at a time, as FMI 2.0 allows).
const _: fn() = || {
    fn assert_send<T: Send>() {}
    assert_send::<FmuSystem>();
};
