//! What a model implements to become an FMU. Models see plain Rust: their variable struct,
//! times in seconds and `Result`s, never a C pointer.

use std::path::PathBuf;

use serde::{Serialize, de::DeserializeOwned};

use crate::vars::{ModelInfo, VariableStore};

/// Log categories every FMU of this project declares in `<LogCategories>`.
pub const LOG_CATEGORIES: [&str; 6] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logAll",
];

/// A log category.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
    All = 5,
}

impl Category {
    pub const fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize]
    }
}

/// Where a model may report events while it steps (category `logEvents`) and warn (category
/// `logStatusWarning`). Formatting happens only when the category is enabled, so a silent run
/// does not allocate.
pub trait EventLog {
    /// Whether events are logged.
    fn enabled(&self) -> bool;
    fn event(&mut self, message: core::fmt::Arguments<'_>);
    /// Warns: the step still completes, but `fmi2DoStep` returns `fmi2Warning` (FMI 2.0,
    /// section 2.1.3: things are not quite right, the computation can go on), and the message
    /// goes to the logger under `logStatusWarning` when that category is enabled.
    fn warning(&mut self, message: core::fmt::Arguments<'_>);
}

/// What the importer told the FMU at instantiation.
#[derive(Debug, Clone, Default)]
pub struct Environment {
    pub instance_name: String,
    /// The `resources` folder of the unpacked FMU, if the importer gave one.
    pub resources: Option<PathBuf>,
    /// `tolerance` of `fmi2SetupExperiment`, if defined.
    pub tolerance: Option<f64>,
    pub start_time: f64,
    pub stop_time: Option<f64>,
}

/// Outcome of one communication step.
#[derive(Debug, Clone, PartialEq)]
pub enum StepOutcome {
    /// The step was completed; outputs are valid at the new time.
    Completed,
    /// The model cannot go on (for example the integrator step size underflowed). The export
    /// layer returns `fmi2Discard` and reports `fmi2Terminated = true`, so importers stop
    /// instead of retrying the same step.
    Terminate(String),
}

/// A model behind the FMI 2.0 Co-Simulation interface.
///
/// Its state is split: `Vars` (generated from the XML) holds every variable's current value;
/// `Self` holds the model's own settings and internal state, built from the parameters when
/// initialisation ends. Both are plain data: an FMU state is a clone of the two.
pub trait FmuModel: Clone + Send + Serialize + DeserializeOwned + 'static {
    /// The variable struct generated from `modelDescription.xml`.
    type Vars: VariableStore + Serialize + DeserializeOwned;

    /// Identity and variable table generated from `modelDescription.xml`.
    fn info() -> &'static ModelInfo;

    /// Builds the model from the parameters and initial inputs in `vars` at
    /// `fmi2ExitInitializationMode`: checks what the variable table cannot say, such as
    /// relations between parameters (an error names the variable, the value and what was
    /// expected; every value is already inside its `min`/`max`, which `fmi2Set*` enforces),
    /// allocates everything the steps need and writes the initial outputs into `vars`.
    fn initialize(vars: &mut Self::Vars, env: &Environment) -> Result<Self, String>;

    /// Advances from `time` by `step` seconds. Inputs are read from `vars`, outputs written
    /// to it. Must not allocate unless it fails or logs.
    fn do_step(
        &mut self,
        vars: &mut Self::Vars,
        time: f64,
        step: f64,
        log: &mut dyn EventLog,
    ) -> Result<StepOutcome, String>;

    /// Called by `fmi2DeSerializeFMUstate` on a model decoded from bytes, which may have
    /// been altered, once the export layer has found every parameter and input of `vars`
    /// inside its limits: checks what initialisation would have checked, and that the model
    /// agrees with `vars` (an error names what is wrong). The default accepts.
    fn check_restored(&self, _vars: &Self::Vars) -> Result<(), String> {
        Ok(())
    }

    /// Called after `fmi2Set*` changed a tunable parameter between steps (`vars` holds the new
    /// value). The default accepts the change without doing anything.
    fn tunable_changed(&mut self, _vars: &Self::Vars, _name: &str) -> Result<(), String> {
        Ok(())
    }
}
