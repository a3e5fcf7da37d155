//! The safe trait a plant author implements. No FMI types and no `unsafe` appear here.

use crate::io::Io;
use crate::variable::Var;

/// `DefaultExperiment` of the model description.
#[derive(Clone, Copy, Debug)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: f64,
}

/// Model-level facts for `modelDescription.xml` and instantiation checks.
#[derive(Clone, Copy, Debug)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// Also the name of the shared library inside the FMU (`binaries/linux64/<id>.so`).
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub author: &'static str,
    pub default_experiment: DefaultExperiment,
    /// Declared `LogCategories` (name, description). The exporter adds its own two.
    pub log_categories: &'static [(&'static str, &'static str)],
}

impl ModelInfo {
    /// A test rig of this project: the author, a default experiment of 32 s in steps of 1/64 s
    /// and no log categories beyond the exporter's, which all the rig plants share.
    pub const fn rig(
        model_name: &'static str,
        model_identifier: &'static str,
        description: &'static str,
        version: &'static str,
    ) -> ModelInfo {
        ModelInfo {
            model_name,
            model_identifier,
            description,
            version,
            author: "rig-iteration project",
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 32.0,
                step_size: 1.0 / 64.0,
                tolerance: 1e-8,
            },
            log_categories: &[],
        }
    }
}

/// A test-rig plant, written as plain physics.
///
/// The exporter owns the variable values ([`Io`]), enforces causality and the FMI state machine,
/// and calls these methods only in legal states.
pub trait Plant: Sized + 'static {
    const INFO: ModelInfo;
    /// Every variable, declared once. The declaration order is the XML order.
    const VARIABLES: &'static [Var];

    /// A plant at rest, before parameters are known.
    fn new() -> Self;

    /// Called once at `fmi2Instantiate` with the FMU's unpacked `resources/` directory (when the
    /// importer gives one): the place to load and compile data files, once per instance.
    fn load_resources(&mut self, _resources: Option<&std::path::Path>) -> Result<(), String> {
        Ok(())
    }

    /// Parameters are final: set up the initial state (normally at rest).
    fn initialize(&mut self, io: &Io) -> Result<(), String>;

    /// Advances the state from `t` to `t + h`. Real inputs are linear over the step:
    /// use [`Io::input_at`] for their value at `t + tau`.
    fn do_step(&mut self, io: &Io, t: f64, h: f64) -> Result<(), String>;

    /// Writes the outputs for the current state and the current input values.
    fn outputs(&self, io: &mut Io);

    /// The complete dynamic state as numbers: used for FMU state snapshots and serialisation.
    fn save(&self) -> Vec<f64>;

    /// Restores a state produced by [`Plant::save`].
    fn restore(&mut self, state: &[f64]) -> Result<(), String>;

    /// Returns to rest (`fmi2Reset`). Parameter values are reset by the exporter. Plants that
    /// loaded resources override this to keep them.
    fn reset(&mut self) {
        *self = Self::new();
    }
}
