//! The export layer's own test model, shared by its C-API, misuse-matrix and proptest tests:
//! y = ∫ gain·u dt, with parameters to fail (`fail_at`), panic (`panic_at`) or ask to
//! terminate (`limit`), and an event when y changes sign. Its variables are generated from
//! `modelDescription.xml` by the same code generator and build step the FMUs use. It is a
//! crate of its own, a dev-dependency of `fmu-export`, so that building the export layer does
//! not build a test model.

use fmu_export::{Environment, EventLog, FmuModel, ModelInfo, StepOutcome};
use serde::{Deserialize, Serialize};

/// The code generated from `modelDescription.xml`.
#[allow(dead_code, clippy::all)]
pub mod model_description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
pub use model_description::{GUID, MODEL_INFO, Variables, vr};

#[derive(Clone, Serialize, Deserialize)]
pub struct Integrator {
    y: f64,
    steps: i32,
}

impl FmuModel for Integrator {
    type Vars = Variables;
    fn info() -> &'static ModelInfo {
        &MODEL_INFO
    }
    fn initialize(vars: &mut Variables, _env: &Environment) -> Result<Self, String> {
        if vars.limit <= 0.0 {
            return Err(format!("limit = {}, expected > 0 m", vars.limit));
        }
        vars.y = 0.0;
        vars.steps = 0;
        vars.positive = false;
        Ok(Integrator { y: 0.0, steps: 0 })
    }
    fn do_step(
        &mut self,
        vars: &mut Variables,
        time: f64,
        step: f64,
        log: &mut dyn EventLog,
    ) -> Result<StepOutcome, String> {
        if vars.panic_at >= 0.0 && time >= vars.panic_at {
            panic!("test panic at t = {time}");
        }
        if vars.fail_at >= 0.0 && time >= vars.fail_at {
            return Err(format!("test failure at t = {time}"));
        }
        let was_positive = self.y > 0.0;
        self.y += vars.gain * vars.u * step;
        self.steps += 1;
        if log.enabled() && was_positive != (self.y > 0.0) {
            log.event(format_args!("y changed sign at t = {}", time + step));
        }
        vars.y = self.y;
        vars.steps = self.steps;
        vars.positive = self.y > 0.0;
        if self.y.abs() > vars.limit {
            return Ok(StepOutcome::Terminate(format!(
                "|y| = {} exceeds the limit",
                self.y
            )));
        }
        Ok(StepOutcome::Completed)
    }
}

fmu_export::export_fmu!(Integrator);
