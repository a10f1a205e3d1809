//! **RotorTdb**: an FMI 2.0 Co-Simulation unit of a horizontal rigid rotor dropping onto its
//! touchdown bearing, the plant of [`rotor_dynamics`] behind the variables of
//! `modelDescription.xml`.
//!
//! Every parameter of the XML is the field of [`PlantParams`] with the same name:
//! [`plant_params`] copies the generated [`Parameters`] into it (the compiler checks that every
//! field of the plant is given), and the tests check that each parameter reaches the field of
//! its name and that the XML's start values are the plant's defaults. Ranges are the XML's,
//! enforced by the export layer; the plant checks the relations between parameters.
//!
//! The plant's clock starts at the experiment's start time: `t = startTime` is the instant the
//! AMB lets go (with zero `amb_force_x`, `amb_force_y`) or the start of the run.
#![deny(unsafe_code)]

use fmu_export::{Environment, EventLog, FmuModel, ModelInfo, StepOutcome};
use rotor_dynamics::{Outputs, Plant, PlantError, PlantParams};
use serde::{Deserialize, Serialize};

/// The code generated from `modelDescription.xml`.
#[allow(dead_code, clippy::all)]
pub mod model_description {
    include!(concat!(env!("OUT_DIR"), "/model_description.rs"));
}
use model_description::{MODEL_INFO, Parameters, Variables};

/// The plant parameters from the parameter variables, field by field.
pub fn plant_params(p: &Parameters) -> PlantParams {
    PlantParams {
        rotor_mass: p.rotor_mass,
        rotor_polar_inertia: p.rotor_polar_inertia,
        journal_radius: p.journal_radius,
        clearance: p.clearance,
        unbalance: p.unbalance,
        gravity: p.gravity,
        initial_speed: p.initial_speed,
        constant_speed: p.constant_speed,
        rotor_drag_coefficient: p.rotor_drag_coefficient,
        initial_rotor_angle: p.initial_rotor_angle,
        initial_x: p.initial_x,
        initial_y: p.initial_y,
        initial_vx: p.initial_vx,
        initial_vy: p.initial_vy,
        contact_stiffness: p.contact_stiffness,
        contact_exponent: p.contact_exponent,
        restitution: p.restitution,
        min_impact_velocity: p.min_impact_velocity,
        friction_coefficient: p.friction_coefficient,
        stribeck_ratio: p.stribeck_ratio,
        stribeck_velocity: p.stribeck_velocity,
        friction_regularization_velocity: p.friction_regularization_velocity,
        friction_temperature_coefficient: p.friction_temperature_coefficient,
        race_inertia: p.race_inertia,
        race_viscous_drag: p.race_viscous_drag,
        race_load_drag_coefficient: p.race_load_drag_coefficient,
        race_pitch_diameter: p.race_pitch_diameter,
        initial_race_speed: p.initial_race_speed,
        race_seized: p.race_seized,
        race_seize_time: p.race_seize_time,
        rigid_support: p.rigid_support,
        tdb_mass: p.tdb_mass,
        support_stiffness: p.support_stiffness,
        support_damping: p.support_damping,
        ambient_temperature: p.ambient_temperature,
        initial_race_temperature: p.initial_race_temperature,
        initial_rotor_temperature: p.initial_rotor_temperature,
        race_heat_capacity: p.race_heat_capacity,
        rotor_heat_capacity: p.rotor_heat_capacity,
        heat_partition: p.heat_partition,
        race_housing_conductance: p.race_housing_conductance,
        race_convection_conductance: p.race_convection_conductance,
        rotor_convection_conductance: p.rotor_convection_conductance,
        thermal_growth: p.thermal_growth,
        race_expansion_coefficient: p.race_expansion_coefficient,
        rotor_expansion_coefficient: p.rotor_expansion_coefficient,
        race_wall_thickness: p.race_wall_thickness,
        rel_tol: p.rel_tol,
        abs_tol: p.abs_tol,
        max_step: p.max_step,
        min_step: p.min_step,
        // The XML keeps the bound ≥ 1; a negative count would be no steps at all.
        max_steps_per_communication_step: u32::try_from(p.max_steps_per_communication_step)
            .unwrap_or(0),
        dense_output: p.dense_output,
        implicit_slip: p.implicit_slip,
        truth_window: p.truth_window,
        truth_duty_threshold: p.truth_duty_threshold,
        truth_whirl_turns: p.truth_whirl_turns,
        sensor_noise_std: p.sensor_noise_std,
        noise_seed: p.noise_seed,
        clearance_wear: p.clearance_wear,
        sensor_offset_x: p.sensor_offset_x,
        sensor_offset_y: p.sensor_offset_y,
        sensor_gain_x: p.sensor_gain_x,
        sensor_gain_y: p.sensor_gain_y,
        sensor_runout: p.sensor_runout,
        sensor_runout_phase: p.sensor_runout_phase,
        support_travel: p.support_travel,
        support_stop_stiffness: p.support_stop_stiffness,
        support_stop_damping: p.support_stop_damping,
        contact_load_limit: p.contact_load_limit,
        temperature_limit: p.temperature_limit,
    }
}

/// Integrator steps (accepted plus rejected) the plant has tried since its start.
fn total_steps(plant: &Plant) -> u64 {
    let s = plant.step_stats();
    s.accepted + s.rejected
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
    vars.model_validity = i32::from(o.model_validity);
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
        let mut plant = Plant::new(plant_params(&vars.parameters())).map_err(|e| e.to_string())?;
        plant.set_amb_force(vars.amb_force_x, vars.amb_force_y);
        write_outputs(vars, &plant.outputs());
        Ok(RotorTdb {
            plant,
            start_time: env.start_time,
        })
    }

    /// A deserialized plant (its derived constants rebuilt from its saved parameters) must
    /// pass the plant's own restore check — valid parameters, a state that fits them — and
    /// carry the same parameters as the parameter variables (which the export layer has found
    /// inside their ranges): altered bytes could otherwise ask for, say, a min_step of 1e-300,
    /// or pair a state with other parameters.
    fn check_restored(&self, vars: &Variables) -> Result<(), String> {
        self.plant.check_restored().map_err(|e| e.to_string())?;
        if *self.plant.params() != plant_params(&vars.parameters()) {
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
        // than max_steps_per_communication_step of them would stop at that bound anyway, after
        // all that work. It is the same bound, refused the same way (fmi2Error), at once.
        // (The span is measured from the plant's own clock, which a restored state sets.)
        let span = time + step - self.start_time - self.plant.time();
        let needed = span / vars.max_step;
        let bound = vars.max_steps_per_communication_step;
        if needed.is_nan() || needed > f64::from(bound) {
            return Err(format!(
                "communicationStepSize = {step:e} s needs at least {needed:e} integrator steps of \
                 max_step = {:e} s, more than max_steps_per_communication_step = {bound}: \
                 expected a communication step of at most {:e} s, or a larger max_step or bound",
                vars.max_step,
                f64::from(bound) * vars.max_step
            ));
        }
        // The outputs before the step are only needed to log what changed; the excursions
        // counted before it, to warn once of each new one.
        let before = log.enabled().then(|| self.plant.outputs());
        let excursions = self.plant.validity_counts();
        self.plant.set_amb_force(vars.amb_force_x, vars.amb_force_y);
        let steps_before = total_steps(&self.plant);
        match self.plant.advance_to(time + step - self.start_time) {
            Ok(()) => {}
            // The integration cannot go on at these tolerances: the run ends here
            // (fmi2Discard, fmi2Terminated).
            Err(e @ PlantError::StepSizeUnderflow { .. }) => {
                return Ok(StepOutcome::Terminate(e.to_string()));
            }
            // The work bound and everything else: fmi2Error with the plant's message.
            Err(e) => return Err(e.to_string()),
        }
        let after = self.plant.outputs();
        write_outputs(vars, &after);
        for warning in self.plant.validity_warnings(excursions) {
            log.warning(format_args!("{warning}"));
        }
        // At most the bound, which the XML keeps below 2^31.
        vars.steps_in_communication_step =
            i32::try_from(total_steps(&self.plant) - steps_before).unwrap_or(i32::MAX);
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

    /// The XML's start values are the plant's defaults, every field of them.
    #[test]
    fn xml_start_values_are_the_plant_defaults() {
        assert_eq!(
            plant_params(&Variables::default().parameters()),
            PlantParams::default()
        );
    }
}
