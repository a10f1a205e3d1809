//! Serving a communication step: the run of integrator steps to a communication time, with
//! the pending step whose continuous extension serves the points inside it, taking it back
//! when the inputs change, the known-time seizure, the step limits of the contact, the work
//! bound, and the bookkeeping of every accepted step (truth window, validity monitor).

use super::*;

impl Plant {
    /// The contact at the communication time, evaluated.
    pub(super) fn contact_now(&self) -> ContactState {
        self.settings.model.contact(self.y_now(), &self.state.disc)
    }

    /// Whether the race seizes now: it is free and `race_seize_time` (> 0) has come.
    pub(super) fn seizure_due(&self) -> bool {
        let seize_time = self.settings.params.race_seize_time;
        !self.state.disc.race_locked && seize_time > 0.0 && self.time() >= seize_time
    }

    pub(super) fn lock_race(&mut self) {
        self.state.disc.race_locked = true;
        self.state.stepper.set_component(IWI, 0.0);
    }

    /// Where the next step must stop: `t_end`, or the seizure if it comes first.
    pub(super) fn stop_time(&self, t_end: f64) -> f64 {
        let seize_time = self.settings.params.race_seize_time;
        if !self.state.disc.race_locked && seize_time > self.time() && seize_time < t_end {
            seize_time
        } else {
            t_end
        }
    }

    /// The longest next step from contact `start`: `max_step`, and short enough that the
    /// tracked contact angle moves at most `MAX_ANGLE_STEP`.
    pub(super) fn step_cap(&self, start: &ContactState) -> f64 {
        let max_step = self.settings.params.max_step;
        if self.state.angle.valid && start.angle_rate != 0.0 {
            max_step.min(MAX_ANGLE_STEP / start.angle_rate.abs())
        } else {
            max_step
        }
    }

    /// Integrates to `t_end` \[s\] and draws the sensor noise for the new time. Allocates
    /// nothing. `t_end` equal to the current time (or below it by rounding, 1e-12 relative)
    /// is a no-op. On error the state stays at the last accepted step, which may lie before
    /// `t_end`.
    ///
    /// With `dense_output`, the integration goes on at its own step past `t_end` while the
    /// AMB forces stay what they were for the last step, and the state at `t_end` is read from
    /// the continuous extension of the step that covers it; when the forces have changed the
    /// step taken past the current time is taken back, the current time reached by a step
    /// that ends on it, and the new forces act from there, `t_end` then ending a step. See
    /// `docs/model.md`, section "Communication points".
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), PlantError> {
        if !t_end.is_finite() {
            return Err(PlantError::NonFiniteTime { t_end });
        }
        let t0 = self.time();
        if t_end < t0 {
            // Accept a master's rounding of the same communication point.
            if t0 - t_end <= TIME_ROUNDING * t0.abs().max(1.0) {
                return Ok(());
            }
            return Err(PlantError::TimeBackwards { t: t0, t_end });
        }
        for (name, value) in [
            ("amb_force_x", self.state.inputs[0]),
            ("amb_force_y", self.state.inputs[1]),
        ] {
            if !value.is_finite() {
                return Err(PlantError::NonFiniteInput { t: t0, name, value });
            }
        }
        if t_end > t0 {
            self.state.validity.begin_interval();
            self.integrate(t_end)?;
            // One new noise sample per new communication time (none for a repeated time).
            let (nx, ny) = self.state.rng.normal_pair();
            let std = self.settings.params.sensor_noise_std;
            self.state.noise_x = std * nx;
            self.state.noise_y = std * ny;
        }
        Ok(())
    }

    /// Brings the communication time to `t_end`: takes the pending step back if the inputs
    /// changed, reads what the pending step covers, then steps on. The steps of both, tried
    /// and taken back included, count against `max_steps_per_communication_step`.
    pub(super) fn integrate(&mut self, t_end: f64) -> Result<(), PlantError> {
        let mut steps = 0;
        let [fx, fy] = self.state.inputs;
        let changed = fx != self.state.disc.amb_fx || fy != self.state.disc.amb_fy;
        if changed {
            if self.state.pending.is_some() {
                self.go_back(&mut steps)?;
            }
            self.state.disc.amb_fx = fx;
            self.state.disc.amb_fy = fy;
            self.state.stepper.rhs_changed();
        }
        if let Some(p) = &mut self.state.pending {
            let t_front = self.state.stepper.time();
            if t_end < t_front {
                let y = p.step.at(t_end);
                let end = self.settings.model.contact(&y, &self.state.disc);
                let (t, start) = (p.t, self.state.contact.in_contact);
                p.t = t_end;
                p.y = y;
                self.record(t, t_end - t, start, &end, &y);
                self.state.contact = end;
                return Ok(());
            }
            // The rest of the pending step.
            let (t, end) = (p.t, p.end);
            self.state.pending = None;
            let y = *self.state.stepper.state();
            self.record(t, t_front - t, self.state.contact.in_contact, &end, &y);
            self.state.contact = end;
        }
        let dense = self.settings.params.dense_output && !changed;
        self.step_to(t_end, if dense { Run::Past } else { Run::Land }, &mut steps)
    }

    /// Takes back the pending step: the integration goes back to the step's start and steps
    /// to the communication time, ending a step there, under the inputs it had. What the
    /// window recorded for the time up to there stays.
    pub(super) fn go_back(&mut self, steps: &mut u32) -> Result<(), PlantError> {
        let Some(p) = self.state.pending.take() else {
            return Ok(());
        };
        self.state
            .stepper
            .restart(p.step.t0, *p.step.start(), p.control);
        self.state.contact = self.contact_now();
        self.step_to(p.t, Run::Replay, steps)
    }

    /// Steps the integration to `t_end` (see [`Run`]): locks the race when its seizure comes
    /// (stopping a step there), keeps the impact velocity of the damping law, limits the steps
    /// (contact angle, change of contact state) and records the steps in the truth window.
    /// Counts each step tried in `steps` and stops short of `t_end`, before trying another,
    /// once that has reached `max_steps_per_communication_step`.
    pub(super) fn step_to(
        &mut self,
        t_end: f64,
        run: Run,
        steps: &mut u32,
    ) -> Result<(), PlantError> {
        let max_steps = self.settings.params.max_steps_per_communication_step;
        let mut start = self.state.contact;
        self.state.stepper.start_run();
        while self.state.stepper.time() < t_end {
            if *steps >= max_steps {
                let stepper = &self.state.stepper;
                return Err(PlantError::TooManySteps {
                    t: self.time(),
                    t_end,
                    max_steps,
                    h: stepper.proposed_step(),
                    limiting: stepper.limiting_component(),
                });
            }
            if self.seizure_due() {
                self.lock_race();
                start = self.contact_now();
                self.state.contact = start;
            }
            if !start.in_contact {
                self.state.disc.impact_velocity = start
                    .normal_velocity
                    .max(self.settings.params.min_impact_velocity);
            }
            let horizon = if run == Run::Past {
                f64::INFINITY
            } else {
                t_end
            };
            let (t_stop, h_max) = (self.stop_time(horizon), self.step_cap(&start));
            let settings = &self.settings;
            let step = self
                .state
                .stepper
                .step(
                    &settings.model,
                    &self.state.disc,
                    &settings.tolerances,
                    t_stop,
                    h_max,
                    |h, end| settings.switch_limit(&start, end, h),
                )
                .map_err(|e| self.step_error(e))?;
            *steps += 1;
            if let Step::Accepted(accepted) = step {
                // An accepted step can still end on a state that is not finite (an overflow
                // the scaled error norm does not see): the run ends there.
                if let Some((i, value)) = first_non_finite(self.state.stepper.state()) {
                    self.state.contact = accepted.end;
                    return Err(PlantError::NonFiniteState {
                        t: self.time(),
                        name: STATE_NAMES[i],
                        value,
                    });
                }
                if self.state.stepper.time() > t_end {
                    // Past the communication time: read it from the step.
                    self.keep_pending(t_end, &start, &accepted);
                    return Ok(());
                }
                if run != Run::Replay {
                    let y = *self.state.stepper.state();
                    self.record(accepted.t0, accepted.h, start.in_contact, &accepted.end, &y);
                }
                start = accepted.end;
                self.state.contact = start;
            }
        }
        // Apply a seizure that falls exactly on t_end.
        if self.seizure_due() {
            self.lock_race();
            self.state.contact = self.contact_now();
        }
        Ok(())
    }

    /// Keeps the step just accepted from contact `start`, which ends past `t`, as the pending
    /// step, with the communication time `t` inside it, and records the part up to `t`.
    pub(super) fn keep_pending(&mut self, t: f64, start: &ContactState, accepted: &AcceptedStep) {
        let step = self.state.stepper.dense(accepted);
        let y = step.at(t);
        let end = self.settings.model.contact(&y, &self.state.disc);
        self.record(accepted.t0, t - accepted.t0, start.in_contact, &end, &y);
        self.state.contact = end;
        self.state.pending = Some(Pending {
            step,
            t,
            y,
            control: accepted.control,
            end: accepted.end,
        });
    }

    /// Follows the contact angle to contact `end` and adds the time from `t0` for `dt` to the
    /// truth window, in contact for the part the trapezoid of the contact at its two ends
    /// gives; samples the validity at the end, state `y`.
    pub(super) fn record(
        &mut self,
        t0: f64,
        dt: f64,
        start_in_contact: bool,
        end: &ContactState,
        y: &State,
    ) {
        self.sample_validity(t0 + dt, y, end);
        let in_contact = f64::from(u8::from(start_in_contact) + u8::from(end.in_contact));
        let contact_dt = dt * 0.5 * in_contact;
        self.state.angle.follow(end);
        let angle = end.in_contact.then_some(self.state.angle.unwrapped);
        self.state
            .truth
            .record(&self.settings.truth, t0 + 0.5 * dt, dt, contact_dt, angle);
    }

    /// Samples the ranges of the laws at time `t`, state `y` with contact `cs`.
    pub(super) fn sample_validity(&mut self, t: f64, y: &State, cs: &ContactState) {
        let sample = Sample {
            t,
            deflection: cs.penetration,
            travel: y[IXH].hypot(y[IYH]),
            temperature: y[ITI].max(y[ITR]),
        };
        self.state.validity.sample(&self.settings.limits, &sample);
    }

    /// The plant's error for a failed step at the current time.
    pub(super) fn step_error(&self, e: StepError) -> PlantError {
        let t = self.time();
        match e {
            StepError::StepSizeUnderflow { h } => PlantError::StepSizeUnderflow {
                t,
                h,
                min_step: self.settings.params.min_step,
            },
            StepError::NonFiniteState { index, value } => PlantError::NonFiniteState {
                t,
                name: STATE_NAMES[index],
                value,
            },
            StepError::SingularMassMatrix(m) => PlantError::SingularMassMatrix {
                t,
                rotor_angle: m.rotor_angle,
                rotor_mass: self.settings.model.m,
                unbalance: self.settings.model.e,
                rotor_polar_inertia: self.settings.model.jc,
            },
        }
    }
}

#[cfg(test)]
mod stiffness_diagnostic {
    //! `cargo test --release -p rotor-dynamics --lib stiffness_diagnostic -- --ignored --nocapture`
    //! prints the largest Jacobian eigenvalues (the explicit-step limit) in whip and pendulum.
    use super::*;
    use nalgebra::SMatrix;

    #[test]
    #[ignore]
    fn print_jacobian_eigenvalues() {
        for (name, json, t) in [
            (
                "whip",
                r#"{"race_seized":true,"friction_coefficient":0.4}"#,
                0.5,
            ),
            ("pend", r#"{}"#, 0.5),
        ] {
            let params: PlantParams = serde_json::from_str(json).unwrap();
            let mut p = Plant::new(params).unwrap();
            p.advance_to(t).unwrap();
            let m = &p.settings.model;
            let d = p.state.disc;
            let y = *p.state.stepper.state();
            let f0 = m.rhs(&y, &d).unwrap();
            let mut jac = SMatrix::<f64, 13, 13>::zeros();
            for j in 0..13 {
                let mut yp = y;
                let h = 1e-7 * y[j].abs().max(1e-6);
                yp[j] += h;
                let f1 = m.rhs(&yp, &d).unwrap();
                for i in 0..13 {
                    jac[(i, j)] = (f1[i] - f0[i]) / h;
                }
            }
            let ev = jac.complex_eigenvalues();
            let mut v: Vec<_> = ev.iter().map(|z| (z.norm(), z.re, z.im)).collect();
            v.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
            println!(
                "{name}: h {:e} stats {:?} eig {:?}",
                p.state.stepper.proposed_step(),
                p.step_stats(),
                &v[..5]
            );
        }
    }
}

#[cfg(test)]
mod step_failure_tests {
    use super::*;

    #[test]
    fn a_singular_mass_matrix_fails_the_step_and_says_what_was_singular() {
        // No valid parameters give one: zero the polar inertia of a built plant (with
        // m = 1 kg at θ = 0 the determinant evaluates to exactly zero).
        let mut plant = Plant::new(PlantParams {
            rotor_mass: 1.0,
            unbalance: 1e-4,
            ..Default::default()
        })
        .unwrap();
        plant.settings.model.jc = 0.0;
        let e = plant.advance_to(1e-3).unwrap_err();
        assert_eq!(
            e,
            PlantError::SingularMassMatrix {
                t: 0.0,
                rotor_angle: 0.0,
                rotor_mass: 1.0,
                unbalance: 1e-4,
                rotor_polar_inertia: 0.0,
            }
        );
        let m = e.to_string();
        assert!(
            m.contains("mass matrix") && m.contains("rotor_polar_inertia = 0 kg·m²"),
            "{m}"
        );
        assert_eq!(plant.time(), 0.0);
    }
}

#[cfg(test)]
mod work_bound_tests {
    use super::*;

    /// The full-rub corner of the light race, friction 0.8 and 100 µm unbalance, with every step
    /// explicit: the slip's relaxation holds the steps at the stability limit, a thousand and
    /// more per millisecond.
    fn full_rub() -> PlantParams {
        PlantParams {
            friction_coefficient: 0.8,
            unbalance: 1e-4,
            implicit_slip: false,
            ..Default::default()
        }
    }

    fn total(p: &Plant) -> u64 {
        let s = p.step_stats();
        s.accepted + s.rejected
    }

    #[test]
    fn a_communication_step_stops_at_the_bound_and_says_what_limits_the_step() {
        let bound = 300;
        let mut plant = Plant::new(PlantParams {
            max_steps_per_communication_step: bound,
            ..full_rub()
        })
        .unwrap();
        let mut t = 0.0;
        let e = loop {
            let before = total(&plant);
            match plant.advance_to(t + 1e-3) {
                Ok(()) => {
                    assert!(total(&plant) - before <= u64::from(bound));
                    t += 1e-3;
                }
                Err(e) => {
                    assert_eq!(
                        total(&plant) - before,
                        u64::from(bound),
                        "stopped at the bound"
                    );
                    break e;
                }
            }
            assert!(t < 0.3, "the full rub reaches the bound");
        };
        let PlantError::TooManySteps {
            t: stopped,
            t_end,
            max_steps,
            h,
            limiting,
        } = e
        else {
            panic!("{e}");
        };
        assert_eq!((t_end, max_steps), (t + 1e-3, bound));
        assert!(stopped > t && stopped < t_end && stopped == plant.time());
        assert_eq!(h, plant.state.stepper.proposed_step());
        // In full rub the light race's friction relaxation sets the step.
        assert_eq!(STATE_NAMES[limiting], "inner_race_speed");
        let m = e.to_string();
        for part in [
            "race speed",
            "race_inertia",
            &format!("{h:e} s"),
            "= 300 integrator",
        ] {
            assert!(m.contains(part), "`{part}` in {m}");
        }
    }

    #[test]
    fn steps_taken_back_with_a_pending_step_count_against_the_bound() {
        // A changed AMB force takes the pending step back: the steps back to the communication
        // time and on count together. A budget that covers the step on alone, but not with the
        // replay, stops it.
        let run = |bound: u32, change: bool| {
            let mut plant = Plant::new(PlantParams::default()).unwrap();
            // The rotor held near the centre by a force balancing its weight: free flight,
            // steps much longer than the communication step (the first one ends a step, as
            // the force changed there; the second leaves one pending).
            plant.set_amb_force(0.0, 98.1);
            plant.advance_to(1e-4).unwrap();
            plant.advance_to(2e-4).unwrap();
            assert!(plant.state.pending.is_some());
            if change {
                plant.set_amb_force(0.0, 98.0);
            }
            // The bound for this communication step only.
            plant.settings.params.max_steps_per_communication_step = bound;
            let before = total(&plant);
            plant.advance_to(4e-4).map(|()| total(&plant) - before)
        };
        let alone = run(1000, false).unwrap();
        let with_replay = run(1000, true).unwrap();
        assert!(with_replay > alone, "{with_replay} > {alone}");
        let bound = u32::try_from(with_replay - 1).unwrap();
        assert!(matches!(
            run(bound, true),
            Err(PlantError::TooManySteps { max_steps, .. }) if max_steps == bound
        ));
        run(u32::try_from(with_replay).unwrap(), true).unwrap();
    }

    #[test]
    fn every_state_component_has_a_part_with_parameters() {
        for (i, name) in STATE_NAMES.iter().enumerate() {
            let (part, look_at) = state_part(i);
            assert!(!part.is_empty() && !look_at.is_empty(), "{name}");
        }
        assert!(state_part(IWI).0.starts_with("race speed"));
        assert!(state_part(IVYH).0.starts_with("support"));
        assert!(state_part(ITR).0.starts_with("thermal"));
        assert!(state_part(IW).0.starts_with("rotor spin"));
        assert!(state_part(IX).0.starts_with("rotor orbit"));
    }
}
