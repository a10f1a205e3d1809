//! **RotorTdb**: an FMI 2.0 Co-Simulation unit of a horizontal rigid rotor dropping onto its
//! touchdown bearing, the plant of [`rotor_dynamics`] behind the variables of
//! `modelDescription.xml`.
//!
//! Every parameter of the XML is a field of [`PlantParams`] with the same name; the mapping is
//! by name (through serde), and a test checks that the two lists and the start values agree.
//! The plant's clock starts at the experiment's start time: `t = startTime` is the instant the
//! AMB lets go (with zero `amb_force_x`, `amb_force_y`) or the start of the run.
#![deny(unsafe_code)]

use fmu_export::{Causality, Environment, EventLog, FmuModel, ModelInfo, StepOutcome};
use rotor_dynamics::{Outputs, Plant, PlantError, PlantParams};
use serde::{Deserialize, Serialize};

/// The code generated from `modelDescription.xml`.
#[allow(dead_code, clippy::all)]
pub mod model_description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use model_description::{MODEL_INFO, Variables};

/// The plant parameters held in the FMU variables.
pub fn params_from(vars: &Variables) -> Result<PlantParams, String> {
    let all = serde_json::to_value(vars).map_err(|e| format!("internal error: {e}"))?;
    let serde_json::Value::Object(all) = all else {
        return Err("internal error: variables are not a struct".into());
    };
    let params: serde_json::Map<String, serde_json::Value> = all
        .into_iter()
        .filter(|(name, _)| {
            MODEL_INFO
                .by_name(name)
                .is_some_and(|v| v.causality == Causality::Parameter)
        })
        .collect();
    serde_json::from_value(serde_json::Value::Object(params))
        .map_err(|e| format!("the parameters do not fit the plant model: {e}"))
}

fn write_outputs(vars: &mut Variables, o: &Outputs) {
    vars.x = o.x;
    vars.y = o.y;
    vars.x_true = o.x_true;
    vars.y_true = o.y_true;
    vars.vx = o.vx;
    vars.vy = o.vy;
    vars.speed = o.speed;
    vars.rotor_angle = o.rotor_angle;
    vars.inner_race_speed = o.inner_race_speed;
    vars.contact_force = o.contact_force;
    vars.friction_force = o.friction_force;
    vars.slip_velocity = o.slip_velocity;
    vars.contact_angle = o.contact_angle;
    vars.tdb_temperature = o.tdb_temperature;
    vars.rotor_temperature = o.rotor_temperature;
    vars.effective_clearance = o.effective_clearance;
    vars.in_contact = o.in_contact;
    vars.orbit_truth = o.orbit_truth.code();
    vars.tdb_x = o.tdb_x;
    vars.tdb_y = o.tdb_y;
    vars.penetration = o.penetration;
    vars.friction_power = o.friction_power;
    vars.contact_duty = o.contact_duty;
    vars.contact_angle_span = o.contact_angle_span;
    vars.contact_angle_travel = o.contact_angle_travel;
}

/// The RotorTdb model: the plant and the experiment's start time.
#[derive(Clone, Serialize, Deserialize)]
pub struct RotorTdb {
    plant: Plant,
    start_time: f64,
}

impl FmuModel for RotorTdb {
    type Vars = Variables;

    fn info() -> &'static ModelInfo {
        &MODEL_INFO
    }

    fn initialize(vars: &mut Variables, env: &Environment) -> Result<Self, String> {
        let params = params_from(vars)?;
        let mut plant = Plant::new(params).map_err(|e| e.to_string())?;
        plant.set_amb_force(vars.amb_force_x, vars.amb_force_y);
        write_outputs(vars, &plant.outputs());
        Ok(RotorTdb {
            plant,
            start_time: env.start_time,
        })
    }

    /// A deserialized plant (its derived constants rebuilt from its saved parameters) must
    /// pass the plant's own restore check — valid parameters, a state that fits them — and
    /// carry the same parameters as the parameter variables: altered bytes could otherwise
    /// ask for, say, a min_step of 1e-300, or pair a state with other parameters.
    fn check_restored(&self, vars: &Variables) -> Result<(), String> {
        self.plant.check_restored().map_err(|e| e.to_string())?;
        if *self.plant.params() != params_from(vars)? {
            return Err("the plant's parameters differ from the parameter variables".into());
        }
        Ok(())
    }

    fn do_step(
        &mut self,
        vars: &mut Variables,
        time: f64,
        step: f64,
        log: &mut dyn EventLog,
    ) -> Result<StepOutcome, String> {
        // Each integrator step is at most max_step long: a communication step needing more
        // than max_steps of them would fail anyway, after minutes of work. Say so at once.
        // (The span is measured from the plant's own clock, which a restored state sets.)
        let span = time + step - self.start_time - self.plant.time();
        let needed = span / vars.max_step;
        if needed.is_nan() || needed > f64::from(vars.max_steps) {
            return Ok(StepOutcome::Terminate(format!(
                "communicationStepSize = {step:e} s needs at least {needed:e} integrator steps of \
                 max_step = {:e} s, more than max_steps = {}",
                vars.max_step, vars.max_steps
            )));
        }
        // The outputs before the step are only needed to log what changed.
        let before = log.enabled().then(|| self.plant.outputs());
        self.plant.set_amb_force(vars.amb_force_x, vars.amb_force_y);
        match self.plant.advance_to(time + step - self.start_time) {
            Ok(()) => {}
            Err(e @ (PlantError::StepSizeUnderflow { .. } | PlantError::TooManySteps { .. })) => {
                return Ok(StepOutcome::Terminate(e.to_string()));
            }
            Err(e) => return Err(e.to_string()),
        }
        let after = self.plant.outputs();
        write_outputs(vars, &after);
        if let Some(before) = before {
            let t = time + step;
            if after.in_contact != before.in_contact {
                log.event(format_args!(
                    "t = {t:.6} s: {} (contact force {:.1} N)",
                    if after.in_contact {
                        "contact"
                    } else {
                        "separation"
                    },
                    after.contact_force
                ));
            }
            if after.orbit_truth != before.orbit_truth {
                log.event(format_args!(
                    "t = {t:.6} s: orbit truth {} -> {} ({})",
                    before.orbit_truth.code(),
                    after.orbit_truth.code(),
                    after.orbit_truth
                ));
            }
        }
        Ok(StepOutcome::Completed)
    }
}

fmu_export::export_fmu!(RotorTdb);

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_export::{VarType, VariableStore};

    /// The XML's parameters are exactly the plant's, with the plant's defaults as start values.
    #[test]
    fn xml_parameters_match_the_plant() {
        let defaults = serde_json::to_value(PlantParams::default()).unwrap();
        let defaults = defaults.as_object().unwrap();
        let params: Vec<_> = MODEL_INFO
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
            .collect();
        for v in &params {
            assert!(
                defaults.contains_key(v.name),
                "XML parameter `{}` is not a plant parameter",
                v.name
            );
        }
        for name in defaults.keys() {
            assert!(
                params.iter().any(|v| v.name == name),
                "plant parameter `{name}` is missing from modelDescription.xml"
            );
        }
        assert_eq!(
            params_from(&Variables::default()).unwrap(),
            PlantParams::default()
        );
        // Start values in the XML equal the plant's defaults, variable by variable.
        let vars = Variables::default();
        for v in &params {
            let d = &defaults[v.name];
            match v.var_type {
                VarType::Real => assert_eq!(
                    vars.get_real(v.value_reference).unwrap(),
                    d.as_f64().unwrap(),
                    "{}",
                    v.name
                ),
                VarType::Integer => assert_eq!(
                    i64::from(vars.get_integer(v.value_reference).unwrap()),
                    d.as_i64().unwrap(),
                    "{}",
                    v.name
                ),
                VarType::Boolean => assert_eq!(
                    vars.get_boolean(v.value_reference).unwrap(),
                    d.as_bool().unwrap(),
                    "{}",
                    v.name
                ),
                VarType::String => panic!("no String parameters"),
            }
        }
    }
}
