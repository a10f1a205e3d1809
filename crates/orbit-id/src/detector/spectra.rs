//! The spectral stage of an analysis: the window into one FFT, the power spectra of
//! `z = x + i·y` and of `x` from it, the noise floor, the dominant lines with their tests, and
//! the runout line. See `docs/model.md`, section "The identifier", subsections "Windows and
//! spectra" and "Runout".
//!
//! The FFT, its scratch and both power spectra live in buffers allocated once from the
//! settings; nothing here allocates.

use std::sync::Arc;

use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use super::noise::noise_floor;
use crate::settings::Settings;

/// Directionality `|P₊ − P₋|/(P₊ + P₋)` above which a line of `x + i·y` is a whirl (the
/// forward and backward powers differ by more than a factor 2).
const DIRECTIONAL: f64 = 1.0 / 3.0;
/// Half-width (bins) of the neighbourhood against which a runout line must stand out, and the
/// share of that neighbourhood's forward excess power its main lobe (±2 bins) must hold.
const RUNOUT_SPREAD_BINS: usize = 10;
const RUNOUT_CONCENTRATION: f64 = 0.7;
/// Largest forward line taken for runout, clearances (the sensor targets' runout is 1–5 %).
const RUNOUT_MAX: f64 = 0.1;
/// Smallest forward line taken for runout, clearances. Below it the line changes the cues
/// by less than their margins, and it is as likely the journal's own synchronous motion
/// between impacts (the unbalance response of a chattering rotor, `e/c` ≈ 1 %), which the
/// envelope must not widen over.
const RUNOUT_MIN: f64 = 0.015;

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
    /// Amplitude of a sharp forward line above `split_frequency` beyond its mirror, m (0 when
    /// none): the candidate for the sensor targets' runout (see [`SensorErrors`]).
    pub runout: f64,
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
    /// Amplitude of the runout line, 0 unless the spectrum's candidate is within
    /// `[RUNOUT_MIN, RUNOUT_MAX]` (a larger line is the orbit, not runout).
    pub runout: f64,
}

impl SensorErrors {
    pub fn new(spec: &SpectralCues, clearance: f64) -> SensorErrors {
        SensorErrors {
            noise: spec.noise_variance.sqrt() / clearance,
            runout: Some(spec.runout / clearance)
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

    /// The spectral cues of the transformed window.
    pub fn analyse(&mut self, s: &Settings) -> SpectralCues {
        let l = s.window_len;
        let n = self.buf.len();
        // Bins inside the main lobe of DC (±2 resolution cells of the window) are not used.
        let kmin = ((2 * n).div_ceil(l)).clamp(1, n / 2 - 1);
        let (kx, kz) = self.power_spectra(kmin);
        let floor_z = noise_floor(&self.pz[kmin..=n - kmin]);
        let df = s.sample_rate / n as f64;
        SpectralCues {
            noise_variance: floor_z / (2.0 * self.taper_sq_sum),
            x_line: self.x_line(kx, floor_z, df, s),
            z_line: self.z_line(kz, floor_z, df, s),
            runout: self.runout_line(kmin, floor_z, df, s),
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

    /// Runout: a small forward line above the split frequency (the sensor target's runout
    /// turns with the rotor: a circle at +Ω in the full spectrum, nothing at −Ω). Its power is
    /// what the forward bins hold beyond their mirrors; returns its amplitude, m, or 0 when
    /// no sharp line stands out.
    fn runout_line(&self, kmin: usize, floor_z: f64, df: f64, s: &Settings) -> f64 {
        let pz = &self.pz;
        let n = pz.len();
        let half = n / 2;
        let ksplit = ((s.split_frequency / df).ceil() as usize).clamp(kmin + 1, half - 1);
        let (mut kr, mut br) = (0, 0.0);
        for k in ksplit..half {
            let excess = pz[k] - pz[n - k];
            if excess > br {
                br = excess;
                kr = k;
            }
        }
        if !(kr > RUNOUT_SPREAD_BINS
            && kr + RUNOUT_SPREAD_BINS < half
            && pz[kr] > s.peak_threshold * floor_z)
        {
            return 0.0;
        }
        // Amplitude from the power of the main lobe (±2 bins) beyond its mirror: a line
        // a·e^{iωt} puts N·a²·Σw² into the spectrum (Parseval), nearly all in its main lobe.
        let excess =
            |lo: usize, hi: usize| (lo..=hi).map(|j| pz[j] - pz[n - j]).sum::<f64>().max(0.0);
        let lobe = excess(kr - 2, kr + 2);
        let wide = excess(kr - RUNOUT_SPREAD_BINS, kr + RUNOUT_SPREAD_BINS);
        // A runout line is sharp (a rotating vector of constant amplitude); the forward share
        // of a bouncing rotor's motion is spread over many bins.
        if lobe >= RUNOUT_CONCENTRATION * wide {
            (lobe / (n as f64 * self.taper_sq_sum)).sqrt()
        } else {
            0.0
        }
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
