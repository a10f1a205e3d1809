//! The saved state of a plant: what a snapshot holds ([`SNAPSHOT_FORMAT`] and the parameters
//! with the evolving state), its decoding with the derived constants rebuilt from the saved
//! parameters, and the checks of a decoded plant ([`Plant::check_restored`]).

use super::*;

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
            // Not within rounding of the step's end, or not a number.
            let ends_there = (front - t0 - h).abs() <= 1e-9 * h;
            if !ends_there {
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
}
