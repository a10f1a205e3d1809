//! The kinematic families: orbits written down as functions of time (pendulum, full rub,
//! levitated), whose truth is the response they were written to be.

use core::f64::consts::{FRAC_PI_2, TAU};

use orbit_class::OrbitClass;

use crate::rng::Rng;
use crate::{Base, Family, Record, pendulum_frequency};

/// Degrees to radians.
const DEG: f64 = core::f64::consts::PI / 180.0;

/// The journal centre at radius `r` and contact angle `phi` measured from the bottom of the
/// bore (positive counter-clockwise, towards +x): `x = r sin φ`, `y = −r cos φ`, m.
pub(crate) fn from_bottom(r: f64, phi: f64) -> (f64, f64) {
    (r * phi.sin(), -r * phi.cos())
}

/// A swing on the wall: `φ(t) = φ₀ e^(−t/τ) sin(2π f t + ϕ)` (rad, from the bottom).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Swing {
    /// Amplitude φ₀ at t = 0, rad.
    pub amplitude: f64,
    /// Decay time τ, s (infinite: no decay).
    pub decay_time: f64,
    /// Swing frequency f, Hz.
    pub frequency: f64,
    /// Phase ϕ, rad.
    pub phase: f64,
}

impl Swing {
    /// The contact angle φ at `t` s, rad.
    pub(crate) fn angle(&self, t: f64) -> f64 {
        self.amplitude
            * (-t / self.decay_time).exp()
            * (TAU * self.frequency * t + self.phase).sin()
    }
}

/// Family 1: pendulum vibration on the wall, kinds `resting` (≈ 10 %), `pendulum_ripple`
/// and `pendulum` (≈ 45 % each).
pub(crate) fn pendulum(seed: u64, rng: &mut Rng) -> Record {
    let base = Base::draw(rng);
    let c = base.clearance;
    let fp = pendulum_frequency(c);
    let u = rng.uniform();
    let kind = if u < 0.1 {
        "resting"
    } else if u < 0.55 {
        "pendulum_ripple"
    } else {
        "pendulum"
    };
    let amplitude = if kind == "resting" {
        rng.range(0.0, 1.0) * DEG
    } else {
        rng.range(6.0, 50.0) * DEG
    };
    let swing = Swing {
        amplitude,
        decay_time: rng.log_range(0.3, 5.0),
        frequency: fp * rng.range(0.85, 1.0),
        phase: rng.angle(),
    };
    let penetration = rng.range(0.0, 3e-6);
    let load_dependent = rng.chance(0.5);
    let ripple = if kind == "pendulum_ripple" {
        rng.range(0.01, 0.03) * c
    } else {
        0.0
    };
    let ripple_phase = rng.angle();
    let omega = TAU * base.spin_frequency;
    let mut rec = base.record(Family::Pendulum, kind, seed);
    rec.params.extend([
        ("swing_amplitude", swing.amplitude),
        ("decay_time", swing.decay_time),
        ("swing_frequency", swing.frequency),
        ("swing_phase", swing.phase),
        ("penetration", penetration),
        ("penetration_with_load", f64::from(u8::from(load_dependent))),
        ("ripple", ripple),
        ("ripple_phase", ripple_phase),
    ]);
    rec.fill(base.samples(), |t| {
        let phi = swing.angle(t);
        let delta = if load_dependent {
            penetration * phi.cos()
        } else {
            penetration
        };
        let r = c + delta + ripple * (omega * t + ripple_phase).cos();
        let (x, y) = from_bottom(r, phi);
        (x, y, OrbitClass::Pendulum, true)
    });
    rec
}

/// A whirl frequency `±(0.5–5)·f_spin` (log-uniform ratio, sign drawn), redrawn up to 16
/// times until `|f_w| ≥ 1.5 f_p`, then clamped to it, Hz.
pub(crate) fn draw_whirl_frequency(rng: &mut Rng, spin: f64, fp: f64) -> f64 {
    let sign = rng.sign();
    let mut f = rng.log_range(0.5, 5.0) * spin;
    for _ in 0..16 {
        if f >= 1.5 * fp {
            break;
        }
        f = rng.log_range(0.5, 5.0) * spin;
    }
    sign * f.max(1.5 * fp)
}

/// Family 2: full rub, the contact going round the bore, kinds `forward_whirl` and
/// `backward_whirl`.
pub(crate) fn full_rub(seed: u64, rng: &mut Rng) -> Record {
    let base = Base::draw(rng);
    let c = base.clearance;
    let fw = draw_whirl_frequency(rng, base.spin_frequency, pendulum_frequency(c));
    let kind = if fw > 0.0 {
        "forward_whirl"
    } else {
        "backward_whirl"
    };
    let penetration = rng.range(0.0, 5e-6);
    let ripple = if rng.chance(0.5) {
        rng.range(0.0, 0.01) * c
    } else {
        0.0
    };
    let ripple_phase = rng.angle();
    let start_angle = rng.angle();
    let wobble = rng.range(0.0, 0.2);
    let wobble_frequency = rng.log_range(1.0, 20.0);
    let wobble_phase = rng.angle();
    let omega = TAU * base.spin_frequency;
    let mut rec = base.record(Family::FullRub, kind, seed);
    rec.params.extend([
        ("whirl_frequency", fw),
        ("penetration", penetration),
        ("ripple", ripple),
        ("ripple_phase", ripple_phase),
        ("start_angle", start_angle),
        ("wobble", wobble),
        ("wobble_frequency", wobble_frequency),
        ("wobble_phase", wobble_phase),
    ]);
    rec.fill(base.samples(), |t| {
        let th =
            TAU * fw * t + start_angle + wobble * (TAU * wobble_frequency * t + wobble_phase).sin();
        let r = c + penetration + ripple * (omega * t + ripple_phase).cos();
        (r * th.cos(), r * th.sin(), OrbitClass::FullRub, true)
    });
    rec
}

/// The orbit of a levitated rotor about the magnetic centre: a synchronous ellipse, a 2×
/// component and a slow wander, all in m, as functions of time in s.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LevitatedOrbit {
    /// Magnetic centre relative to the bore centre, m.
    pub centre: (f64, f64),
    /// Semi-axes of the synchronous ellipse, m.
    pub semi_axes: (f64, f64),
    /// Orientation of the ellipse's first axis from +x, rad.
    pub orientation: f64,
    /// +1 forward (with the spin), −1 backward.
    pub sense: f64,
    /// Phase of the synchronous ellipse, rad.
    pub phase: f64,
    /// Radius of the forward 2× circle, m.
    pub second: f64,
    /// Phase of the 2× circle, rad.
    pub second_phase: f64,
    /// Wander amplitudes in x and y, m.
    pub wander: (f64, f64),
    /// Wander frequencies in x and y, Hz.
    pub wander_frequency: (f64, f64),
    /// Wander phases in x and y, rad.
    pub wander_phase: (f64, f64),
    /// Spin speed Ω, rad/s.
    pub omega: f64,
}

/// Largest radius of a levitated orbit, as a fraction of the clearance.
pub(crate) const LEVITATED_LIMIT: f64 = 0.49;

impl LevitatedOrbit {
    /// Draws the orbit for clearance `c` m and spin `spin` Hz: centre offset 0–0.15 c in a
    /// uniform direction; semi-axes log-uniform 0.01–0.3 c (forward in 80 % of the draws);
    /// 2× radius 0–30 % of the larger semi-axis; wander of total amplitude 0–0.05 c at
    /// 0.5–5 Hz per axis. When the sum of the parts could exceed 0.49 c the ellipse and its
    /// 2× component are scaled down together until it cannot.
    pub(crate) fn draw(rng: &mut Rng, c: f64, spin: f64) -> LevitatedOrbit {
        let offset = rng.range(0.0, 0.15) * c;
        let offset_dir = rng.angle();
        let mut semi_axes = (rng.log_range(0.01, 0.3) * c, rng.log_range(0.01, 0.3) * c);
        let orientation = rng.angle();
        let sense = if rng.chance(0.8) { 1.0 } else { -1.0 };
        let phase = rng.angle();
        let mut second = rng.range(0.0, 0.3) * semi_axes.0.max(semi_axes.1);
        let second_phase = rng.angle();
        let wander_total = rng.range(0.0, 0.05) * c;
        let split = rng.range(0.0, FRAC_PI_2);
        let wander = (wander_total * split.cos(), wander_total * split.sin());
        let wander_frequency = (rng.range(0.5, 5.0), rng.range(0.5, 5.0));
        let wander_phase = (rng.angle(), rng.angle());
        let dynamic = semi_axes.0.max(semi_axes.1) + second;
        let room = LEVITATED_LIMIT * c - offset - wander_total;
        if dynamic > room {
            let s = room / dynamic;
            semi_axes = (semi_axes.0 * s, semi_axes.1 * s);
            second *= s;
        }
        LevitatedOrbit {
            centre: (offset * offset_dir.cos(), offset * offset_dir.sin()),
            semi_axes,
            orientation,
            sense,
            phase,
            second,
            second_phase,
            wander,
            wander_frequency,
            wander_phase,
            omega: TAU * spin,
        }
    }

    /// Position (m) and velocity (m/s) at `t` s.
    pub(crate) fn state(&self, t: f64) -> ([f64; 2], [f64; 2]) {
        let w = self.omega;
        let a1 = self.sense * w * t + self.phase;
        let (ex, ey) = (self.semi_axes.0 * a1.cos(), self.semi_axes.1 * a1.sin());
        let (dex, dey) = (
            -self.semi_axes.0 * self.sense * w * a1.sin(),
            self.semi_axes.1 * self.sense * w * a1.cos(),
        );
        let (so, co) = self.orientation.sin_cos();
        let a2 = 2.0 * w * t + self.second_phase;
        let (wx, wy) = (
            TAU * self.wander_frequency.0 * t + self.wander_phase.0,
            TAU * self.wander_frequency.1 * t + self.wander_phase.1,
        );
        let x =
            self.centre.0 + co * ex - so * ey + self.second * a2.cos() + self.wander.0 * wx.cos();
        let y =
            self.centre.1 + so * ex + co * ey + self.second * a2.sin() + self.wander.1 * wy.sin();
        let vx = co * dex
            - so * dey
            - 2.0 * w * self.second * a2.sin()
            - TAU * self.wander_frequency.0 * self.wander.0 * wx.sin();
        let vy = so * dex
            + co * dey
            + 2.0 * w * self.second * a2.cos()
            + TAU * self.wander_frequency.1 * self.wander.1 * wy.cos();
        ([x, y], [vx, vy])
    }

    /// The drawn values, for a record's parameter list (SI).
    pub(crate) fn params(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("centre_x", self.centre.0),
            ("centre_y", self.centre.1),
            ("semi_axis_1", self.semi_axes.0),
            ("semi_axis_2", self.semi_axes.1),
            ("ellipse_orientation", self.orientation),
            ("ellipse_sense", self.sense),
            ("second_harmonic", self.second),
            ("wander_x", self.wander.0),
            ("wander_y", self.wander.1),
            ("wander_frequency_x", self.wander_frequency.0),
            ("wander_frequency_y", self.wander_frequency.1),
            ("ellipse_phase", self.phase),
            ("second_harmonic_phase", self.second_phase),
        ]
    }
}

/// Family 3: the rotor levitated by the AMB, kind `levitated`.
pub(crate) fn levitated(seed: u64, rng: &mut Rng) -> Record {
    let base = Base::draw(rng);
    let orbit = LevitatedOrbit::draw(rng, base.clearance, base.spin_frequency);
    let mut rec = base.record(Family::Levitated, "levitated", seed);
    rec.params.extend(orbit.params());
    rec.fill(base.samples(), |t| {
        let ([x, y], _) = orbit.state(t);
        (x, y, OrbitClass::NoTouchdown, false)
    });
    rec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    fn radius(rec: &Record, k: usize) -> f64 {
        rec.x[k].hypot(rec.y[k])
    }

    #[test]
    fn pendulum_stays_on_the_wall_except_for_the_ripple() {
        let mut kinds = std::collections::BTreeSet::new();
        for seed in 0..40 {
            let rec = generate(Family::Pendulum, seed);
            let c = rec.clearance;
            kinds.insert(rec.kind);
            assert_eq!(rec.truth.len(), rec.len());
            assert_eq!(rec.in_contact.len(), rec.len());
            assert!(rec.truth.iter().all(|&t| t == OrbitClass::Pendulum));
            assert!(rec.in_contact.iter().all(|&b| b));
            let ripple = rec.param("ripple").unwrap();
            let phase = rec.param("ripple_phase").unwrap();
            let w = TAU * rec.spin_frequency;
            let mut deviation: f64 = 0.0;
            for k in 0..rec.len() {
                let r = radius(&rec, k);
                let t = k as f64 / rec.sample_rate;
                assert!(r >= c * (1.0 - 0.031), "seed {seed}: r/c = {}", r / c);
                // Without the ripple the journal sits on the wall, 0–3 µm into it.
                let bare = r - ripple * (w * t + phase).cos();
                assert!(bare >= c - 1e-15 && bare <= c + 3e-6 + 1e-15, "seed {seed}");
                deviation = deviation.max((r - bare).abs());
                assert!(rec.y[k] < 0.0);
            }
            if rec.kind == "pendulum_ripple" {
                assert!(ripple >= 0.01 * c && ripple <= 0.03 * c);
                assert!(deviation > 0.99 * ripple, "seed {seed}");
            } else {
                assert_eq!(ripple, 0.0);
            }
            let phi0 = rec.param("swing_amplitude").unwrap();
            if rec.kind == "resting" {
                assert!(phi0 < 1.0 * DEG);
            } else {
                assert!((6.0 * DEG..50.0 * DEG).contains(&phi0));
            }
            let f = rec.param("swing_frequency").unwrap() / pendulum_frequency(c);
            assert!((0.85..=1.0).contains(&f));
        }
        assert_eq!(kinds.len(), 3, "{kinds:?}");
    }

    #[test]
    fn full_rub_goes_round_at_the_wall() {
        let mut senses = [0, 0];
        for seed in 0..30 {
            let rec = generate(Family::FullRub, seed);
            let c = rec.clearance;
            let fw = rec.param("whirl_frequency").unwrap();
            assert!(fw.abs() >= 1.5 * pendulum_frequency(c) * (1.0 - 1e-12));
            assert!(fw.abs() <= 5.0 * rec.spin_frequency * (1.0 + 1e-12));
            senses[usize::from(fw > 0.0)] += 1;
            assert_eq!(rec.truth.len(), rec.len());
            assert!(rec.truth.iter().all(|&t| t == OrbitClass::FullRub));
            for k in 0..rec.len() {
                let r = radius(&rec, k);
                assert!(r >= 0.99 * c - 1e-15 && r <= 1.01 * c + 5e-6, "seed {seed}");
            }
            // The contact angle travels the way of the whirl.
            let mut travel = 0.0;
            for k in 1..rec.len() {
                let a = rec.y[k].atan2(rec.x[k]) - rec.y[k - 1].atan2(rec.x[k - 1]);
                travel += (a + core::f64::consts::PI).rem_euclid(TAU) - core::f64::consts::PI;
            }
            let expected = TAU * fw * rec.duration();
            assert!((travel / expected - 1.0).abs() < 0.05, "seed {seed}");
        }
        assert!(senses[0] > 5 && senses[1] > 5, "{senses:?}");
    }

    #[test]
    fn levitated_orbit_stays_inside_half_the_clearance() {
        for seed in 0..30 {
            let rec = generate(Family::Levitated, seed);
            let c = rec.clearance;
            assert_eq!(rec.truth.len(), rec.len());
            assert!(rec.truth.iter().all(|&t| t == OrbitClass::NoTouchdown));
            assert!(rec.in_contact.iter().all(|&b| !b));
            assert_eq!(rec.first_contact(), None);
            for k in 0..rec.len() {
                assert!(radius(&rec, k) < 0.5 * c, "seed {seed}");
            }
        }
    }

    #[test]
    fn levitated_velocity_is_the_derivative_of_the_position() {
        let mut rng = Rng::new(5);
        let orbit = LevitatedOrbit::draw(&mut rng, 3e-4, 150.0);
        let h = 1e-8;
        for i in 0..20 {
            let t = 0.013 * i as f64;
            let (p0, v) = orbit.state(t);
            let (p1, _) = orbit.state(t + h);
            let (pm, _) = orbit.state(t - h);
            for a in 0..2 {
                let fd = (p1[a] - pm[a]) / (2.0 * h);
                assert!(
                    (fd - v[a]).abs() < 1e-6 * (v[a].abs() + 1e-3),
                    "{fd} {}",
                    v[a]
                );
            }
            assert!(p0[0].hypot(p0[1]) < 0.5 * 3e-4);
        }
    }
}
