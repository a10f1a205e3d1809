//! Where the plant's laws hold, and a monitor of the excursions beyond; `docs/model.md`,
//! section "Validity".
//!
//! Three ranges, each a reason with its own bit of `model_validity`:
//!
//! - [`HERTZ`]: the contact deflection `δ` is at most the deflection at which the Hertz
//!   law reaches `contact_load_limit`, `δ_v = (contact_load_limit / K)^(1/n)`;
//! - [`STOP`]: the housing is within its travel, `|p_h| ≤ support_travel` (on the stop the
//!   linear support no longer carries it, a stiff stop law of its own does);
//! - [`TEMPERATURE`]: race and rotor sleeve are at most at `temperature_limit`.
//!
//! The monitor samples the state at the end of every stretch the plant records (each
//! accepted integrator step up to the communication time, and the communication time
//! itself). An *excursion* of a reason starts at the first sample beyond its range and ends
//! at the first sample back inside; the monitor counts them and keeps the time and value of
//! the last entry and the worst value since. `model_validity` is the set of reasons that
//! held at any sample since the previous communication point.

use core::fmt;

use serde::{Deserialize, Serialize};

use crate::params::PlantParams;

/// Bit of `model_validity`: the contact deflection is beyond the Hertz law's range.
pub const HERTZ: u8 = 1;
/// Bit of `model_validity`: the housing is on its stop.
pub const STOP: u8 = 2;
/// Bit of `model_validity`: a temperature is above the thermal model's range.
pub const TEMPERATURE: u8 = 4;

/// The reasons in bit order.
const REASONS: [u8; 3] = [HERTZ, STOP, TEMPERATURE];

/// The limits of the ranges, derived from the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limits {
    /// Largest contact deflection of the Hertz law \[m\].
    pub deflection: f64,
    /// Housing travel to the stop \[m\] (infinite on a rigid support).
    pub travel: f64,
    /// Highest temperature of the thermal model \[K\].
    pub temperature: f64,
}

impl Limits {
    pub fn new(p: &PlantParams) -> Limits {
        Limits {
            deflection: valid_deflection(p),
            travel: if p.rigid_support {
                f64::INFINITY
            } else {
                p.support_travel
            },
            temperature: p.temperature_limit,
        }
    }

    fn of(&self, reason: u8) -> f64 {
        match reason {
            HERTZ => self.deflection,
            STOP => self.travel,
            _ => self.temperature,
        }
    }
}

/// The contact deflection up to which the Hertz law holds, `(contact_load_limit / K)^(1/n)`
/// \[m\].
pub fn valid_deflection(p: &PlantParams) -> f64 {
    (p.contact_load_limit / p.contact_stiffness).powf(1.0 / p.contact_exponent)
}

/// One sample of what the ranges bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Sample {
    /// Time \[s\].
    pub t: f64,
    /// Contact penetration δ \[m\].
    pub deflection: f64,
    /// Housing travel `|p_h|` \[m\].
    pub travel: f64,
    /// The higher of the race and rotor sleeve temperatures \[K\].
    pub temperature: f64,
}

impl Sample {
    fn of(&self, reason: u8) -> f64 {
        match reason {
            HERTZ => self.deflection,
            STOP => self.travel,
            _ => self.temperature,
        }
    }
}

/// The excursions of one reason.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Excursion {
    /// Excursions entered since t = 0.
    pub count: u32,
    /// Time the last one was entered \[s\].
    pub entered_at: f64,
    /// Value at that entry (m for the deflection and the travel, K for the temperature).
    pub entry_value: f64,
    /// Worst value of the last (or current) excursion.
    pub worst: f64,
}

/// The monitor's state: part of the plant's saved state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct Monitor {
    /// Reasons holding at the last sample.
    now: u8,
    /// Reasons that held at a sample since the last communication point.
    since: u8,
    /// Per reason, in bit order.
    excursions: [Excursion; 3],
}

impl Monitor {
    /// Takes a sample: starts, follows and ends the excursions.
    pub fn sample(&mut self, limits: &Limits, s: &Sample) {
        let mut now = 0;
        for (i, &reason) in REASONS.iter().enumerate() {
            let value = s.of(reason);
            // NaN is not beyond the range: a non-finite state is an error of its own.
            if value.is_nan() || value <= limits.of(reason) {
                continue;
            }
            now |= reason;
            let e = &mut self.excursions[i];
            if self.now & reason == 0 {
                e.count += 1;
                e.entered_at = s.t;
                e.entry_value = value;
                e.worst = value;
            } else {
                e.worst = e.worst.max(value);
            }
        }
        self.now = now;
        self.since |= now;
    }

    /// A new communication step begins: what held before is forgotten but what holds now.
    pub fn begin_interval(&mut self) {
        self.since = self.now;
    }

    /// `model_validity`: 0, or the bits of the reasons that held since the last
    /// communication point.
    pub fn code(&self) -> u8 {
        self.since
    }

    /// The reasons out of range at the last sample.
    #[cfg(test)]
    pub fn now(&self) -> u8 {
        self.now
    }

    /// The excursions of `reason` (one of [`HERTZ`], [`STOP`], [`TEMPERATURE`]).
    pub fn excursion(&self, reason: u8) -> Excursion {
        let i = REASONS.iter().position(|&r| r == reason).unwrap_or(0);
        self.excursions[i]
    }

    /// Checks a restored monitor: finite times and values, only known bits, every reason that
    /// holds counted.
    pub fn check(&self) -> Result<(), (&'static str, f64, String)> {
        let all = HERTZ | STOP | TEMPERATURE;
        for (name, bits) in [("validity now", self.now), ("validity since", self.since)] {
            if bits & !all != 0 {
                return Err((name, f64::from(bits), format!("a set of the bits {all}")));
            }
        }
        for (i, e) in self.excursions.iter().enumerate() {
            for v in [e.entered_at, e.entry_value, e.worst] {
                if !v.is_finite() {
                    return Err(("validity excursion", v, "a finite value".into()));
                }
            }
            if self.now & REASONS[i] != 0 && e.count == 0 {
                return Err((
                    "validity excursion count",
                    0.0,
                    "at least 1 for a reason that holds".into(),
                ));
            }
        }
        Ok(())
    }
}

/// A new excursion, for a warning: the reason, its entry and the range it left.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Warning {
    /// The reason's bit.
    pub reason: u8,
    /// The excursion.
    pub excursion: Excursion,
    /// The range's limit (m or K).
    pub limit: f64,
    /// Excursions of this reason entered since the last report (1 unless several came and
    /// went within it).
    pub new: u32,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = &self.excursion;
        let t = e.entered_at;
        match self.reason {
            HERTZ => write!(
                f,
                "t = {t:.6} s: the contact deflection {:.3e} m is beyond the range of the Hertz law, \
                 up to {:.3e} m (the deflection at contact_load_limit); worst so far {:.3e} m",
                e.entry_value, self.limit, e.worst
            ),
            STOP => write!(
                f,
                "t = {t:.6} s: the housing reached its stop: travel {:.3e} m beyond support_travel = {:.3e} m; \
                 worst so far {:.3e} m",
                e.entry_value, self.limit, e.worst
            ),
            _ => write!(
                f,
                "t = {t:.6} s: a temperature of {:.2} K is above the thermal model's range, up to \
                 temperature_limit = {:.2} K; worst so far {:.2} K",
                e.entry_value, self.limit, e.worst
            ),
        }?;
        if self.new > 1 {
            write!(f, " ({} excursions since the last report)", self.new)?;
        }
        f.write_str("; model_validity reports it")
    }
}

impl Monitor {
    /// The excursions entered since `counts` (the counts of [`Monitor::counts`] at the last
    /// report), one [`Warning`] per reason that had any.
    pub fn warnings_since(
        &self,
        limits: &Limits,
        counts: [u32; 3],
    ) -> impl Iterator<Item = Warning> + '_ {
        let limits = *limits;
        REASONS.iter().enumerate().filter_map(move |(i, &reason)| {
            let e = self.excursions[i];
            let new = e.count.saturating_sub(counts[i]);
            (new > 0).then_some(Warning {
                reason,
                excursion: e,
                limit: limits.of(reason),
                new,
            })
        })
    }

    /// Excursions entered so far per reason, in bit order.
    pub fn counts(&self) -> [u32; 3] {
        self.excursions.map(|e| e.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Limits {
        Limits {
            deflection: 1e-5,
            travel: 1e-4,
            temperature: 400.0,
        }
    }

    fn sample(t: f64, deflection: f64) -> Sample {
        Sample {
            t,
            deflection,
            travel: 0.0,
            temperature: 300.0,
        }
    }

    #[test]
    fn an_excursion_is_counted_once_from_entry_to_exit() {
        let (l, mut m) = (limits(), Monitor::default());
        m.sample(&l, &sample(0.0, 5e-6));
        assert_eq!((m.code(), m.counts()), (0, [0, 0, 0]));
        for (k, d) in [2e-5, 3e-5, 1.5e-5].iter().enumerate() {
            m.sample(&l, &sample(1.0 + k as f64, *d));
        }
        let e = m.excursion(HERTZ);
        assert_eq!(
            (e.count, e.entered_at, e.entry_value, e.worst),
            (1, 1.0, 2e-5, 3e-5)
        );
        assert_eq!((m.code(), m.now()), (HERTZ, HERTZ));
        m.sample(&l, &sample(4.0, 9e-6));
        assert_eq!((m.code(), m.now()), (HERTZ, 0), "held since the last point");
        m.begin_interval();
        assert_eq!(m.code(), 0);
        m.sample(&l, &sample(5.0, 2e-5));
        assert_eq!(m.excursion(HERTZ).count, 2);
        let w: Vec<_> = m.warnings_since(&l, [1, 0, 0]).collect();
        assert_eq!(w.len(), 1);
        assert_eq!((w[0].reason, w[0].new, w[0].limit), (HERTZ, 1, 1e-5));
        let text = w[0].to_string();
        assert!(
            text.contains("t = 5.000000 s") && text.contains("2.000e-5 m"),
            "{text}"
        );
        assert_eq!(m.warnings_since(&l, m.counts()).count(), 0);
    }

    #[test]
    fn several_reasons_are_a_bit_set() {
        let (l, mut m) = (limits(), Monitor::default());
        m.sample(
            &l,
            &Sample {
                t: 0.1,
                deflection: 2e-5,
                travel: 2e-4,
                temperature: 450.0,
            },
        );
        assert_eq!(m.code(), HERTZ | STOP | TEMPERATURE);
        assert_eq!(m.warnings_since(&l, [0; 3]).count(), 3);
        m.check().unwrap();
        let mut bad = m;
        bad.excursions[1].count = 0;
        assert!(bad.check().is_err());
    }

    #[test]
    fn the_default_valid_deflection_is_the_elastic_limit_of_the_default_contact() {
        let p = PlantParams::default();
        let d = valid_deflection(&p);
        assert!((d - 5.74e-5).abs() < 0.01e-5, "{d}");
        // The point contact of steel (E* = 114.3 GPa) with the default stiffness reaches the
        // 4.2 GPa of the static load rating at contact_load_limit.
        let e_star = 208e9 / (2.0 * (1.0 - 0.09));
        let radius = (3.0 * p.contact_stiffness / (4.0 * e_star)).powi(2);
        let pressure = (6.0 * p.contact_load_limit * e_star * e_star
            / (core::f64::consts::PI.powi(3) * radius * radius))
            .cbrt();
        assert!((pressure - 4.2e9).abs() < 0.01e9, "{pressure}");
    }
}
