//! Orbit responses of a horizontal rotor that has dropped onto its touchdown bearings (TDB).
//!
//! The integer codes are part of the public interface of both FMUs (`orbit_class` of
//! OrbitIdentifier, `orbit_truth` of RotorTdb) and of the command-line tool, so they never change.
//! [`score`] scores an identified class sequence against the truth (accuracy, latency) with the
//! definitions of docs/validation.md, for every Rust test and tool that does.
#![forbid(unsafe_code)]

use core::fmt;

pub mod score;

use serde::{Deserialize, Serialize};

/// One of the orbit responses of a rotor during a touchdown, or none.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Serialize, Deserialize,
)]
#[repr(i32)]
pub enum OrbitClass {
    /// The rotor is not on the touchdown bearing (levitated, or still falling).
    #[default]
    NoTouchdown = 0,
    /// Combined rub and bouncing: impacts, separations, flights and new impacts.
    RubBouncing = 1,
    /// Pendulum vibration: permanent contact, swinging on an arc at the bottom of the bore.
    Pendulum = 2,
    /// Full rub: permanent contact travelling all the way round the bore (whirl).
    FullRub = 3,
}

impl OrbitClass {
    /// All classes, in code order.
    pub const ALL: [OrbitClass; 4] = [
        OrbitClass::NoTouchdown,
        OrbitClass::RubBouncing,
        OrbitClass::Pendulum,
        OrbitClass::FullRub,
    ];

    /// The integer code used by the FMU interfaces.
    pub const fn code(self) -> i32 {
        self as i32
    }

    /// The class with the given code, if there is one.
    pub const fn from_code(code: i32) -> Option<Self> {
        match code {
            0 => Some(OrbitClass::NoTouchdown),
            1 => Some(OrbitClass::RubBouncing),
            2 => Some(OrbitClass::Pendulum),
            3 => Some(OrbitClass::FullRub),
            _ => None,
        }
    }

    /// A short machine-friendly name (`none`, `bouncing`, `pendulum`, `full_rub`).
    pub const fn name(self) -> &'static str {
        match self {
            OrbitClass::NoTouchdown => "none",
            OrbitClass::RubBouncing => "bouncing",
            OrbitClass::Pendulum => "pendulum",
            OrbitClass::FullRub => "full_rub",
        }
    }

    /// A human-readable description.
    pub const fn description(self) -> &'static str {
        match self {
            OrbitClass::NoTouchdown => "no touchdown",
            OrbitClass::RubBouncing => "combined rub and bouncing",
            OrbitClass::Pendulum => "pendulum vibration",
            OrbitClass::FullRub => "full rub",
        }
    }
}

impl fmt::Display for OrbitClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.description())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for c in OrbitClass::ALL {
            assert_eq!(OrbitClass::from_code(c.code()), Some(c));
        }
        assert_eq!(OrbitClass::from_code(4), None);
        assert_eq!(OrbitClass::from_code(-1), None);
    }

    #[test]
    fn codes_are_the_interface_values() {
        assert_eq!(OrbitClass::NoTouchdown.code(), 0);
        assert_eq!(OrbitClass::RubBouncing.code(), 1);
        assert_eq!(OrbitClass::Pendulum.code(), 2);
        assert_eq!(OrbitClass::FullRub.code(), 3);
    }
}
