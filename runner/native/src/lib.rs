//! Runs an exporter [`Plant`] directly, without FMI: the reference system for tests and
//! benchmarks, with the same sample alignment and hold as the FMU simulation service.
#![deny(unsafe_code)]

use fmu_export::{Causality, Io, Plant, Var, VarType};

use runner_core::system::{RunMode, System};
use runner_core::{Error, Result};

/// A plant driven in-process with the same sample alignment and first-order hold as the
/// FMU simulation service: at t_i set x_i (slope to x_{i+1}), read y_i, then step.
pub struct NativeSystem<P: Plant> {
    plant: P,
    io: Io,
    inputs: Vec<Var>,
    outputs: Vec<Var>,
    fs: f64,
}

impl<P: Plant> NativeSystem<P> {
    /// `params` overrides start values by variable name; `inputs`/`outputs` name the channels.
    pub fn new(fs: f64, params: &[(&str, f64)], inputs: &[&str], outputs: &[&str]) -> Result<Self> {
        NativeSystem::with_plant(P::new(), fs, params, inputs, outputs)
    }

    /// Like [`NativeSystem::new`] for a plant prepared beforehand, e.g. one that loaded its
    /// resources (a scripted restoring law); runs keep it and only [`Plant::reset`] it.
    pub fn with_plant(plant: P, fs: f64, params: &[(&str, f64)], inputs: &[&str], outputs: &[&str]) -> Result<Self> {
        let find = |name: &str| {
            P::VARIABLES
                .iter()
                .copied()
                .find(|v| v.name == name)
                .ok_or_else(|| Error::invalid(format!("plant {} has no variable '{name}'", P::INFO.model_name)))
        };
        let mut io = Io::new(P::VARIABLES);
        for (name, value) in params {
            let v = find(name)?;
            if v.causality != Causality::Parameter {
                return Err(Error::invalid(format!("'{name}' is not a parameter")));
            }
            let value = if v.ty == VarType::Real { *value } else { value.round() };
            io.set(v, value);
        }
        let inputs = inputs.iter().map(|n| find(n)).collect::<Result<Vec<_>>>()?;
        let outputs = outputs.iter().map(|n| find(n)).collect::<Result<Vec<_>>>()?;
        if !(fs > 0.0 && fs.is_finite()) {
            return Err(Error::invalid(format!("sample rate must be positive, got {fs}")));
        }
        Ok(NativeSystem { plant, io, inputs, outputs, fs })
    }

    fn pass(&mut self, drive: &[Vec<f64>], mut out: Option<&mut [Vec<f64>]>) -> Result<()> {
        let n = drive[0].len();
        let h = 1.0 / self.fs;
        for i in 0..n {
            for (c, var) in self.inputs.iter().enumerate() {
                let x = drive[c][i];
                let next = drive[c][(i + 1) % n];
                let pos = self.io.position(var.ty, var.vr).expect("declared");
                self.io.set_at(pos, x);
                self.io.set_derivative_at(pos, (next - x) * self.fs);
            }
            self.plant.outputs(&mut self.io);
            if let Some(out) = out.as_deref_mut() {
                for (c, var) in self.outputs.iter().enumerate() {
                    out[c][i] = self.io.get(*var);
                }
            }
            self.plant
                .do_step(&self.io, i as f64 * h, h)
                .map_err(|e| Error::Numeric(format!("{} at sample {i}: {e}", P::INFO.model_name)))?;
        }
        Ok(())
    }
}

impl<P: Plant> System for NativeSystem<P> {
    fn sample_rate(&self) -> f64 {
        self.fs
    }
    fn n_inputs(&self) -> usize {
        self.inputs.len()
    }
    fn n_outputs(&self) -> usize {
        self.outputs.len()
    }

    fn run(&mut self, drive: &[Vec<f64>], mode: RunMode) -> Result<Vec<Vec<f64>>> {
        if drive.len() != self.inputs.len() || drive.iter().any(|d| d.len() != drive[0].len()) || drive[0].is_empty() {
            return Err(Error::invalid(format!(
                "drive must have {} channels of equal, non-zero length",
                self.inputs.len()
            )));
        }
        self.plant.reset();
        self.plant.initialize(&self.io).map_err(Error::Numeric)?;
        let n = drive[0].len();
        let mut out = vec![vec![0.0; n]; self.outputs.len()];
        // In transient mode the last sample's slope is to the next period start (periodic record);
        // the response at t_i never depends on it, only the state after the record does.
        if let RunMode::Periodic { lead_in } = mode {
            for _ in 0..lead_in {
                self.pass(drive, None)?;
            }
        }
        self.pass(drive, Some(&mut out))?;
        Ok(out)
    }
}
