//! The streaming detector: ring buffer, running sums, one FFT per hop, cues, decision,
//! debounce.

use std::sync::Arc;

use orbit_class::OrbitClass;
use rustfft::num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use serde::{Deserialize, Serialize};

use crate::bore::{BoreEstimate, BoreScratch, BoreState, Moments, Update};
use crate::paper::paper_rule;
use crate::settings::{Settings, SettingsError};

mod snapshot;
pub use snapshot::SNAPSHOT_FORMAT;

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
    /// Texture of the window: RMS residual of the window's own circle fit over its radius,
    /// noise corrected, 1. Needs no geometry: a few per cent in permanent contact, more when
    /// the rotor flies between impacts.
    pub texture: f64,
    /// Share of the window's samples at the contact circle (radius ratio within the noise
    /// band of 1), [0, 1].
    pub envelope_share: f64,
    /// Amplitude of the forward line above the split frequency taken for sensor-target runout
    /// and allowed for in the texture, the shortfall and the envelope, m; 0 when none.
    pub runout: f64,
    /// The bore geometry the cues were measured against (sensors' frame, m).
    pub bore: BoreEstimate,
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
            texture: 0.0,
            envelope_share: 0.0,
            runout: 0.0,
            bore: BoreEstimate::default(),
            ready: false,
            analyses: 0,
        }
    }
}

/// Window sums: Σx, Σy, Σx², Σy².
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Sums {
    x: f64,
    y: f64,
    xx: f64,
    yy: f64,
}

/// One hop of samples as the analyses see it: where it lies in the ring, its moments
/// (geometry free), and its sums against the bore geometry (recomputed when the geometry
/// moves).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
struct Block {
    /// Ring index of the oldest sample.
    start: usize,
    len: usize,
    /// Moments of the samples in clearances of the prior, about the sensor zero.
    moments: Moments,
    /// Σ r/R_local about the estimated centre, and Σ (r/R_local)².
    ratio: f64,
    ratio2: f64,
    /// Σ max(0, 1 − r/R_local).
    short: f64,
    /// Number of samples with r/R_local within the envelope band of 1.
    at_envelope: f64,
    /// Σ r about the sensor zero, in clearances of the prior (the paper's rule).
    r0: f64,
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
    /// Samples accepted since the last analysis closed its block.
    open: usize,
    /// Ring of blocks covering (at most) the window, oldest at `block_head`.
    blocks: Vec<Block>,
    block_head: usize,
    block_count: usize,
    /// The bore-geometry estimate.
    bore: BoreState,
    debounce: Debounce,
    decision: Decision,
    samples: u64,
    rejected: u64,
}

impl State {
    fn new(len: usize, hop: usize) -> State {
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
            open: 0,
            blocks: vec![Block::default(); block_capacity(len, hop)],
            block_head: 0,
            block_count: 0,
            bore: BoreState::default(),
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
        let cap = block_capacity(l, s.hop);
        if self.blocks.len() != cap
            || self.block_head >= cap
            || self.block_count > cap
            || self.open > l
            || self.blocks.iter().any(|b| b.start >= l || b.len > l)
        {
            return Err(format!(
                "block ring of {} blocks (head {}, count {}, open {}), expected {cap} blocks for window_len = {l} and hop = {}",
                self.blocks.len(),
                self.block_head,
                self.block_count,
                self.open,
                s.hop
            ));
        }
        Ok(())
    }
}

/// Blocks the ring must hold: a window's worth of hops, plus the one being added.
fn block_capacity(window_len: usize, hop: usize) -> usize {
    window_len.div_ceil(hop.max(1)) + 2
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
    bore: BoreScratch,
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
            bore: BoreScratch::default(),
        }
    }
}

/// Streaming orbit-response identifier. See the crate documentation for the method.
///
/// `Clone` is a complete snapshot; serialisation carries the settings and the state, and the
/// FFT plan, the work buffers and the bore geometry are rebuilt on deserialisation (the state
/// is checked against the settings).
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

impl Detector {
    /// Validates the settings, allocates the window, plans the FFT and allocates its scratch.
    /// Nothing allocates after this.
    pub fn new(settings: Settings) -> Result<Detector, SettingsError> {
        settings.validate()?;
        let mut state = State::new(settings.window_len, settings.hop);
        state.decision.bore = state.bore.estimate(settings.clearance);
        let engine = Engine::new(&settings);
        Ok(Detector {
            settings,
            state,
            engine,
        })
    }

    /// Rebuilds a detector from settings and a state taken from another detector: checks the
    /// state against the settings, rebuilds the engine and the bore geometry.
    pub fn from_parts(settings: Settings, mut state: State) -> Result<Detector, String> {
        settings.validate().map_err(|e| e.to_string())?;
        let engine = Engine::new(&settings);
        state
            .check(&settings)
            .and_then(|()| state.bore.restore(settings.bore_tolerance, &engine.bore))
            .map_err(|e| format!("detector state does not fit its settings: {e}"))?;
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

    /// The bore-geometry estimate (in clearances of the prior).
    pub fn bore(&self) -> &BoreState {
        &self.state.bore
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
        st.open = 0;
        st.blocks.fill(Block::default());
        st.block_head = 0;
        st.block_count = 0;
        st.bore.reset();
        st.debounce = Debounce::default();
        st.decision = Decision::default();
        st.decision.bore = st.bore.estimate(self.settings.clearance);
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
        let st = &mut self.state;
        let h = st.head;
        if st.filled == l {
            let (ox, oy) = (st.xs[h], st.ys[h]);
            st.sums.x -= ox;
            st.sums.y -= oy;
            st.sums.xx -= ox * ox;
            st.sums.yy -= oy * oy;
        } else {
            st.filled += 1;
        }
        st.xs[h] = x;
        st.ys[h] = y;
        let (x2, y2) = (x * x, y * y);
        st.sums.x += x;
        st.sums.y += y;
        st.sums.xx += x2;
        st.sums.yy += y2;
        st.fresh.x += x;
        st.fresh.y += y;
        st.fresh.xx += x2;
        st.fresh.yy += y2;
        st.fresh_count += 1;
        if st.fresh_count == l {
            st.sums = st.fresh;
            st.fresh = Sums::default();
            st.fresh_count = 0;
        }
        st.open += 1;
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

    /// Second half of an analysis: spectra and noise floor, the new block and the bore
    /// geometry, the window cues, the decision, the debounce.
    fn finish_analysis(&mut self) {
        let spec = self.spectral_cues();
        let s = &self.settings;
        let c = s.clearance;
        // Noise per axis in clearances of the prior.
        let sn = spec.sigma2.sqrt() / c;
        // Runout in clearances; a line larger than RUNOUT_MAX is the orbit, not runout.
        let runout = Some(spec.runout / c)
            .filter(|a| (RUNOUT_MIN..=RUNOUT_MAX).contains(a))
            .unwrap_or(0.0);
        // Under heavy noise the texture cannot tell a rotor hopping at the bottom from one
        // swinging there; a coherent line (the swing, or a whirl) must then confirm contact.
        let coherent = spec.x_line || spec.whirl;
        let texture = self.close_blocks(sn, runout, coherent);
        let win = self.window_cues(&spec, sn, runout, texture);
        let s = &self.settings;
        let (raw, conf, score) = classify(&win, &spec, s);
        let paper = paper_rule(win.paper_ratio, spec.fx, s);

        let st = &mut self.state;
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
        d.mean_radius_ratio = win.rho;
        d.dominant_frequency = if spec.x_line { spec.fx } else { 0.0 };
        d.whirl_frequency = if spec.whirl { spec.fz } else { 0.0 };
        d.horizontal_amplitude_ratio = win.amp;
        d.centroid_ratio = win.centroid;
        d.shortfall_ratio = win.shortfall;
        d.noise_std = spec.sigma2.sqrt();
        d.full_rub_score = score;
        d.texture = win.texture;
        d.envelope_share = win.envelope_share;
        d.runout = runout * c;
        d.bore = st.bore.estimate(c);
        d.confidence = if raw == d.class { conf } else { 1.0 - conf }.clamp(0.0, 1.0);
        d.analyses += 1;
    }

    /// Power spectra of `z = x + i·y` and `x` from the FFT buffer, the noise floor, and the
    /// dominant lines with their tests.
    fn spectral_cues(&mut self) -> Spectral {
        let s = &self.settings;
        let en = &mut self.engine;
        let l = s.window_len;
        let n = en.buf.len();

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

        // Runout: a small forward line above the split frequency (the sensor target's runout
        // turns with the rotor: a circle at +Ω in the full spectrum, nothing at −Ω). Its
        // power is what the forward bins hold beyond their mirrors.
        let ksplit = ((s.split_frequency / df).ceil() as usize).clamp(kmin + 1, half - 1);
        let (mut kr, mut br) = (0, 0.0);
        for k in ksplit..half {
            let excess = en.pz[k] - en.pz[n - k];
            if excess > br {
                br = excess;
                kr = k;
            }
        }
        // Amplitude from the power of the main lobe (±2 bins) beyond its mirror: a line
        // a·e^{iωt} puts N·a²·Σw² into the spectrum (Parseval), nearly all in its main lobe.
        let runout = if kr > RUNOUT_SPREAD_BINS
            && kr + RUNOUT_SPREAD_BINS < half
            && en.pz[kr] > threshold * floor_z
        {
            let excess = |lo: usize, hi: usize| {
                (lo..=hi)
                    .map(|j| en.pz[j] - en.pz[n - j])
                    .sum::<f64>()
                    .max(0.0)
            };
            let lobe = excess(kr - 2, kr + 2);
            let wide = excess(kr - RUNOUT_SPREAD_BINS, kr + RUNOUT_SPREAD_BINS);
            // A runout line is sharp (a rotating vector of constant amplitude); the forward
            // share of a bouncing rotor's motion is spread over many bins.
            if lobe >= RUNOUT_CONCENTRATION * wide {
                (lobe / (n as f64 * en.taper_sq_sum)).sqrt()
            } else {
                0.0
            }
        } else {
            0.0
        };
        Spectral {
            sigma2,
            fx,
            x_line,
            fz,
            z_line,
            whirl,
            runout,
        }
    }

    /// Closes the block of the samples taken since the last analysis (split into hops at the
    /// first analysis), evicts the blocks that left the window, feeds the new samples to the
    /// bore estimator and refits it, and brings the blocks' geometry sums up to date: the new
    /// blocks always, all of them when the geometry moved.
    fn close_blocks(&mut self, sn: f64, runout: f64, coherent: bool) -> f64 {
        let s = &self.settings;
        let st = &mut self.state;
        let l = s.window_len;
        let hop = s.hop;
        let inv_c = 1.0 / s.clearance;
        let cap = st.blocks.len();
        // The newest `open` samples end just before `head`; split them into hops, the oldest
        // chunk taking the remainder.
        let mut remaining = st.open;
        let mut start = (st.head + l - remaining) % l;
        let mut len = match remaining % hop {
            0 => hop.min(remaining),
            r => r,
        };
        let mut new_blocks = 0;
        while remaining > 0 {
            let slot = (st.block_head + st.block_count) % cap;
            let (moments, r0) = block_sums(&st.xs, &st.ys, start, len, inv_c);
            st.blocks[slot] = Block {
                start,
                len,
                moments,
                r0,
                ..Block::default()
            };
            if st.block_count < cap {
                st.block_count += 1;
            } else {
                st.block_head = (st.block_head + 1) % cap;
            }
            new_blocks += 1;
            remaining -= len;
            start = (start + len) % l;
            len = hop.min(remaining);
        }
        st.open = 0;
        // Keep at most a window of samples.
        let mut total: usize = (0..st.block_count)
            .map(|i| st.blocks[(st.block_head + i) % cap].len)
            .sum();
        while total > l && st.block_count > 1 {
            total -= st.blocks[st.block_head].len;
            st.block_head = (st.block_head + 1) % cap;
            st.block_count -= 1;
            new_blocks = new_blocks.min(st.block_count);
        }

        // The window's own circle and its texture (clearances), the runout's share of the
        // radial variance (a²/2) taken out.
        let mut wm = Moments::default();
        for i in 0..st.block_count {
            wm.merge(&st.blocks[(st.block_head + i) % cap].moments);
        }
        // Two circles: the free fit (a long arc tells its radius) and the fit with the bore's
        // radius held (a short arc does not; a free fit would curl round a cloud of points).
        // The texture is the smaller residual of the two, a free circle counting only when it
        // is a plausible bore.
        let s2 = sn * sn;
        let tol = s.bore_tolerance;
        let free = wm.circle_fit(s2).filter(|f| {
            (f.radius - 1.0).abs() <= tol + 2.0 * sn && f.cu.hypot(f.cv) <= tol + 2.0 * sn
        });
        let (cu, cv) = st.bore.centre();
        let held = wm.circle_fit_with_radius(s2, st.bore.radius(), cu, cv);
        let residual = |f: &crate::bore::CircleFit| f.texture * f.radius;
        let fit = match (free, held) {
            (Some(a), Some(b)) => Some(if residual(&a) <= residual(&b) { a } else { b }),
            (a, b) => a.or(b),
        };
        let texture = fit.map_or(0.0, |f| {
            let t = residual(&f);
            (t * t - 0.5 * runout * runout).max(0.0).sqrt()
        });

        // The new blocks against the current geometry, and the texture against the map: the
        // spread of r/R_local (noise and runout taken out), which follows a contact curve the
        // circle cannot (an ellipse from unequal gains).
        let band = envelope_band(sn);
        let update = |st: &mut State, from: usize| {
            for i in from..st.block_count {
                let k = (st.block_head + i) % cap;
                let b = st.blocks[k];
                let g = block_geometry(&st.xs, &st.ys, b.start, b.len, inv_c, &st.bore, band);
                let blk = &mut st.blocks[k];
                blk.ratio = g.ratio;
                blk.ratio2 = g.ratio2;
                blk.short = g.short;
                blk.at_envelope = g.at_envelope;
            }
        };
        // The spread against the map from the older blocks (measured against the current or a
        // recent geometry); the new ones are measured once, after the fit.
        let (mut n, mut t1, mut t2) = (0.0, 0.0, 0.0);
        for i in 0..st.block_count - new_blocks {
            let b = &st.blocks[(st.block_head + i) % cap];
            n += b.len as f64;
            t1 += b.ratio;
            t2 += b.ratio2;
        }
        let radius = st.bore.radius();
        let (sb, ab) = (sn / radius, runout / radius);
        let texture = if n > 0.0 {
            let var_t = t2 / n - (t1 / n) * (t1 / n) - sb * sb - 0.5 * ab * ab;
            texture.min(var_t.max(0.0).sqrt() * radius)
        } else {
            texture
        };

        // The bore geometry.
        if s.bore_estimation {
            let mode = learning_mode(fit.as_ref(), texture, &wm, sn, runout, coherent, st, s);
            let mut changed = false;
            for i in st.block_count - new_blocks..st.block_count {
                let b = st.blocks[(st.block_head + i) % cap];
                let points = ring_points(&st.xs, &st.ys, b.start, b.len, inv_c);
                changed |= st.bore.learn(
                    points,
                    mode,
                    sn,
                    runout,
                    s.bore_tolerance,
                    &mut self.engine.bore,
                );
            }
            // The new blocks are measured against the refitted geometry; the older ones keep
            // the sums against the geometry they were measured with unless it moved appreciably.
            if changed && st.bore.fit(s.bore_tolerance, &self.engine.bore) > RESCAN_MOVE {
                update(st, 0);
            } else {
                update(st, st.block_count - new_blocks);
            }
        } else {
            update(st, st.block_count - new_blocks);
        }
        texture
    }

    /// The window's cues against the bore geometry, noise corrected.
    fn window_cues(&self, spec: &Spectral, sn: f64, runout: f64, texture: f64) -> WindowCues {
        let s = &self.settings;
        let st = &self.state;
        let c = s.clearance;
        let lf = s.window_len as f64;
        let cap = st.blocks.len();
        let (mut n, mut ratio, mut short, mut env, mut r0) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..st.block_count {
            let b = &st.blocks[(st.block_head + i) % cap];
            n += b.len as f64;
            ratio += b.ratio;
            short += b.short;
            env += b.at_envelope;
            r0 += b.r0;
        }
        let n = n.max(1.0);
        let (cu, cv) = st.bore.centre();
        let radius = st.bore.radius();
        // Noise per axis relative to the bore.
        let sb = sn / radius;
        let mean_t = ratio / n;
        // Rice: E[r] ≈ s + σ²/(2s) for a point at radius s under 2-D noise σ per axis;
        // inverted, s = (E + sqrt(E² − 2σ²))/2.
        let rho = 0.5 * (mean_t + (mean_t * mean_t - 2.0 * sb * sb).max(0.0).sqrt());
        let mx = st.sums.x / lf;
        let my = st.sums.y / lf;
        let var_x = (st.sums.xx / lf - mx * mx).max(0.0);
        let amp = (2.0 * (var_x - spec.sigma2).max(0.0)).sqrt() / (c * radius);
        let centroid = (mx / c - cu).hypot(my / c - cv) / radius;
        // Radial noise σ on a point at the wall adds E[(−n)⁺] = σ/√(2π) to the shortfall, a
        // runout of amplitude a adds a/π (the mean of the negative half of a cosine); the two
        // together are taken as the root sum of squares, exact at either limit.
        let ab = runout / radius;
        let bias = (sb * sb / core::f64::consts::TAU
            + ab * ab / (core::f64::consts::PI * core::f64::consts::PI))
            .sqrt();
        let shortfall = (short / n - bias).max(0.0);
        let texture = texture / radius;
        WindowCues {
            rho,
            paper_ratio: r0 / n,
            amp,
            centroid,
            shortfall,
            texture,
            envelope_share: env / n,
            noise: sb,
        }
    }
}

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
/// Allowance of the contact texture per unit of noise (the texture's noise correction is
/// uncertain by a fraction of the noise).
const CONTACT_TEXTURE_NOISE: f64 = 0.1;
/// Allowance of the contact texture per unit of runout.
const CONTACT_TEXTURE_RUNOUT: f64 = 0.4;
/// Noise per axis (clearances) above which the texture alone does not prove contact
/// (about 17 dB).
const TEXTURE_RELIABLE_NOISE: f64 = 0.05;
/// Mean resultant length below which the window's points cover most of the circle.
const LONG_ARC_RESULTANT: f64 = 0.5;
/// Largest texture of a contact window that covers most of the circle (an ellipse of axes
/// within ±10 % of each other leaves about 0.07).
const LONG_ARC_TEXTURE: f64 = 0.1;
/// Texture (bore radii) above which even a whirl is bouncing: a whirl in contact leaves at
/// most the ellipse of unequal gains (≈ 0.07) and a little runout.
const WHIRL_TEXTURE: f64 = 0.15;
/// Mean radius ratio below which that rough, short-falling path counts as bouncing (a whirl
/// that drags the housing out on its support shows radii well beyond the bore).
const WHIRL_TEXTURE_MAX_RATIO: f64 = 1.1;
/// Texture (bore radii) above which a window not in whirl is bouncing, and its allowance per
/// unit of noise.
const TEXTURE_BOUNCE: f64 = 0.04;
const TEXTURE_BOUNCE_NOISE: f64 = 0.15;

/// Moves of the geometry (clearances) beyond which every block's geometry sums are recomputed.
const RESCAN_MOVE: f64 = 0.002;

/// The spectral cues of one analysis.
struct Spectral {
    /// Noise variance per axis, m².
    sigma2: f64,
    /// Dominant line of x, Hz, and whether it passed the tests.
    fx: f64,
    x_line: bool,
    /// Dominant line of z, Hz (signed), whether it passed the tests, and whether it is a whirl.
    fz: f64,
    z_line: bool,
    whirl: bool,
    /// Amplitude of the forward line taken for runout, m (0 when none).
    runout: f64,
}

/// The window's cues against the bore geometry.
struct WindowCues {
    /// Noise-corrected mean radius over the local bore radius.
    rho: f64,
    /// The paper's uncorrected mean radius about the sensor zero over the clearance.
    paper_ratio: f64,
    /// Horizontal amplitude over the bore radius.
    amp: f64,
    /// Distance of the orbit centre from the bore centre over the bore radius.
    centroid: f64,
    /// Mean shortfall below the bore, noise corrected.
    shortfall: f64,
    /// RMS residual of the window's own circle fit over its radius, noise corrected.
    texture: f64,
    /// Share of samples within the envelope band of the bore.
    envelope_share: f64,
    /// Noise per axis over the bore radius.
    noise: f64,
}

/// Width of the band below the local radius (ratio) inside which a sample is at the envelope.
fn envelope_band(sn: f64) -> f64 {
    ENVELOPE_SHARE_BAND + 2.0 * sn
}

/// Band of the envelope share without noise, 1.
const ENVELOPE_SHARE_BAND: f64 = 0.01;

/// How the new samples of this analysis may teach the bore estimator. A window at a plausible
/// wall whose texture is smooth (at most [`crate::bore::CONTACT_TEXTURE`] clearances, or
/// [`LONG_ARC_TEXTURE`] when it covers most of the circle, plus allowances for the noise and
/// the runout) is in permanent contact — under heavy noise only if a `coherent` spectral line
/// confirms it; else, at low noise, its envelope counts; else nothing.
#[allow(clippy::too_many_arguments)]
fn learning_mode(
    fit: Option<&crate::bore::CircleFit>,
    texture: f64,
    wm: &Moments,
    sn: f64,
    runout: f64,
    coherent: bool,
    st: &State,
    s: &Settings,
) -> Update {
    let tol = s.bore_tolerance;
    let Some(f) = fit else {
        return Update::None;
    };
    let (cu, cv) = st.bore.centre();
    // Mean distance² from the current centre, noise taken out: is the window at a wall?
    let mean_q = wm.mean_square_distance(cu, cv) - 2.0 * sn * sn;
    let at_wall = mean_q.max(0.0).sqrt() >= s.no_touchdown_ratio * (1.0 - tol);
    if !at_wall {
        return Update::None;
    }
    // A long arc (most of the circle: a whirl) may be an ellipse in the sensors' frame
    // (unequal gains) and a circle fit leaves that in its residual; no bouncing orbit covers
    // the circle with so smooth a path.
    let limit = if f.resultant < LONG_ARC_RESULTANT {
        LONG_ARC_TEXTURE
    } else {
        crate::bore::CONTACT_TEXTURE
    };
    // The runout correction of the texture (a²/2) is not exact: what it leaves is allowed for.
    let smooth = texture <= limit + CONTACT_TEXTURE_NOISE * sn + CONTACT_TEXTURE_RUNOUT * runout;
    if smooth && (sn <= TEXTURE_RELIABLE_NOISE || coherent) {
        Update::Contact
    } else if smooth {
        Update::None
    } else if sn <= crate::bore::ENVELOPE_MAX_NOISE {
        Update::Envelope
    } else {
        Update::None
    }
}

/// The decision of one analysis from the cues: the class, its confidence and the full-rub score.
fn classify(w: &WindowCues, sp: &Spectral, s: &Settings) -> (OrbitClass, f64, f64) {
    let rho = w.rho;
    // The contact cues vote first (they are needed for the whirl exception of the shortfall
    // test).
    let score = {
        let mut votes = 0.0;
        let mut count = 0.0;
        if sp.x_line {
            votes += freq_vote(sp.fx, s.split_frequency);
            count += 1.0;
        }
        if sp.z_line {
            votes += if sp.whirl {
                freq_vote(sp.fz, s.split_frequency)
            } else {
                PLANAR_VOTE
            };
            count += 1.0;
        }
        votes += ((w.amp - s.amplitude_split) / SHAPE_VOTE_WIDTH).tanh();
        votes += ((s.centroid_split - w.centroid) / SHAPE_VOTE_WIDTH).tanh();
        count += 2.0;
        votes / count
    };
    let short_d = shortfall_distance(w.shortfall, s);
    let tex_d = if s.bore_estimation {
        (w.texture - (TEXTURE_BOUNCE + TEXTURE_BOUNCE_NOISE * w.noise))
            * (RADIUS_MARGIN_WIDTH / TEXTURE_BOUNCE)
    } else {
        f64::NEG_INFINITY
    };
    if rho < s.no_touchdown_ratio {
        (
            OrbitClass::NoTouchdown,
            margin(s.no_touchdown_ratio - rho),
            0.0,
        )
    } else if rho < s.contact_ratio {
        let d = (rho - s.no_touchdown_ratio).min(s.contact_ratio - rho);
        (OrbitClass::RubBouncing, margin(d), 0.0)
    } else if score > 0.0
        && !(w.texture > WHIRL_TEXTURE + TEXTURE_BOUNCE_NOISE * w.noise
            && short_d > 0.0
            && rho < WHIRL_TEXTURE_MAX_RATIO)
    {
        // A whirl round the bore (unless its path is far rougher than any contact and falls
        // short of the wall: a rotor thrown round the bore from impact to impact): the shortfall is not a flight here, the race and its
        // support orbit with the rotor, and the housing-fixed sensor sees r < c.
        let conf = margin(rho - s.contact_ratio) * (0.5 + 0.5 * score);
        (OrbitClass::FullRub, conf, score)
    } else if short_d > 0.0 || tex_d > 0.0 {
        let conf = margin(short_d.max(tex_d).min(rho - s.no_touchdown_ratio));
        (OrbitClass::RubBouncing, conf, score)
    } else {
        let d = (rho - s.contact_ratio).min(-short_d).min(-tex_d);
        let conf = margin(d) * (0.5 - 0.5 * score);
        (OrbitClass::Pendulum, conf, score)
    }
}

/// The samples `start .. start + len` of the ring (wrapping), in clearances (`inv_c = 1/c₀`).
#[inline]
fn ring_points<'a>(
    xs: &'a [f64],
    ys: &'a [f64],
    start: usize,
    len: usize,
    inv_c: f64,
) -> impl Iterator<Item = (f64, f64)> + Clone + 'a {
    let l = xs.len();
    let first = len.min(l - start);
    let a = xs[start..start + first]
        .iter()
        .zip(&ys[start..start + first]);
    let b = xs[..len - first].iter().zip(&ys[..len - first]);
    a.chain(b).map(move |(&x, &y)| (x * inv_c, y * inv_c))
}

/// The geometry-free sums of a block's samples, in clearances about the sensor zero: their
/// moments and Σ r.
fn block_sums(xs: &[f64], ys: &[f64], start: usize, len: usize, inv_c: f64) -> (Moments, f64) {
    let mut m = Moments::default();
    let mut r0 = 0.0;
    for (u, v) in ring_points(xs, ys, start, len, inv_c) {
        m.add(u, v, 1.0);
        r0 += (u * u + v * v).sqrt();
    }
    (m, r0)
}

/// A block's sums against the bore: Σ r/R_local, Σ (r/R_local)², Σ max(0, 1 − r/R_local) and
/// the count within `band` of the envelope.
fn block_geometry(
    xs: &[f64],
    ys: &[f64],
    start: usize,
    len: usize,
    inv_c: f64,
    bore: &BoreState,
    band: f64,
) -> BlockGeometry {
    let (cu, cv) = bore.centre();
    let (mut ratio, mut ratio2, mut short, mut env) = (0.0, 0.0, 0.0, 0.0);
    for (u, v) in ring_points(xs, ys, start, len, inv_c) {
        let (du, dv) = (u - cu, v - cv);
        let r = (du * du + dv * dv).sqrt();
        let t = if r > 0.0 {
            r / bore.local_radius(du, dv)
        } else {
            0.0
        };
        ratio += t;
        ratio2 += t * t;
        short += (1.0 - t).max(0.0);
        env += if t >= 1.0 - band { 1.0 } else { 0.0 };
    }
    BlockGeometry {
        ratio,
        ratio2,
        short,
        at_envelope: env,
    }
}

/// A block's sums against the bore (see [`Block`]).
struct BlockGeometry {
    ratio: f64,
    ratio2: f64,
    short: f64,
    at_envelope: f64,
}

/// Copies one contiguous part of the ring into the FFT buffer, mean removed and tapered.
#[inline]
fn copy_tapered(xs: &[f64], ys: &[f64], taper: &[f64], out: &mut [Complex64], mx: f64, my: f64) {
    for (((&x, &y), &w), b) in xs.iter().zip(ys).zip(taper).zip(out.iter_mut()) {
        *b = Complex64::new((x - mx) * w, (y - my) * w);
    }
}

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
