//! The short analyses: per-sample contact tracking against the current bore geometry, which
//! gives the `touchdown` flag and the classes whose physical evidence is short (see
//! `docs/model.md`, section "Early decisions").
//!
//! Every accepted sample gives `q = r²/R_local²`, the squared radius about the estimated bore
//! centre over the squared local bore radius. Its mean over the latest `m` samples, less the
//! noise's share `2σ²/R²` (exact for white noise: `E r² = s² + 2σ²`), is tested against two
//! thresholds a gap `g` below and `2·max(g, FLIGHT_DEPTH)` below the wall, `q = 1`:
//!
//! * **contact** when the mean is at least `1 − g`;
//! * **flight** when it is at most `1 − 2·max(g, FLIGHT_DEPTH)`.
//!
//! The gap and `m` follow from the noise `σ_u = σ/R` (per axis): the standard deviation of
//! `q` near the wall is `2σ_u`, and both thresholds stand [`SEPARATION`] standard deviations of
//! the mean clear of the wall and of each other. Noise-free the gap is `1 − contact_ratio²`
//! and `m = 1`: contact is seen at the sample that touches. Under noise `m` grows (at most
//! [`FAST_SPAN`] of a second while the gap can stay at its noise-free value), then the gap
//! (at most [`MAX_GAP`]), then `m` again, up to a quarter of a pendulum period.
//!
//! The noise is estimated from second differences, `E|Δ²z|² = 12σ²` for white noise per
//! axis, over blocks that double from [`FIRST_NOISE_BLOCK`] samples to a quarter pendulum
//! period: it is known after a few samples, long before the first analysis window has filled.
//! A fast whirl adds its own curvature to the second differences, so once the window has been
//! analysed the smaller of this and the spectral noise floor is used.
//!
//! The contact direction is tracked in octants (no trigonometry): the signed count of octant
//! boundaries crossed, `turn`, and its range since the last flight, the contact run.

use orbit_class::OrbitClass;
use serde::{Deserialize, Serialize};

use crate::bore::BoreState;
use crate::settings::Settings;

/// Standard deviations of the mean of `q` between each threshold and what it must not be
/// confused with (the wall, a levitated orbit): 6 gives a false alarm below 1e-9 per sample.
pub const SEPARATION: f64 = 6.0;
/// Largest gap below the wall at which contact is still taken, in `q = r²/R²`: `1 − 0.8²`,
/// a radius of 0.8 R. A levitated orbit stays within 0.5 R of the magnetic centre, which sits
/// within 0.15 R of the bore centre: 0.65 R at most, `q ≤ 0.42`.
pub const MAX_GAP: f64 = 0.36;
/// Smallest half-depth of the flight threshold below the wall, in `q`: a flight is a mean `q`
/// of at most `1 − 2·0.2 = 0.6`, a radius 22.5 % of the clearance inside the wall. That is
/// deeper than a sensor ripple, runout or gain error of up to 10 %, and than the dip of a
/// whirl on an orbit up to 0.15 c off the estimated centre (a yielding support, a bore
/// estimate not yet settled), which bring the radius 10–15 % inside the wall once a turn.
pub const FLIGHT_DEPTH: f64 = 0.2;
/// Longest averaging, s, while the gap can stay at its noise-free value: the contact of a
/// journal arriving at the wall must be seen within a millisecond.
pub const FAST_SPAN: f64 = 0.5e-3;
/// Samples of the first noise estimate; the blocks double from there.
pub const FIRST_NOISE_BLOCK: usize = 6;
/// Octant boundaries the contact direction must cross, one way, in one contact run, for a
/// full rub: at least seven octants (315°) of travel, so the contact has been over the top of
/// the bore, where only a whirl can stay in contact, and nearly round it.
pub const FULL_RUB_OCTANTS: i32 = 8;
/// Largest range of the contact direction, in octant boundaries, over a contact run that is
/// taken as a pendulum: at most 225°, more than the ±90° any swing in contact can reach, and
/// less than the travel of a whirl at the pendulum frequency over half a pendulum period (π).
pub const PENDULUM_OCTANTS: i32 = 4;
/// Standard errors of the travel's mean `q` within which a full rub's travel must stand at the
/// wall. A miss only delays a true whirl (the test is repeated at every sample of its travel);
/// what it must reject is a journal thrown round the bore whose shallow flights pass the
/// per-sample contact test under noise.
pub const WALL_SIGMAS: f64 = 3.0;
/// Largest shortfall of the mean `q` over a full rub's travel below the wall: a mean radius
/// 1 % inside it. In sustained contact the radius is the wall's or beyond (the contact
/// deflection), and over a whole turn the gain errors, runout and a centre offset of the
/// sensors average out of `q` to a few 0.1 %; flights averaging more than 1 % are bouncing.
pub const TRAVEL_GAP: f64 = 0.02;
/// A turn back of the direction by this many octant boundaries (90°) ends a one-way travel:
/// the end of a swing. Noise dithering across one boundary never reaches it.
pub const REVERSAL_OCTANTS: i32 = 2;

/// A move of the bore geometry (centre plus radius, clearances) after which the impacts seen
/// so far are forgotten: a tenth of the shallowest flight.
pub const GEOMETRY_MOVE: f64 = 0.02;

/// What the short analyses decide, and how strongly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct EarlyVerdict {
    pub class: OrbitClass,
    /// A strong verdict (a full rub over the top, repeated impacts) holds against the window;
    /// a weak one (the onset of contact, a swing that has lasted half a period) only while the
    /// window has not seen the touchdown.
    pub strong: bool,
    pub confidence: f64,
    /// Samples since the evidence began (the travel, the first impact of the episode, the
    /// contact run, the touchdown): once an analysis window has seen all of it, the window
    /// decides.
    pub age: u64,
}

/// Thresholds derived from the noise, in `q`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Thresholds {
    /// Samples averaged.
    m: usize,
    /// Noise share `2σ²/R²` taken off the mean.
    bias: f64,
    contact: f64,
    flight: f64,
}

/// The state of the short analyses (part of the detector's [`State`](super::State)).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Early {
    /// `q` of the latest samples (a ring of `capacity` values).
    ring: Vec<f64>,
    head: usize,
    filled: usize,
    /// Sum of the latest `th.m` values of the ring.
    sum: f64,
    th: Thresholds,
    /// The latest two samples, clearances (for the second differences).
    prev: [(f64, f64); 2],
    /// Second differences of the current noise block: Σ|Δ²z|² and their count.
    d2_sum: f64,
    d2_count: usize,
    block: usize,
    /// Noise variance per axis from the second differences, clearances²; None before the first
    /// block.
    noise_d2: Option<f64>,
    /// Noise variance per axis from the latest analysis, clearances².
    noise_window: Option<f64>,
    touchdown: bool,
    /// Samples since the latest contact sample.
    since_contact: u64,
    in_contact: bool,
    /// A flight since the latest contact sample.
    flew: bool,
    /// The radius has gone beyond the wall, by as much as a flight goes inside it, since the
    /// latest flight: the journal does not sit on a wall there (a whirl on a yielding support,
    /// an orbit about another centre), so the next dip is no bouncing flight.
    beyond: bool,
    /// Samples of the contact run (since the first contact after the latest flight); 0 when
    /// none.
    run: u64,
    /// Samples of the contact run out of contact (neither contact nor flight).
    gaps: u64,
    octant: u8,
    /// Octant boundaries crossed, counter-clockwise positive.
    turn: i32,
    /// Where the current one-way travel of the direction began, and how far it has got; a
    /// turn back by [`REVERSAL_OCTANTS`] starts a new one from the furthest point.
    anchor: i32,
    peak: i32,
    /// Sample number at which the travel last got further; a travel that stalls for a quarter
    /// pendulum period (a whirl at the pendulum frequency crosses a boundary every eighth) ends.
    peak_at: u64,
    /// Sample number at which the current one-way travel began, and the sum of `q` (less the
    /// noise's share) and the number of samples since.
    anchor_at: u64,
    travel_sum: f64,
    travel_n: u64,
    run_min: i32,
    run_max: i32,
    /// Sample number of the latest impact (contact after a flight).
    last_impact: Option<u64>,
    /// An impact has been seen since the touchdown (the journal arrived from a flight).
    impacted: bool,
    /// Impacts in the current bouncing episode (each within a pendulum period of the last),
    /// and the sample number of its first.
    impacts: u32,
    episode_at: u64,
    /// Sample numbers of the start of the contact run and of the touchdown.
    run_at: u64,
    onset_at: u64,
    samples: u64,
}

/// The pendulum period of the settings, samples.
#[inline]
fn period(s: &Settings) -> f64 {
    s.sample_rate / s.pendulum_frequency
}

/// Octant of the direction `(u, v)`, counter-clockwise from +u.
#[inline]
fn octant(u: f64, v: f64) -> u8 {
    let flat = u.abs() >= v.abs();
    match (u >= 0.0, v >= 0.0, flat) {
        (true, true, true) => 0,
        (true, true, false) => 1,
        (false, true, false) => 2,
        (false, true, true) => 3,
        (false, false, true) => 4,
        (false, false, false) => 5,
        (true, false, false) => 6,
        (true, false, true) => 7,
    }
}

impl Early {
    /// The state for the settings: a ring of a quarter pendulum period (at least the fast span
    /// and 4 samples).
    pub fn new(s: &Settings) -> Early {
        Early::with_ring(vec![0.0; Self::capacity(s)])
    }

    fn capacity(s: &Settings) -> usize {
        let quarter = (0.25 * period(s)).ceil();
        let fast = (FAST_SPAN * s.sample_rate).ceil();
        let cap = quarter.max(fast).max(4.0);
        if cap.is_finite() {
            (cap as usize).min(s.window_len)
        } else {
            s.window_len
        }
    }

    /// Back to the state of [`new`](Self::new), without allocating.
    pub fn reset(&mut self) {
        let mut ring = core::mem::take(&mut self.ring);
        ring.fill(0.0);
        *self = Early::with_ring(ring);
    }

    fn with_ring(ring: Vec<f64>) -> Early {
        Early {
            ring,
            head: 0,
            filled: 0,
            sum: 0.0,
            th: Thresholds {
                m: 1,
                bias: 0.0,
                contact: f64::MAX,
                flight: f64::MIN,
            },
            prev: [(0.0, 0.0); 2],
            d2_sum: 0.0,
            d2_count: 0,
            block: FIRST_NOISE_BLOCK,
            noise_d2: None,
            noise_window: None,
            touchdown: false,
            since_contact: 0,
            in_contact: false,
            flew: false,
            beyond: false,
            run: 0,
            gaps: 0,
            octant: 0,
            turn: 0,
            anchor: 0,
            peak: 0,
            peak_at: 0,
            anchor_at: 0,
            travel_sum: 0.0,
            travel_n: 0,
            run_min: 0,
            run_max: 0,
            last_impact: None,
            impacted: false,
            impacts: 0,
            episode_at: 0,
            run_at: 0,
            onset_at: 0,
            samples: 0,
        }
    }

    /// Checks a restored state against the settings.
    pub fn check(&self, s: &Settings) -> Result<(), String> {
        let cap = Self::capacity(s);
        if self.ring.len() != cap || self.head >= cap || self.filled > cap {
            return Err(format!(
                "short-analysis ring of {} samples (head {}, filled {}), expected {cap}",
                self.ring.len(),
                self.head,
                self.filled
            ));
        }
        if self.th.m == 0 || self.th.m > cap || self.octant > 7 {
            return Err(format!(
                "short-analysis mean over {} samples (octant {}), expected 1 to {cap} (0 to 7)",
                self.th.m, self.octant
            ));
        }
        let times = [
            self.peak_at,
            self.anchor_at,
            self.episode_at,
            self.run_at,
            self.onset_at,
            self.last_impact.unwrap_or(0),
        ];
        if times.iter().any(|&t| t > self.samples) {
            return Err(format!(
                "short-analysis sample numbers {times:?} beyond the {} samples seen",
                self.samples
            ));
        }
        if self.ring.iter().any(|v| !v.is_finite()) || !self.sum.is_finite() {
            return Err("non-finite value in the short-analysis ring".into());
        }
        Ok(())
    }

    /// Forgets the impacts seen so far (the bore geometry they were measured against moved).
    pub fn forget_impacts(&mut self) {
        self.impacts = 0;
        self.last_impact = None;
    }

    /// Whether the rotor has touched down (see the module documentation).
    pub fn touchdown(&self) -> bool {
        self.touchdown
    }

    /// The noise variance per axis from the latest analysis, m² (so that a fast whirl's
    /// curvature does not inflate the estimate).
    pub fn set_window_noise(&mut self, variance: f64, s: &Settings) {
        let inv_c = 1.0 / s.clearance;
        self.noise_window = Some(variance * inv_c * inv_c);
    }

    /// The noise variance per axis the thresholds use, clearances².
    fn noise(&self) -> Option<f64> {
        match (self.noise_d2, self.noise_window) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Thresholds from the noise and the bore radius (clearances).
    fn thresholds(&self, s: &Settings, radius: f64) -> Thresholds {
        let cap = self.ring.len();
        let var = self.noise().unwrap_or(0.0) / (radius * radius);
        let spread = SEPARATION * 2.0 * var.sqrt();
        let wall_gap = (1.0 - s.contact_ratio * s.contact_ratio).max(1e-3);
        let fast = ((FAST_SPAN * s.sample_rate).ceil() as usize).clamp(1, cap);
        let need = |gap: f64| (spread / gap).powi(2).ceil().max(1.0);
        let m = if need(wall_gap) <= fast as f64 {
            need(wall_gap) as usize
        } else {
            (need(MAX_GAP).min(cap as f64) as usize).max(fast)
        };
        let gap = wall_gap.max(spread / (m as f64).sqrt());
        Thresholds {
            m,
            bias: 2.0 * var,
            contact: 1.0 - gap,
            flight: 1.0 - 2.0 * gap.max(FLIGHT_DEPTH),
        }
    }

    /// One accepted sample `(x, y)`, m, measured against `bore`.
    #[inline]
    pub fn push(&mut self, x: f64, y: f64, bore: &BoreState, s: &Settings) {
        let inv_c = 1.0 / s.clearance;
        let (xc, yc) = (x * inv_c, y * inv_c);
        self.samples += 1;
        if self.samples > 2 {
            let ex = xc - 2.0 * self.prev[0].0 + self.prev[1].0;
            let ey = yc - 2.0 * self.prev[0].1 + self.prev[1].1;
            self.d2_sum += ex * ex + ey * ey;
            self.d2_count += 1;
        }
        self.prev[1] = self.prev[0];
        self.prev[0] = (xc, yc);
        let (cu, cv) = bore.centre();
        let (u, v) = (xc - cu, yc - cv);
        let r2 = u * u + v * v;
        let q = if r2 > 0.0 {
            let rl = bore.local_radius(u, v);
            r2 / (rl * rl)
        } else {
            0.0
        };
        // The mean of the latest m values of q.
        let cap = self.ring.len();
        let m = self.th.m;
        if self.filled >= m {
            let k = self.head + cap - m;
            self.sum -= self.ring[if k >= cap { k - cap } else { k }];
        }
        self.sum += q;
        self.ring[self.head] = q;
        self.head = if self.head + 1 == cap {
            0
        } else {
            self.head + 1
        };
        self.filled = (self.filled + 1).min(cap);
        if self.d2_count >= self.block {
            self.update_noise(s, bore.radius());
        }
        let o = octant(u, v);
        let step = (i32::from(o) - i32::from(self.octant)).rem_euclid(8);
        self.turn += match step {
            0..=3 => step,
            5..=7 => step - 8,
            _ => 0, // half a turn in one sample: the direction is ambiguous
        };
        self.octant = o;
        let period = period(s);
        self.follow_travel(period);
        self.travel_sum += q - self.th.bias;
        self.travel_n += 1;
        if self.noise_d2.is_none() || self.filled < self.th.m {
            return;
        }
        let mean = self.sum / self.th.m as f64 - self.th.bias;
        let beyond = mean >= 2.0 - self.th.flight;
        self.track(
            mean >= self.th.contact,
            mean <= self.th.flight,
            beyond,
            period,
            s,
        );
    }

    /// The one-way travel of the direction: its furthest point, and a new travel from there
    /// when the direction has turned back or stalled.
    fn follow_travel(&mut self, period: f64) {
        let dir = (self.peak - self.anchor).signum();
        let further = self.turn - self.peak;
        let stall = 0.25 * period;
        if further != 0 && (dir == 0 || further * dir > 0) {
            self.peak = self.turn;
            self.peak_at = self.samples;
        } else if (self.peak - self.turn).abs() >= REVERSAL_OCTANTS
            || (self.samples - self.peak_at) as f64 > stall
        {
            self.anchor = self.peak;
            self.anchor_at = self.peak_at;
            self.peak = self.turn;
            self.peak_at = self.samples;
            self.travel_sum = 0.0;
            self.travel_n = 0;
        }
    }

    /// Ends a noise block: the estimate from its second differences (averaged with the
    /// previous block's once there is one), the thresholds, and the mean over the new `m`
    /// summed afresh.
    fn update_noise(&mut self, s: &Settings, radius: f64) {
        let block = self.d2_sum / (12.0 * self.d2_count as f64);
        self.noise_d2 = Some(match self.noise_d2 {
            Some(old) => 0.5 * (old + block),
            None => block,
        });
        self.d2_sum = 0.0;
        self.d2_count = 0;
        self.block = (2 * self.block).min(self.ring.len().max(FIRST_NOISE_BLOCK));
        self.retune(s, radius);
    }

    /// New thresholds from the current noise estimates, and the mean summed afresh.
    pub fn retune(&mut self, s: &Settings, radius: f64) {
        self.th = self.thresholds(s, radius);
        let cap = self.ring.len();
        let n = self.th.m.min(self.filled);
        self.sum = (1..=n)
            .map(|k| self.ring[(self.head + cap - k) % cap])
            .sum();
    }

    /// The contact state machine for one sample.
    fn track(&mut self, contact: bool, flight: bool, beyond: bool, period: f64, s: &Settings) {
        let n = self.samples;
        if contact {
            if !self.in_contact && (!self.touchdown || self.flew) {
                // A contact run starts: after a flight it is an impact.
                self.anchor = self.turn;
                self.peak = self.turn;
                self.peak_at = n;
                self.anchor_at = n;
                self.travel_sum = 0.0;
                self.travel_n = 0;
                self.run_at = n;
                self.run_min = self.turn;
                self.run_max = self.turn;
                self.run = 0;
                self.gaps = 0;
                if self.flew {
                    let recent = self.last_impact.is_some_and(|t| ((n - t) as f64) <= period);
                    if recent {
                        self.impacts += 1;
                    } else {
                        self.impacts = 1;
                        self.episode_at = n;
                    }
                    self.last_impact = Some(n);
                    self.impacted = true;
                }
                if !self.touchdown {
                    self.touchdown = true;
                    self.onset_at = n;
                }
            }
            self.since_contact = 0;
            self.flew = false;
        } else {
            self.since_contact += 1;
            if flight {
                if !self.flew && self.beyond {
                    // Bouncing sits on the wall between flights, never beyond it.
                    self.forget_impacts();
                }
                self.flew = true;
                self.beyond = false;
            }
            if self.touchdown && self.since_contact >= s.window_len as u64 {
                // A whole analysis window without contact: back to levitation.
                self.touchdown = false;
                self.impacted = false;
                self.forget_impacts();
                self.run = 0;
            }
        }
        self.beyond |= beyond;
        self.in_contact = contact;
        if self.touchdown && !self.flew {
            self.run += 1;
            self.gaps += u64::from(!contact);
            self.run_min = self.run_min.min(self.turn);
            self.run_max = self.run_max.max(self.turn);
        }
    }

    /// Whether the mean `q` over the one-way travel stands at the wall: within [`TRAVEL_GAP`],
    /// or [`WALL_SIGMAS`] standard errors of the travel's mean, of 1. Under noise the
    /// per-sample thresholds let shallow flights pass as contact; a journal thrown round the
    /// bore from impact to impact still sits well inside the wall on average.
    fn on_the_wall_while_travelling(&self) -> bool {
        let n = self.travel_n.max(1) as f64;
        let spread = WALL_SIGMAS * 2.0 * self.noise().unwrap_or(0.0).sqrt() / n.sqrt();
        self.travel_sum / n >= 1.0 - TRAVEL_GAP.max(spread)
    }

    /// What the short analyses decide now; None before touchdown.
    pub fn verdict(&self, s: &Settings) -> Option<EarlyVerdict> {
        if !self.touchdown {
            return None;
        }
        let period = period(s);
        let n = self.samples;
        // Sustained contact: a run without flights, in contact nine samples in ten (the share at
        // which the orbit classes call contact sustained).
        let in_run = self.run > 0 && !self.flew && 10 * self.gaps <= self.run;
        let travel = (self.peak - self.anchor).abs();
        if in_run && travel >= FULL_RUB_OCTANTS && self.on_the_wall_while_travelling() {
            return Some(EarlyVerdict {
                class: OrbitClass::FullRub,
                strong: true,
                confidence: (f64::from(travel) / 8.0).min(1.0),
                age: n - self.anchor_at,
            });
        }
        let within = |t: u64| ((n - t) as f64) <= period;
        if self.impacts >= 2 && self.last_impact.is_some_and(within) {
            return Some(EarlyVerdict {
                class: OrbitClass::RubBouncing,
                strong: true,
                confidence: 1.0 - 0.5f64.powi(self.impacts as i32),
                age: n - self.episode_at,
            });
        }
        let run = self.run as f64;
        // Only for a journal that has not arrived by impacts: after a drop, sustained contact
        // for half a period cannot be told from chatter whose flights are too shallow to see.
        if !self.impacted
            && in_run
            && run >= 0.5 * period
            && self.run_max - self.run_min <= PENDULUM_OCTANTS
        {
            return Some(EarlyVerdict {
                class: OrbitClass::Pendulum,
                strong: false,
                confidence: (0.5 + 0.5 * run / period).min(1.0),
                age: n - self.run_at,
            });
        }
        // Touched down, and neither sustained contact nor repeated impacts yet.
        Some(EarlyVerdict {
            class: OrbitClass::RubBouncing,
            strong: false,
            confidence: 0.5,
            age: n - self.onset_at,
        })
    }
}

#[cfg(test)]
mod tests;
