//! The streaming detector: ring buffer, running sums, one FFT per hop, cues, decision,
//! debounce.

use std::sync::Arc;

use orbit_class::OrbitClass;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};

use crate::paper::paper_rule;
use crate::settings::{Settings, SettingsError};

/// Largest displacement magnitude accepted, in clearances: anything larger cannot be a
/// rotor inside its bearing and is treated like a non-finite sample (counted, ignored).
pub const MAX_ABS_RATIO: f64 = 1e6;

/// Width of the soft transition of the mean-radius test used for the confidence, 1.
const RADIUS_MARGIN_WIDTH: f64 = 0.02;
/// Width of the soft transitions of the amplitude and centre votes, 1.
const SHAPE_VOTE_WIDTH: f64 = 0.1;
/// Gain of the frequency votes per octave away from `split_frequency`.
const FREQ_VOTE_GAIN: f64 = 1.5;
/// Vote of a significant but planar (non-directional) line: no whirl, so not a full rub.
const PLANAR_VOTE: f64 = -0.9;
/// Directionality `|P₊ − P₋|/(P₊ + P₋)` above which a line of `x + i·y` is a whirl (the
/// forward and backward powers differ by more than a factor 2).
const DIRECTIONAL: f64 = 1.0 / 3.0;

/// The latest result of the detector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// The reported class, debounced by `hysteresis`. `NoTouchdown` until ready.
    pub class: OrbitClass,
    /// The class of the latest analysis alone (full identifier, not debounced).
    pub raw_class: OrbitClass,
    /// The class by the paper's rule alone on the same window: uncorrected mean radius,
    /// then the arg-max frequency of the spectrum of `x` (no noise tests, no other cues).
    pub paper_class: OrbitClass,
    /// Mean radial displacement over the window divided by the clearance, corrected for the
    /// upward bias of sensor noise, 1.
    pub mean_radius_ratio: f64,
    /// Frequency of the dominant line of the horizontal displacement `x`, Hz; 0 when no line
    /// stands out of the noise floor.
    pub dominant_frequency: f64,
    /// Signed whirl frequency from the full spectrum of `x + i·y`, Hz: positive forward,
    /// negative backward; 0 when no directional line stands out (planar motion or noise).
    pub whirl_frequency: f64,
    /// Horizontal amplitude `sqrt(2·var(x))/c`, noise corrected, 1 (1 for a whirl round the
    /// bore, `sin φ₀` for a pendulum swinging by ±φ₀).
    pub horizontal_amplitude_ratio: f64,
    /// Distance of the orbit centre (window mean of `x + i·y`) from the bore centre divided by
    /// the clearance, 1 (≈ 1 for a pendulum at the bottom, ≈ 0 for a whirl).
    pub centroid_ratio: f64,
    /// Mean shortfall of the radius below the clearance, `mean(max(0, c − r))/c`, noise
    /// corrected, 1: 0 in permanent contact, the depth × duration of the flights when
    /// bouncing.
    pub shortfall_ratio: f64,
    /// Estimated standard deviation of the white sensor noise per axis, m.
    pub noise_std: f64,
    /// Combined full-rub score of the contact cues in [−1, 1]: > 0 full rub, < 0 pendulum;
    /// 0 when the rotor is not in permanent contact.
    pub full_rub_score: f64,
    /// Confidence in `class`, [0, 1].
    pub confidence: f64,
    /// False until the first window has filled and been analysed.
    pub ready: bool,
    /// Number of analyses so far.
    pub analyses: u64,
}

impl Default for Decision {
    fn default() -> Self {
        Decision {
            class: OrbitClass::NoTouchdown,
            raw_class: OrbitClass::NoTouchdown,
            paper_class: OrbitClass::NoTouchdown,
            mean_radius_ratio: 0.0,
            dominant_frequency: 0.0,
            whirl_frequency: 0.0,
            horizontal_amplitude_ratio: 0.0,
            centroid_ratio: 0.0,
            shortfall_ratio: 0.0,
            noise_std: 0.0,
            full_rub_score: 0.0,
            confidence: 0.0,
            ready: false,
            analyses: 0,
        }
    }
}

/// Window sums: Σx, Σy, Σx², Σy², Σr (r² = x² + y² needs no sum of its own), and the sum of
/// the shortfall of the radius below the clearance, Σ max(0, c − r).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Sums {
    x: f64,
    y: f64,
    xx: f64,
    yy: f64,
    r: f64,
    short: f64,
}

/// Debounce state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Debounce {
    candidate: OrbitClass,
    streak: u32,
}

impl Debounce {
    /// One analysis with class `raw` while `class` is reported: returns the class to report.
    /// A new class must win `k` consecutive analyses; a win of the reported class clears the
    /// streak.
    fn update(&mut self, class: OrbitClass, raw: OrbitClass, k: u32) -> OrbitClass {
        if raw == class {
            self.candidate = raw;
            self.streak = 0;
            return class;
        }
        if raw == self.candidate {
            self.streak += 1;
        } else {
            self.candidate = raw;
            self.streak = 1;
        }
        if self.streak >= k {
            self.streak = 0;
            raw
        } else {
            class
        }
    }
}

/// The mutable state of a detector: everything that changes with the samples. Together
/// with the [`Settings`] it is the complete snapshot that serialisation carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Next write position in the ring; the oldest sample once the window is full.
    head: usize,
    /// Samples in the window (≤ window_len).
    filled: usize,
    /// Samples since the last analysis.
    since: usize,
    /// The FFT of the window has been computed (the first half of an analysis) and the
    /// spectra and decision (the second half) run at the start of the next push.
    pending: bool,
    /// Running window sums (add the new sample, subtract the one leaving).
    sums: Sums,
    /// Sums of the samples since the last re-anchoring; after `window_len` samples they are
    /// the exact window sums and replace `sums`, so rounding in the subtractions never
    /// accumulates beyond one window.
    fresh: Sums,
    fresh_count: usize,
    debounce: Debounce,
    decision: Decision,
    samples: u64,
    rejected: u64,
}

impl State {
    fn new(len: usize) -> State {
        State {
            xs: vec![0.0; len],
            ys: vec![0.0; len],
            head: 0,
            filled: 0,
            since: 0,
            pending: false,
            sums: Sums::default(),
            fresh: Sums::default(),
            fresh_count: 0,
            debounce: Debounce::default(),
            decision: Decision::default(),
            samples: 0,
            rejected: 0,
        }
    }

    fn check(&self, s: &Settings) -> Result<(), String> {
        let l = s.window_len;
        if self.xs.len() != l || self.ys.len() != l {
            return Err(format!(
                "window buffers of {} and {} samples, expected window_len = {l}",
                self.xs.len(),
                self.ys.len()
            ));
        }
        if self.head >= l || self.filled > l || self.since > s.hop.max(l) || self.fresh_count >= l {
            return Err(format!(
                "ring indices head = {}, filled = {}, since = {} inconsistent with window_len = {l}",
                self.head, self.filled, self.since
            ));
        }
        if self.xs.iter().chain(&self.ys).any(|v| !v.is_finite()) {
            return Err("non-finite sample in the window".into());
        }
        Ok(())
    }
}

/// Everything derived from the settings: FFT plan, taper, work buffers. Not serialised.
#[derive(Clone)]
struct Engine {
    fft: Arc<dyn Fft<f64>>,
    taper: Vec<f64>,
    taper_sum: f64,
    taper_sq_sum: f64,
    buf: Vec<Complex64>,
    scratch: Vec<Complex64>,
    pz: Vec<f64>,
    px: Vec<f64>,
}

impl Engine {
    fn new(s: &Settings) -> Engine {
        let l = s.window_len;
        let n = s.fft_len();
        let fft = FftPlanner::<f64>::new().plan_fft_forward(n);
        let taper: Vec<f64> = (0..l).map(|i| s.taper.weight(i, l)).collect();
        let taper_sum = taper.iter().sum();
        let taper_sq_sum = taper.iter().map(|w| w * w).sum();
        let scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
        Engine {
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
}

/// Streaming orbit-response identifier. See the crate documentation for the method.
///
/// `Clone` is a complete snapshot; serialisation carries the settings and the state, and the
/// FFT plan and work buffers are rebuilt on deserialisation (the state is checked against
/// the settings).
#[derive(Clone)]
pub struct Detector {
    settings: Settings,
    state: State,
    engine: Engine,
}

impl core::fmt::Debug for Detector {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Detector")
            .field("settings", &self.settings)
            .field("decision", &self.state.decision)
            .field("samples", &self.state.samples)
            .finish_non_exhaustive()
    }
}

/// Serialisation format version of [`Detector`].
pub const SNAPSHOT_FORMAT: u32 = 1;

#[derive(Serialize)]
struct SnapshotRef<'a> {
    format: u32,
    settings: &'a Settings,
    state: &'a State,
}

#[derive(Deserialize)]
struct Snapshot {
    format: u32,
    settings: Settings,
    state: State,
}

impl Serialize for Detector {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SnapshotRef {
            format: SNAPSHOT_FORMAT,
            settings: &self.settings,
            state: &self.state,
        }
        .serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Detector {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let snap = Snapshot::deserialize(deserializer)?;
        if snap.format != SNAPSHOT_FORMAT {
            return Err(D::Error::custom(format!(
                "detector snapshot format {} is not supported, expected {SNAPSHOT_FORMAT}",
                snap.format
            )));
        }
        Detector::from_parts(snap.settings, snap.state).map_err(D::Error::custom)
    }
}

impl Detector {
    /// Validates the settings, allocates the window, plans the FFT and allocates its scratch.
    /// Nothing allocates after this.
    pub fn new(settings: Settings) -> Result<Detector, SettingsError> {
        settings.validate()?;
        let state = State::new(settings.window_len);
        let engine = Engine::new(&settings);
        Ok(Detector {
            settings,
            state,
            engine,
        })
    }

    /// Rebuilds a detector from settings and a state taken from another detector.
    pub fn from_parts(settings: Settings, state: State) -> Result<Detector, String> {
        settings.validate().map_err(|e| e.to_string())?;
        state
            .check(&settings)
            .map_err(|e| format!("detector state does not fit its settings: {e}"))?;
        let engine = Engine::new(&settings);
        let mut det = Detector {
            settings,
            state,
            engine,
        };
        if det.state.pending {
            // The FFT buffer is not serialised: redo the first half of the pending analysis
            // from the window, which has not changed since.
            det.start_analysis();
        }
        Ok(det)
    }

    /// The settings the detector runs with.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// The state (for inspection and snapshots).
    pub fn state(&self) -> &State {
        &self.state
    }

    /// The latest decision.
    pub fn decision(&self) -> &Decision {
        &self.state.decision
    }

    /// Samples accepted so far.
    pub fn samples(&self) -> u64 {
        self.state.samples
    }

    /// Samples rejected so far because `x` or `y` was not finite or larger than
    /// [`MAX_ABS_RATIO`] clearances. A rejected sample is ignored: it does not enter the
    /// window and does not advance the hop counter.
    pub fn rejected(&self) -> u64 {
        self.state.rejected
    }

    /// Back to an empty window and the initial decision, without allocating.
    pub fn reset(&mut self) {
        let st = &mut self.state;
        st.xs.fill(0.0);
        st.ys.fill(0.0);
        st.head = 0;
        st.filled = 0;
        st.since = 0;
        st.pending = false;
        st.sums = Sums::default();
        st.fresh = Sums::default();
        st.fresh_count = 0;
        st.debounce = Debounce::default();
        st.decision = Decision::default();
        st.samples = 0;
        st.rejected = 0;
    }

    /// Pushes one sample of the displacements `x` (horizontal) and `y` (vertical, up), m,
    /// relative to the bearing centre. Updates the window sums in O(1); once the window is
    /// full, runs an analysis every `hop` samples. Never allocates.
    ///
    /// To bound the worst case per sample, an analysis is split over two pushes: the push
    /// that completes the window (the first time) or the hop copies and transforms the
    /// window (one FFT); the next accepted push first evaluates the spectra and updates the
    /// decision, then takes its own sample. Returns true when a decision update completed in
    /// this call, i.e. one sample after the hop; [`flush`](Self::flush) completes a pending
    /// analysis at the end of a record.
    ///
    /// A sample with a non-finite coordinate or one larger than [`MAX_ABS_RATIO`] clearances
    /// is counted in [`rejected`](Self::rejected) and otherwise ignored: nothing else changes
    /// and the call returns false.
    #[inline]
    pub fn push(&mut self, x: f64, y: f64) -> bool {
        let lim = MAX_ABS_RATIO * self.settings.clearance;
        // `!(a <= lim)` is also true for NaN.
        if !(x.abs() <= lim && y.abs() <= lim) {
            self.state.rejected += 1;
            return false;
        }
        let finished = self.flush();
        let l = self.settings.window_len;
        let c = self.settings.clearance;
        let st = &mut self.state;
        let h = st.head;
        if st.filled == l {
            let (ox, oy) = (st.xs[h], st.ys[h]);
            st.sums.x -= ox;
            st.sums.y -= oy;
            st.sums.xx -= ox * ox;
            st.sums.yy -= oy * oy;
            let or = (ox * ox + oy * oy).sqrt();
            st.sums.r -= or;
            st.sums.short -= (c - or).max(0.0);
        } else {
            st.filled += 1;
        }
        st.xs[h] = x;
        st.ys[h] = y;
        let (x2, y2) = (x * x, y * y);
        let r = (x2 + y2).sqrt();
        let short = (c - r).max(0.0);
        st.sums.x += x;
        st.sums.y += y;
        st.sums.xx += x2;
        st.sums.yy += y2;
        st.sums.r += r;
        st.sums.short += short;
        st.fresh.x += x;
        st.fresh.y += y;
        st.fresh.xx += x2;
        st.fresh.yy += y2;
        st.fresh.r += r;
        st.fresh.short += short;
        st.fresh_count += 1;
        if st.fresh_count == l {
            st.sums = st.fresh;
            st.fresh = Sums::default();
            st.fresh_count = 0;
        }
        st.head = if h + 1 == l { 0 } else { h + 1 };
        st.samples += 1;
        st.since += 1;
        if st.filled == l && (st.since >= self.settings.hop || st.decision.analyses == 0) {
            st.since = 0;
            st.pending = true;
            self.start_analysis();
        }
        finished
    }

    /// True between the two halves of an analysis (the FFT is done, the decision update runs
    /// at the next push or [`flush`](Self::flush)).
    pub fn analysis_pending(&self) -> bool {
        self.state.pending
    }

    /// Completes a pending analysis (see [`push`](Self::push)); returns true if there was
    /// one. Never allocates.
    pub fn flush(&mut self) -> bool {
        if self.state.pending {
            self.state.pending = false;
            self.finish_analysis();
            true
        } else {
            false
        }
    }

    /// First half of an analysis: the window, mean removed and tapered, into the FFT.
    fn start_analysis(&mut self) {
        let s = &self.settings;
        let st = &self.state;
        let en = &mut self.engine;
        let l = s.window_len;
        let lf = l as f64;
        // Copy the window, oldest first, mean removed and tapered, zero padded.
        let acc = st.sums;
        let mx = acc.x / lf;
        let my = acc.y / lf;
        let h = st.head;
        let older = l - h;
        copy_tapered(
            &st.xs[h..],
            &st.ys[h..],
            &en.taper[..older],
            &mut en.buf[..older],
            mx,
            my,
        );
        copy_tapered(
            &st.xs[..h],
            &st.ys[..h],
            &en.taper[older..],
            &mut en.buf[older..l],
            mx,
            my,
        );
        en.buf[l..].fill(Complex64::new(0.0, 0.0));

        en.fft.process_with_scratch(&mut en.buf, &mut en.scratch);
    }

    /// Second half of an analysis: spectra, noise floor, cues, decision, debounce.
    fn finish_analysis(&mut self) {
        let s = &self.settings;
        let st = &mut self.state;
        let en = &mut self.engine;
        let l = s.window_len;
        let n = en.buf.len();
        let lf = l as f64;
        let c = s.clearance;
        let acc = st.sums;
        let mx = acc.x / lf;
        let my = acc.y / lf;

        // Bins inside the main lobe of DC (±2 resolution cells of the window) are not used.
        let kmin = ((2 * n).div_ceil(l)).clamp(1, n / 2 - 1);
        let half = n / 2;
        // Power spectra of z and x, and their peaks, in one pass over k and N − k.
        let (mut kx, mut bx) = (kmin, f64::NEG_INFINITY);
        let (mut kz, mut bz) = (kmin, f64::NEG_INFINITY);
        en.pz[0] = en.buf[0].norm_sqr();
        en.px[0] = en.buf[0].re * en.buf[0].re;
        for k in 1..=half {
            let a = en.buf[k];
            let b = en.buf[n - k];
            let (pa, pb) = (a.norm_sqr(), b.norm_sqr());
            en.pz[k] = pa;
            en.pz[n - k] = pb;
            let p = 0.25 * (a + b.conj()).norm_sqr();
            en.px[k] = p;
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
        let floor_z = noise_floor(&en.pz[kmin..=n - kmin]);
        let floor_x = 0.5 * floor_z;
        let sigma2 = floor_z / (2.0 * en.taper_sq_sum);
        let df = s.sample_rate / n as f64;
        let threshold = s.peak_threshold;
        let min_amp = s.min_line_amplitude;

        // Dominant line of x.
        let px_peak = en.px[kx];
        let fx = (kx as f64 + parabolic(en.px[kx - 1], px_peak, en.px[kx + 1])) * df;
        let x_line =
            px_peak > threshold * floor_x && 2.0 * px_peak.sqrt() / en.taper_sum >= min_amp;

        // Dominant line of the full spectrum of z = x + i·y, either sign.
        let pz_peak = en.pz[kz];
        let z_line = pz_peak > threshold * floor_z && pz_peak.sqrt() / en.taper_sum >= min_amp;
        let around = |k: usize| en.pz[k - 1] + en.pz[k] + en.pz[(k + 1) % n];
        let p_here = around(kz);
        let p_mirror = around(n - kz);
        let direction = if p_here + p_mirror > 0.0 {
            (p_here - p_mirror) / (p_here + p_mirror)
        } else {
            0.0
        };
        let kz_signed = if kz <= n / 2 {
            kz as f64
        } else {
            kz as f64 - n as f64
        };
        let fz = (kz_signed + parabolic(en.pz[kz - 1], pz_peak, en.pz[(kz + 1) % n])) * df;
        let whirl = z_line && direction.abs() > DIRECTIONAL;

        // Window statistics, noise corrected.
        let var_x = (acc.xx / lf - mx * mx).max(0.0);
        let mean_r = acc.r / lf;
        // Rice: E[r] ≈ s + σ²/(2s) for a point at radius s under 2-D noise σ per axis;
        // inverted, s = (E + sqrt(E² − 2σ²))/2.
        let radius = 0.5 * (mean_r + (mean_r * mean_r - 2.0 * sigma2).max(0.0).sqrt());
        let rho = radius / c;
        let amp = (2.0 * (var_x - sigma2).max(0.0)).sqrt() / c;
        let centroid = (mx * mx + my * my).sqrt() / c;
        // Radial noise σ on a point at the wall adds E[(−n)⁺] = σ/√(2π) to the shortfall.
        let shortfall = (acc.short / lf - sigma2.sqrt() * FRAC_1_SQRT_2PI).max(0.0) / c;

        // The paper's rule on the same window.
        let paper = paper_rule(mean_r / c, fx, s);

        // Full identifier. The contact cues vote first (they are needed for the whirl
        // exception of the shortfall test).
        let score = {
            let mut votes = 0.0;
            let mut count = 0.0;
            if x_line {
                votes += freq_vote(fx, s.split_frequency);
                count += 1.0;
            }
            if z_line {
                votes += if whirl {
                    freq_vote(fz, s.split_frequency)
                } else {
                    PLANAR_VOTE
                };
                count += 1.0;
            }
            votes += ((amp - s.amplitude_split) / SHAPE_VOTE_WIDTH).tanh();
            votes += ((s.centroid_split - centroid) / SHAPE_VOTE_WIDTH).tanh();
            count += 2.0;
            votes / count
        };
        let short_d = shortfall_distance(shortfall, s);
        let (raw, conf, score) = if rho < s.no_touchdown_ratio {
            (
                OrbitClass::NoTouchdown,
                margin(s.no_touchdown_ratio - rho),
                0.0,
            )
        } else if rho < s.contact_ratio {
            let d = (rho - s.no_touchdown_ratio).min(s.contact_ratio - rho);
            (OrbitClass::RubBouncing, margin(d), 0.0)
        } else if score > 0.0 {
            // A whirl round the bore: the shortfall is not a flight here, the race and its
            // support orbit with the rotor, and the housing-fixed sensor sees r < c.
            let conf = margin(rho - s.contact_ratio) * (0.5 + 0.5 * score);
            (OrbitClass::FullRub, conf, score)
        } else if short_d > 0.0 {
            let conf = margin(short_d.min(rho - s.no_touchdown_ratio));
            (OrbitClass::RubBouncing, conf, score)
        } else {
            let d = (rho - s.contact_ratio).min(-short_d);
            let conf = margin(d) * (0.5 - 0.5 * score);
            (OrbitClass::Pendulum, conf, score)
        };

        // Debounce.
        let d = &mut st.decision;
        let db = &mut st.debounce;
        d.ready = true;
        // The first analysis sets the class: there is no established class to protect yet.
        d.class = if d.analyses == 0 {
            raw
        } else {
            db.update(d.class, raw, s.hysteresis)
        };
        d.raw_class = raw;
        d.paper_class = paper;
        d.mean_radius_ratio = rho;
        d.dominant_frequency = if x_line { fx } else { 0.0 };
        d.whirl_frequency = if whirl { fz } else { 0.0 };
        d.horizontal_amplitude_ratio = amp;
        d.centroid_ratio = centroid;
        d.shortfall_ratio = shortfall;
        d.noise_std = sigma2.sqrt();
        d.full_rub_score = score;
        d.confidence = if raw == d.class { conf } else { 1.0 - conf }.clamp(0.0, 1.0);
        d.analyses += 1;
    }
}

/// Copies one contiguous part of the ring into the FFT buffer, mean removed and tapered.
#[inline]
fn copy_tapered(xs: &[f64], ys: &[f64], taper: &[f64], out: &mut [Complex64], mx: f64, my: f64) {
    for (((&x, &y), &w), b) in xs.iter().zip(ys).zip(taper).zip(out.iter_mut()) {
        *b = Complex64::new((x - mx) * w, (y - my) * w);
    }
}

/// `1/√(2π)`.
const FRAC_1_SQRT_2PI: f64 = 0.398_942_280_401_432_7;

/// Signed distance of the shortfall above its threshold, scaled to the width of the radius
/// margin (the shortfall threshold is half as wide): > 0 bouncing.
fn shortfall_distance(shortfall: f64, s: &Settings) -> f64 {
    (shortfall - s.shortfall_ratio) * (RADIUS_MARGIN_WIDTH / (0.5 * s.shortfall_ratio))
}

/// Confidence of a threshold decision taken at distance `d ≥ 0` from the threshold: 0.5 at
/// the threshold, → 1 far from it.
fn margin(d: f64) -> f64 {
    0.5 + 0.5 * (d.max(0.0) / RADIUS_MARGIN_WIDTH).tanh()
}

/// Vote of a line at `f` (Hz, either sign) for full rub: +1 well above the split, −1 well
/// below, `tanh(1.5·log₂(|f|/split))`.
fn freq_vote(f: f64, split: f64) -> f64 {
    let f = f.abs().max(1e-9 * split);
    (FREQ_VOTE_GAIN * (f / split).log2()).tanh()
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

/// Mean power of the noise in a periodogram, robust to the few bins that carry lines.
///
/// The periodogram of white Gaussian noise is exponentially distributed with mean μ. The
/// estimate is an iterated clipped mean: keep the bins below `T·μ` (T = 4), whose mean is
/// `κ·μ` with `κ = (1 − (1 + T)e^−T)/(1 − e^−T)`, divide by κ, repeat until it settles
/// (≤ 3 passes). It starts from the smallest of 8 block means (a block without lines is
/// already close). Every second bin is used: with a taper and zero padding neighbouring bins
/// are correlated anyway; the ≈ 500 used of the 1024 bins at the defaults estimate the floor
/// within about 5 % (power), i.e. the noise standard deviation within about 2.5 %.
pub(crate) fn noise_floor(p: &[f64]) -> f64 {
    const T: f64 = 4.0;
    const BLOCKS: usize = 8;
    const STRIDE: usize = 2;
    let kappa = (1.0 - (1.0 + T) * (-T).exp()) / (1.0 - (-T).exp());
    let len = p.len().div_ceil(STRIDE);
    if len == 0 {
        return 0.0;
    }
    let per = len.div_ceil(BLOCKS);
    let mut mu = f64::INFINITY;
    let mut total = 0.0;
    for block in p.chunks(STRIDE * per) {
        let sum: f64 = block.iter().step_by(STRIDE).sum();
        total += sum;
        mu = mu.min(sum / block.len().div_ceil(STRIDE) as f64);
    }
    if mu.is_nan() || mu <= 0.0 {
        mu = total / len as f64;
    }
    for _ in 0..3 {
        let lim = T * mu;
        let (mut sum, mut cnt) = (0.0, 0.0);
        for &v in p.iter().step_by(STRIDE) {
            // Branch-free: the comparison is unpredictable on noise.
            let keep = if v <= lim { 1.0 } else { 0.0 };
            sum += keep * v;
            cnt += keep;
        }
        if cnt == 0.0 {
            break;
        }
        let next = sum / cnt / kappa;
        let settled = (mu - next).abs() <= 1e-3 * mu;
        mu = next;
        if settled {
            break;
        }
    }
    mu
}

#[cfg(test)]
mod tests;
