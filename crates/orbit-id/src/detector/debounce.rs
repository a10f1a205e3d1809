//! The debounce of the reported class (see `docs/model.md`, section "The identifier",
//! subsection "Classification and debounce").

use orbit_class::OrbitClass;
use serde::{Deserialize, Serialize};

/// The class that is winning against the reported one, and for how many analyses in a row.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub(super) struct Debounce {
    candidate: OrbitClass,
    streak: u32,
}

impl Debounce {
    /// One analysis with class `raw` while `class` is reported: returns the class to report.
    /// A new class must win `k` consecutive analyses; a win of the reported class clears the
    /// streak.
    pub fn update(&mut self, class: OrbitClass, raw: OrbitClass, k: u32) -> OrbitClass {
        if raw == class {
            self.candidate = raw;
            self.streak = 0;
            return class;
        }
        if raw == self.candidate {
            self.streak += 1;
        } else {
            self.candidate = raw;
            self.streak = 1;
        }
        if self.streak >= k {
            self.streak = 0;
            raw
        } else {
            class
        }
    }
}
