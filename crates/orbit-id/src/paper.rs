//! The paper's two-step rule alone, as plain functions, for comparison with the full
//! identifier on the same signals.

use orbit_class::OrbitClass;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex64;

use crate::settings::Settings;

/// The paper's rule: step 1, the mean radius ratio `mean(r)/c` against `no_touchdown_ratio`
/// (below: no touchdown) and `contact_ratio` (below: combined rub and bouncing); step 2, the
/// dominant frequency of `x` (Hz) against `split_frequency` (below: pendulum, above: full
/// rub). No noise correction, no other cue.
pub fn paper_rule(
    mean_radius_ratio: f64,
    dominant_frequency: f64,
    settings: &Settings,
) -> OrbitClass {
    if mean_radius_ratio.is_nan() || mean_radius_ratio < settings.no_touchdown_ratio {
        OrbitClass::NoTouchdown
    } else if mean_radius_ratio < settings.contact_ratio {
        OrbitClass::RubBouncing
    } else if dominant_frequency.abs() < settings.split_frequency {
        OrbitClass::Pendulum
    } else {
        OrbitClass::FullRub
    }
}

/// The paper's rule on one window of samples (`x`, `y` in m, equal lengths ≥ 4), offline:
/// the plain mean of `r`, the arg-max bin of the tapered, mean-removed spectrum of `x`
/// (taper from `settings`, FFT size the next power of two). Allocates; for studies, not for
/// the real-time path. Returns the class, the mean radius ratio and the dominant frequency
/// (Hz, bin centre).
pub fn paper_classify_window(x: &[f64], y: &[f64], settings: &Settings) -> (OrbitClass, f64, f64) {
    assert_eq!(x.len(), y.len(), "x and y must have the same length");
    let l = x.len();
    assert!(l >= 4, "a window needs at least 4 samples, got {l}");
    let mean_r = x
        .iter()
        .zip(y)
        .map(|(a, b)| (a * a + b * b).sqrt())
        .sum::<f64>()
        / l as f64;
    let mx = x.iter().sum::<f64>() / l as f64;
    let n = l.next_power_of_two();
    let mut buf: Vec<Complex64> = (0..n)
        .map(|i| {
            if i < l {
                Complex64::new((x[i] - mx) * settings.taper.weight(i, l), 0.0)
            } else {
                Complex64::new(0.0, 0.0)
            }
        })
        .collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut buf);
    let kmin = (2 * n).div_ceil(l).clamp(1, n / 2 - 1);
    let k = (kmin..n / 2)
        .max_by(|&a, &b| buf[a].norm_sqr().total_cmp(&buf[b].norm_sqr()))
        .unwrap_or(kmin);
    let f = k as f64 * settings.sample_rate / n as f64;
    let rho = mean_r / settings.clearance;
    (paper_rule(rho, f, settings), rho, f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_follows_the_two_steps() {
        let s = Settings::derived(0.25e-3, 10e3);
        assert_eq!(paper_rule(0.1, 500.0, &s), OrbitClass::NoTouchdown);
        assert_eq!(paper_rule(f64::NAN, 500.0, &s), OrbitClass::NoTouchdown);
        assert_eq!(paper_rule(0.8, 500.0, &s), OrbitClass::RubBouncing);
        assert_eq!(paper_rule(1.0, 31.5, &s), OrbitClass::Pendulum);
        assert_eq!(paper_rule(1.0, -700.0, &s), OrbitClass::FullRub);
    }

    #[test]
    fn window_form_on_clean_signals() {
        let c = 0.25e-3;
        let s = Settings::derived(c, 10e3);
        let p = fixtures::synth::pendulum(c, 10e3, 0.2, 0.3, s.pendulum_frequency);
        let l = s.window_len;
        let (class, rho, f) = paper_classify_window(&p.x[..l], &p.y[..l], &s);
        assert_eq!(class, OrbitClass::Pendulum);
        assert!((rho - 1.0).abs() < 1e-9);
        assert!((f - s.pendulum_frequency).abs() < 10e3 / 1024.0);
        let w = fixtures::synth::full_rub(c, 10e3, 0.2, -700.0, 1.0);
        let (class, _, f) = paper_classify_window(&w.x[..l], &w.y[..l], &s);
        assert_eq!(class, OrbitClass::FullRub);
        assert!((f - 700.0).abs() < 10e3 / 1024.0);
    }
}
