//! The plant's own orbit truth, decided from its contact physics over a trailing window.
//!
//! # Rule
//!
//! The trailing window of length `truth_window` (default 0.1 s, about three pendulum periods
//! of the reference machine and tens of whirl turns) is kept as `TRUTH_BINS` bins in a ring
//! buffer. After every accepted integrator step (or every part of a step between communication
//! points read inside it) its duration, its time in contact (trapezoidal in the contact
//! indicator at its ends) and, when it ends in contact, the *unwrapped* contact angle are added
//! to the bin of its midpoint. Then
//!
//! - no contact at all in the window → `NoTouchdown` (0);
//! - contact duty (time in contact / window time) below `truth_duty_threshold` (default 0.9)
//!   → `RubBouncing` (1): the rotor separates and flies between impacts;
//! - otherwise the contact is permanent; if the contact angle sampled in contact spans at
//!   least `truth_whirl_turns` full turns (default 1, i.e. 2π) within the window, the contact
//!   travels round the bore → `FullRub` (3), else it stays on a bounded arc → `Pendulum` (2).
//!
//! Spectra of `x` are never used, so the identifier is validated against independent truth.
//! The signed net angle travel is also kept, so the whirl direction is known (negative:
//! backward whirl). See `docs/model.md`, section "Truth".
//!
//! `TruthRule` holds what the parameters fix (bin width, thresholds), `TruthWindow` the
//! bins that fill as the plant steps. The window keeps the sums over its older bins (all but
//! the newest), taken again only when the newest bin moves on, so that its statistics cost a
//! combination of two bins however often they are read; they are bit for bit the walk over
//! all bins from the oldest.

use orbit_class::OrbitClass;
use serde::{Deserialize, Serialize};

/// Number of bins of the trailing window.
pub const TRUTH_BINS: usize = 100;

#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Bin {
    time: f64,
    contact_time: f64,
    angle_min: f64,
    angle_max: f64,
    first_angle: f64,
    last_angle: f64,
    has_angle: bool,
}

/// Statistics of the trailing window.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WindowStats {
    /// Time covered by the window \[s\].
    pub time: f64,
    /// Time in contact within it \[s\].
    pub contact_time: f64,
    /// Contact duty \[-\].
    pub duty: f64,
    /// Span (max − min) of the unwrapped contact angle sampled in contact \[rad\].
    pub angle_span: f64,
    /// Net travel of the contact angle (last − first sample in contact) \[rad\]; negative for
    /// backward whirl.
    pub angle_travel: f64,
}

/// The rule: the window's bin width and the two thresholds, from the parameters.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TruthRule {
    bin_width: f64,
    duty_threshold: f64,
    whirl_span: f64,
}

impl TruthRule {
    /// The rule for a window of `window` s, the duty threshold and the whirl turns.
    pub fn new(window: f64, duty_threshold: f64, whirl_turns: f64) -> Self {
        TruthRule {
            bin_width: window / TRUTH_BINS as f64,
            duty_threshold,
            whirl_span: whirl_turns * core::f64::consts::TAU,
        }
    }

    /// The orbit class from window statistics already computed by [`TruthWindow::stats`].
    pub fn classify(&self, s: &WindowStats) -> OrbitClass {
        if s.contact_time <= 0.0 {
            OrbitClass::NoTouchdown
        } else if s.duty < self.duty_threshold {
            OrbitClass::RubBouncing
        } else if s.angle_span >= self.whirl_span {
            OrbitClass::FullRub
        } else {
            OrbitClass::Pendulum
        }
    }
}

/// The trailing window: a ring of `TRUTH_BINS` bins, `current` the index of the newest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(from = "SavedWindow")]
pub(crate) struct TruthWindow {
    bins: Vec<Bin>,
    current: i64,
    /// The bins but the newest, summed from the oldest (rebuilt from the bins, not saved).
    #[serde(skip)]
    older: Sums,
}

/// What a saved window holds.
#[derive(Deserialize)]
struct SavedWindow {
    #[serde(deserialize_with = "exactly_the_bins")]
    bins: Vec<Bin>,
    current: i64,
}

impl From<SavedWindow> for TruthWindow {
    fn from(w: SavedWindow) -> TruthWindow {
        let mut window = TruthWindow {
            bins: w.bins,
            current: w.current,
            older: Sums::default(),
        };
        window.rebuild();
        window
    }
}

/// Running sums over bins taken from the oldest.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Sums {
    time: f64,
    contact_time: f64,
    lo: f64,
    hi: f64,
    first: Option<f64>,
    last: f64,
}

impl Default for Sums {
    fn default() -> Self {
        Sums {
            time: 0.0,
            contact_time: 0.0,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
            first: None,
            last: 0.0,
        }
    }
}

impl Sums {
    /// The sums with bin `b` (newer than all before) added.
    #[inline]
    fn add(mut self, b: &Bin) -> Sums {
        self.time += b.time;
        self.contact_time += b.contact_time;
        if b.has_angle {
            self.lo = self.lo.min(b.angle_min);
            self.hi = self.hi.max(b.angle_max);
            if self.first.is_none() {
                self.first = Some(b.first_angle);
            }
            self.last = b.last_angle;
        }
        self
    }
}

/// Decodes the bins, refusing any other number than `TRUTH_BINS` (the ring is indexed modulo
/// that).
fn exactly_the_bins<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Bin>, D::Error> {
    let bins = Vec::<Bin>::deserialize(d)?;
    if bins.len() != TRUTH_BINS {
        let expected = format!("the {TRUTH_BINS} bins of the truth window");
        return Err(serde::de::Error::invalid_length(
            bins.len(),
            &expected.as_str(),
        ));
    }
    Ok(bins)
}

impl TruthWindow {
    /// An empty window.
    pub fn new() -> Self {
        TruthWindow {
            bins: vec![Bin::default(); TRUTH_BINS],
            current: 0,
            older: Sums::default(),
        }
    }

    /// Takes the sums over the older bins again (after the newest bin moved on, or after
    /// decoding).
    pub fn rebuild(&mut self) {
        let mut s = Sums::default();
        for k in (1..TRUTH_BINS as i64).rev() {
            s = s.add(&self.bins[self.ring(self.current - k)]);
        }
        self.older = s;
    }

    /// The ring position of bin index `i`.
    #[inline]
    fn ring(&self, i: i64) -> usize {
        i.rem_euclid(TRUTH_BINS as i64) as usize
    }

    /// Adds one accepted step: midpoint time, duration, time in contact and the unwrapped
    /// contact angle at its end if it ends in contact.
    pub fn record(
        &mut self,
        rule: &TruthRule,
        t_mid: f64,
        dt: f64,
        contact_dt: f64,
        angle: Option<f64>,
    ) {
        let idx = (t_mid / rule.bin_width).floor() as i64;
        if idx > self.current {
            let gap = (idx - self.current).min(TRUTH_BINS as i64);
            for k in 0..gap {
                let j = self.ring(idx - k);
                self.bins[j] = Bin::default();
            }
            self.current = idx;
            self.rebuild();
        }
        let j = self.ring(self.current);
        let b = &mut self.bins[j];
        b.time += dt;
        b.contact_time += contact_dt;
        if let Some(a) = angle {
            if b.has_angle {
                b.angle_min = b.angle_min.min(a);
                b.angle_max = b.angle_max.max(a);
            } else {
                b.angle_min = a;
                b.angle_max = a;
                b.first_angle = a;
                b.has_angle = true;
            }
            b.last_angle = a;
        }
    }

    /// Checks a decoded window at time `t` under `rule`: every bin finite, the newest bin not
    /// ahead of `t`. Gives the name, value and expectation of what does not fit.
    pub fn check(&self, rule: &TruthRule, t: f64) -> Result<(), (&'static str, f64, String)> {
        let now = (t / rule.bin_width).floor();
        if !(self.current >= 0 && self.current as f64 <= now) {
            return Err((
                "truth window bin",
                self.current as f64,
                format!("a bin from 0 to {now}, the bin of t = {t} s"),
            ));
        }
        for b in &self.bins {
            let sums = [
                b.time,
                b.contact_time,
                b.angle_min,
                b.angle_max,
                b.first_angle,
                b.last_angle,
            ];
            for v in sums {
                if !v.is_finite() {
                    return Err(("truth window sum", v, "a finite value".into()));
                }
            }
        }
        Ok(())
    }

    /// The statistics of the window: the older bins' sums and the newest bin.
    #[inline]
    pub fn stats(&self) -> WindowStats {
        self.older.add(&self.bins[self.ring(self.current)]).into()
    }

    /// The statistics walked over every bin from the oldest (what [`TruthWindow::stats`]
    /// must equal).
    #[cfg(test)]
    fn walked_stats(&self) -> WindowStats {
        (0..TRUTH_BINS as i64)
            .rev()
            .fold(Sums::default(), |s, k| {
                s.add(&self.bins[self.ring(self.current - k)])
            })
            .into()
    }
}

impl From<Sums> for WindowStats {
    fn from(all: Sums) -> WindowStats {
        let mut s = WindowStats {
            time: all.time,
            contact_time: all.contact_time,
            ..WindowStats::default()
        };
        if s.time > 0.0 {
            s.duty = (s.contact_time / s.time).clamp(0.0, 1.0);
        }
        if let Some(f) = all.first {
            s.angle_span = all.hi - all.lo;
            s.angle_travel = all.last - f;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Truth {
        rule: TruthRule,
        window: TruthWindow,
    }

    impl Truth {
        fn classify(&self) -> OrbitClass {
            self.rule.classify(&self.window.stats())
        }

        fn stats(&self) -> WindowStats {
            self.window.stats()
        }
    }

    fn feed(w: &mut Truth, t0: f64, t1: f64, dt: f64, f: impl Fn(f64) -> (bool, f64)) {
        let mut t = t0;
        while t < t1 {
            let (c, a) = f(t + dt);
            let contact_dt = if c { dt } else { 0.0 };
            w.window
                .record(&w.rule, t + 0.5 * dt, dt, contact_dt, c.then_some(a));
            assert_eq!(w.window.stats(), w.window.walked_stats(), "t = {t}");
            t += dt;
        }
    }

    #[test]
    fn rule_on_synthetic_histories() {
        let mut w = Truth {
            rule: TruthRule::new(0.1, 0.9, 1.0),
            window: TruthWindow::new(),
        };
        assert_eq!(w.classify(), OrbitClass::NoTouchdown);
        feed(&mut w, 0.0, 0.2, 1e-4, |_| (false, 0.0));
        assert_eq!(w.classify(), OrbitClass::NoTouchdown);
        // Contact half of the time: bouncing.
        feed(&mut w, 0.2, 0.4, 1e-4, |t| {
            ((t * 100.0).fract() < 0.5, -1.5)
        });
        assert_eq!(w.classify(), OrbitClass::RubBouncing);
        // Permanent contact swinging ±0.3 rad at 30 Hz: pendulum.
        feed(&mut w, 0.4, 0.6, 1e-4, |t| {
            (
                true,
                -core::f64::consts::FRAC_PI_2 + 0.3 * (188.0 * t).sin(),
            )
        });
        assert_eq!(w.classify(), OrbitClass::Pendulum);
        // Contact travelling backward at 200 Hz: full rub with negative travel.
        feed(&mut w, 0.6, 0.8, 1e-4, |t| (true, -1256.0 * t));
        assert_eq!(w.classify(), OrbitClass::FullRub);
        assert!(w.stats().angle_travel < -50.0);
        // A long gap clears the window.
        feed(&mut w, 5.0, 5.2, 1e-4, |_| (false, 0.0));
        assert_eq!(w.classify(), OrbitClass::NoTouchdown);
    }

    #[test]
    fn a_decoded_window_has_the_statistics_of_its_bins() {
        let mut w = Truth {
            rule: TruthRule::new(0.1, 0.9, 1.0),
            window: TruthWindow::new(),
        };
        feed(&mut w, 0.0, 0.25, 1e-4, |t| {
            ((t * 100.0).fract() < 0.7, 40.0 * t)
        });
        let decoded: TruthWindow =
            serde_json::from_value(serde_json::to_value(&w.window).unwrap()).unwrap();
        assert_eq!(decoded, w.window);
        assert!(w.stats().angle_span > 0.0 && w.stats().duty > 0.5);
    }

    #[test]
    fn a_window_of_another_size_does_not_decode() {
        let w = serde_json::to_value(TruthWindow::new()).unwrap();
        assert_eq!(
            serde_json::from_value::<TruthWindow>(w.clone()).unwrap(),
            TruthWindow::new()
        );
        let mut short = w;
        short["bins"].as_array_mut().unwrap().pop();
        let e = serde_json::from_value::<TruthWindow>(short).unwrap_err();
        assert!(e.to_string().contains("99"), "{e}");
    }
}
