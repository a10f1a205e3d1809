//! The plant: settings (the parameters and what is derived from them) and state (what
//! evolves), stepped by the Dormand–Prince stepper of the `integrator` module;
//! `docs/model.md`, section "Integration".
//!
//! # Communication points
//!
//! With `dense_output` (the default) the integration keeps its own step while the AMB forces
//! stay what it assumed: the step that ends past a communication point stays pending, and the
//! point is read from its continuous extension (the state, the contact there, the truth window
//! up to there). When the forces change, a pending step is taken back: the integration goes
//! back to its start and steps to the point under the old forces, ending a step there, and the
//! new forces act from there; that communication step then ends a step on its end point too.
//! Without `dense_output` every communication point ends a step.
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
//!
//! # Saved state
//!
//! A plant serialises as its format ([`SNAPSHOT_FORMAT`]), its parameters and what evolves:
//! the integration's time, continuous state and step-size control, its discrete memory (AMB
//! forces assumed, impact velocity, race lock), the AMB forces set for the next step, the
//! pending step (its continuous extension, the communication time in it, the state there and
//! the step control at its start), the unwrapped contact angle, the truth window's bins, the
//! noise generator, the current noise draws and the validity monitor (its excursions and the
//! reasons that held since the last communication point). Everything derived from the parameters (model constants,
//! tolerances, step limits, the truth rule) is rebuilt from them when it is deserialised,
//! and the first stage of the next step is evaluated again from the state, so a restored
//! plant continues bit for bit. The parameters come with the state, so a state always meets
//! the parameters it evolved under; bytes altered on the way may still pair them wrongly or
//! carry invalid values, which [`Plant::check_restored`] refuses (see there). The contact at
//! the communication time is evaluated again from the state. `Clone` copies everything,
//! derived constants included.

use core::f64::consts::TAU;
use core::fmt;

use orbit_class::OrbitClass;
use serde::{Deserialize, Serialize};

pub use crate::integrator::StepStats;
use crate::integrator::{
    AcceptedStep, Control, DenseStep, Step, StepError, Stepper, Tolerances, first_non_finite,
};
use crate::model::{ContactState, Discrete, ITH, ITI, ITR, IVX, IVY, IW, IWI, IX, IXH, IY, IYH};
use crate::model::{IVXH, IVYH};
use crate::model::{Model, N, State};
use crate::params::{ParamError, PlantParams};
use crate::rng::NoiseRng;
use crate::truth::{TruthRule, TruthWindow, WindowStats};
use crate::validity::{self, Limits, Monitor, Sample};

/// Serialisation format version of [`Plant`]. 2: derived constants are no longer saved. 3: the
/// inputs for the next step and the pending dense step are saved. 4: the validity monitor is
/// saved. 5: the step statistics count the additive (slip-implicit) steps.
pub const SNAPSHOT_FORMAT: u32 = 5;

/// Steps per shortest contact period allowed across a change of contact state.
const STEPS_PER_CONTACT_PERIOD: f64 = 50.0;
/// A step across a change of contact state may exceed `h_switch` by this factor (rounding).
const SWITCH_SLACK: f64 = 1.000001;
/// A step refused across a change of contact state is retried at most this fraction as long
/// (and at most `h_switch`).
const SWITCH_RETRY_FRACTION: f64 = 0.5;
/// The first step is this fraction of `h_switch` …
const FIRST_STEP_FRACTION: f64 = 0.1;
/// … and at most this long \[s\].
const FIRST_STEP_MAX: f64 = 1e-5;
/// Largest change of the contact angle in one step \[rad\].
const MAX_ANGLE_STEP: f64 = 1.5;
/// Distance from the race centre below which the contact angle is not tracked, as a fraction
/// of the effective clearance.
const ANGLE_TRACK_FRACTION: f64 = 0.3;
/// A communication time this much (relative, at least 1 s absolute) before the plant's time is
/// the same time rounded by the master.
const TIME_ROUNDING: f64 = 1e-12;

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
    /// Where the laws held since the previous communication point: 0 valid, else the bits of
    /// the reasons ([`validity::HERTZ`], [`validity::STOP`], [`validity::TEMPERATURE`]).
    pub model_validity: u8,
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
    /// The communication step to `t_end` took `max_steps_per_communication_step` integrator
    /// steps (accepted plus rejected) and stopped at `t`, with the step control proposing `h`
    /// and state component `limiting` having the largest scaled error in the last step tried.
    TooManySteps {
        t: f64,
        t_end: f64,
        max_steps: u32,
        h: f64,
        limiting: usize,
    },
    /// The rotor's mass matrix (mass `m`, unbalance `e`, polar inertia `J_c`) could not be
    /// inverted at rotor angle `rotor_angle`.
    SingularMassMatrix {
        t: f64,
        rotor_angle: f64,
        rotor_mass: f64,
        unbalance: f64,
        rotor_polar_inertia: f64,
    },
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
                h,
                limiting,
            } => {
                let (part, look_at) = state_part(*limiting);
                write!(
                    f,
                    "stopped at t = {t} s before the communication point {t_end} s: this \
                     communication step took max_steps_per_communication_step = {max_steps} \
                     integrator steps (accepted plus rejected); the step size is down to \
                     {h:e} s and the {part} limits it (the largest scaled component of the \
                     error estimate is `{}`); look at {look_at}, or rel_tol and abs_tol",
                    STATE_NAMES[*limiting]
                )
            }
            PlantError::SingularMassMatrix {
                t,
                rotor_angle,
                rotor_mass,
                unbalance,
                rotor_polar_inertia,
            } => write!(
                f,
                "at t = {t} s the rotor's mass matrix (rotor_mass = {rotor_mass} kg, unbalance = {unbalance} m, rotor_polar_inertia = {rotor_polar_inertia} kg·m², rotor angle {rotor_angle} rad) is singular: its determinant evaluated to 0, expected rotor_mass² · rotor_polar_inertia > 0"
            ),
        }
    }
}

impl std::error::Error for PlantError {}

/// Why a plant decoded from bytes is refused by [`Plant::check_restored`].
#[derive(Debug, Clone, PartialEq)]
pub enum RestoreError {
    /// A parameter is invalid.
    Params(ParamError),
    /// A part of the state no plant with these parameters reaches.
    State {
        /// The part of the state.
        name: &'static str,
        /// The value that arrived.
        value: f64,
        /// What was expected.
        expected: String,
    },
}

impl fmt::Display for RestoreError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RestoreError::Params(e) => e.fmt(f),
            RestoreError::State {
                name,
                value,
                expected,
            } => write!(
                f,
                "restored plant state `{name}` = {value} does not fit the plant's parameters: expected {expected}"
            ),
        }
    }
}

impl std::error::Error for RestoreError {}

/// Fixed settings: the parameters and what is derived from them.
#[derive(Debug, Clone, PartialEq)]
struct Settings {
    params: PlantParams,
    model: Model,
    tolerances: Tolerances,
    /// Largest step allowed across a change of contact state \[s\].
    h_switch: f64,
    truth: TruthRule,
    /// The ranges of the laws.
    limits: Limits,
}

impl Settings {
    /// Everything derived from the parameters (which are not validated here).
    fn derive(params: PlantParams) -> Settings {
        let model = Model::new(&params);
        let mut tolerances =
            Tolerances::new(&model, params.abs_tol, params.rel_tol, params.min_step);
        tolerances.implicit_slip = params.implicit_slip;
        let t_rotor = TAU / model.contact_frequency();
        let t_housing = if model.rigid_support {
            f64::INFINITY
        } else {
            let kc = model.series_stiffness();
            TAU * (model.mh / (model.ks + kc)).sqrt()
        };
        let h_switch = (t_rotor.min(t_housing) / STEPS_PER_CONTACT_PERIOD).min(params.max_step);
        let truth = TruthRule::new(
            params.truth_window,
            params.truth_duty_threshold,
            params.truth_whirl_turns,
        );
        let limits = Limits::new(&params);
        Settings {
            params,
            model,
            tolerances,
            h_switch,
            truth,
            limits,
        }
    }

    /// The retry step when a step of length `h` from contact `start` to contact `end` is too
    /// long for a change of contact state; `None` when it may be taken.
    #[inline]
    fn switch_limit(&self, start: &ContactState, end: &ContactState, h: f64) -> Option<f64> {
        (start.in_contact != end.in_contact && h > self.h_switch * SWITCH_SLACK)
            .then(|| self.h_switch.min(h * SWITCH_RETRY_FRACTION))
    }
}

/// The contact angle unwrapped across ±π (for the truth's angle span and travel), followed
/// while the rotor is far enough from the race centre for the angle to mean something.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct ContactAngle {
    /// Unwrapped angle \[rad\].
    unwrapped: f64,
    /// The raw angle it was last updated from \[rad\].
    raw: f64,
    /// Tracked now.
    valid: bool,
}

impl ContactAngle {
    /// Follows the angle to contact `cs`: unwrapped from the last one while tracked, seeded
    /// afresh when tracking starts again.
    fn follow(&mut self, cs: &ContactState) {
        if cs.distance > ANGLE_TRACK_FRACTION * cs.effective_clearance {
            if self.valid {
                let mut da = cs.angle() - self.raw;
                da -= TAU * (da / TAU).round();
                self.unwrapped += da;
            } else {
                self.unwrapped = cs.angle();
            }
            self.raw = cs.angle();
            self.valid = true;
        } else {
            self.valid = false;
        }
    }
}

/// What evolves: the stepper (the integration's time, continuous state and step control),
/// its discrete memory, the inputs for the next step, the pending dense step, the contact
/// angle, the truth window, the noise generator and the current noise draws.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct PlantState {
    /// The integration: at the communication time, or at the end of the pending step.
    stepper: Stepper,
    /// The discrete memory of the integration, with the AMB forces it assumes.
    disc: Discrete,
    /// The AMB forces set for the next step \[N\].
    inputs: [f64; 2],
    /// The step the integration took past the communication time, if it did.
    pending: Option<Pending>,
    angle: ContactAngle,
    truth: TruthWindow,
    rng: NoiseRng,
    noise_x: f64,
    noise_y: f64,
    /// The excursions beyond the ranges of the laws.
    validity: Monitor,
    /// The contact at the communication time (derived from the state, not saved).
    #[serde(skip)]
    contact: ContactState,
}

/// An accepted step that ends after the communication time: the communication time inside it,
/// the state there from the step's continuous extension, and the step control at the step's
/// start to go back to when the inputs change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Pending {
    step: DenseStep,
    /// The communication time, `step.t0 <= t <` the integration's time \[s\].
    t: f64,
    /// The state at `t`.
    y: State,
    /// The step control at `step.t0`.
    control: Control,
    /// The contact at the step's end (the integration's state; evaluated again when decoded).
    #[serde(skip)]
    end: ContactState,
}

/// How [`Plant::step_to`] steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Run {
    /// The last step ends on the time.
    Land,
    /// The steps take their own length; the one that covers the time becomes pending.
    Past,
    /// As `Land`, recording nothing: the time was recorded before (going back).
    Replay,
}

/// The rotor–TDB plant. `Clone` is a complete snapshot; serde gives the saved state (see the
/// module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    settings: Settings,
    state: PlantState,
}

#[derive(Serialize)]
struct SavedRef<'a> {
    format: u32,
    params: &'a PlantParams,
    state: &'a PlantState,
}

#[derive(Deserialize)]
struct Saved {
    format: u32,
    params: PlantParams,
    state: PlantState,
}

impl Serialize for Plant {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SavedRef {
            format: SNAPSHOT_FORMAT,
            params: &self.settings.params,
            state: &self.state,
        }
        .serialize(serializer)
    }
}

/// Decodes the saved state and rebuilds the derived constants from the saved parameters,
/// without validating them: see [`Plant::check_restored`].
impl<'de> Deserialize<'de> for Plant {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let saved = Saved::deserialize(deserializer)?;
        if saved.format != SNAPSHOT_FORMAT {
            return Err(serde::de::Error::custom(format!(
                "plant snapshot format {} is not supported, expected {SNAPSHOT_FORMAT}",
                saved.format
            )));
        }
        let mut plant = Plant {
            settings: Settings::derive(saved.params),
            state: saved.state,
        };
        plant.state.contact = plant.contact_now();
        let model = &plant.settings.model;
        if let Some(p) = &mut plant.state.pending {
            p.end = model.contact(plant.state.stepper.state(), &plant.state.disc);
        }
        Ok(plant)
    }
}

impl Plant {
    /// Validates the parameters and sets the plant to its initial state at t = 0.
    pub fn new(params: PlantParams) -> Result<Plant, ParamError> {
        params.validate()?;
        let settings = Settings::derive(params);
        let p = &settings.params;
        let race_locked = p.race_seized || p.race_seize_time == 0.0;
        let mut y = State::zeros();
        y[IX] = p.initial_x;
        y[IY] = p.initial_y;
        y[ITH] = p.initial_rotor_angle;
        y[IVX] = p.initial_vx;
        y[IVY] = p.initial_vy;
        y[IW] = p.initial_speed;
        y[IWI] = if race_locked {
            0.0
        } else {
            p.initial_race_speed
        };
        y[ITI] = p.initial_race_temperature;
        y[ITR] = p.initial_rotor_temperature;
        let disc = Discrete {
            amb_fx: 0.0,
            amb_fy: 0.0,
            impact_velocity: p.min_impact_velocity,
            race_locked,
        };
        let mut rng = NoiseRng::new(p.noise_seed);
        let (nx, ny) = rng.normal_pair();
        let mut angle = ContactAngle::default();
        let contact = settings.model.contact(&y, &disc);
        angle.follow(&contact);
        let h0 = (settings.h_switch * FIRST_STEP_FRACTION).min(FIRST_STEP_MAX);
        let state = PlantState {
            stepper: Stepper::new(y, h0),
            disc,
            inputs: [0.0, 0.0],
            pending: None,
            angle,
            truth: TruthWindow::new(),
            rng,
            noise_x: p.sensor_noise_std * nx,
            noise_y: p.sensor_noise_std * ny,
            validity: Monitor::default(),
            contact,
        };
        let mut plant = Plant { settings, state };
        plant.sample_validity(0.0, &y, &contact);
        Ok(plant)
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &PlantParams {
        &self.settings.params
    }

    /// Checks a plant decoded from bytes that may have been altered: its parameters must be
    /// valid, and its state one that a plant with these parameters can be in — finite time
    /// ≥ 0, state, forces, noise draws and contact angle; a positive finite proposed step; a
    /// pending step with a finite extension and step control, as long as the integration has
    /// gone past its start, and the communication time inside it; an impact
    /// velocity not below `min_impact_velocity`; the race locked exactly when the parameters
    /// have it seized (locked from the start, or at `race_seize_time` once that has passed)
    /// and then not turning; the truth window not ahead of the time. A plant that passes steps
    /// as one built by [`Plant::new`] would from the same state: errors are reported, nothing
    /// panics or runs without end. What it cannot tell (a state altered to other plausible
    /// values) is taken as the state it is.
    pub fn check_restored(&self) -> Result<(), RestoreError> {
        let p = &self.settings.params;
        p.validate().map_err(RestoreError::Params)?;
        let s = &self.state;
        let t = self.time();
        let y = s.stepper.state();
        let refuse = |name: &'static str, value: f64, expected: String| {
            Err(RestoreError::State {
                name,
                value,
                expected,
            })
        };
        if !(t.is_finite() && t >= 0.0) {
            return refuse("t", t, "a finite time >= 0 s".into());
        }
        if let Some((i, v)) = first_non_finite(y) {
            return refuse(STATE_NAMES[i], v, "a finite value".into());
        }
        s.stepper
            .check()
            .or_else(|(name, value, expected)| refuse(name, value, expected))?;
        if let Some(pending) = &s.pending {
            let front = s.stepper.time();
            let (t0, h) = (pending.step.t0, pending.step.h);
            pending
                .step
                .check()
                .and_then(|()| pending.control.check())
                .or_else(|(name, value, expected)| refuse(name, value, expected))?;
            if !(t0 <= t && t < front) {
                return refuse(
                    "t",
                    t,
                    format!("a time in the pending step, from {t0} s to before {front} s"),
                );
            }
            if !((front - t0 - h).abs() <= 1e-9 * h) {
                return refuse(
                    "pending step length",
                    h,
                    format!("the step from {t0} s to the integration's time {front} s"),
                );
            }
            if let Some((i, v)) = first_non_finite(&pending.y) {
                return refuse(STATE_NAMES[i], v, "a finite value".into());
            }
        }
        for (name, v) in [
            ("amb_force_x", s.inputs[0]),
            ("amb_force_y", s.inputs[1]),
            ("assumed amb_force_x", s.disc.amb_fx),
            ("assumed amb_force_y", s.disc.amb_fy),
            ("noise_x", s.noise_x),
            ("noise_y", s.noise_y),
            ("unwrapped contact angle", s.angle.unwrapped),
            ("raw contact angle", s.angle.raw),
        ] {
            if !v.is_finite() {
                return refuse(name, v, "a finite value".into());
            }
        }
        let v = s.disc.impact_velocity;
        if !(v.is_finite() && v >= p.min_impact_velocity) {
            return refuse(
                "impact velocity",
                v,
                format!(
                    "a finite velocity >= min_impact_velocity = {} m/s",
                    p.min_impact_velocity
                ),
            );
        }
        let locked_from_start = p.race_seized || p.race_seize_time == 0.0;
        let locked = f64::from(u8::from(s.disc.race_locked));
        if locked_from_start && !s.disc.race_locked {
            return refuse(
                "race locked",
                locked,
                "1 (locked): the race is seized from the start".into(),
            );
        }
        if s.disc.race_locked && !locked_from_start && t < p.race_seize_time {
            return refuse(
                "race locked",
                locked,
                format!(
                    "0 (free) before race_seize_time = {} s, at t = {t} s",
                    p.race_seize_time
                ),
            );
        }
        if s.disc.race_locked && y[IWI] != 0.0 {
            return refuse(
                STATE_NAMES[IWI],
                y[IWI],
                "0 rad/s: the race is locked".into(),
            );
        }
        s.validity
            .check()
            .or_else(|(name, value, expected)| refuse(name, value, expected))?;
        s.truth
            .check(&self.settings.truth, t)
            .or_else(|(name, value, expected)| refuse(name, value, expected))
    }

    /// Current (communication) time \[s\].
    pub fn time(&self) -> f64 {
        match &self.state.pending {
            Some(p) => p.t,
            None => self.state.stepper.time(),
        }
    }

    /// The time the integration has reached \[s\]: the current time, or after it the end of
    /// the step that covers the current time (with `dense_output`).
    pub fn integration_time(&self) -> f64 {
        self.state.stepper.time()
    }

    /// The continuous state at the communication time.
    fn y_now(&self) -> &State {
        match &self.state.pending {
            Some(p) => &p.y,
            None => self.state.stepper.state(),
        }
    }

    /// Sets the AMB force on the rotor centre \[N\] from the current time on; it holds until
    /// changed.
    pub fn set_amb_force(&mut self, fx: f64, fy: f64) {
        self.state.inputs = [fx, fy];
    }

    /// Integrator statistics (every step tried, those a change of the inputs took back
    /// included).
    pub fn step_stats(&self) -> StepStats {
        self.state.stepper.stats()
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
            .mechanical_energy(self.y_now(), &self.state.disc)
    }

    /// Whether the inner race is locked now.
    pub fn race_locked(&self) -> bool {
        self.state.disc.race_locked
    }

    /// The contact at the communication time, evaluated.
    fn contact_now(&self) -> ContactState {
        self.settings.model.contact(self.y_now(), &self.state.disc)
    }

    /// Whether the race seizes now: it is free and `race_seize_time` (> 0) has come.
    fn seizure_due(&self) -> bool {
        let seize_time = self.settings.params.race_seize_time;
        !self.state.disc.race_locked && seize_time > 0.0 && self.time() >= seize_time
    }

    fn lock_race(&mut self) {
        self.state.disc.race_locked = true;
        self.state.stepper.set_component(IWI, 0.0);
    }

    /// Where the next step must stop: `t_end`, or the seizure if it comes first.
    fn stop_time(&self, t_end: f64) -> f64 {
        let seize_time = self.settings.params.race_seize_time;
        if !self.state.disc.race_locked && seize_time > self.time() && seize_time < t_end {
            seize_time
        } else {
            t_end
        }
    }

    /// The longest next step from contact `start`: `max_step`, and short enough that the
    /// tracked contact angle moves at most `MAX_ANGLE_STEP`.
    fn step_cap(&self, start: &ContactState) -> f64 {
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
    fn integrate(&mut self, t_end: f64) -> Result<(), PlantError> {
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
    fn go_back(&mut self, steps: &mut u32) -> Result<(), PlantError> {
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
    fn step_to(&mut self, t_end: f64, run: Run, steps: &mut u32) -> Result<(), PlantError> {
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
    fn keep_pending(&mut self, t: f64, start: &ContactState, accepted: &AcceptedStep) {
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
    fn record(&mut self, t0: f64, dt: f64, start_in_contact: bool, end: &ContactState, y: &State) {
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
    fn sample_validity(&mut self, t: f64, y: &State, cs: &ContactState) {
        let sample = Sample {
            t,
            deflection: cs.penetration,
            travel: y[IXH].hypot(y[IYH]),
            temperature: y[ITI].max(y[ITR]),
        };
        self.state.validity.sample(&self.settings.limits, &sample);
    }

    /// Excursions beyond the ranges of the laws entered so far, per reason in bit order: pass
    /// them to [`Plant::validity_warnings`] later to hear of the new ones.
    pub fn validity_counts(&self) -> [u32; 3] {
        self.state.validity.counts()
    }

    /// One warning per reason with excursions entered since `counts` (from
    /// [`Plant::validity_counts`]): its time, value and limit.
    pub fn validity_warnings(
        &self,
        counts: [u32; 3],
    ) -> impl Iterator<Item = validity::Warning> + '_ {
        self.state
            .validity
            .warnings_since(&self.settings.limits, counts)
    }

    /// The excursions of one reason ([`validity::HERTZ`], [`validity::STOP`],
    /// [`validity::TEMPERATURE`]) since t = 0.
    pub fn validity_excursion(&self, reason: u8) -> validity::Excursion {
        self.state.validity.excursion(reason)
    }

    /// The plant's error for a failed step at the current time.
    fn step_error(&self, e: StepError) -> PlantError {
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

    /// What the two displacement sensors read:
    /// `offset + gain · (true + runout) + noise` per axis, the runout vector
    /// `sensor_runout · (cos(θ_r + phase), sin(θ_r + phase))` turning with the rotor angle.
    /// A term at its neutral value (no runout, gain 1, offset 0) is skipped rather than
    /// applied, so that default sensors read exactly `true + noise`, signed zeros included.
    /// `docs/model.md`, section "Sensors".
    fn sensor_readings(&self) -> (f64, f64) {
        let p = &self.settings.params;
        let y = self.y_now();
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

    /// All outputs at the current time. A pure read of what the last step left: the state,
    /// the contact there and the truth window's statistics.
    pub fn outputs(&self) -> Outputs {
        let y = self.y_now();
        let cs = &self.state.contact;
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
            orbit_truth: self.settings.truth.classify(&ws),
            tdb_x: y[IXH],
            tdb_y: y[IYH],
            penetration: cs.penetration,
            friction_power: cs.friction_power,
            contact_duty: ws.duty,
            contact_angle_span: ws.angle_span,
            contact_angle_travel: ws.angle_travel,
            model_validity: self.state.validity.code(),
        }
    }
}

/// The part of the plant state component `i` belongs to, and the parameters that set how fast
/// that part moves: what to look at when it limits the integrator's step.
fn state_part(i: usize) -> (&'static str, &'static str) {
    match i {
        IX | IY | IVX | IVY => (
            "rotor orbit (the journal on the contact)",
            "contact_stiffness, contact_exponent, restitution and min_impact_velocity against \
             rotor_mass, and support_stiffness in series with the contact",
        ),
        ITH | IW => (
            "rotor spin",
            "friction_coefficient and friction_regularization_velocity against \
             rotor_polar_inertia and journal_radius",
        ),
        IWI => (
            "race speed (the inner race's friction relaxation)",
            "race_inertia, friction_coefficient, friction_regularization_velocity, \
             race_load_drag_coefficient and race_pitch_diameter (or race_seized)",
        ),
        IXH | IYH | IVXH | IVYH => (
            "support (the TDB housing on its support)",
            "tdb_mass against support_stiffness, support_damping and contact_stiffness (or \
             rigid_support)",
        ),
        _ => (
            "thermal state",
            "race_heat_capacity and rotor_heat_capacity against race_housing_conductance, \
             race_convection_conductance and rotor_convection_conductance",
        ),
    }
}

/// The names of the continuous state's components, in order.
const STATE_NAMES: [&str; N] = [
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
            model_validity,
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
        v.push(model_validity as u64);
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
            assert_eq!(a.settings.tolerances, b.settings.tolerances);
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
            let y = a.y_now();
            assert_eq!(oa.x.to_bits(), (y[IX] + s.noise_x).to_bits());
            assert_eq!(oa.y.to_bits(), (y[IY] + s.noise_y).to_bits());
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
