//! The plant: settings (the parameters and what is derived from them) and state (what
//! evolves), stepped by the stepper of the `integrator` module (Dormand–Prince, and the
//! additive pair where the slip is stiff); `docs/model.md`, section "Integration". The right-hand
//! side is the `model` module's; here are the plant's types and outputs, and in submodules
//! the serving of a communication step (`stepping`), the saved state and its checks (`saved`)
//! and the sensor model (`sensors`).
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

mod saved;
mod sensors;
mod stepping;

pub use saved::RestoreError;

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
