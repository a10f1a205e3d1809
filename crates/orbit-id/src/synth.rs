//! Synthetic displacement signals of known answer for tests and validation studies.
//!
//! Coordinates: `x` horizontal, `y` vertical up, both in m, relative to the bearing centre;
//! gravity pulls towards −y. Every generator is deterministic (seeded where random).

use crate::settings::STANDARD_GRAVITY;
use core::f64::consts::{PI, TAU};

/// A sampled pair of displacement signals.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// Horizontal displacement, m.
    pub x: Vec<f64>,
    /// Vertical displacement (up), m.
    pub y: Vec<f64>,
    /// Sample rate, Hz.
    pub sample_rate: f64,
}

impl Signal {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when there are no samples.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// This signal followed by `other` (same sample rate).
    pub fn then(mut self, other: &Signal) -> Signal {
        assert_eq!(self.sample_rate, other.sample_rate, "sample rates differ");
        self.x.extend_from_slice(&other.x);
        self.y.extend_from_slice(&other.y);
        self
    }

    /// Mean power per axis `mean(x² + y²)/2` of the signal, m² (the reference of
    /// [`add_noise_snr`]).
    pub fn power_per_axis(&self) -> f64 {
        let n = self.len().max(1) as f64;
        self.x
            .iter()
            .zip(&self.y)
            .map(|(a, b)| a * a + b * b)
            .sum::<f64>()
            / (2.0 * n)
    }
}

fn samples(sample_rate: f64, duration: f64) -> usize {
    (duration * sample_rate).round().max(0.0) as usize
}

fn from_fn(sample_rate: f64, duration: f64, f: impl Fn(f64) -> (f64, f64)) -> Signal {
    let n = samples(sample_rate, duration);
    let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        let (a, b) = f(i as f64 / sample_rate);
        x.push(a);
        y.push(b);
    }
    Signal { x, y, sample_rate }
}

/// Pendulum vibration: the rotor stays in contact at the bottom of the bore and swings on the
/// arc `φ(t) = φ₀ sin(2π f t)`, `x = c sin φ`, `y = −c cos φ`, with `sin φ₀ = swing_ratio`
/// (the horizontal amplitude over the clearance, ≤ 1) and `frequency` in Hz.
pub fn pendulum(
    clearance: f64,
    sample_rate: f64,
    duration: f64,
    swing_ratio: f64,
    frequency: f64,
) -> Signal {
    let phi0 = swing_ratio.clamp(-1.0, 1.0).asin();
    from_fn(sample_rate, duration, |t| {
        let phi = phi0 * (TAU * frequency * t).sin();
        (clearance * phi.sin(), -clearance * phi.cos())
    })
}

/// Full rub: the rotor travels round the bore at radius `radius_ratio·c` with the signed whirl
/// frequency `whirl_frequency` (Hz; negative = backward whirl).
pub fn full_rub(
    clearance: f64,
    sample_rate: f64,
    duration: f64,
    whirl_frequency: f64,
    radius_ratio: f64,
) -> Signal {
    let a = radius_ratio * clearance;
    from_fn(sample_rate, duration, |t| {
        let th = TAU * whirl_frequency * t - 0.5 * PI;
        (a * th.cos(), a * th.sin())
    })
}

/// The rotor resting at the bottom of the bore: `x = 0`, `y = −c`.
pub fn resting(clearance: f64, sample_rate: f64, duration: f64) -> Signal {
    from_fn(sample_rate, duration, |_| (0.0, -clearance))
}

/// A levitated rotor: a small synchronous orbit of radius `orbit_ratio·c` at
/// `spin_frequency` (Hz) round the bearing centre.
pub fn levitated(
    clearance: f64,
    sample_rate: f64,
    duration: f64,
    orbit_ratio: f64,
    spin_frequency: f64,
) -> Signal {
    let a = orbit_ratio * clearance;
    from_fn(sample_rate, duration, |t| {
        let th = TAU * spin_frequency * t;
        (a * th.cos(), a * th.sin())
    })
}

/// Combined rub and bouncing: ballistic flights under gravity inside the bore, with impacts on
/// the race. At each impact the tangential velocity keeps 80 % and the rotor is relaunched
/// towards the centre with a speed that would lift it `hop_ratio·c` from the bottom (±20 %,
/// seeded), plus a random tangential kick: the energy the unbalance feeds in. Integrated at 8
/// sub-steps per sample.
pub fn bouncing(
    clearance: f64,
    sample_rate: f64,
    duration: f64,
    hop_ratio: f64,
    seed: u64,
) -> Signal {
    let c = clearance;
    let g = STANDARD_GRAVITY;
    let v0 = (2.0 * g * hop_ratio * c).sqrt();
    let mut rng = Rng::new(seed);
    let n = samples(sample_rate, duration);
    let sub = 8;
    let dt = 1.0 / (sample_rate * sub as f64);
    let (mut px, mut py) = (0.0, -c);
    let (mut vx, mut vy) = (0.2 * v0, v0);
    let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        x.push(px);
        y.push(py);
        for _ in 0..sub {
            vy -= g * dt;
            px += vx * dt;
            py += vy * dt;
            let r = (px * px + py * py).sqrt();
            if r >= c {
                let (nx, ny) = (px / r, py / r);
                px = nx * c;
                py = ny * c;
                let vn = vx * nx + vy * ny;
                if vn > 0.0 {
                    let (tx, ty) = (-ny, nx);
                    let vt = 0.8 * (vx * tx + vy * ty) + 0.3 * v0 * (2.0 * rng.uniform() - 1.0);
                    let launch = v0 * (0.8 + 0.4 * rng.uniform());
                    vx = vt * tx - launch * nx;
                    vy = vt * ty - launch * ny;
                }
            }
        }
    }
    Signal { x, y, sample_rate }
}

/// Combined rub and bouncing on a soft support: the rotor dwells `dwell` s at the bottom of
/// the bore pressed `overshoot·c` into the yielding race (`r = (1 + overshoot)·c`), then flies
/// for `flight` s on a parabola `depth·c` deep, again and again, drifting sideways a little.
/// Its mean radius is near (or above) `c`, so the mean alone misses the flights.
pub fn soft_support_bouncing(
    clearance: f64,
    sample_rate: f64,
    duration: f64,
    dwell: f64,
    flight: f64,
    depth: f64,
    overshoot: f64,
) -> Signal {
    let period = dwell + flight;
    from_fn(sample_rate, duration, |t| {
        let k = (t / period).floor();
        let u = t - k * period;
        let r = if u < dwell {
            (1.0 + overshoot) * clearance
        } else {
            let v = (u - dwell) / flight;
            clearance * (1.0 - 4.0 * depth * v * (1.0 - v))
        };
        // The contact point wanders ±10° round the bottom from one bounce to the next.
        let ang = -0.5 * PI + 0.17 * (1.3 * k).sin();
        (r * ang.cos(), r * ang.sin())
    })
}

/// Adds white Gaussian noise of standard deviation `sigma` (m) to each axis.
pub fn add_noise(signal: &mut Signal, sigma: f64, seed: u64) {
    let mut rng = Rng::new(seed);
    for v in signal.x.iter_mut().chain(signal.y.iter_mut()) {
        *v += sigma * rng.gaussian();
    }
}

/// Adds white Gaussian noise at a signal-to-noise ratio `snr_db` (dB) defined on the
/// noise-free displacement: `SNR = 10 log₁₀(P/σ²)` with `P = mean(x² + y²)/2` the mean power
/// per axis (including the static offset: a rotor at the bottom has `P ≈ c²/2`). Returns σ, m.
pub fn add_noise_snr(signal: &mut Signal, snr_db: f64, seed: u64) -> f64 {
    let sigma = (signal.power_per_axis() / 10f64.powf(snr_db / 10.0)).sqrt();
    add_noise(signal, sigma, seed);
    sigma
}

/// A tiny deterministic random generator (SplitMix64) for reproducible signals.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    /// A generator with the given seed.
    pub fn new(seed: u64) -> Rng {
        Rng(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    pub fn gaussian(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generators_have_their_geometry() {
        let c = 0.25e-3;
        let p = pendulum(c, 10e3, 0.1, 0.3, 31.5);
        assert_eq!(p.len(), 1000);
        for (x, y) in p.x.iter().zip(&p.y) {
            assert!(((x * x + y * y).sqrt() - c).abs() < 1e-12 && *y < 0.0);
        }
        let w = full_rub(c, 10e3, 0.1, -700.0, 1.0);
        assert!((w.power_per_axis() - c * c / 2.0).abs() < 1e-15);
        let b = bouncing(c, 10e3, 1.0, 0.3, 1);
        let mean_r =
            b.x.iter()
                .zip(&b.y)
                .map(|(x, y)| (x * x + y * y).sqrt())
                .sum::<f64>()
                / b.len() as f64;
        assert!(mean_r > 0.6 * c && mean_r < 0.93 * c, "{}", mean_r / c);
        assert!(
            b.x.iter()
                .zip(&b.y)
                .all(|(x, y)| (x * x + y * y).sqrt() <= c * (1.0 + 1e-9))
        );
    }

    #[test]
    fn noise_has_the_requested_power() {
        let c = 1.0;
        let mut s = resting(c, 1e3, 100.0);
        let sigma = add_noise_snr(&mut s, 10.0, 7);
        assert!((sigma - (0.05f64).sqrt()).abs() < 1e-12);
        let n = s.len() as f64;
        let var = s.x.iter().map(|v| v * v).sum::<f64>() / n;
        assert!((var / (sigma * sigma) - 1.0).abs() < 0.03, "{var}");
    }
}
