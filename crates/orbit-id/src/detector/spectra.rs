//! The spectral stage of an analysis: the window into one FFT, the power spectra of
//! `z = x + i·y` and of `x` from it, the noise floor, the dominant lines with their tests, and
//! the runout line. See `docs/model.md`, section "The identifier", subsections "Windows and
//! spectra" and "Runout".
//!
//! The FFT, its scratch and both power spectra live in buffers allocated once from the
//! settings; nothing here allocates.

use core::f64::consts::PI;
use std::sync::Arc;

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::noise::noise_floor;
use crate::settings::Settings;

/// Directionality `|P₊ − P₋|/(P₊ + P₋)` above which a line of `x + i·y` is a whirl (the
/// forward and backward powers differ by more than a factor 2).
const DIRECTIONAL: f64 = 1.0 / 3.0;
/// Bins above a sensor line's lobe against which it must stand out, and the share of the
/// power of its lobe and twice those bins that the lobe must hold.
const RUNOUT_SPREAD_BINS: usize = 10;
const RUNOUT_CONCENTRATION: f64 = 0.7;
/// Harmonics of the swing (of the dominant line of `x` below the split) that are neither a
/// sensor line nor fast motion: `e^{iφ(t)}` of a swing `φ₀ sin ω_p t` has its h-th harmonic at
/// `J_h(φ₀)`, 0.12 at h = 2 and 0.02 at h = 3 for the widest swing that stays in contact
/// (±60°), and a swing that wide is anharmonic enough to put a few 10⁻³ of the clearance into
/// h = 4 and 5; from h = 7 on they fall below 10⁻⁴.
const SWING_HARMONICS: usize = 6;
/// Allowance on the Bessel bound of a swing's harmonics for the distortion of a wide swing.
const SWING_ANHARMONIC: f64 = 10.0;
/// Directionality `|P₊ − P₋|/(P₊ + P₋)` above which a line at a harmonic of the swing is
/// still a candidate for the sensor line (a turning runout vector, one-sided).
const RUNOUT_ONE_SIDED: f64 = 0.8;
/// Noise per axis (clearances) above which a symmetric sensor line no longer counts, only a
/// one-sided one (about 31 dB on the definition of docs/validation.md).
const SYMMETRIC_LINE_MAX_NOISE: f64 = 0.02;
/// Lowest frequency of the fast-motion band, in swing frequencies.
const FAST_BAND_OVER_SWING: f64 = 3.5;
/// Power of a sensor line's peak bin over the mean power per bin of the bins above its lobe:
/// a tone, not a local maximum of broadband motion or noise (the largest of a thousand
/// exponential noise bins reaches about 7 times their mean).
const RUNOUT_PEAK_OVER_NEIGHBOURS: f64 = 20.0;
/// Largest share of a sensor line's power its harmonics (2f, 3f) may hold.
const RUNOUT_HARMONICS: f64 = 0.01;
/// Largest radial amplitude taken for a sensor line, clearances (targets' runout is 1–5 %, an
/// out-of-round target's ripple up to 3 %); a larger line is the orbit.
const RUNOUT_MAX: f64 = 0.1;
/// Smallest radial amplitude taken for a sensor line, clearances: below it the line changes the
/// cues by less than their margins.
const RUNOUT_MIN: f64 = 0.005;

/// The dominant line of the spectrum of `x` (outside the DC main lobe, below Nyquist).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct XLine {
    /// Frequency, Hz: the arg-max bin refined by the vertex of a parabola through the
    /// logarithms of the peak and its neighbours. The paper's rule reads it whether the line
    /// is significant or not.
    pub frequency: f64,
    /// Its power exceeds `peak_threshold` times the noise floor and its amplitude
    /// `min_line_amplitude`.
    pub significant: bool,
}

/// The dominant line of the full spectrum of `z = x + i·y` (either sign of frequency).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum ZLine {
    /// No line passes the tests of [`XLine::significant`] (with the floor of `z`).
    Absent,
    /// A significant line whose forward and backward powers differ by at most a factor 2:
    /// planar motion (a swing), not a whirl.
    Planar,
    /// A significant directional line: a whirl at `frequency` Hz, positive forward.
    Whirl { frequency: f64 },
}

impl ZLine {
    /// The whirl frequency, Hz, when the line is a whirl.
    pub fn whirl(self) -> Option<f64> {
        match self {
            ZLine::Whirl { frequency } => Some(frequency),
            ZLine::Absent | ZLine::Planar => None,
        }
    }
}

/// What the spectrum of one window says.
#[derive(Debug, Clone, Copy)]
pub(super) struct SpectralCues {
    /// Variance of the white sensor noise per axis, m² (`E|Z_k|² = 2σ²Σw²`).
    pub noise_variance: f64,
    pub x_line: XLine,
    pub z_line: ZLine,
    /// RMS amplitude of the radial motion above a few swing frequencies other than the sensor
    /// line, the strongest fast line and the swing's harmonics, noise removed, m (see
    /// [`Spectra::fast_motion`]).
    pub fast_motion: f64,
    /// The smallest fast motion the noise lets the spectrum measure, m: the three standard
    /// deviations of the noise's sum that [`Spectra::fast_motion`] subtracts, as an amplitude.
    pub fast_motion_limit: f64,
    /// The sharp single tone above `split_frequency` that may be the sensors' own line
    /// (runout or an out-of-round target, see [`SensorErrors`]); None when none passes.
    pub sensor_line: Option<SensorLine>,
    /// The line of `x` is significant and below `split_frequency`: the journal swings.
    pub swinging: bool,
}

/// A sharp single tone of the full spectrum at `±f`: its forward and backward amplitudes and
/// the product of its two peak bins, which carries their relative phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct SensorLine {
    /// Amplitudes of the components `P·e^{iωt}` and `M·e^{−iωt}`, m.
    pub forward: f64,
    pub backward: f64,
    /// `Z_k·Z_{N−k}` at the peak bin: its phase is that of `P·M`, whatever the time origin
    /// and the bin offset (the window's phase factors at `±δ` cancel).
    pub cross: Complex64,
}

impl SensorLine {
    /// Amplitude of the tone's radial component along the direction `(du, dv)` (any length):
    /// with `P`, `M` turned into that frame, the radial displacement is
    /// `Re((P + M̄)·e^{iωt})`, of amplitude `|P + M̄|`, so
    /// `a_r² = A₊² + A₋² + 2A₊A₋·cos θ`, `θ` the phase of `P·M·e^{−2iψ}`. A turning runout
    /// vector (`A₋ = 0`) gives `A₊`; a radial ripple `(1 + a cos ωt)·e^{iψ}` gives
    /// `A₊ + A₋ = a`; a tangential rocking gives `|A₊ − A₋| ≈ 0`. With no direction (an orbit
    /// centred on the bore) the larger bound `A₊ + A₋`.
    pub fn radial_amplitude(&self, du: f64, dv: f64) -> f64 {
        let (a, b) = (self.forward, self.backward);
        let q = du * du + dv * dv;
        let norm = self.cross.norm();
        if q <= 0.0 || norm <= 0.0 {
            return a + b;
        }
        // e^{−2iψ} = conj(d)²/|d|².
        let turn = Complex64::new(du * du - dv * dv, -2.0 * du * dv) / q;
        let cos = (self.cross * turn).re / norm;
        (a * a + b * b + 2.0 * a * b * cos).max(0.0).sqrt()
    }
}

impl SpectralCues {
    /// A coherent line stands out: the swing (the line of `x`) or a whirl.
    pub fn coherent(&self) -> bool {
        self.x_line.significant || self.z_line.whirl().is_some()
    }
}

/// What the sensors add to the orbit, in clearances of the prior; the geometry and the cues
/// are corrected for both.
#[derive(Debug, Clone, Copy)]
pub(super) struct SensorErrors {
    /// Standard deviation of the white noise per axis.
    pub noise: f64,
    /// Radial amplitude of the sensor line, 0 unless the spectrum's candidate is within
    /// `[RUNOUT_MIN, RUNOUT_MAX]` (a larger line is the orbit, not runout).
    pub runout: f64,
}

impl SensorErrors {
    /// The sensor errors of a window whose orbit centre lies at `(du, dv)` from the bore
    /// centre (clearances): the sensor line counts by its radial amplitude there.
    ///
    /// Only the one-sided part of the line counts (a turning runout vector) under noise above
    /// [`SYMMETRIC_LINE_MAX_NOISE`] and when the journal does not swing: a symmetric pair can
    /// then as well be the fundamental of a rotor hopping once a revolution, whose harmonics
    /// the noise hides or whose contact point stays put; an out-of-round target's ripple shows
    /// as the sensors' own along a swing, riding on the arc the journal traces, and under noise
    /// a ripple of a few per cent changes the cues by less than their noise allowances.
    pub fn new(spec: &SpectralCues, clearance: f64, du: f64, dv: f64) -> SensorErrors {
        let noise = spec.noise_variance.sqrt() / clearance;
        SensorErrors {
            noise,
            runout: spec
                .sensor_line
                .map(|l| {
                    if noise > SYMMETRIC_LINE_MAX_NOISE || !spec.swinging {
                        (l.forward - l.backward).abs() / clearance
                    } else {
                        l.radial_amplitude(du, dv) / clearance
                    }
                })
                .filter(|a| (RUNOUT_MIN..=RUNOUT_MAX).contains(a))
                .unwrap_or(0.0),
        }
    }
}

/// The FFT plan, the taper and the spectral work buffers, all from the settings.
#[derive(Clone)]
pub(super) struct Spectra {
    fft: Arc<dyn Fft<f64>>,
    taper: Vec<f64>,
    taper_sum: f64,
    taper_sq_sum: f64,
    /// The tapered window, zero padded to the FFT size `N`; after [`transform`](Self::transform)
    /// its spectrum `Z`.
    pub(super) buf: Vec<Complex64>,
    pub(super) scratch: Vec<Complex64>,
    /// `|Z_k|²`, `k = 0 .. N`.
    pub(super) pz: Vec<f64>,
    /// `|X_k|²`, `k = 0 ..= N/2`.
    pub(super) px: Vec<f64>,
}

impl Spectra {
    pub fn new(s: &Settings) -> Spectra {
        let l = s.window_len;
        let n = s.fft_len();
        let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
        let taper: Vec<f64> = (0..l).map(|i| s.taper.weight(i, l)).collect();
        let taper_sum = taper.iter().sum();
        let taper_sq_sum = taper.iter().map(|w| w * w).sum();
        let scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        Spectra {
            fft,
            taper,
            taper_sum,
            taper_sq_sum,
            buf: vec![Complex64::new(0.0, 0.0); n],
            scratch,
            pz: vec![0.0; n],
            px: vec![0.0; n / 2 + 1],
        }
    }

    /// The first half of an analysis: the ring `xs`, `ys` (oldest sample at `head`) copied
    /// oldest first, mean `(mx, my)` removed, tapered and zero padded, then one complex FFT
    /// of `z = x + i·y`.
    pub fn transform(&mut self, xs: &[f64], ys: &[f64], head: usize, mx: f64, my: f64) {
        let l = xs.len();
        let older = l - head;
        copy_tapered(
            &xs[head..],
            &ys[head..],
            &self.taper[..older],
            &mut self.buf[..older],
            mx,
            my,
        );
        copy_tapered(
            &xs[..head],
            &ys[..head],
            &self.taper[older..],
            &mut self.buf[older..l],
            mx,
            my,
        );
        self.buf[l..].fill(Complex64::new(0.0, 0.0));
        self.fft
            .process_with_scratch(&mut self.buf, &mut self.scratch);
    }

    /// The spectral cues of the transformed window, whose orbit centre lies at `(du, dv)` from
    /// the bore centre (clearances; the radial direction of the fast motion).
    pub fn analyse(&mut self, s: &Settings, du: f64, dv: f64) -> SpectralCues {
        let l = s.window_len;
        let n = self.buf.len();
        // Bins inside the main lobe of DC (±2 resolution cells of the window) are not used.
        let kmin = ((2 * n).div_ceil(l)).clamp(1, n / 2 - 1);
        let (kx, kz) = self.power_spectra(kmin);
        let floor_z = noise_floor(&self.pz[kmin..=n - kmin]);
        let df = s.sample_rate / n as f64;
        let x_line = self.x_line(kx, floor_z, df, s);
        // x = c sin(φ₀ sin ω_p t) has its fundamental at 2c·J₁(φ₀) ≈ c·φ₀.
        let swing = (x_line.frequency < s.split_frequency).then(|| Swing {
            frequency: x_line.frequency,
            angle: (2.0 * self.px[kx].sqrt() / self.taper_sum / s.clearance).min(PI / 2.0),
        });
        let grid = Grid {
            kmin,
            df,
            floor: floor_z,
        };
        let line = self.sensor_line(grid, swing, s);
        let (fast_motion, fast_motion_limit) =
            self.fast_motion(grid, swing, line.map(|l| l.1), (du, dv), s);
        SpectralCues {
            noise_variance: floor_z / (2.0 * self.taper_sq_sum),
            x_line,
            z_line: self.z_line(kz, floor_z, df, s),
            sensor_line: line.map(|l| l.0),
            swinging: x_line.significant && x_line.frequency < s.split_frequency,
            fast_motion,
            fast_motion_limit,
        }
    }

    /// Power spectra of `z` and of `x` (`X_k = (Z_k + conj Z_{N−k})/2`) from the FFT buffer
    /// into `pz`, `px`, and their peaks from bin `kmin` on, in one pass over `k` and `N − k`:
    /// the peak bin of `x` (below `N/2`) and of `z` (either half).
    fn power_spectra(&mut self, kmin: usize) -> (usize, usize) {
        let n = self.buf.len();
        let half = n / 2;
        let (mut kx, mut bx) = (kmin, f64::NEG_INFINITY);
        let (mut kz, mut bz) = (kmin, f64::NEG_INFINITY);
        self.pz[0] = self.buf[0].norm_sqr();
        self.px[0] = self.buf[0].re * self.buf[0].re;
        for k in 1..=half {
            let a = self.buf[k];
            let b = self.buf[n - k];
            let (pa, pb) = (a.norm_sqr(), b.norm_sqr());
            self.pz[k] = pa;
            self.pz[n - k] = pb;
            let p = 0.25 * (a + b.conj()).norm_sqr();
            self.px[k] = p;
            if k >= kmin {
                if k < half && p > bx {
                    bx = p;
                    kx = k;
                }
                if pa > bz {
                    bz = pa;
                    kz = k;
                }
                if pb > bz {
                    bz = pb;
                    kz = n - k;
                }
            }
        }
        (kx, kz)
    }

    /// The line of `x` at its peak bin `kx`, tested against the floor of `x` (half that of
    /// `z`, `floor_z`).
    fn x_line(&self, kx: usize, floor_z: f64, df: f64, s: &Settings) -> XLine {
        let floor_x = 0.5 * floor_z;
        let peak = self.px[kx];
        XLine {
            frequency: (kx as f64 + parabolic(self.px[kx - 1], peak, self.px[kx + 1])) * df,
            significant: peak > s.peak_threshold * floor_x
                && 2.0 * peak.sqrt() / self.taper_sum >= s.min_line_amplitude,
        }
    }

    /// The line of `z` at its peak bin `kz` and its direction: the power of the peak and its
    /// neighbours against that of their mirrors at `−f`.
    fn z_line(&self, kz: usize, floor_z: f64, df: f64, s: &Settings) -> ZLine {
        let pz = &self.pz;
        let n = pz.len();
        let peak = pz[kz];
        if !(peak > s.peak_threshold * floor_z
            && peak.sqrt() / self.taper_sum >= s.min_line_amplitude)
        {
            return ZLine::Absent;
        }
        let around = |k: usize| pz[k - 1] + pz[k] + pz[(k + 1) % n];
        let p_here = around(kz);
        let p_mirror = around(n - kz);
        let direction = if p_here + p_mirror > 0.0 {
            (p_here - p_mirror) / (p_here + p_mirror)
        } else {
            0.0
        };
        if direction.abs() > DIRECTIONAL {
            let kz_signed = if kz <= n / 2 {
                kz as f64
            } else {
                kz as f64 - n as f64
            };
            ZLine::Whirl {
                frequency: (kz_signed + parabolic(pz[kz - 1], peak, pz[(kz + 1) % n])) * df,
            }
        } else {
            ZLine::Planar
        }
    }

    /// Fast radial motion and the smallest the noise lets it measure (see below), m.
    ///
    /// Fast radial motion: the RMS amplitude, m, of the radial projection of the orbit (along
    /// `(du, dv)`, the direction of the orbit centre from the bore centre) above a few swing
    /// frequencies, besides the sensor line (`line`: its peak bin and half-width) and the
    /// swing's harmonics, less the noise floor and three standard deviations of its sum. A
    /// journal on the wall moves radially only by its contact deflection and what the sensors
    /// add, and its rocking along the wall is tangential; flights move it radially, and the
    /// kinks of their impacts put power into every harmonic of the revolution.
    fn fast_motion(
        &self,
        grid: Grid,
        swing: Option<Swing>,
        line: Option<(usize, usize)>,
        (du, dv): (f64, f64),
        s: &Settings,
    ) -> (f64, f64) {
        let Grid {
            kmin,
            df,
            floor: floor_z,
        } = grid;
        let pz = &self.pz;
        let n = pz.len();
        let half = n / 2;
        // The swing's own line leaks through the taper's side lobes: the band starts six
        // resolution cells (two pendulum frequencies, for a window of three periods) above it.
        let fp = swing.map_or(s.pendulum_frequency, |w| {
            w.frequency.max(s.pendulum_frequency)
        });
        let start = ((FAST_BAND_OVER_SWING * fp / df).ceil() as usize).clamp(kmin + 1, half - 1);
        let floor = 0.5 * s.min_line_amplitude / s.clearance;
        let q = du.hypot(dv);
        let turn = if q > 0.0 {
            Complex64::new(du / q, -dv / q)
        } else {
            Complex64::new(1.0, 0.0)
        };
        let harmonics = HarmonicBins::of(swing, df, floor);
        // The strongest fast line: the journal rocking along the wall at 1× under its
        // unbalance, whose radial projection the swing modulates into sidebands at ±f_p, ±2f_p
        // (or a sensor line, or the fundamental of the impacts). Its neighbourhood is left out;
        // the impacts show in the harmonics beyond it.
        let side = ((fp / df).ceil() as usize).max(1) + 2;
        let mut excluded = [(0, 0); SWING_HARMONICS + 2];
        let mut count = harmonics.count;
        excluded[..count].copy_from_slice(&harmonics.ranges[..count]);
        let (mut peak, mut best) = (None, f64::NEG_INFINITY);
        for_each_bin_outside(start, half, &mut excluded[..count], |k| {
            let p = pz[k] + pz[n - k];
            if p > best {
                (peak, best) = (Some(k), p);
            }
        });
        for (k, width) in [line, peak.map(|k| (k, side))].into_iter().flatten() {
            excluded[count] = (k.saturating_sub(2 * width), k + 2 * width);
            count += 1;
        }
        let (mut sum, mut bins) = (0.0, 0usize);
        for_each_bin_outside(start, half, &mut excluded[..count], |k| {
            // The radial projection `Re(z·e^{−iψ})` has the spectrum
            // `R_k = (Z_k e^{−iψ} + conj(Z_{N−k} e^{−iψ}))/2`, as `x` has for ψ = 0; its two
            // sides hold `2|R_k|²`, of which white noise puts `2σ²Σw²`, the floor of `|Z_k|²`.
            let p = self.buf[k] * turn;
            let m = self.buf[n - k] * turn;
            sum += 0.5 * (p + m.conj()).norm_sqr();
            bins += 1;
        });
        let margin = 3.0 * floor_z * (bins as f64).sqrt();
        let excess = sum - floor_z * bins as f64 - margin;
        let scale = n as f64 * self.taper_sq_sum;
        ((excess.max(0.0) / scale).sqrt(), (margin / scale).sqrt())
    }

    /// The sensor line: a small sharp line above the split frequency that the sensors, not
    /// the journal, put into the orbit. The sensor target's runout turns with the rotor (a
    /// line at +Ω in the full spectrum, nothing at −Ω); an out-of-round target moves the
    /// measured point along the radius, a symmetric 1× ripple `(1 + a cos Ωt)·e^{iφ}` that puts
    /// `a/2` at +Ω and at −Ω. Either way the radius carries a line of amplitude `a`, the sum of
    /// the amplitudes at ±f, while a rocking of the contact point along the wall at 1× puts
    /// the same pair with the opposite relative phase and no radial amplitude (see
    /// [`SensorLine::radial_amplitude`]). Returns the line, or None when none passes the
    /// tests: sharp (its lobes, widened by the swing's sidebands, hold most of the power of
    /// their neighbourhood) and without a ladder of harmonics (an impact every revolution is
    /// periodic too, but its kinks put power into 2f and 3f; a sensor line is a single tone).
    ///
    /// A wide swing has harmonics of its own above the split (`x = c sin(φ₀ sin ω_p t)`):
    /// planar lines at the swing's harmonics that could be as large as a sensor line (see
    /// [`Swing::highest_harmonic`]) are not candidates, and the line must stand out of the bins above
    /// it (below it lie the swing and its harmonics).
    fn sensor_line(
        &self,
        grid: Grid,
        swing: Option<Swing>,
        s: &Settings,
    ) -> Option<(SensorLine, (usize, usize))> {
        let Grid {
            kmin,
            df,
            floor: floor_z,
        } = grid;
        let pz = &self.pz;
        let n = pz.len();
        let half = n / 2;
        let ksplit = ((s.split_frequency / df).ceil() as usize).clamp(kmin + 1, half - 1);
        // The pendulum swing modulates the direction of a radial ripple: sidebands at ±f_p.
        let side = ((s.pendulum_frequency / df).ceil() as usize).max(1) + 2;
        let wide_bins = side + RUNOUT_SPREAD_BINS;
        let (mut kr, mut br) = (0, 0.0);
        // A swing's harmonic is planar: a line at its frequency that is nearly all forward is
        // the runout vector, not the swing.
        let harmonics = HarmonicBins::of(swing, df, 0.5 * RUNOUT_MIN);
        let swing_harmonic = |k: usize| {
            harmonics.contains(k)
                && (pz[k] - pz[n - k]).abs() <= RUNOUT_ONE_SIDED * (pz[k] + pz[n - k])
        };
        for k in ksplit..half {
            let p = pz[k] + pz[n - k];
            if p > br && !swing_harmonic(k) {
                br = p;
                kr = k;
            }
        }
        if !(kr > side + kmin
            && kr + wide_bins < half
            && pz[kr].max(pz[n - kr]) > s.peak_threshold * floor_z)
        {
            return None;
        }
        // Power of the bins `lo..=hi` on each side, less the noise floor.
        let power = |lo: usize, hi: usize| {
            let (mut fwd, mut bwd) = (0.0, 0.0);
            for j in lo..=hi.min(half - 1) {
                fwd += pz[j] - floor_z;
                bwd += pz[n - j] - floor_z;
            }
            (fwd.max(0.0), bwd.max(0.0))
        };
        // A tone stands out of the bins above it, noise included (broadband motion under
        // noise has local maxima too).
        let above = (kr + side + 1..=kr + wide_bins)
            .map(|j| pz[j] + pz[n - j])
            .sum::<f64>()
            / (2 * RUNOUT_SPREAD_BINS) as f64;
        if pz[kr].max(pz[n - kr]) < RUNOUT_PEAK_OVER_NEIGHBOURS * above {
            return None;
        }
        let (fwd, bwd) = power(kr - side, kr + side);
        let (af, ab) = power(kr + side + 1, kr + wide_bins);
        // The bins above the lobe stand for both sides of it.
        if fwd + bwd < RUNOUT_CONCENTRATION * (fwd + bwd + 2.0 * (af + ab)) {
            return None;
        }
        // Harmonics: the lobes at 2f and 3f against the line's.
        let ladder = [2, 3]
            .iter()
            .filter(|&&h| h * kr + side < half)
            .map(|&h| {
                let (a, b) = power(h * kr - side, h * kr + side);
                a + b
            })
            .fold(0.0, f64::max);
        // The lobes' sum of noise scatters by the floor times the root of their bin count.
        let ladder_noise = 3.0 * floor_z * ((2 * (2 * side + 1)) as f64).sqrt();
        if ladder > RUNOUT_HARMONICS * (fwd + bwd) + ladder_noise {
            return None;
        }
        // A line a·e^{iωt} puts N·a²·Σw² into the spectrum (Parseval).
        let scale = n as f64 * self.taper_sq_sum;
        Some((
            SensorLine {
                forward: (fwd / scale).sqrt(),
                backward: (bwd / scale).sqrt(),
                cross: self.buf[kr] * self.buf[n - kr],
            },
            (kr, side),
        ))
    }
}

/// The spectrum's grid: the first bin outside the DC main lobe, the bin width (Hz) and the
/// noise floor of `|Z_k|²`.
#[derive(Debug, Clone, Copy)]
struct Grid {
    kmin: usize,
    df: f64,
    floor: f64,
}

/// The swing as the spectrum of `x` shows it: its frequency (Hz) and its angular amplitude
/// (rad), from the dominant line of `x` when that lies below the split frequency.
#[derive(Debug, Clone, Copy)]
struct Swing {
    frequency: f64,
    angle: f64,
}

impl Swing {
    /// The highest harmonic of the swing that may be as large as `amplitude` (clearances),
    /// up to [`SWING_HARMONICS`]; below 2 when none. The h-th harmonic of
    /// `e^{iφ₀ sin ω_p t}` is `J_h(φ₀) ≤ (φ₀/2)^h/h!`; [`SWING_ANHARMONIC`] times that bound
    /// allows for a wide swing's own distortion.
    fn highest_harmonic(&self, amplitude: f64) -> usize {
        let mut bound = SWING_ANHARMONIC;
        let mut highest = 0;
        for h in 1..=SWING_HARMONICS {
            bound *= 0.5 * self.angle / h as f64;
            if bound < amplitude {
                break;
            }
            highest = h;
        }
        highest
    }

    /// The bins (of width `df` Hz) within 2.5 bins of the harmonics `2..=highest` of the swing.
    fn harmonic_bins(&self, df: f64, highest: usize) -> HarmonicBins {
        let mut out = HarmonicBins::default();
        for h in 2..=highest.min(SWING_HARMONICS) {
            let centre = h as f64 * self.frequency / df;
            out.ranges[out.count] = (
                (centre - 2.5).ceil().max(0.0) as usize,
                (centre + 2.5).floor().max(0.0) as usize,
            );
            out.count += 1;
        }
        out
    }
}

/// Bin ranges (inclusive) at the harmonics of the swing, at most [`SWING_HARMONICS`] of them.
#[derive(Debug, Clone, Copy, Default)]
struct HarmonicBins {
    ranges: [(usize, usize); SWING_HARMONICS],
    count: usize,
}

impl HarmonicBins {
    /// The bins of the swing's harmonics that may be as large as `amplitude` (clearances);
    /// none without a swing.
    fn of(swing: Option<Swing>, df: f64, amplitude: f64) -> HarmonicBins {
        swing.map_or_else(HarmonicBins::default, |w| {
            w.harmonic_bins(df, w.highest_harmonic(amplitude))
        })
    }

    /// Whether bin `k` lies in one of the ranges.
    fn contains(&self, k: usize) -> bool {
        self.ranges[..self.count]
            .iter()
            .any(|&(lo, hi)| (lo..=hi).contains(&k))
    }
}

/// Calls `f` for every bin of `start..end` outside the inclusive ranges `excluded` (sorted in
/// place; they may overlap), in order.
fn for_each_bin_outside(
    start: usize,
    end: usize,
    excluded: &mut [(usize, usize)],
    mut f: impl FnMut(usize),
) {
    excluded.sort_unstable();
    let mut k = start;
    for &(lo, hi) in excluded.iter() {
        for j in k..lo.min(end) {
            f(j);
        }
        k = k.max(hi + 1);
    }
    for j in k..end {
        f(j);
    }
}

/// Copies one contiguous part of the ring into the FFT buffer, mean removed and tapered.
#[inline]
fn copy_tapered(xs: &[f64], ys: &[f64], taper: &[f64], out: &mut [Complex64], mx: f64, my: f64) {
    for (((&x, &y), &w), b) in xs.iter().zip(ys).zip(taper).zip(out.iter_mut()) {
        *b = Complex64::new((x - mx) * w, (y - my) * w);
    }
}

/// Offset (in bins, within ±½) of the vertex of the parabola through the logarithms of a
/// peak and its neighbours.
fn parabolic(left: f64, mid: f64, right: f64) -> f64 {
    if left <= 0.0 || mid <= 0.0 || right <= 0.0 {
        return 0.0;
    }
    let (a, b, c) = (left.ln(), mid.ln(), right.ln());
    let den = a - 2.0 * b + c;
    if den >= 0.0 {
        return 0.0;
    }
    (0.5 * (a - c) / den).clamp(-0.5, 0.5)
}
