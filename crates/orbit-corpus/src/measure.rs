//! What a real installation does to the signals: clearance error, sensor offsets and gains,
//! 1× runout and noise.

use core::f64::consts::{FRAC_1_SQRT_2, TAU};

use serde::Serialize;

use crate::Record;
use crate::rng::Rng;

/// The imperfections of an installation, each relative to the record's clearance c.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Installation {
    /// Relative error of the clearance the identifier is given: it is given
    /// `c · (1 + clearance_error)` \[-\].
    pub clearance_error: f64,
    /// Zero offset of the x sensor, in units of c \[-\].
    pub offset_x: f64,
    /// Zero offset of the y sensor, in units of c \[-\].
    pub offset_y: f64,
    /// Sensitivity of the x sensor \[-\].
    pub gain_x: f64,
    /// Sensitivity of the y sensor \[-\].
    pub gain_y: f64,
    /// Amplitude of the forward-rotating 1× runout vector at the spin frequency, in units of
    /// c \[-\].
    pub runout: f64,
    /// Phase of the runout vector at t = 0 \[rad\].
    pub runout_phase: f64,
}

impl Installation {
    /// No imperfection: the exact clearance, no offset, unit gains, no runout.
    pub const PERFECT: Installation = Installation {
        clearance_error: 0.0,
        offset_x: 0.0,
        offset_y: 0.0,
        gain_x: 1.0,
        gain_y: 1.0,
        runout: 0.0,
        runout_phase: 0.0,
    };

    /// The imperfections at their maxima, each alone and all combined, with names:
    /// `perfect`; `clearance+20%` and `clearance-20%` (clearance error ±0.2); `offset_0`,
    /// `offset_90`, `offset_180`, `offset_270` (an offset of 0.15 c towards 0°, 90°, 180°,
    /// 270° from +x); `gains` (x 0.9, y 1.1) and `gains_low` (0.9, 0.9); `runout` (0.05 c);
    /// `combined` (clearance +0.2, offset 0.15 c towards 225°, gains 1.1/0.9, runout 0.05 c).
    pub fn extremes() -> Vec<(&'static str, Installation)> {
        let p = Installation::PERFECT;
        let offset = |deg: f64| {
            let a = deg.to_radians();
            Installation {
                offset_x: 0.15 * a.cos(),
                offset_y: 0.15 * a.sin(),
                ..p
            }
        };
        // Exact zeros for the axis directions (cos 90° is 6e-17 in floating point).
        let axis = |x: f64, y: f64| Installation {
            offset_x: x,
            offset_y: y,
            ..p
        };
        vec![
            ("perfect", p),
            (
                "clearance+20%",
                Installation {
                    clearance_error: 0.2,
                    ..p
                },
            ),
            (
                "clearance-20%",
                Installation {
                    clearance_error: -0.2,
                    ..p
                },
            ),
            ("offset_0", axis(0.15, 0.0)),
            ("offset_90", axis(0.0, 0.15)),
            ("offset_180", axis(-0.15, 0.0)),
            ("offset_270", axis(0.0, -0.15)),
            (
                "gains",
                Installation {
                    gain_x: 0.9,
                    gain_y: 1.1,
                    ..p
                },
            ),
            (
                "gains_low",
                Installation {
                    gain_x: 0.9,
                    gain_y: 0.9,
                    ..p
                },
            ),
            ("runout", Installation { runout: 0.05, ..p }),
            (
                "combined",
                Installation {
                    clearance_error: 0.2,
                    gain_x: 1.1,
                    gain_y: 0.9,
                    runout: 0.05,
                    ..offset(225.0)
                },
            ),
        ]
    }
}

impl Default for Installation {
    /// [`Installation::PERFECT`].
    fn default() -> Self {
        Installation::PERFECT
    }
}

/// The noise standard deviation per axis \[m\] at a signal-to-noise ratio of `snr_db` dB
/// relative to `c²/2`: `σ = c · 10^(−snr_db/20) / √2`, for a clearance `clearance` \[m\].
pub fn noise_sigma(clearance: f64, snr_db: f64) -> f64 {
    clearance * 10f64.powf(-snr_db / 20.0) * FRAC_1_SQRT_2
}

/// The measured signals of `record` \[m\] through installation `inst`:
/// `sensor = offset·c + gain·(x_true + runout vector(t)) + noise` per axis, with the runout
/// vector `runout·c·(cos(2π f_spin t + phase), sin(2π f_spin t + phase))` at the record's
/// spin frequency (for a plant record its initial spin: the runout does not follow the
/// coast-down) and white Gaussian noise of `σ =` [`noise_sigma`]`(c, snr_db)` per axis
/// (`None`: noise-free), drawn from `noise_seed` (same seed, same noise). Returns
/// `(x, y, clearance parameter to give the identifier = c·(1 + clearance_error))`.
pub fn measure(
    record: &Record,
    inst: &Installation,
    snr_db: Option<f64>,
    noise_seed: u64,
) -> (Vec<f64>, Vec<f64>, f64) {
    let c = record.clearance;
    let sigma = snr_db.map_or(0.0, |snr| noise_sigma(c, snr));
    let mut rng = Rng::new(noise_seed);
    let w = TAU * record.spin_frequency;
    let n = record.len();
    let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let t = k as f64 / record.sample_rate;
        let (s, co) = (w * t + inst.runout_phase).sin_cos();
        let rx = inst.runout * c * co;
        let ry = inst.runout * c * s;
        let (nx, ny) = if sigma > 0.0 {
            (sigma * rng.gaussian(), sigma * rng.gaussian())
        } else {
            (0.0, 0.0)
        };
        x.push(inst.offset_x * c + inst.gain_x * (record.x[k] + rx) + nx);
        y.push(inst.offset_y * c + inst.gain_y * (record.y[k] + ry) + ny);
    }
    (x, y, c * (1.0 + inst.clearance_error))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Family, generate};

    #[test]
    fn extremes_are_named_and_at_their_maxima() {
        let ex = Installation::extremes();
        let names: Vec<_> = ex.iter().map(|e| e.0).collect();
        assert_eq!(
            names,
            [
                "perfect",
                "clearance+20%",
                "clearance-20%",
                "offset_0",
                "offset_90",
                "offset_180",
                "offset_270",
                "gains",
                "gains_low",
                "runout",
                "combined"
            ]
        );
        assert_eq!(ex[0].1, Installation::PERFECT);
        for (name, i) in &ex[3..7] {
            assert!(
                (i.offset_x.hypot(i.offset_y) - 0.15).abs() < 1e-15,
                "{name}"
            );
        }
        let comb = ex[10].1;
        assert!((comb.offset_x + 0.15 * FRAC_1_SQRT_2).abs() < 1e-15);
        assert!((comb.offset_y + 0.15 * FRAC_1_SQRT_2).abs() < 1e-15);
        assert_eq!((comb.gain_x, comb.gain_y, comb.runout), (1.1, 0.9, 0.05));
        assert_eq!(comb.clearance_error, 0.2);
    }

    #[test]
    fn noise_has_the_specified_sigma() {
        let mut rec = generate(Family::Levitated, 9);
        // A long record: 200 000 samples of the orbit repeated.
        let n = rec.len();
        for k in 0..(200_000 - n) {
            rec.x.push(rec.x[k]);
            rec.y.push(rec.y[k]);
        }
        let c = rec.clearance;
        for snr in [0.0, 20.0, 40.0] {
            let (x, y, clearance) = measure(&rec, &Installation::PERFECT, Some(snr), 3);
            assert_eq!(clearance, c);
            let sigma = noise_sigma(c, snr);
            for (m, t) in [(&x, &rec.x), (&y, &rec.y)] {
                let var =
                    m.iter().zip(t).map(|(a, b)| (a - b).powi(2)).sum::<f64>() / m.len() as f64;
                assert!(
                    (var.sqrt() / sigma - 1.0).abs() < 0.03,
                    "{snr}: {}",
                    var.sqrt()
                );
            }
        }
        // σ per axis at SNR 0 dB relative to c²/2 is c/√2.
        assert!((noise_sigma(c, 0.0) - c / 2f64.sqrt()).abs() < 1e-18);
        let (a, _, _) = measure(&rec, &Installation::PERFECT, Some(20.0), 3);
        let (b, _, _) = measure(&rec, &Installation::PERFECT, Some(20.0), 3);
        let (d, _, _) = measure(&rec, &Installation::PERFECT, Some(20.0), 4);
        assert_eq!(a, b);
        assert_ne!(a, d);
    }

    #[test]
    fn offset_gain_and_runout_are_applied() {
        let rec = generate(Family::Pendulum, 4);
        let c = rec.clearance;
        let (x, y, cl) = measure(&rec, &Installation::PERFECT, None, 0);
        assert_eq!(
            (x.as_slice(), y.as_slice(), cl),
            (rec.x.as_slice(), rec.y.as_slice(), c)
        );
        let inst = Installation {
            clearance_error: -0.2,
            offset_x: 0.1,
            offset_y: -0.05,
            gain_x: 0.9,
            gain_y: 1.2,
            runout: 0.05,
            runout_phase: 0.3,
        };
        let (x, y, cl) = measure(&rec, &inst, None, 0);
        assert!((cl - 0.8 * c).abs() < 1e-18);
        let w = TAU * rec.spin_frequency;
        for k in (0..rec.len()).step_by(97) {
            let t = k as f64 / rec.sample_rate;
            let ex = 0.1 * c + 0.9 * (rec.x[k] + 0.05 * c * (w * t + 0.3).cos());
            let ey = -0.05 * c + 1.2 * (rec.y[k] + 0.05 * c * (w * t + 0.3).sin());
            assert!((x[k] - ex).abs() < 1e-18 && (y[k] - ey).abs() < 1e-18);
        }
        // The runout alone is a forward circle of 0.05 c at the spin frequency.
        let only = Installation {
            runout: 0.05,
            ..Installation::PERFECT
        };
        let (x, y, _) = measure(&rec, &only, None, 0);
        for k in 0..rec.len() {
            let d = (x[k] - rec.x[k]).hypot(y[k] - rec.y[k]);
            assert!((d - 0.05 * c).abs() < 1e-15);
        }
    }
}
