//! The independent impact model: a point journal in a rigid circular bore, event-driven.
//!
//! Nothing here comes from the project's plant: no penalty or Hertz contact, no shared code.
//! Between impacts the journal flies under gravity and the rotating unbalance force, a motion
//! with a closed form; an impact is an instantaneous rigid collision (restitution on the normal
//! velocity, a Coulomb friction impulse on the tangential one); when the rebounds die out the
//! journal slides on the wall (sustained contact, integrated by RK4) until the wall's push
//! would turn negative and it takes off again. Only accelerations enter (forces per unit
//! mass), so the journal mass never appears.

use core::f64::consts::{PI, TAU};

use orbit_class::OrbitClass;

use crate::rng::Rng;
use crate::{Base, Family, GRAVITY, Record, truth_window};

/// Regularisation speed of the sliding friction `μ N tanh(slip/V_REG)`, m/s.
pub(crate) const V_REG: f64 = 1e-3;
/// A rebound whose flight apex (at the largest acceleration) would stay under this height
/// ends the bouncing: the journal slides on the wall instead, m.
const APEX: f64 = 1e-9;
/// Impacts are detected when the journal is beyond the wall by more than this fraction of
/// the clearance (well above rounding, far below any test tolerance).
const OVERSHOOT: f64 = 1e-12;
/// Smallest step of the impact search in flight, s.
const SEARCH_MIN: f64 = 2e-8;
/// Largest step of the impact search in flight, s.
const SEARCH_MAX: f64 = 20e-6;
/// Bisection of the impact time stops below this interval, s.
const BISECT_TIME: f64 = 1e-10;
/// Largest RK4 step in sustained contact, s (also at most 1/(20 f_spin)).
const CONTACT_STEP: f64 = 20e-6;
/// Step near stick, times the time constant `v₀/(μ N/m)` of the regularised friction: RK4
/// then damps the slip by a factor 3 per step (stable up to 2.78).
const STICK_STEP: f64 = 2.0;
/// This many impacts within [`ZENO_SPAN`] count as accumulating (Zeno): the journal slides.
const ZENO_COUNT: usize = 25;
/// See [`ZENO_COUNT`], s.
const ZENO_SPAN: f64 = 1e-3;
/// Safety cap on the events (impacts, take-offs) of one run: a bug if ever reached.
const MAX_EVENTS: usize = 20_000_000;

/// Physical parameters of the impact model, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ImpactParams {
    /// Radius of the circle the journal centre meets, c, m.
    pub clearance: f64,
    /// Spin frequency of the rotor, the rotation of the unbalance force, Hz.
    pub spin_frequency: f64,
    /// Unbalance force over weight, F_u/(m g).
    pub unbalance_ratio: f64,
    /// Direction of the unbalance force at t = 0 from +x, rad (it turns at +Ω).
    pub unbalance_phase: f64,
    /// Coefficient of restitution e of the normal velocity.
    pub restitution: f64,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
    /// Journal surface slip speed s_r added to the tangential velocity of the centre to give
    /// the slip at the contact, m/s.
    pub slip_speed: f64,
}

impl ImpactParams {
    /// The drawn values, for a record's parameter list.
    pub(crate) fn list(&self) -> [(&'static str, f64); 6] {
        [
            ("unbalance_ratio", self.unbalance_ratio),
            ("unbalance_phase", self.unbalance_phase),
            ("restitution", self.restitution),
            ("friction", self.friction),
            ("slip_speed", self.slip_speed),
            ("rebound_threshold", self.rebound_threshold()),
        ]
    }

    /// Rebound normal speed below which the journal slides: `sqrt(2 (g + F_u/m) · 1 nm)`, m/s.
    pub(crate) fn rebound_threshold(&self) -> f64 {
        (2.0 * GRAVITY * (1.0 + self.unbalance_ratio) * APEX).sqrt()
    }

    /// Unbalance acceleration F_u/m, m/s².
    fn unbalance(&self) -> f64 {
        self.unbalance_ratio * GRAVITY
    }

    /// Spin speed Ω, rad/s.
    fn omega(&self) -> f64 {
        TAU * self.spin_frequency
    }

    /// Applied acceleration (gravity plus unbalance) at `t` s, m/s².
    fn forcing(&self, t: f64) -> [f64; 2] {
        let (s, c) = (self.omega() * t + self.unbalance_phase).sin_cos();
        let a = self.unbalance();
        [a * c, a * s - GRAVITY]
    }

    /// Position (m) and velocity (m/s) at `t` of a flight, in closed form.
    ///
    /// With `α₀ = Ω t₀ + ψ`, `τ = t − t₀`, `u = Ω τ` and `A = F_u/m`:
    /// `x = x₀ + vx₀ τ + A/Ω² [cos α₀ (1 − cos u) − sin α₀ (u − sin u)]`,
    /// `y = y₀ + vy₀ τ − g τ²/2 + A/Ω² [cos α₀ (u − sin u) + sin α₀ (1 − cos u)]`,
    /// written with `1 − cos u = 2 sin²(u/2)` and a series for `u − sin u` at small `u` so
    /// that short flights lose no digits.
    pub(crate) fn flight_state(&self, f: &Flight, t: f64) -> ([f64; 2], [f64; 2]) {
        let tau = t - f.t0;
        let a = self.unbalance();
        let w = self.omega();
        let (mut px, mut py) = (f.p0[0] + f.v0[0] * tau, f.p0[1] + f.v0[1] * tau);
        let (mut vx, mut vy) = (f.v0[0], f.v0[1] - GRAVITY * tau);
        py -= 0.5 * GRAVITY * tau * tau;
        if a != 0.0 && w != 0.0 {
            let (s0, c0) = (w * f.t0 + self.unbalance_phase).sin_cos();
            let u = w * tau;
            let (su, _) = u.sin_cos();
            let half = (0.5 * u).sin();
            let one_minus_cos = 2.0 * half * half;
            let u_minus_sin = u_minus_sin(u);
            let k = a / (w * w);
            px += k * (c0 * one_minus_cos - s0 * u_minus_sin);
            py += k * (c0 * u_minus_sin + s0 * one_minus_cos);
            let kv = a / w;
            vx += kv * (c0 * su - s0 * one_minus_cos);
            vy += kv * (c0 * one_minus_cos + s0 * su);
        }
        ([px, py], [vx, vy])
    }

    /// Rates of the sliding state `(θ, ω)` at `t` and the wall's push per unit mass N/m
    /// (m/s², positive inward): `N/m = c ω² + a·n`, `c ω̇ = a·t − μ max(N/m, 0) tanh(slip/v₀)`
    /// with `slip = c ω + s_r`, `n` the outward normal and `t` the counter-clockwise tangent.
    fn slide_rates(&self, t: f64, theta: f64, omega: f64) -> (f64, f64, f64) {
        let c = self.clearance;
        let (s, co) = theta.sin_cos();
        let a = self.forcing(t);
        let a_out = a[0] * co + a[1] * s;
        let a_tan = -a[0] * s + a[1] * co;
        let push = c * omega * omega + a_out;
        let slip = c * omega + self.slip_speed;
        let friction = self.friction * push.max(0.0) * (slip / V_REG).tanh();
        (omega, (a_tan - friction) / c, push)
    }

    /// One RK4 step of the sliding state from `t` over `h`.
    fn slide_step(&self, t: f64, theta: f64, omega: f64, h: f64) -> (f64, f64) {
        let (k1a, k1b, _) = self.slide_rates(t, theta, omega);
        let (k2a, k2b, _) =
            self.slide_rates(t + 0.5 * h, theta + 0.5 * h * k1a, omega + 0.5 * h * k1b);
        let (k3a, k3b, _) =
            self.slide_rates(t + 0.5 * h, theta + 0.5 * h * k2a, omega + 0.5 * h * k2b);
        let (k4a, k4b, _) = self.slide_rates(t + h, theta + h * k3a, omega + h * k3b);
        (
            theta + h / 6.0 * (k1a + 2.0 * k2a + 2.0 * k3a + k4a),
            omega + h / 6.0 * (k1b + 2.0 * k2b + 2.0 * k3b + k4b),
        )
    }

    /// The wall's push per unit mass N/m (m/s²) on a journal at angle `theta` moving along the
    /// wall at `omega` rad/s at time `t`.
    fn push(&self, t: f64, theta: f64, omega: f64) -> f64 {
        self.slide_rates(t, theta, omega).2
    }

    /// The rigid impact of a journal at `p` (on the wall) arriving with velocity `v`: the
    /// normal velocity reverses times e, and friction kicks the tangential velocity by
    /// `−sign(slip) · min(μ (1 + e) v_n, |slip|)`, `slip = v_t + s_r`. Returns the velocity
    /// after the impact and the arriving normal speed v_n (≥ 0; a grazing arrival counts 0).
    pub(crate) fn impact(&self, p: [f64; 2], v: [f64; 2]) -> ([f64; 2], f64) {
        let r = p[0].hypot(p[1]);
        let n = [p[0] / r, p[1] / r];
        let tn = [-n[1], n[0]];
        let vn = (v[0] * n[0] + v[1] * n[1]).max(0.0);
        let vt = v[0] * tn[0] + v[1] * tn[1];
        let e = self.restitution;
        let slip = vt + self.slip_speed;
        let kick = (self.friction * (1.0 + e) * vn).min(slip.abs());
        let vt_after = vt - slip.signum() * kick;
        let vn_after = -e * vn;
        (
            [
                vn_after * n[0] + vt_after * tn[0],
                vn_after * n[1] + vt_after * tn[1],
            ],
            vn,
        )
    }
}

/// `u − sin u`, accurate for small `u` too.
fn u_minus_sin(u: f64) -> f64 {
    if u.abs() < 0.1 {
        let u2 = u * u;
        u * u2 / 6.0 * (1.0 - u2 / 20.0 * (1.0 - u2 / 42.0 * (1.0 - u2 / 72.0)))
    } else {
        u - u.sin()
    }
}

/// A flight from time `t0` s at position `p0` m with velocity `v0` m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Flight {
    /// Start time, s.
    pub t0: f64,
    /// Position at the start, m.
    pub p0: [f64; 2],
    /// Velocity at the start, m/s.
    pub v0: [f64; 2],
}

/// The sampled motion and contact history of one run.
#[derive(Debug, Clone, Default)]
pub(crate) struct Run {
    /// Journal centre, m, one per sample from the first sample of the run.
    pub x: Vec<f64>,
    /// See `x`.
    pub y: Vec<f64>,
    /// In sustained contact at the sample time, or struck the wall since the previous sample.
    pub in_contact: Vec<bool>,
    /// Unwrapped angle of the latest contact point from +x, rad; NaN before the first contact.
    pub angle: Vec<f64>,
    /// Intervals of sustained contact, s.
    pub contacts: Vec<(f64, f64)>,
    /// Time of the first impact or contact, s.
    pub first_contact: Option<f64>,
    /// Number of impacts.
    pub impacts: usize,
}

/// What the journal is doing.
enum Mode {
    Flight(Flight),
    Slide { t: f64, theta: f64, omega: f64 },
    Done,
}

/// The event-driven simulation of one run and its sampling.
struct Sim<'a> {
    p: &'a ImpactParams,
    sample_rate: f64,
    next: usize,
    end: usize,
    run: Run,
    angle: f64,
    struck: bool,
    recent: [f64; ZENO_COUNT],
    recent_len: usize,
    events: usize,
}

/// Simulates the impact model from `start` (time, position inside the bore, velocity) and
/// samples it at `k / sample_rate` for `k` in `first_sample..end_sample` (the first sample
/// time must not be before the start).
pub(crate) fn simulate(
    p: &ImpactParams,
    start: &Flight,
    sample_rate: f64,
    first_sample: usize,
    end_sample: usize,
) -> Run {
    let mut sim = Sim {
        p,
        sample_rate,
        next: first_sample,
        end: end_sample,
        run: Run::default(),
        angle: f64::NAN,
        struck: false,
        recent: [f64::NEG_INFINITY; ZENO_COUNT],
        recent_len: 0,
        events: 0,
    };
    let n = end_sample.saturating_sub(first_sample);
    sim.run.x.reserve(n);
    sim.run.y.reserve(n);
    let mut mode = Mode::Flight(*start);
    loop {
        mode = match mode {
            Mode::Flight(f) => sim.fly(&f),
            Mode::Slide { t, theta, omega } => sim.slide(t, theta, omega),
            Mode::Done => break,
        };
        sim.events += 1;
        assert!(sim.events < MAX_EVENTS, "impact model: too many events");
    }
    sim.run
}

impl Sim<'_> {
    fn sample_time(&self, k: usize) -> f64 {
        k as f64 / self.sample_rate
    }

    fn last_time(&self) -> f64 {
        self.sample_time(self.end.saturating_sub(1))
    }

    fn emit(&mut self, pos: [f64; 2], sliding: bool) {
        self.run.x.push(pos[0]);
        self.run.y.push(pos[1]);
        self.run.in_contact.push(sliding || self.struck);
        self.run.angle.push(self.angle);
        self.struck = false;
        self.next += 1;
    }

    /// Flies until the next impact (or the last sample), emitting the samples on the way.
    fn fly(&mut self, f: &Flight) -> Mode {
        let hit = self.find_impact(f, self.last_time());
        let until = hit.unwrap_or(f64::INFINITY);
        while self.next < self.end && self.sample_time(self.next) < until {
            let (pos, _) = self.p.flight_state(f, self.sample_time(self.next));
            self.emit(pos, false);
        }
        match hit {
            None => Mode::Done,
            Some(t) => self.strike(f, t),
        }
    }

    /// The first time after `f.t0` and up to `t_max` at which the journal is beyond the wall,
    /// by adaptive stepping (a step never longer than the journal can take to cross the gap
    /// left, by `|p(τ) − p₀| ≤ |v| τ + a_max τ²/2`) and bisection.
    fn find_impact(&self, f: &Flight, t_max: f64) -> Option<f64> {
        let c = self.p.clearance;
        let limit = c * (1.0 + OVERSHOOT);
        let a_max = GRAVITY + self.p.unbalance();
        let mut t = f.t0;
        let (mut pos, mut vel) = (f.p0, f.v0);
        while t < t_max {
            let gap = (c - pos[0].hypot(pos[1])).max(0.0);
            let speed = vel[0].hypot(vel[1]);
            // Largest h with speed·h + a_max h²/2 ≤ gap.
            let safe = 2.0 * gap / (speed + (speed * speed + 2.0 * a_max * gap).sqrt());
            let t_next = t + safe.clamp(SEARCH_MIN, SEARCH_MAX).min(t_max - t);
            let (p_next, v_next) = self.p.flight_state(f, t_next);
            if p_next[0].hypot(p_next[1]) > limit {
                let (mut lo, mut hi) = (t, t_next);
                while hi - lo > BISECT_TIME {
                    let mid = 0.5 * (lo + hi);
                    let (pm, _) = self.p.flight_state(f, mid);
                    if pm[0].hypot(pm[1]) > limit {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return Some(lo);
            }
            t = t_next;
            pos = p_next;
            vel = v_next;
        }
        None
    }

    /// The impact at `t` of flight `f`: rebound, or slide when the rebound is too small to
    /// matter or the impacts accumulate and the wall pushes.
    fn strike(&mut self, f: &Flight, t: f64) -> Mode {
        let (p, v) = self.p.flight_state(f, t);
        let r = p[0].hypot(p[1]);
        let c = self.p.clearance;
        let on_wall = [p[0] * c / r, p[1] * c / r];
        let (v_after, vn) = self.p.impact(on_wall, v);
        self.run.impacts += 1;
        self.run.first_contact.get_or_insert(t);
        self.struck = true;
        let theta = on_wall[1].atan2(on_wall[0]);
        self.angle = if self.angle.is_nan() {
            theta
        } else {
            self.angle + wrap(theta - self.angle)
        };
        self.recent[self.recent_len % ZENO_COUNT] = t;
        self.recent_len += 1;
        let oldest = self.recent[self.recent_len % ZENO_COUNT];
        let zeno = self.recent_len >= ZENO_COUNT && t - oldest < ZENO_SPAN;
        let tangent = [-on_wall[1] / c, on_wall[0] / c];
        let vt = v_after[0] * tangent[0] + v_after[1] * tangent[1];
        let omega = vt / c;
        let small = self.p.restitution * vn < self.p.rebound_threshold();
        if (small || zeno) && self.p.push(t, self.angle, omega) >= 0.0 {
            self.recent_len = 0;
            return Mode::Slide {
                t,
                theta: self.angle,
                omega,
            };
        }
        Mode::Flight(Flight {
            t0: t,
            p0: on_wall,
            v0: v_after,
        })
    }

    /// Slides on the wall from `t0` until the wall's push turns negative (take-off) or the last
    /// sample, emitting the samples on the way.
    fn slide(&mut self, t0: f64, theta0: f64, omega0: f64) -> Mode {
        let p = self.p;
        let c = p.clearance;
        self.run.first_contact.get_or_insert(t0);
        let h_max = CONTACT_STEP.min(1.0 / (20.0 * p.spin_frequency.max(1e-9)));
        let a_max = GRAVITY + p.unbalance();
        let (mut t, mut theta, mut omega) = (t0, theta0, omega0);
        loop {
            self.angle = theta;
            // Samples at the current time.
            while self.next < self.end && self.sample_time(self.next) <= t {
                self.emit([c * theta.cos(), c * theta.sin()], true);
            }
            if self.next >= self.end {
                self.run.contacts.push((t0, t));
                return Mode::Done;
            }
            let t_sample = self.sample_time(self.next);
            let push = p.push(t, theta, omega);
            let slip = c * omega + p.slip_speed;
            let mut h = h_max.min(0.05 / omega.abs().max(1e-300));
            let stiffness = p.friction * push.max(0.0) / V_REG;
            if stiffness > 0.0 {
                // Far from stick the friction law is flat; near it, it is a stiff damping of
                // the slip of rate `stiffness`, which RK4 damps stably up to h·rate = 2.78.
                let rate = a_max + p.friction * push.abs() + c * omega * omega;
                h = h.min((0.5 * slip.abs() / rate).max(STICK_STEP / stiffness));
            }
            let to_sample = t_sample - t;
            let lands = h >= to_sample;
            if lands {
                h = to_sample;
            }
            let (th1, om1) = p.slide_step(t, theta, omega, h);
            if p.push(t + h, th1, om1) < 0.0 {
                // Take-off within the step: bisect its length for the sign change of the push.
                let (mut lo, mut hi) = (0.0, h);
                let mut state = (th1, om1);
                for _ in 0..40 {
                    let mid = 0.5 * (lo + hi);
                    let s = p.slide_step(t, theta, omega, mid);
                    if p.push(t + mid, s.0, s.1) < 0.0 {
                        hi = mid;
                        state = s;
                    } else {
                        lo = mid;
                    }
                }
                let t_off = t + hi;
                self.angle = state.0;
                self.run.contacts.push((t0, t_off));
                let (s, co) = state.0.sin_cos();
                let vt = c * state.1;
                return Mode::Flight(Flight {
                    t0: t_off,
                    p0: [c * co, c * s],
                    v0: [-vt * s, vt * co],
                });
            }
            t = if lands { t_sample } else { t + h };
            theta = th1;
            omega = om1;
        }
    }
}

/// `a` wrapped into [−π, π), rad.
pub(crate) fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Contact duty at and above which the contact counts as permanent.
pub(crate) const DUTY_THRESHOLD: f64 = 0.9;

/// The truth of every sample from a contact history alone: over the trailing window of
/// `window` s (cut at t = 0), `NoTouchdown` before the first contact; `RubBouncing` when the
/// time in sustained contact is below 0.9 of the window; else `FullRub` when the unwrapped
/// contact angle has travelled at least one full turn over the window, else `Pendulum`.
///
/// `angle` has one unwrapped contact angle per sample (NaN before the first contact),
/// `contacts` the sorted, disjoint intervals of sustained contact, `first_contact` the time
/// of the first impact or contact.
pub(crate) fn label(
    sample_rate: f64,
    window: f64,
    first_contact: Option<f64>,
    contacts: &[(f64, f64)],
    angle: &[f64],
) -> Vec<OrbitClass> {
    // Contact time accumulated before each interval.
    let mut before = Vec::with_capacity(contacts.len());
    let mut sum = 0.0;
    for &(a, b) in contacts {
        before.push(sum);
        sum += b - a;
    }
    let contact_time_until = |t: f64| -> f64 {
        // Intervals starting at or before t.
        let i = contacts.partition_point(|&(a, _)| a <= t);
        if i == 0 {
            return 0.0;
        }
        let (a, b) = contacts[i - 1];
        before[i - 1] + (t.min(b) - a)
    };
    let in_contact_at = |t: f64| -> bool {
        let i = contacts.partition_point(|&(a, _)| a <= t);
        i > 0 && t <= contacts[i - 1].1
    };
    let lag = (window * sample_rate).round() as usize;
    let mut out = Vec::with_capacity(angle.len());
    for (k, &theta) in angle.iter().enumerate() {
        let t = k as f64 / sample_rate;
        let touched = first_contact.is_some_and(|t1| t1 <= t) && !theta.is_nan();
        if !touched {
            out.push(OrbitClass::NoTouchdown);
            continue;
        }
        let lo = (t - window).max(0.0);
        let duty = if t > lo {
            (contact_time_until(t) - contact_time_until(lo)) / (t - lo)
        } else if in_contact_at(t) {
            1.0
        } else {
            0.0
        };
        if duty < DUTY_THRESHOLD {
            out.push(OrbitClass::RubBouncing);
            continue;
        }
        let j0 = k.saturating_sub(lag);
        let first = (j0..=k).find(|&j| !angle[j].is_nan()).unwrap_or(k);
        let travel = (theta - angle[first]).abs();
        out.push(if travel >= TAU {
            OrbitClass::FullRub
        } else {
            OrbitClass::Pendulum
        });
    }
    out
}

/// Largest free unbalance orbit `F_u/(m Ω²)` of a `chatter` record, in units of c.
const CHATTER_ORBIT: f64 = 0.25;

/// Largest whirl the slip speed may drive, in units of the spin frequency (the FullRub
/// family's largest ratio).
const WHIRL_RATIO: f64 = 5.0;

/// A slip speed s_r uniform in 0–2 m/s, capped at `2π · 5 f_spin · c` so that the rolling
/// backward whirl it can drive (`s_r/(2π c)`) stays within 5 f_spin, m/s.
pub(crate) fn draw_slip_speed(rng: &mut Rng, base: &Base) -> f64 {
    let cap = TAU * WHIRL_RATIO * base.spin_frequency * base.clearance;
    rng.range(0.0, 2.0f64.min(cap))
}

/// Draws restitution 0.35–0.75, μ 0.05–0.3, s_r ([`draw_slip_speed`]) and the unbalance
/// direction around an unbalance ratio, for clearance and spin of `base`.
pub(crate) fn draw_params(rng: &mut Rng, base: &Base, unbalance_ratio: f64) -> ImpactParams {
    ImpactParams {
        clearance: base.clearance,
        spin_frequency: base.spin_frequency,
        unbalance_ratio,
        unbalance_phase: rng.angle(),
        restitution: rng.range(0.35, 0.75),
        friction: rng.range(0.05, 0.3),
        slip_speed: draw_slip_speed(rng, base),
    }
}

/// Draws a `chatter` set: F_u/W 1.2–3 log-uniform, the spin raised (uniform between the lowest spin
/// allowed and 250 Hz) when the free unbalance orbit would exceed 0.25 c, the ratio lowered
/// if even 250 Hz is not enough. Changes `base.spin_frequency` accordingly.
pub(crate) fn draw_chatter(rng: &mut Rng, base: &mut Base) -> ImpactParams {
    let mut ratio = rng.log_range(1.2, 3.0);
    let orbit = |ratio: f64, spin: f64| ratio * GRAVITY / (TAU * spin).powi(2);
    if orbit(ratio, base.spin_frequency) > CHATTER_ORBIT * base.clearance {
        let lowest = (ratio * GRAVITY / (CHATTER_ORBIT * base.clearance)).sqrt() / TAU;
        if lowest < 250.0 {
            base.spin_frequency = rng.range(lowest, 250.0);
        } else {
            base.spin_frequency = 250.0;
            ratio = CHATTER_ORBIT * base.clearance * (TAU * 250.0f64).powi(2) / GRAVITY;
        }
    }
    draw_params(rng, base, ratio)
}

/// Draws a `bouncing` set: F_u/W 0.3–1.2.
pub(crate) fn draw_bouncing(rng: &mut Rng, base: &Base) -> ImpactParams {
    let ratio = rng.range(0.3, 1.2);
    draw_params(rng, base, ratio)
}

/// Runs the model from `start` to the record's end, sampling from `first_sample`, and
/// appends the samples to `rec` (which holds the samples before `first_sample`, if any, all
/// without contact); then labels the whole record from the contact history and adds the
/// parameters and the contact statistics (`contact_duty`: time in sustained contact over
/// the time since the first contact; `impacts`).
pub(crate) fn run_into(
    rec: &mut Record,
    p: &ImpactParams,
    start: &Flight,
    first_sample: usize,
    end_sample: usize,
) -> f64 {
    let run = simulate(p, start, rec.sample_rate, first_sample, end_sample);
    let mut angle = vec![f64::NAN; first_sample];
    angle.extend_from_slice(&run.angle);
    rec.x.extend_from_slice(&run.x);
    rec.y.extend_from_slice(&run.y);
    rec.in_contact.extend_from_slice(&run.in_contact);
    let window = truth_window(p.clearance, p.spin_frequency);
    rec.truth = label(
        rec.sample_rate,
        window,
        run.first_contact,
        &run.contacts,
        &angle,
    );
    let end = end_sample.saturating_sub(1) as f64 / rec.sample_rate;
    let in_contact = run.contacts.iter().fold(0.0, |s, (a, b)| s + (b - a));
    let duty = match run.first_contact {
        Some(t1) if end > t1 => in_contact / (end - t1),
        _ => 0.0,
    };
    rec.params.extend(p.list());
    rec.params.extend([
        ("start_time", start.t0),
        ("start_x", start.p0[0]),
        ("start_y", start.p0[1]),
        ("start_vx", start.v0[0]),
        ("start_vy", start.v0[1]),
        ("truth_window", window),
        ("contact_duty", duty),
        ("impacts", run.impacts as f64),
    ]);
    duty
}

/// The kind of a record of the `chatter` draw, from what its physics did: `chatter_to_whirl`
/// when it ends in full rub, `sustained_bouncing` when less than 0.1 of the time since the
/// first impact was spent sliding on the wall, `chatter_to_rest` when more than 0.9 was, else
/// `chatter`.
fn chatter_outcome(rec: &Record, duty: f64) -> &'static str {
    if rec.truth.last() == Some(&OrbitClass::FullRub) {
        "chatter_to_whirl"
    } else if duty < 0.1 {
        "sustained_bouncing"
    } else if duty > 0.9 {
        "chatter_to_rest"
    } else {
        "chatter"
    }
}

/// Family 5: the impact model, the `chatter` draw and the `bouncing` draw half each (the
/// first named after its outcome, [`chatter_outcome`]).
pub(crate) fn family(seed: u64, rng: &mut Rng) -> Record {
    let mut base = Base::draw(rng);
    let c = base.clearance;
    let chatter = rng.chance(0.5);
    let p = if chatter {
        draw_chatter(rng, &mut base)
    } else {
        draw_bouncing(rng, &base)
    };
    let p0 = if chatter && rng.chance(0.5) {
        let (r, a) = (0.5 * c * rng.uniform().sqrt(), rng.angle());
        [r * a.cos(), r * a.sin()]
    } else {
        [0.0, 0.0]
    };
    let start = Flight {
        t0: 0.0,
        p0,
        v0: [0.0, 0.0],
    };
    let mut rec = base.record(Family::Impact, "bouncing", seed);
    rec.params.push(("regime", if chatter { 1.0 } else { 2.0 }));
    let duty = run_into(&mut rec, &p, &start, 0, base.samples());
    if chatter {
        rec.kind = chatter_outcome(&rec, duty);
    }
    rec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Family, generate};

    fn params(ratio: f64, e: f64, mu: f64) -> ImpactParams {
        ImpactParams {
            clearance: 2e-4,
            spin_frequency: 120.0,
            unbalance_ratio: ratio,
            unbalance_phase: 0.7,
            restitution: e,
            friction: mu,
            slip_speed: 0.8,
        }
    }

    #[test]
    fn frictionless_impact_loses_one_minus_e_squared_of_the_normal_energy() {
        let p = params(0.0, 0.6, 0.0);
        let c = p.clearance;
        for i in 0..12 {
            let th = 0.5 * i as f64;
            let pos = [c * th.cos(), c * th.sin()];
            let (n, tn) = ([th.cos(), th.sin()], [-th.sin(), th.cos()]);
            let (vn, vt) = (0.03 + 0.01 * i as f64, -0.2 + 0.05 * i as f64);
            let v = [vn * n[0] + vt * tn[0], vn * n[1] + vt * tn[1]];
            let (w, arriving) = p.impact(pos, v);
            assert!((arriving - vn).abs() < 1e-15);
            let ke = |v: [f64; 2]| 0.5 * (v[0] * v[0] + v[1] * v[1]);
            let lost = ke(v) - ke(w);
            let expected = (1.0 - 0.36) * 0.5 * vn * vn;
            assert!((lost - expected).abs() < 1e-12 * ke(v), "{lost} {expected}");
            // Tangential velocity unchanged, normal reversed times e.
            let wt = w[0] * tn[0] + w[1] * tn[1];
            let wn = w[0] * n[0] + w[1] * n[1];
            assert!((wt - vt).abs() < 1e-15 && (wn + 0.6 * vn).abs() < 1e-15);
        }
    }

    #[test]
    fn friction_impulse_is_bounded_and_never_reverses_the_slip() {
        let p = params(0.0, 0.5, 0.3);
        let c = p.clearance;
        let pos = [0.0, -c];
        // Bottom of the bore: normal (0, −1), tangent (1, 0).
        for &(vt, vn) in &[(0.5, 0.1), (-0.79, 0.5), (-3.0, 0.01), (0.0, 0.2)] {
            let (w, _) = p.impact(pos, [vt, -vn]);
            let slip_before: f64 = vt + p.slip_speed;
            let slip_after = w[0] + p.slip_speed;
            assert!(slip_after.abs() <= slip_before.abs() + 1e-15);
            assert!(slip_after * slip_before >= 0.0);
            assert!((w[0] - vt).abs() <= 0.3 * 1.5 * vn + 1e-15);
        }
    }

    #[test]
    fn frictionless_sliding_keeps_its_energy_and_swings_at_the_pendulum_frequency() {
        let p = params(0.0, 0.5, 0.0);
        let c = p.clearance;
        let fp = crate::pendulum_frequency(c);
        // 2° swing about the bottom, released at rest: θ = −π/2 + 2°.
        let (mut th, mut om) = (-0.5 * PI + 2f64.to_radians(), 0.0);
        let energy = |th: f64, om: f64| 0.5 * (c * om).powi(2) + GRAVITY * c * th.sin();
        let e0 = energy(th, om);
        let h = 20e-6;
        let mut crossings = Vec::new();
        let mut t = 0.0;
        for _ in 0..50_000 {
            let before = th + 0.5 * PI;
            (th, om) = p.slide_step(t, th, om, h);
            t += h;
            // The wall pushes with about the weight near the bottom.
            assert!((p.push(t, th, om) / GRAVITY - 1.0).abs() < 3e-3);
            if before > 0.0 && th + 0.5 * PI <= 0.0 {
                crossings.push(t);
            }
        }
        assert!((energy(th, om) - e0).abs() < 1e-9 * GRAVITY * c);
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        assert!((period * fp - 1.0).abs() < 1e-3, "{}", period * fp);
        // At the top, slower than sqrt(g c), the wall cannot hold the journal.
        assert!(p.push(0.0, 0.5 * PI, 0.5 * (GRAVITY / c).sqrt()) < 0.0);
        assert!(p.push(0.0, 0.5 * PI, 1.5 * (GRAVITY / c).sqrt()) > 0.0);
    }

    #[test]
    fn flight_without_unbalance_is_a_parabola() {
        let p = params(0.0, 0.5, 0.1);
        let f = Flight {
            t0: 0.123,
            p0: [3e-5, -2e-5],
            v0: [0.02, 0.05],
        };
        for i in 1..20 {
            let tau = 1e-3 * i as f64;
            let (pos, vel) = p.flight_state(&f, f.t0 + tau);
            let x = f.p0[0] + f.v0[0] * tau;
            let y = f.p0[1] + f.v0[1] * tau - 0.5 * GRAVITY * tau * tau;
            assert!((pos[0] - x).abs() <= 1e-12 * x.abs(), "{} {x}", pos[0]);
            assert!((pos[1] - y).abs() <= 1e-12 * y.abs(), "{} {y}", pos[1]);
            assert!((vel[1] - (f.v0[1] - GRAVITY * tau)).abs() <= 1e-12);
        }
    }

    #[test]
    fn flight_with_unbalance_matches_a_fine_integration() {
        let p = ImpactParams {
            spin_frequency: 80.0,
            ..params(2.5, 0.5, 0.1)
        };
        let f = Flight {
            t0: 0.0317,
            p0: [-4e-5, 6e-5],
            v0: [0.01, -0.03],
        };
        // RK4 on ẍ = forcing(t), 20 000 steps over 20 ms.
        let (mut t, mut x, mut v) = (f.t0, f.p0, f.v0);
        let h = 1e-6;
        for step in 1..=20_000 {
            let a1 = p.forcing(t);
            let a2 = p.forcing(t + 0.5 * h);
            let a4 = p.forcing(t + h);
            for i in 0..2 {
                let k1v = a1[i];
                let k2v = a2[i];
                let k3v = a2[i];
                let k4v = a4[i];
                let k1x = v[i];
                let k2x = v[i] + 0.5 * h * k1v;
                let k3x = v[i] + 0.5 * h * k2v;
                let k4x = v[i] + h * k3v;
                x[i] += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
                v[i] += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            }
            t = f.t0 + step as f64 * h;
            if step % 2000 == 0 {
                let (pos, vel) = p.flight_state(&f, t);
                for i in 0..2 {
                    assert!((pos[i] - x[i]).abs() < 1e-13, "{step}: {} {}", pos[i], x[i]);
                    assert!((vel[i] - v[i]).abs() < 1e-11, "{step}: {} {}", vel[i], v[i]);
                }
            }
        }
    }

    #[test]
    fn a_drop_without_unbalance_settles_at_the_bottom() {
        // No slip speed: friction only opposes the journal's own sliding, so it comes to rest.
        let p = ImpactParams {
            slip_speed: 0.0,
            ..params(0.0, 0.5, 0.2)
        };
        let fs = 10e3;
        let run = simulate(
            &p,
            &Flight {
                t0: 0.0,
                p0: [0.0, 0.0],
                v0: [0.0, 0.0],
            },
            fs,
            0,
            3000,
        );
        assert_eq!(run.x.len(), 3000);
        // First impact at the free-fall time sqrt(2c/g).
        let t1 = run.first_contact.unwrap();
        assert!(
            (t1 - (2.0 * p.clearance / GRAVITY).sqrt()).abs() < 1e-9,
            "{t1}"
        );
        assert!(run.impacts > 3 && !run.contacts.is_empty());
        let last = run.x.len() - 1;
        assert!(run.in_contact[last]);
        assert!((run.y[last] + p.clearance).abs() < 1e-3 * p.clearance);
    }

    #[test]
    fn chatter_records_chatter_and_stay_inside_the_bore() {
        let mut kinds = std::collections::BTreeMap::new();
        for seed in 0..40 {
            let rec = generate(Family::Impact, seed);
            let c = rec.clearance;
            for k in 0..rec.len() {
                let r = rec.x[k].hypot(rec.y[k]);
                assert!(r <= c + 1e-9, "seed {seed} k {k}: r − c = {}", r - c);
            }
            assert_eq!(rec.truth.len(), rec.len());
            *kinds.entry(rec.kind).or_insert(0) += 1;
            let duty = rec.param("contact_duty").unwrap();
            let ratio = rec.param("unbalance_ratio").unwrap();
            let last = *rec.truth.last().unwrap();
            match rec.kind {
                "bouncing" => assert!((0.3..=1.2).contains(&ratio)),
                "chatter" => {
                    assert!((0.1..=0.9).contains(&duty), "seed {seed}: duty {duty}");
                    assert_ne!(last, OrbitClass::FullRub);
                    // Impacts all along: the unbalance lifts the journal again and again.
                    let late = rec.in_contact[rec.len() / 2..]
                        .iter()
                        .filter(|&&b| b)
                        .count();
                    assert!(late > 0 && late < rec.len() / 2, "seed {seed}");
                }
                "sustained_bouncing" => assert!(duty < 0.1),
                "chatter_to_rest" => assert!(duty > 0.9),
                "chatter_to_whirl" => assert_eq!(last, OrbitClass::FullRub),
                other => panic!("unknown kind {other}"),
            }
            if rec.kind != "bouncing" {
                assert!((1.2..=3.0).contains(&ratio), "seed {seed}: {ratio}");
                // The free unbalance orbit stays within a quarter of the clearance.
                let w = TAU * rec.spin_frequency;
                assert!(ratio * GRAVITY / (w * w) <= 0.25 * c * (1.0 + 1e-12));
            }
        }
        assert!(kinds.get("chatter").copied().unwrap_or(0) >= 3, "{kinds:?}");
        assert!(
            kinds.get("bouncing").copied().unwrap_or(0) >= 10,
            "{kinds:?}"
        );
    }

    #[test]
    fn same_seed_same_record() {
        for family in [Family::Impact, Family::Transition] {
            for seed in [3, 17] {
                assert_eq!(generate(family, seed), generate(family, seed));
            }
            assert_ne!(generate(family, 1).x, generate(family, 2).x);
        }
    }

    #[test]
    fn labels_follow_the_contact_history() {
        let fs = 1000.0;
        let n = 400;
        // No contact until 0.1 s, bouncing to 0.2 s, then permanent contact swinging, then
        // whirling from 0.3 s.
        let mut angle = vec![f64::NAN; n];
        let mut contacts = vec![(0.2, 0.4)];
        for (k, a) in angle.iter_mut().enumerate().skip(100) {
            let t = k as f64 / fs;
            *a = if t < 0.3 {
                -1.5 + 0.3 * (60.0 * t).sin()
            } else {
                -1.5 + 200.0 * (t - 0.3)
            };
        }
        contacts.insert(0, (0.15, 0.151));
        let truth = label(fs, 0.05, Some(0.1), &contacts, &angle);
        assert_eq!(truth[99], OrbitClass::NoTouchdown);
        assert_eq!(truth[100], OrbitClass::RubBouncing);
        assert_eq!(truth[200], OrbitClass::RubBouncing);
        assert_eq!(truth[260], OrbitClass::Pendulum);
        assert_eq!(truth[399], OrbitClass::FullRub);
    }
}
