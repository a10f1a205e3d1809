//! Settings of the detector and their physics-derived defaults.
//!
//! See the crate-level documentation for the derivation of every default.

use core::fmt;

use serde::{Deserialize, Serialize};

/// Standard gravity, m/s².
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Number of pendulum periods the default window covers.
///
/// A Hann window of duration `T_w` has a main lobe of half-width `2/T_w`; the residual of the
/// removed mean leaks into that lobe and those bins are not searched for lines. With
/// `T_w = 3/f_p` the lobe ends at `2 f_p/3`, below the lowest pendulum frequency
/// `sqrt(2g/(3c)) ≈ 0.82 f_p` (a solid rotor rolling in a fixed bush). A longer window would
/// only add latency: the class can follow a change no faster than about one window.
pub const WINDOW_PENDULUM_PERIODS: f64 = 3.0;

/// Ratio of the frequency split between pendulum and full rub to the pendulum frequency.
///
/// A rotor that stays in contact all the way round a bore of radius `c` needs a centripetal
/// acceleration `c·ω²` at least `g` at the top, i.e. `|ω| ≥ sqrt(g/c) = 2π·f_p`; a pendulum
/// swings at `f_p` or below (`sqrt(2g/(3c))` for a solid rotor rolling in a fixed bush, lower
/// for large swings and for `c_eff > c`). Factor 2 puts the split at an octave above the
/// pendulum, where a full rub still presses on the race with `(4 − 1)·m·g` at the top.
pub const SPLIT_OVER_PENDULUM: f64 = 2.0;

/// False-alarm probability of the spectral line test per analysis (per spectrum).
pub const LINE_FALSE_ALARM: f64 = 1e-3;

/// Taper applied to the window before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Taper {
    /// No taper (`w[n] = 1`). Sharpest lines, worst leakage (−13 dB side lobes).
    Rectangular = 0,
    /// Hann taper `w[n] = sin²(π (n + ½) / L)`: −31 dB side lobes, main lobe ±2 bins of
    /// `1/T_w`.
    #[default]
    Hann = 1,
}

impl Taper {
    /// The integer code (0 rectangular, 1 Hann) used by the FMU parameter `taper`.
    pub const fn code(self) -> i32 {
        self as i32
    }

    /// The taper with the given code.
    pub const fn from_code(code: i32) -> Option<Taper> {
        match code {
            0 => Some(Taper::Rectangular),
            1 => Some(Taper::Hann),
            _ => None,
        }
    }

    /// The weight of sample `n` of a window of `len` samples.
    pub fn weight(self, n: usize, len: usize) -> f64 {
        match self {
            Taper::Rectangular => 1.0,
            Taper::Hann => {
                let s = (core::f64::consts::PI * (n as f64 + 0.5) / len as f64).sin();
                s * s
            }
        }
    }
}

/// Everything the detector needs to know; the field names are the FMU parameter names.
///
/// Build it with [`Settings::derived`] and change what you need; [`Settings::validate`] says
/// which relation between settings is broken. The range of each setting on its own is decided
/// by the OrbitIdentifier's `modelDescription.xml` (its FMU refuses values outside it when
/// they are set); the fixed defaults here are its start values, which a test of the
/// OrbitIdentifier compares. Lengths are in samples, frequencies in Hz, lengths of the orbit in
/// metres, ratios are relative to the clearance.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Radial clearance `c` of the touchdown bearing, m.
    pub clearance: f64,
    /// Sample rate `f_s` of the displacement signals, Hz.
    pub sample_rate: f64,
    /// Expected pendulum frequency `f_p`, Hz. Default `sqrt(g/c)/2π` with standard gravity
    /// (31.5 Hz at c = 0.25 mm). Set it to `sqrt(g/c_eff)/2π` when the support is soft.
    /// Informational: the window length and `split_frequency` are derived from it.
    pub pendulum_frequency: f64,
    /// Analysis window length `L`, samples. Default `ceil(3·f_s/f_p)` (three pendulum
    /// periods, at least 32; 952 samples = 95 ms at 10 kHz and c = 0.25 mm, FFT 1024). The FFT size is the next power of two ≥ `L` (zero padded).
    pub window_len: usize,
    /// Hop between analyses, samples (1 ≤ hop ≤ window_len). Default `L/6`: with
    /// `hysteresis = 2` a new class is reported about `L + hop = 7L/6` samples after it
    /// starts (target: two windows), the timeline has a resolution of `T_w/6` (16 ms at the
    /// reference), and the analysis cost spread over the hop stays well inside the
    /// 100 ns/sample budget.
    pub hop: usize,
    /// Taper applied before the FFT. Default Hann.
    pub taper: Taper,
    /// Mean radius ratio below which the rotor is taken as centred (no touchdown), 1.
    /// Default 0.5: the ISO 14839-2 zone C/D limit for a levitated rotor is half the minimum
    /// clearance; a rotor on its touchdown bearing has a mean radius well above it (the
    /// bouncing of the reference scenarios stays at 0.73–0.99).
    pub no_touchdown_ratio: f64,
    /// Mean radius ratio at and above which the rotor is taken as in permanent contact, 1;
    /// between `no_touchdown_ratio` and this, combined rub and bouncing. Default 0.96: in
    /// contact `r = c + δ ≥ c`, so the noise-corrected mean is ≥ 1; the 4 % margin is more than five
    /// standard errors of the mean of L = 952 samples at SNR 10 dB (σ ≈ 0.22 c per axis,
    /// standard error ≈ 0.007 c) and stays above the bouncing of the reference scenarios (≤ 0.91; the shallow flights of
    /// micro_bouncing, at 0.985, are caught by the shortfall).
    pub contact_ratio: f64,
    /// Mean shortfall of the radius below the clearance, `mean(max(0, c − r))/c`, above which
    /// the rotor is taken as bouncing even when the mean radius is near `c`, 1. Default 0.01:
    /// the orbit classes call a rotor bouncing when it is out of contact at least 10 % of the
    /// time; 10 % of the time in flights averaging 0.1 c deep (a free flight from the bottom
    /// of `sqrt(1.2 c/g)`, 5.5 ms at c = 0.25 mm) gives 0.01. On a soft support the impacts
    /// push `r` above `c` and hide such flights from the mean radius, not from the shortfall.
    pub shortfall_ratio: f64,
    /// Frequency separating pendulum (below) from full rub (above), Hz. Default `2·f_p`
    /// (see [`SPLIT_OVER_PENDULUM`]).
    pub split_frequency: f64,
    /// Horizontal amplitude ratio `A_h = sqrt(2·var(x))/c` separating pendulum (below) from
    /// full rub (above), 1. Default `sin 60° ≈ 0.866`: a full rub round the bore gives
    /// `A_h ≥ 1` (more when the support yields); a pendulum swinging by ±φ₀ gives
    /// `sqrt(1 − J₀(2φ₀))`, and it stays in contact only for φ₀ < 90° (the normal force at
    /// the turning points is `m g cos φ₀`). The widest pendulum of the reference scenarios
    /// swings by 49° (0.78); the split is reached at φ₀ ≈ 56°, between it and the full rub.
    pub amplitude_split: f64,
    /// Orbit-centre ratio `|mean(x + i·y)|/c` below which the orbit is taken as centred
    /// (full rub), 1. Default `J0(π/2)/2 ≈ 0.236`: a pendulum arc of amplitude φ₀ ≤ 90° keeps
    /// its centre at `c·J0(φ₀) ≥ 0.47 c` below the bore centre; a whirl round the bore is
    /// centred (0). The default is half the smallest pendulum value.
    pub centroid_split: f64,
    /// Power ratio a spectral line must exceed over the estimated noise floor, 1. Default
    /// `ln(N/p_fa)` with `N` the FFT size and `p_fa = 1e-3`: the periodogram of white
    /// Gaussian noise is exponentially distributed, so the chance that any of the `N` bins
    /// exceeds the threshold is `N·exp(−T) = p_fa` (≈ 13.8, 11.4 dB for N = 1024).
    pub peak_threshold: f64,
    /// Smallest amplitude a spectral line must have to count, m. Default `1e-3·c` (0.25 µm
    /// at c = 0.25 mm, the resolution of an eddy-current displacement sensor); stops
    /// rounding-level ripple of noise-free signals from being read as a line.
    pub min_line_amplitude: f64,
    /// Hysteresis: a new class replaces the reported one only after winning this many
    /// consecutive analyses, 1. Default 2: if single analyses err independently with
    /// probability p, a false switch needs p² (0.25 % for p = 5 %), at the price of one hop
    /// of latency. The first analysis sets the class directly.
    pub hysteresis: u32,
    /// Whether the bore geometry is estimated from the orbit (see [`crate::bore`]). Default
    /// true. Off, every cue is measured against the prior: a circle of radius `clearance`
    /// centred on the sensor zero (the identifier as it was before the estimator, kept for
    /// comparison).
    pub bore_estimation: bool,
    /// Plausibility bound of the bore estimate relative to the prior, 1: the radius may differ
    /// from `clearance` and the centre from the sensor zero by at most this fraction of
    /// `clearance`. Default 0.3: clearance tolerance, wear and thermal growth of ±10–20 %, and
    /// sensor zero offsets of 5–15 % of the clearance, with margin.
    pub bore_tolerance: f64,
    /// Whether the short analyses may report a class before the analysis window confirms it
    /// (see `docs/model.md`, "Early decisions"). Default true. Off, the reported class is the
    /// analyses' alone, one window and the debounce after a change (the identifier as it was
    /// before the short analyses, kept for comparison); the `touchdown` flag is computed
    /// either way.
    pub early_decision: bool,
}

/// A setting that breaks a relation with others: which one, the value that arrived, what was
/// expected.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingsError {
    /// The field name (the FMU parameter name).
    pub name: &'static str,
    /// The value that arrived.
    pub value: f64,
    /// What was expected, in words.
    pub expected: String,
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "setting `{}` = {} is out of range: expected {}",
            self.name, self.value, self.expected
        )
    }
}

impl std::error::Error for SettingsError {}

/// Smallest window the detector accepts, samples.
pub const MIN_WINDOW: usize = 16;
/// Largest window the detector accepts, samples (2^20).
pub const MAX_WINDOW: usize = 1 << 20;

impl Settings {
    /// The physics-derived defaults for a bearing of radial clearance `clearance` (m) sampled
    /// at `sample_rate` (Hz). See each field for its derivation. The result may still fail
    /// [`validate`](Self::validate) for some pairs (a sample rate too low for the split
    /// frequency of the clearance, for one).
    pub fn derived(clearance: f64, sample_rate: f64) -> Settings {
        Self::derived_with_pendulum(
            clearance,
            sample_rate,
            pendulum_frequency(clearance, STANDARD_GRAVITY),
        )
    }

    /// As [`derived`](Self::derived), for a known pendulum frequency (Hz) instead of the one of
    /// a rigid support, `sqrt(g/c)/2π`: the window and `split_frequency` follow from it.
    pub fn derived_with_pendulum(
        clearance: f64,
        sample_rate: f64,
        pendulum_frequency: f64,
    ) -> Settings {
        let window = (WINDOW_PENDULUM_PERIODS * sample_rate / pendulum_frequency).ceil();
        let window_len = if window.is_finite() && window > 0.0 {
            (window as usize).clamp(32, MAX_WINDOW)
        } else {
            MIN_WINDOW
        };
        Settings {
            clearance,
            sample_rate,
            pendulum_frequency,
            window_len: 0,
            hop: 0,
            taper: Taper::Hann,
            no_touchdown_ratio: 0.5,
            contact_ratio: 0.96,
            shortfall_ratio: 0.01,
            split_frequency: SPLIT_OVER_PENDULUM * pendulum_frequency,
            amplitude_split: 0.75f64.sqrt(),
            centroid_split: 0.236,
            peak_threshold: 0.0,
            min_line_amplitude: 1e-3 * clearance,
            hysteresis: 2,
            bore_estimation: true,
            bore_tolerance: 0.3,
            early_decision: true,
        }
        .with_window_len(window_len)
    }

    /// The same settings with another window length (samples): the hop and the line threshold,
    /// which are derived from the window, follow it.
    pub fn with_window_len(mut self, window_len: usize) -> Settings {
        self.window_len = window_len;
        self.hop = (window_len / 6).max(1);
        self.peak_threshold =
            (window_len.max(1).next_power_of_two() as f64 / LINE_FALSE_ALARM).ln();
        self
    }

    /// The FFT size: the next power of two ≥ `window_len`, samples.
    pub fn fft_len(&self) -> usize {
        self.window_len.next_power_of_two()
    }

    /// Checks what no range of a single setting can express, each a named check with its
    /// message: [`window_fits_the_engine`](Self::window_fits_the_engine),
    /// [`hop_within_the_window`](Self::hop_within_the_window),
    /// [`contact_ratio_above_no_touchdown_ratio`](Self::contact_ratio_above_no_touchdown_ratio),
    /// [`split_frequency_below_nyquist`](Self::split_frequency_below_nyquist) and
    /// [`peak_threshold_above_the_floor`](Self::peak_threshold_above_the_floor). The range of
    /// each setting on its own is the OrbitIdentifier's `modelDescription.xml`'s, checked where
    /// the values are set.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.window_fits_the_engine()?;
        self.hop_within_the_window()?;
        self.contact_ratio_above_no_touchdown_ratio()?;
        self.split_frequency_below_nyquist()?;
        self.peak_threshold_above_the_floor()
    }

    /// The window is one the analysis engine takes: [`MIN_WINDOW`] to [`MAX_WINDOW`] samples
    /// (a window parameter of 0 asks for the derived window, which is always inside).
    pub fn window_fits_the_engine(&self) -> Result<(), SettingsError> {
        if (MIN_WINDOW..=MAX_WINDOW).contains(&self.window_len) {
            return Ok(());
        }
        Err(SettingsError {
            name: "window_len",
            value: self.window_len as f64,
            expected: format!("a window of {MIN_WINDOW} to {MAX_WINDOW} samples"),
        })
    }

    /// `1 ≤ hop ≤ window_len`: every sample is analysed.
    pub fn hop_within_the_window(&self) -> Result<(), SettingsError> {
        if (1..=self.window_len).contains(&self.hop) {
            return Ok(());
        }
        Err(SettingsError {
            name: "hop",
            value: self.hop as f64,
            expected: format!("a hop of 1 to window_len = {} samples", self.window_len),
        })
    }

    /// `contact_ratio > no_touchdown_ratio`: the band of combined rub and bouncing between
    /// them is not empty.
    pub fn contact_ratio_above_no_touchdown_ratio(&self) -> Result<(), SettingsError> {
        if self.contact_ratio > self.no_touchdown_ratio {
            return Ok(());
        }
        Err(SettingsError {
            name: "contact_ratio",
            value: self.contact_ratio,
            expected: format!(
                "a ratio above no_touchdown_ratio = {}",
                self.no_touchdown_ratio
            ),
        })
    }

    /// `0 < split_frequency < sample_rate / 2`: the split lies inside the spectrum.
    pub fn split_frequency_below_nyquist(&self) -> Result<(), SettingsError> {
        let nyquist = 0.5 * self.sample_rate;
        if self.split_frequency > 0.0 && self.split_frequency < nyquist {
            return Ok(());
        }
        Err(SettingsError {
            name: "split_frequency",
            value: self.split_frequency,
            expected: format!("a frequency between 0 and the Nyquist frequency {nyquist} Hz"),
        })
    }

    /// `peak_threshold ≥ 1`: a line must stand out of the noise floor, not under it (a
    /// threshold parameter of 0 asks for the derived one, which is always above).
    pub fn peak_threshold_above_the_floor(&self) -> Result<(), SettingsError> {
        if self.peak_threshold >= 1.0 {
            return Ok(());
        }
        Err(SettingsError {
            name: "peak_threshold",
            value: self.peak_threshold,
            expected: "a power ratio ≥ 1".into(),
        })
    }
}

/// Small-swing pendulum frequency `sqrt(g/c)/2π` of a rotor rolling in a bore of clearance
/// `clearance` (m) under gravity `gravity` (m/s²), Hz.
pub fn pendulum_frequency(clearance: f64, gravity: f64) -> f64 {
    (gravity / clearance).sqrt() / (2.0 * core::f64::consts::PI)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_defaults_for_the_reference_rotor() {
        let s = Settings::derived(0.25e-3, 10e3);
        assert!((s.pendulum_frequency - 31.52).abs() < 0.01);
        assert_eq!(s.window_len, 952);
        assert_eq!(s.hop, 158);
        assert_eq!(s.fft_len(), 1024);
        assert!((s.split_frequency - 63.04).abs() < 0.02);
        assert!((s.peak_threshold - 13.84).abs() < 0.01);
        s.validate().unwrap();
    }

    /// Each relation refuses by name, with the value and what was expected.
    #[test]
    fn each_relation_names_the_setting_the_value_and_the_expectation() {
        type Case = (fn(&mut Settings), &'static str, &'static str);
        let cases: [Case; 6] = [
            (|s| s.window_len = 8, "window_len", "16 to 1048576 samples"),
            (|s| s.hop = 0, "hop", "1 to window_len = 952 samples"),
            (|s| s.hop = 953, "hop", "1 to window_len = 952 samples"),
            (
                |s| s.contact_ratio = 0.5,
                "contact_ratio",
                "above no_touchdown_ratio = 0.5",
            ),
            (
                |s| s.split_frequency = 5000.0,
                "split_frequency",
                "Nyquist frequency 5000 Hz",
            ),
            (|s| s.peak_threshold = 0.5, "peak_threshold", "≥ 1"),
        ];
        for (change, name, expected) in cases {
            let mut s = Settings::derived(0.25e-3, 10e3);
            change(&mut s);
            let e = s.validate().unwrap_err();
            assert_eq!(e.name, name);
            let text = e.to_string();
            assert!(
                text.contains(&format!("`{name}`")) && text.contains(expected),
                "{text}"
            );
        }
        // A sample rate too low for the split frequency derived from the clearance.
        let e = Settings::derived(0.25e-3, 100.0).validate().unwrap_err();
        assert_eq!(e.name, "split_frequency");
    }

    #[test]
    fn taper_codes_round_trip() {
        for t in [Taper::Rectangular, Taper::Hann] {
            assert_eq!(Taper::from_code(t.code()), Some(t));
        }
        assert_eq!(Taper::from_code(2), None);
    }
}
