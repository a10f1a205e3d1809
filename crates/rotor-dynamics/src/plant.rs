//! The plant: settings (parameters and derived constants) and state, stepped exactly to the
//! communication points by the adaptive Dormand–Prince integrator.
//!
//! # Contact onset and loss
//!
//! The Hunt–Crossley force is continuous at `δ = 0` (both the spring and the damping
//! term carry `δ^n`), so no event location is needed for correctness; what is needed is
//! resolution of the short impact. We **limit the step across a change of contact state**:
//! a trial step whose end is in a different contact state than its start is rejected and
//! retried with at most `h_switch` = 1/50 of the shortest contact period (the rotor on
//! contact + support in series, and the TDB mass between contact and support), after which
//! the error control resolves the impact. The impact velocity `δ̇₀` of the damping law is
//! the normal approach velocity at the start of the step that begins out of contact.
//!
//! Known-time events (the race seizing at `race_seize_time`) are hit exactly: the step is
//! clipped to end there, the race is locked (ω_i = 0) and the FSAL stage is recomputed.
//! The step is also limited so the contact angle moves less than 1.5 rad per step, which
//! keeps the unwrapping of the angle for the orbit truth unambiguous.

use core::fmt;

use orbit_class::OrbitClass;
use serde::{Deserialize, Serialize};

use crate::integrator::{Trial, abs_tolerances, dopri_step, error_norm};
use crate::model::{ContactState, Discrete, ITH, ITI, ITR, IVX, IVY, IW, IWI, IX, IXH, IY, IYH};
use crate::model::{Model, State};
use crate::params::{ParamError, PlantParams};
use crate::rng::NoiseRng;
use crate::truth::{TruthWindow, WindowStats};

/// Everything the plant reports at the current time. A pure read of the state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Sensor x \[m\]: `sensor_offset_x + sensor_gain_x · (x_true + runout_x) + noise_x`,
    /// with the runout `sensor_runout · cos(θ_r + sensor_runout_phase)` and the optional
    /// Gaussian sensor noise; at the default sensor parameters exactly `x_true + noise_x`.
    pub x: f64,
    /// Sensor y (vertical, up) \[m\], as `x` with the y offset and gain and the runout
    /// `sensor_runout · sin(θ_r + sensor_runout_phase)`.
    pub y: f64,
    /// True x \[m\]: rotor (journal) centre in the machine frame, origin at the nominal TDB
    /// centre; no noise, offset, gain or runout.
    pub x_true: f64,
    /// True y \[m\], as `x_true`.
    pub y_true: f64,
    /// Rotor centre velocity x \[m/s\].
    pub vx: f64,
    /// Rotor centre velocity y \[m/s\].
    pub vy: f64,
    /// Rotor spin speed \[rad/s\].
    pub speed: f64,
    /// Rotor angle θ_r (direction of the unbalance) \[rad\].
    pub rotor_angle: f64,
    /// TDB inner race speed \[rad/s\].
    pub inner_race_speed: f64,
    /// Normal contact force \[N\], ≥ 0.
    pub contact_force: f64,
    /// Friction force \[N\], signed like the slip velocity.
    pub friction_force: f64,
    /// Slip velocity at the contact \[m/s\].
    pub slip_velocity: f64,
    /// Contact angle `atan2(y, x)` of the rotor centre relative to the race centre \[rad\].
    pub contact_angle: f64,
    /// Inner race temperature \[K\].
    pub tdb_temperature: f64,
    /// Rotor sleeve temperature \[K\].
    pub rotor_temperature: f64,
    /// Clearance after thermal growth \[m\].
    pub effective_clearance: f64,
    /// Rotor touching the race.
    pub in_contact: bool,
    /// Orbit response from the plant's own contact physics over the trailing window.
    pub orbit_truth: OrbitClass,
    /// TDB (housing) displacement x on its support \[m\].
    pub tdb_x: f64,
    /// TDB (housing) displacement y on its support \[m\].
    pub tdb_y: f64,
    /// Contact penetration δ \[m\] (negative: gap).
    pub penetration: f64,
    /// Frictional power \[W\].
    pub friction_power: f64,
    /// Contact duty over the truth window \[-\].
    pub contact_duty: f64,
    /// Span of the unwrapped contact angle over the truth window \[rad\].
    pub contact_angle_span: f64,
    /// Net contact-angle travel over the truth window \[rad\] (negative: backward whirl).
    pub contact_angle_travel: f64,
}

/// Why `advance_to` failed. The plant state is left at the last accepted step.
#[derive(Debug, Clone, PartialEq)]
pub enum PlantError {
    /// `t_end` is before the current time.
    TimeBackwards { t: f64, t_end: f64 },
    /// `t_end` is NaN or infinite.
    NonFiniteTime { t_end: f64 },
    /// An input (AMB force) is NaN or infinite.
    NonFiniteInput {
        t: f64,
        name: &'static str,
        value: f64,
    },
    /// The error control asked for a step below `min_step`.
    StepSizeUnderflow { t: f64, h: f64, min_step: f64 },
    /// The state became NaN or infinite.
    NonFiniteState {
        t: f64,
        name: &'static str,
        value: f64,
    },
    /// More than `max_steps` steps in one call.
    TooManySteps { t: f64, t_end: f64, max_steps: u32 },
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PlantError::TimeBackwards { t, t_end } => write!(
                f,
                "cannot integrate backwards: expected t_end >= current time {t} s but got t_end = {t_end} s"
            ),
            PlantError::NonFiniteTime { t_end } => {
                write!(f, "expected a finite t_end but got {t_end} s")
            }
            PlantError::NonFiniteInput { t, name, value } => write!(
                f,
                "at t = {t} s the input `{name}` = {value} N is not finite; expected a finite force in N"
            ),
            PlantError::StepSizeUnderflow { t, h, min_step } => write!(
                f,
                "step size underflow at t = {t} s: the error control needs h = {h:e} s, below min_step = {min_step:e} s (loosen rel_tol/abs_tol or lower min_step)"
            ),
            PlantError::NonFiniteState { t, name, value } => write!(
                f,
                "state `{name}` became {value} at t = {t} s (expected a finite value)"
            ),
            PlantError::TooManySteps {
                t,
                t_end,
                max_steps,
            } => write!(
                f,
                "stopped at t = {t} s before t_end = {t_end} s: more than max_steps = {max_steps} integrator steps in one call"
            ),
        }
    }
}

impl std::error::Error for PlantError {}

/// Integrator statistics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepStats {
    /// Accepted steps since the start.
    pub accepted: u64,
    /// Rejected steps since the start.
    pub rejected: u64,
}

/// Fixed settings: parameters and what is derived from them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Settings {
    params: PlantParams,
    model: Model,
    atol: State,
    /// Largest step allowed across a change of contact state \[s\].
    h_switch: f64,
}

/// The evolving state: continuous states, discrete memory, integrator memory, truth window,
/// noise generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct PlantState {
    t: f64,
    y: State,
    /// f(y) at the current state (FSAL), valid if `k1_valid`.
    k1: State,
    k1_valid: bool,
    /// Proposed next step \[s\].
    h: f64,
    /// Error norm of the last accepted step (PI controller memory).
    err_old: f64,
    disc: Discrete,
    /// Unwrapped contact angle \[rad\] and the raw angle it was last updated from.
    unwrapped_angle: f64,
    raw_angle: f64,
    angle_valid: bool,
    truth: TruthWindow,
    rng: NoiseRng,
    noise_x: f64,
    noise_y: f64,
    stats: StepStats,
}

/// The rotor–TDB plant. `Clone` is a complete snapshot (settings and state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    settings: Settings,
    state: PlantState,
}

/// Distance from the race centre below which the contact angle is not tracked, as a fraction
/// of the effective clearance.
const ANGLE_TRACK_FRACTION: f64 = 0.3;

impl Plant {
    /// Validates the parameters and sets the plant to its initial state at t = 0.
    pub fn new(params: PlantParams) -> Result<Plant, ParamError> {
        params.validate()?;
        let model = Model::new(&params);
        let atol = abs_tolerances(&model, params.abs_tol);
        let t_rotor = core::f64::consts::TAU / model.contact_frequency();
        let t_housing = if model.rigid_support {
            f64::INFINITY
        } else {
            let kc = model.series_stiffness();
            core::f64::consts::TAU * (model.mh / (model.ks + kc)).sqrt()
        };
        let h_switch = (t_rotor.min(t_housing) / 50.0).min(params.max_step);
        let mut y = State::zeros();
        y[IX] = params.initial_x;
        y[IY] = params.initial_y;
        y[ITH] = params.initial_rotor_angle;
        y[IVX] = params.initial_vx;
        y[IVY] = params.initial_vy;
        y[IW] = params.initial_speed;
        y[IWI] = if params.race_seized {
            0.0
        } else {
            params.initial_race_speed
        };
        y[ITI] = params.initial_race_temperature;
        y[ITR] = params.initial_rotor_temperature;
        let disc = Discrete {
            amb_fx: 0.0,
            amb_fy: 0.0,
            impact_velocity: params.min_impact_velocity,
            race_locked: params.race_seized || params.race_seize_time == 0.0,
        };
        let truth = TruthWindow::new(
            params.truth_window,
            params.truth_duty_threshold,
            params.truth_whirl_turns,
        );
        let mut rng = NoiseRng::new(params.noise_seed);
        let (nx, ny) = rng.normal_pair();
        let h0 = (h_switch * 0.1).min(1e-5);
        let mut plant = Plant {
            settings: Settings {
                params,
                model,
                atol,
                h_switch,
            },
            state: PlantState {
                t: 0.0,
                y,
                k1: State::zeros(),
                k1_valid: false,
                h: h0,
                err_old: 1e-4,
                disc,
                unwrapped_angle: 0.0,
                raw_angle: 0.0,
                angle_valid: false,
                truth,
                rng,
                noise_x: 0.0,
                noise_y: 0.0,
                stats: StepStats::default(),
            },
        };
        if plant.state.disc.race_locked {
            plant.state.y[IWI] = 0.0;
        }
        let std = plant.settings.params.sensor_noise_std;
        plant.state.noise_x = std * nx;
        plant.state.noise_y = std * ny;
        plant.update_angle();
        Ok(plant)
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &PlantParams {
        &self.settings.params
    }

    /// Whether the fixed settings — the parameters and everything derived from them — are
    /// valid and exactly what [`Plant::new`] derives from the parameters. A plant restored from
    /// altered bytes can fail this; stepping it could then panic or never finish.
    pub fn settings_are_consistent(&self) -> bool {
        Plant::new(self.settings.params.clone()).is_ok_and(|fresh| fresh.settings == self.settings)
    }

    /// Current time \[s\].
    pub fn time(&self) -> f64 {
        self.state.t
    }

    /// Sets the AMB force on the rotor centre \[N\]; it holds until changed.
    pub fn set_amb_force(&mut self, fx: f64, fy: f64) {
        if fx != self.state.disc.amb_fx || fy != self.state.disc.amb_fy {
            self.state.disc.amb_fx = fx;
            self.state.disc.amb_fy = fy;
            self.state.k1_valid = false;
        }
    }

    /// Integrator statistics.
    pub fn step_stats(&self) -> StepStats {
        self.state.stats
    }

    /// Statistics of the orbit-truth window.
    pub fn window_stats(&self) -> WindowStats {
        self.state.truth.stats()
    }

    /// Mechanical energy \[J\] (rotor, housing, race, elastic contact and support springs,
    /// gravity potential of the rotor).
    pub fn mechanical_energy(&self) -> f64 {
        self.settings
            .model
            .mechanical_energy(&self.state.y, &self.state.disc)
    }

    /// Whether the inner race is locked now.
    pub fn race_locked(&self) -> bool {
        self.state.disc.race_locked
    }

    fn contact_now(&self) -> ContactState {
        self.settings.model.contact(&self.state.y, &self.state.disc)
    }

    /// Re-seeds the unwrapped contact angle from the current state.
    fn update_angle(&mut self) {
        let cs = self.contact_now();
        if cs.distance > ANGLE_TRACK_FRACTION * cs.effective_clearance {
            self.state.unwrapped_angle = cs.angle();
            self.state.raw_angle = cs.angle();
            self.state.angle_valid = true;
        } else {
            self.state.angle_valid = false;
        }
    }

    fn lock_race(&mut self) {
        self.state.disc.race_locked = true;
        self.state.y[IWI] = 0.0;
        self.state.k1_valid = false;
    }

    /// Integrates exactly to `t_end` \[s\] and draws the sensor noise for the new time.
    /// Allocates nothing. `t_end` equal to the current time (or below it by rounding,
    /// 1e-12 relative) is a no-op. On error the state stays at the last accepted step, which
    /// may lie before `t_end`.
    pub fn advance_to(&mut self, t_end: f64) -> Result<(), PlantError> {
        if !t_end.is_finite() {
            return Err(PlantError::NonFiniteTime { t_end });
        }
        let t0 = self.state.t;
        if t_end < t0 {
            // Accept a master's rounding of the same communication point.
            if t0 - t_end <= 1e-12 * t0.abs().max(1.0) {
                return Ok(());
            }
            return Err(PlantError::TimeBackwards { t: t0, t_end });
        }
        for (name, value) in [
            ("amb_force_x", self.state.disc.amb_fx),
            ("amb_force_y", self.state.disc.amb_fy),
        ] {
            if !value.is_finite() {
                return Err(PlantError::NonFiniteInput { t: t0, name, value });
            }
        }
        if t_end > t0 {
            self.integrate(t_end)?;
            // One new noise sample per new communication time (none for a repeated time).
            let (nx, ny) = self.state.rng.normal_pair();
            let std = self.settings.params.sensor_noise_std;
            self.state.noise_x = std * nx;
            self.state.noise_y = std * ny;
        }
        Ok(())
    }

    fn integrate(&mut self, t_end: f64) -> Result<(), PlantError> {
        let p = &self.settings.params;
        let (rtol, max_step, min_step, max_steps) =
            (p.rel_tol, p.max_step, p.min_step, p.max_steps);
        let seize_time = p.race_seize_time;
        let v_min = p.min_impact_velocity;
        let h_switch = self.settings.h_switch;
        let mut steps: u32 = 0;
        let mut rejected_last = false;
        let mut cs0 = self.contact_now();
        while self.state.t < t_end {
            // Known-time event: the race seizes.
            if !self.state.disc.race_locked && seize_time > 0.0 && self.state.t >= seize_time {
                self.lock_race();
                cs0 = self.contact_now();
            }
            let mut t_stop = t_end;
            if !self.state.disc.race_locked && seize_time > self.state.t && seize_time < t_end {
                t_stop = seize_time;
            }
            let model = &self.settings.model;
            if !cs0.in_contact {
                self.state.disc.impact_velocity = cs0.normal_velocity.max(v_min);
            }
            if !self.state.k1_valid {
                self.state.k1 = model.rhs_with(&self.state.y, &self.state.disc, &cs0);
                self.state.k1_valid = true;
            }
            let mut h = self.state.h.min(max_step);
            if self.state.angle_valid && cs0.angle_rate != 0.0 {
                h = h.min(1.5 / cs0.angle_rate.abs());
            }
            let remaining = t_stop - self.state.t;
            let last = h >= remaining * (1.0 - 1e-9) || self.state.t + h >= t_stop;
            if last {
                h = remaining;
            }
            let trial: Trial =
                dopri_step(model, &self.state.disc, &self.state.y, &self.state.k1, h);
            let mut err = error_norm(&self.state.y, &trial, &self.settings.atol, rtol);
            if !err.is_finite() {
                err = f64::INFINITY;
            }
            let cs1 = trial.contact;
            let switch = cs0.in_contact != cs1.in_contact;
            steps += 1;
            if err <= 1.0 && !(switch && h > h_switch * 1.000001) {
                // Accept.
                let t_new = if last { t_stop } else { self.state.t + h };
                let contact_dt = h * 0.5 * (cs0.in_contact as u8 + cs1.in_contact as u8) as f64;
                // Unwrap the contact angle.
                if cs1.distance > ANGLE_TRACK_FRACTION * cs1.effective_clearance {
                    if self.state.angle_valid {
                        let mut da = cs1.angle() - self.state.raw_angle;
                        da -= core::f64::consts::TAU * (da / core::f64::consts::TAU).round();
                        self.state.unwrapped_angle += da;
                    } else {
                        self.state.unwrapped_angle = cs1.angle();
                    }
                    self.state.raw_angle = cs1.angle();
                    self.state.angle_valid = true;
                } else {
                    self.state.angle_valid = false;
                }
                let angle = cs1.in_contact.then_some(self.state.unwrapped_angle);
                self.state
                    .truth
                    .record(self.state.t + 0.5 * h, h, contact_dt, angle);
                self.state.y = trial.y;
                self.state.k1 = trial.k7;
                self.state.t = t_new;
                self.state.stats.accepted += 1;
                // PI step-size control (Hairer–Wanner DOPRI5).
                const BETA: f64 = 0.04;
                let fac11 = err.max(1e-10).powf(0.2 - BETA * 0.75);
                let fac = (fac11 / self.state.err_old.powf(BETA) / 0.9).clamp(0.2, 10.0);
                let mut h_new = h / fac;
                if rejected_last {
                    h_new = h_new.min(h);
                }
                self.state.err_old = err.max(1e-4);
                // A step clipped to hit t_stop keeps the step the controller had before.
                self.state.h = if last { h_new.max(self.state.h) } else { h_new };
                rejected_last = false;
                cs0 = cs1;
                if let Some((name, value)) = first_non_finite(&self.state.y) {
                    return Err(PlantError::NonFiniteState {
                        t: self.state.t,
                        name,
                        value,
                    });
                }
            } else {
                // Reject.
                self.state.stats.rejected += 1;
                let h_new = if err <= 1.0 {
                    h_switch.min(h * 0.5)
                } else if err.is_finite() {
                    h * (0.9 * err.powf(-0.2)).clamp(0.1, 0.9)
                } else {
                    h * 0.1
                };
                if h_new < min_step {
                    if let Some((name, value)) =
                        first_non_finite(&trial.y).filter(|_| !err.is_finite())
                    {
                        return Err(PlantError::NonFiniteState {
                            t: self.state.t,
                            name,
                            value,
                        });
                    }
                    return Err(PlantError::StepSizeUnderflow {
                        t: self.state.t,
                        h: h_new,
                        min_step,
                    });
                }
                self.state.h = h_new;
                rejected_last = true;
            }
            if steps >= max_steps && self.state.t < t_end {
                return Err(PlantError::TooManySteps {
                    t: self.state.t,
                    t_end,
                    max_steps,
                });
            }
        }
        // Apply a seizure that falls exactly on t_end.
        if !self.state.disc.race_locked && seize_time > 0.0 && self.state.t >= seize_time {
            self.lock_race();
        }
        Ok(())
    }

    /// What the two displacement sensors read:
    /// `offset + gain · (true + runout) + noise` per axis, the runout vector
    /// `sensor_runout · (cos(θ_r + phase), sin(θ_r + phase))` turning with the rotor angle.
    /// A term at its neutral value (no runout, gain 1, offset 0) is skipped rather than
    /// applied, so that default sensors read exactly `true + noise`, signed zeros included.
    fn sensor_readings(&self) -> (f64, f64) {
        let p = &self.settings.params;
        let y = &self.state.y;
        let (mut sx, mut sy) = (y[IX], y[IY]);
        if p.sensor_runout != 0.0 {
            let (s, c) = (y[ITH] + p.sensor_runout_phase).sin_cos();
            sx += p.sensor_runout * c;
            sy += p.sensor_runout * s;
        }
        let axis = |v: f64, offset: f64, gain: f64, noise: f64| {
            let v = if gain == 1.0 { v } else { gain * v };
            let v = if offset == 0.0 { v } else { offset + v };
            v + noise
        };
        (
            axis(sx, p.sensor_offset_x, p.sensor_gain_x, self.state.noise_x),
            axis(sy, p.sensor_offset_y, p.sensor_gain_y, self.state.noise_y),
        )
    }

    /// All outputs at the current time. Pure read.
    pub fn outputs(&self) -> Outputs {
        let y = &self.state.y;
        let cs = self.contact_now();
        let ws = self.state.truth.stats();
        let (sx, sy) = self.sensor_readings();
        Outputs {
            x: sx,
            y: sy,
            x_true: y[IX],
            y_true: y[IY],
            vx: y[IVX],
            vy: y[IVY],
            speed: y[IW],
            rotor_angle: y[ITH],
            inner_race_speed: y[IWI],
            contact_force: cs.normal_force,
            friction_force: cs.friction_force,
            slip_velocity: cs.slip_velocity,
            contact_angle: cs.angle(),
            tdb_temperature: y[ITI],
            rotor_temperature: y[ITR],
            effective_clearance: cs.effective_clearance,
            in_contact: cs.in_contact,
            orbit_truth: self.state.truth.classify_stats(&ws),
            tdb_x: y[IXH],
            tdb_y: y[IYH],
            penetration: cs.penetration,
            friction_power: cs.friction_power,
            contact_duty: ws.duty,
            contact_angle_span: ws.angle_span,
            contact_angle_travel: ws.angle_travel,
        }
    }
}

const STATE_NAMES: [&str; crate::model::N] = [
    "x",
    "y",
    "rotor_angle",
    "vx",
    "vy",
    "speed",
    "tdb_x",
    "tdb_y",
    "tdb_vx",
    "tdb_vy",
    "inner_race_speed",
    "tdb_temperature",
    "rotor_temperature",
];

fn first_non_finite(y: &State) -> Option<(&'static str, f64)> {
    y.iter()
        .enumerate()
        .find(|(_, v)| !v.is_finite())
        .map(|(i, v)| (STATE_NAMES[i], *v))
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
            let y = p.state.y;
            let f0 = m.rhs(&y, &d);
            let mut jac = SMatrix::<f64, 13, 13>::zeros();
            for j in 0..13 {
                let mut yp = y;
                let h = 1e-7 * y[j].abs().max(1e-6);
                yp[j] += h;
                let f1 = m.rhs(&yp, &d);
                for i in 0..13 {
                    jac[(i, j)] = (f1[i] - f0[i]) / h;
                }
            }
            let ev = jac.complex_eigenvalues();
            let mut v: Vec<_> = ev.iter().map(|z| (z.norm(), z.re, z.im)).collect();
            v.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap());
            println!(
                "{name}: h {:e} stats {:?} eig {:?}",
                p.state.h,
                p.state.stats,
                &v[..5]
            );
        }
    }
}

#[cfg(test)]
mod sensor_and_wear_tests {
    //! The sensor imperfections change only `x` and `y`; the wear is a larger bore.
    use super::*;

    /// The bits of every output but the two sensor readings. Written as a full destructuring
    /// so that a new output field has to be listed here.
    fn physics_bits(o: &Outputs) -> Vec<u64> {
        let Outputs {
            x: _,
            y: _,
            x_true,
            y_true,
            vx,
            vy,
            speed,
            rotor_angle,
            inner_race_speed,
            contact_force,
            friction_force,
            slip_velocity,
            contact_angle,
            tdb_temperature,
            rotor_temperature,
            effective_clearance,
            in_contact,
            orbit_truth,
            tdb_x,
            tdb_y,
            penetration,
            friction_power,
            contact_duty,
            contact_angle_span,
            contact_angle_travel,
        } = *o;
        let mut v: Vec<u64> = [
            x_true,
            y_true,
            vx,
            vy,
            speed,
            rotor_angle,
            inner_race_speed,
            contact_force,
            friction_force,
            slip_velocity,
            contact_angle,
            tdb_temperature,
            rotor_temperature,
            effective_clearance,
            tdb_x,
            tdb_y,
            penetration,
            friction_power,
            contact_duty,
            contact_angle_span,
            contact_angle_travel,
        ]
        .iter()
        .map(|f| f.to_bits())
        .collect();
        v.push(in_contact as u64);
        v.push(orbit_truth.code() as u64);
        v
    }

    fn all_bits(o: &Outputs) -> Vec<u64> {
        let mut v = physics_bits(o);
        v.extend([o.x.to_bits(), o.y.to_bits()]);
        v
    }

    /// A drop of the reference machine with sensor noise, through a few contacts and into
    /// the pendulum (0.15 s, 500 communication points).
    fn drop_params() -> PlantParams {
        PlantParams {
            sensor_noise_std: 2e-6,
            noise_seed: 7,
            unbalance: 5e-6,
            ..Default::default()
        }
    }

    /// Steps both plants to the same communication points and hands each pair of outputs to
    /// `check`.
    fn run_pair(a: PlantParams, b: PlantParams, mut check: impl FnMut(&Plant, &Plant)) {
        let mut pa = Plant::new(a).unwrap();
        let mut pb = Plant::new(b).unwrap();
        check(&pa, &pb);
        let mut contacts = 0;
        for k in 1..=500 {
            let t = k as f64 * 3e-4;
            pa.advance_to(t).unwrap();
            pb.advance_to(t).unwrap();
            contacts += pa.outputs().in_contact as u32;
            check(&pa, &pb);
        }
        assert!(contacts > 10, "the run must reach the bearing ({contacts})");
    }

    #[test]
    fn sensor_imperfections_change_only_the_readings_and_follow_the_formula() {
        let plain = drop_params();
        let imperfect = PlantParams {
            sensor_offset_x: 1.3e-4,
            sensor_offset_y: -2.1e-4,
            sensor_gain_x: 1.15,
            sensor_gain_y: 0.85,
            sensor_runout: 2e-5,
            sensor_runout_phase: 0.7,
            ..plain.clone()
        };
        run_pair(imperfect.clone(), plain, |pi, pp| {
            let (oi, op) = (pi.outputs(), pp.outputs());
            assert_eq!(physics_bits(&oi), physics_bits(&op), "t = {}", pi.time());
            assert_eq!(pi.step_stats(), pp.step_stats());
            // The same noise draws.
            let (nx, ny) = (pi.state.noise_x, pi.state.noise_y);
            assert_eq!((nx.to_bits(), ny.to_bits()), {
                let s = &pp.state;
                (s.noise_x.to_bits(), s.noise_y.to_bits())
            });
            let p = &imperfect;
            let phase = oi.rotor_angle + p.sensor_runout_phase;
            let rx = p.sensor_runout * phase.cos();
            let ry = p.sensor_runout * phase.sin();
            let x = p.sensor_offset_x + p.sensor_gain_x * (oi.x_true + rx) + nx;
            let y = p.sensor_offset_y + p.sensor_gain_y * (oi.y_true + ry) + ny;
            assert_eq!(oi.x.to_bits(), x.to_bits(), "x at t = {}", pi.time());
            assert_eq!(oi.y.to_bits(), y.to_bits(), "y at t = {}", pi.time());
        });
    }

    #[test]
    fn the_runout_turns_with_the_rotor_during_the_coast_down() {
        // Rotor held off the bearing by an AMB force balancing gravity: x, y stay at the
        // centre, so the readings are the runout alone, at the (decaying) spin speed.
        let params = PlantParams {
            unbalance: 0.0,
            rotor_drag_coefficient: 2e-2,
            sensor_runout: 1e-5,
            sensor_runout_phase: -0.4,
            ..Default::default()
        };
        let mut p = Plant::new(params.clone()).unwrap();
        p.set_amb_force(0.0, params.rotor_mass * params.gravity);
        p.advance_to(0.5).unwrap();
        let o = p.outputs();
        assert!(
            o.speed < 0.8 * params.initial_speed,
            "coasting: {}",
            o.speed
        );
        let a = o.rotor_angle + params.sensor_runout_phase;
        assert!((o.x - 1e-5 * a.cos()).abs() < 1e-12, "{} {}", o.x, a.cos());
        assert!((o.y - 1e-5 * a.sin()).abs() < 1e-12, "{} {}", o.y, a.sin());
        assert!(o.x_true.abs() < 1e-12 && o.y_true.abs() < 1e-12);
    }

    #[test]
    fn wear_is_the_same_physics_as_a_larger_nominal_clearance() {
        let (c, w) = (2.5e-4, 5e-5);
        let worn = PlantParams {
            clearance: c,
            clearance_wear: w,
            ..drop_params()
        };
        let larger = PlantParams {
            clearance: c + w,
            clearance_wear: 0.0,
            ..drop_params()
        };
        {
            let (a, b) = (
                Plant::new(worn.clone()).unwrap(),
                Plant::new(larger.clone()).unwrap(),
            );
            assert_eq!(a.settings.model, b.settings.model);
            assert_eq!(a.settings.h_switch.to_bits(), b.settings.h_switch.to_bits());
            assert_eq!(a.settings.atol, b.settings.atol);
            assert_eq!(a.outputs().effective_clearance, c + w);
            assert_eq!(a.params().clearance, c, "the nominal clearance is kept");
        }
        run_pair(worn, larger, |a, b| {
            assert_eq!(
                all_bits(&a.outputs()),
                all_bits(&b.outputs()),
                "t = {}",
                a.time()
            );
            assert_eq!(a.step_stats(), b.step_stats());
        });
        // The wear does change the physics: the first contact comes later.
        let first_contact = |p: PlantParams| {
            let mut plant = Plant::new(p).unwrap();
            (1..).find(|k| {
                plant.advance_to(*k as f64 * 1e-4).unwrap();
                plant.outputs().in_contact
            })
        };
        assert!(
            first_contact(drop_params())
                < first_contact(PlantParams {
                    clearance_wear: w,
                    ..drop_params()
                })
        );
    }

    #[test]
    fn an_initial_position_in_the_worn_bore_is_accepted() {
        let p = PlantParams {
            initial_y: -2.8e-4,
            ..Default::default()
        };
        assert!(
            Plant::new(p.clone())
                .unwrap_err()
                .expected
                .contains("< clearance =")
        );
        let worn = PlantParams {
            clearance_wear: 5e-5,
            ..p
        };
        Plant::new(worn.clone()).unwrap();
        let e = Plant::new(PlantParams {
            initial_y: -3.1e-4,
            ..worn
        })
        .unwrap_err();
        assert!(e.expected.contains("clearance + clearance_wear"), "{e}");
    }

    #[test]
    fn the_defaults_read_exactly_as_before() {
        // The reading before the sensor parameters existed was `x_true + noise`; the default
        // plant and one with every new field spelled out at its default still read that, bit
        // for bit (signed zeros included: the rotor starts at x = -0), with the same physics.
        let base = PlantParams {
            initial_x: -0.0,
            ..drop_params()
        };
        let spelled = PlantParams {
            clearance_wear: 0.0,
            sensor_offset_x: 0.0,
            sensor_offset_y: 0.0,
            sensor_gain_x: 1.0,
            sensor_gain_y: 1.0,
            sensor_runout: 0.0,
            sensor_runout_phase: 0.0,
            ..base.clone()
        };
        assert_eq!(spelled, base);
        let d = PlantParams::default();
        assert_eq!(
            (d.clearance_wear, d.sensor_offset_x, d.sensor_offset_y),
            (0.0, 0.0, 0.0)
        );
        assert_eq!((d.sensor_gain_x, d.sensor_gain_y), (1.0, 1.0));
        assert_eq!((d.sensor_runout, d.sensor_runout_phase), (0.0, 0.0));
        let mut checked_zero = false;
        run_pair(base.clone(), spelled, |a, b| {
            let (oa, ob) = (a.outputs(), b.outputs());
            assert_eq!(all_bits(&oa), all_bits(&ob));
            let s = &a.state;
            assert_eq!(oa.x.to_bits(), (s.y[IX] + s.noise_x).to_bits());
            assert_eq!(oa.y.to_bits(), (s.y[IY] + s.noise_y).to_bits());
            checked_zero |= oa.x_true.to_bits() == (-0.0f64).to_bits();
        });
        assert!(checked_zero, "the -0 start was read");
        let quiet = Plant::new(PlantParams {
            sensor_noise_std: 0.0,
            ..base.clone()
        })
        .unwrap();
        let s = &quiet.state;
        assert_eq!(quiet.outputs().x.to_bits(), (-0.0 + s.noise_x).to_bits());
        // The model's clearance is the parameter itself, not a sum that could round.
        let plant = Plant::new(base.clone()).unwrap();
        assert_eq!(plant.settings.model.c.to_bits(), base.clearance.to_bits());
    }
}
