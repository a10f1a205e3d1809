//! The streaming detector: a ring buffer of the window with O(1) running sums per sample, and
//! one analysis every hop, split over two pushes (see [`Detector::push`]). The method is
//! described in `docs/model.md`, section "The identifier", and in the crate documentation.
//!
//! An analysis runs in stages, each its own module:
//!
//! 1. [`spectra`]: the window, mean removed and tapered, into one FFT of `z = x + i·y` (the
//!    first push); then (the next push) the power spectra of `z` and of `x`, the noise floor
//!    ([`noise`]), the dominant lines with their tests and the runout line.
//! 2. [`blocks`] and [`geometry`]: the hop's samples become a block of the window; the window's
//!    texture; what the new samples teach the [`bore`](crate::bore) estimator; the blocks'
//!    sums against the refitted geometry.
//! 3. [`cues`]: every cue the classification reads, against the bore and noise corrected.
//! 4. [`classify`](mod@classify): the class, its confidence and the full-rub score from the
//!    cues and the settings alone, and the paper's rule on the same window.
//! 5. [`debounce`]: the class of the analyses.
//!
//! Beside the analyses, every sample feeds the short analyses of [`early`]: contact against
//! the bore, the `touchdown` flag, and the classes whose physical evidence is short (a full
//! rub over the top of the bore, repeated impacts, a swing that has lasted half a pendulum
//! period). The reported class combines the two after every sample ([`Detector::push`]).

use orbit_class::OrbitClass;
use serde::{Deserialize, Serialize};

use crate::bore::{BoreEstimate, BoreScratch, BoreState};
use crate::settings::{Settings, SettingsError};

mod blocks;
mod classify;
mod cues;
mod debounce;
mod early;
mod geometry;
mod noise;
mod snapshot;
mod spectra;

use blocks::Blocks;
use classify::{Verdict, classify, fast_floor, paper_class};
use cues::Cues;
use debounce::Debounce;
use early::Early;
use geometry::{RESCAN_MOVE, learning_mode, texture, window_circle};
pub use snapshot::SNAPSHOT_FORMAT;
use spectra::{SensorErrors, Spectra, SpectralCues};

/// Largest displacement magnitude accepted, in clearances: anything larger cannot be a
/// rotor inside its bearing and is treated like a non-finite sample (counted, ignored).
pub const MAX_ABS_RATIO: f64 = 1e6;

/// The latest result of the detector.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// The reported class: the short analyses' where their evidence holds (see
    /// [`early`](Self::early)), else the analyses' class debounced by `hysteresis`.
    /// `NoTouchdown` until the first contact or the first analysis.
    pub class: OrbitClass,
    /// True from the first contact with the estimated bore (within the short analyses'
    /// averaging, one sample noise-free) until a whole analysis window has passed without
    /// contact.
    pub touchdown: bool,
    /// True when `class` comes from the short analyses rather than from the analysis window.
    pub early: bool,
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
    /// Horizontal amplitude `sqrt(2·var(x))` over the local bore radius, noise corrected, 1
    /// (1 for a whirl round the bore, `sqrt(1 − J₀(2φ₀))` for a pendulum swinging by ±φ₀).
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
    /// RMS amplitude of the fast motion over the bore radius, 1: what moves above the split
    /// frequency besides the sensor line and the swing's harmonics (impacts, a whirl).
    pub fast_motion: f64,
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
            touchdown: false,
            early: false,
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
            fast_motion: 0.0,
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

impl Sums {
    #[inline]
    fn add(&mut self, x: f64, y: f64) {
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.yy += y * y;
    }

    #[inline]
    fn remove(&mut self, x: f64, y: f64) {
        self.x -= x;
        self.y -= y;
        self.xx -= x * x;
        self.yy -= y * y;
    }
}

/// The mutable state of a detector: everything that changes with the samples. Together
/// with the [`Settings`] it is the snapshot that serialisation carries (the bore estimate as
/// the map its geometry is fitted to, see [`BoreState`]).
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
    /// The window as blocks of hops, and the samples not yet in one.
    blocks: Blocks,
    /// The bore-geometry estimate.
    bore: BoreState,
    debounce: Debounce,
    /// The analyses' class after the debounce, its confidence, the number of samples seen when
    /// it last changed and the class before that change.
    window_class: OrbitClass,
    window_confidence: f64,
    window_since: u64,
    window_before: OrbitClass,
    /// The short analyses.
    early: Early,
    decision: Decision,
    samples: u64,
    rejected: u64,
}

impl State {
    /// Whether a verdict of the short analyses decides the reported class (docs/model.md,
    /// "Early decisions"): any verdict while no analysis has seen the touchdown (none has run,
    /// or the analyses' class is still "no touchdown"); a strong one (a full rub over the top,
    /// repeated impacts) until a window and the debounce have passed over all of its evidence.
    /// A weak one (the onset of contact, a swing of half a period) never overrides analyses
    /// that have seen the contact.
    fn early_holds(&self, v: &early::EarlyVerdict, s: &Settings) -> bool {
        // No analysis has seen the touchdown yet: every verdict decides.
        if !self.decision.ready || self.window_class == OrbitClass::NoTouchdown {
            return true;
        }
        // Otherwise only a strong one whose evidence the analyses cannot all have seen.
        let seen_after = (s.window_len + s.hysteresis as usize * s.hop) as u64;
        if !v.strong || v.age >= seen_after {
            return false;
        }
        if v.class == OrbitClass::FullRub {
            // A journal thrown round the bore can keep to the wall for a turn or two between
            // flights: against analyses that see bouncing, their window decides — unless they
            // turned from a swing to bouncing while the travel went on, confused by the change
            // itself (a swing becoming a whirl passes through windows that are neither).
            self.window_class != OrbitClass::RubBouncing
                || (self.window_before == OrbitClass::Pendulum
                    && self.window_since > self.samples - v.age)
        } else {
            // Flights are depths below the wall: they need a wall learnt from contact (or the
            // prior taken as it is, with the estimator off).
            self.decision.bore.valid || !s.bore_estimation
        }
    }

    fn new(s: &Settings) -> State {
        let (len, hop) = (s.window_len, s.hop);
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
            blocks: Blocks::new(len, hop),
            bore: BoreState::default(),
            debounce: Debounce::default(),
            window_class: OrbitClass::NoTouchdown,
            window_confidence: 0.0,
            window_since: 0,
            window_before: OrbitClass::NoTouchdown,
            early: Early::new(s),
            decision: Decision::default(),
            samples: 0,
            rejected: 0,
        }
    }

    /// Checks a state restored from bytes against the settings (the bore estimate is checked
    /// as it is restored, see [`BoreState::restore`]).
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
        if self.window_since > self.samples {
            return Err(format!(
                "analyses' class changed at sample {} of {}",
                self.window_since, self.samples
            ));
        }
        if self.xs.iter().chain(&self.ys).any(|v| !v.is_finite()) {
            return Err("non-finite sample in the window".into());
        }
        self.blocks.check(l, s.hop)?;
        self.early.check(s)
    }
}

/// Everything derived from the settings: the FFT plan, the taper and the work buffers of the
/// spectra and of the bore estimator. Not serialised.
#[derive(Clone)]
struct Engine {
    spectra: Spectra,
    bore: BoreScratch,
}

impl Engine {
    fn new(s: &Settings) -> Engine {
        Engine {
            spectra: Spectra::new(s),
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
        let mut state = State::new(&settings);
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
        st.blocks.reset();
        st.bore.reset();
        st.debounce = Debounce::default();
        st.window_class = OrbitClass::NoTouchdown;
        st.window_confidence = 0.0;
        st.window_since = 0;
        st.window_before = OrbitClass::NoTouchdown;
        st.early.reset();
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
            st.sums.remove(st.xs[h], st.ys[h]);
        } else {
            st.filled += 1;
        }
        st.xs[h] = x;
        st.ys[h] = y;
        st.sums.add(x, y);
        st.fresh.add(x, y);
        st.fresh_count += 1;
        if st.fresh_count == l {
            st.sums = st.fresh;
            st.fresh = Sums::default();
            st.fresh_count = 0;
        }
        st.blocks.add_sample();
        st.early.push(x, y, &st.bore, &self.settings);
        st.head = if h + 1 == l { 0 } else { h + 1 };
        st.samples += 1;
        st.since += 1;
        if st.filled == l && (st.since >= self.settings.hop || st.decision.analyses == 0) {
            st.since = 0;
            st.pending = true;
            self.start_analysis();
        }
        self.combine();
        finished
    }

    /// The reported class after every sample: the short analyses' verdict where it holds
    /// ([`State::early_holds`]), otherwise the analyses' debounced class.
    fn combine(&mut self) {
        let s = &self.settings;
        let st = &mut self.state;
        st.decision.touchdown = st.early.touchdown();
        let verdict = if s.early_decision {
            st.early.verdict(s).filter(|v| st.early_holds(v, s))
        } else {
            None
        };
        let (class, confidence, early) = match verdict {
            Some(v) => {
                let agree = st.decision.ready && v.class == st.window_class;
                let conf = if agree {
                    v.confidence.max(st.window_confidence)
                } else {
                    v.confidence
                };
                (v.class, conf, true)
            }
            None => (st.window_class, st.window_confidence, false),
        };
        let d = &mut st.decision;
        (d.class, d.confidence, d.early) = (class, confidence, early);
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

    /// First half of an analysis: the window into the FFT.
    fn start_analysis(&mut self) {
        let st = &self.state;
        let lf = self.settings.window_len as f64;
        let (mx, my) = (st.sums.x / lf, st.sums.y / lf);
        self.engine
            .spectra
            .transform(&st.xs, &st.ys, st.head, mx, my);
    }

    /// Second half of an analysis: the stages of the module documentation in turn.
    fn finish_analysis(&mut self) {
        // Where the orbit sits from the bore centre (clearances): the radial direction of the
        // sensor line and of the fast motion.
        let (du, dv) = {
            let st = &self.state;
            let lc = self.settings.window_len as f64 * self.settings.clearance;
            let (cu, cv) = st.bore.centre();
            (st.sums.x / lc - cu, st.sums.y / lc - cv)
        };
        let spec = self.engine.spectra.analyse(&self.settings, du, dv);
        let errors = SensorErrors::new(&spec, self.settings.clearance, du, dv);
        // Under heavy noise the texture cannot tell a rotor hopping at the bottom from one
        // swinging there; a coherent line (the swing, or a whirl) must then confirm contact.
        // A swing whose radius moves only slowly follows the wall, whatever its texture
        // against a circle (the ellipse of unequal gains): flights move the radius fast.
        let s = &self.settings;
        // (Under noise that hides motion of that size, the slowness is not established.)
        let slow = 0.5 * fast_floor(s) * s.clearance;
        let slow_swing =
            spec.swinging && spec.fast_motion <= slow && spec.fast_motion_limit <= slow;
        let before = self.state.bore.estimate(1.0);
        let texture = self.update_geometry(errors, spec.coherent(), slow_swing);
        let after = self.state.bore.estimate(1.0);
        let moved = (after.centre_x - before.centre_x).hypot(after.centre_y - before.centre_y)
            + (after.radius - before.radius).abs();
        if moved > early::GEOMETRY_MOVE || after.valid != before.valid {
            // Flights measured against the old wall are not flights against the new one.
            self.state.early.forget_impacts();
        }
        let s = &self.settings;
        let cues = Cues::measure(&self.state, s, &spec, errors, texture);
        let verdict = classify(&cues, s);
        let paper = paper_class(&cues, s);
        self.report(verdict, paper, &cues, &spec, errors);
        let st = &mut self.state;
        st.early
            .set_window_noise(spec.noise_variance, &self.settings);
        st.early.retune(&self.settings, st.bore.radius());
        self.combine();
    }

    /// The geometry stage: closes the block of the samples taken since the last analysis and
    /// evicts the blocks that left the window, measures the window's texture, feeds the new
    /// samples to the bore estimator and refits it, and brings the blocks' sums against the
    /// geometry up to date: the new blocks always, all of them when the geometry moved.
    /// Returns the texture, clearances.
    fn update_geometry(&mut self, errors: SensorErrors, coherent: bool, slow_swing: bool) -> f64 {
        let s = &self.settings;
        let st = &mut self.state;
        let inv_c = 1.0 / s.clearance;
        let new_blocks = st.blocks.close(&st.xs, &st.ys, st.head, s.hop, inv_c);
        let older = st.blocks.count() - new_blocks;
        let wm = st.blocks.moments();
        let fit = window_circle(&wm, errors.noise, s.bore_tolerance, &st.bore);
        // The spread against the map from the older blocks (measured against the current or a
        // recent geometry); the new ones are measured once, after the fit.
        let texture = texture(
            fit.as_ref(),
            st.blocks.ratio_sums(older),
            errors,
            st.bore.radius(),
        );
        let mut remeasure_from = older;
        if s.bore_estimation {
            let motion = geometry::Motion {
                coherent,
                slow_swing,
            };
            let mode = learning_mode(fit.as_ref(), texture, &wm, errors, motion, &st.bore, s);
            let mut changed = false;
            for b in st.blocks.iter().skip(older) {
                changed |= st.bore.learn(
                    b.points(&st.xs, &st.ys, inv_c),
                    mode,
                    errors.noise,
                    errors.runout,
                    s.bore_tolerance,
                    &mut self.engine.bore,
                );
            }
            // The new blocks are measured against the refitted geometry; the older ones keep
            // the sums against the geometry they were measured with unless it moved
            // appreciably.
            if changed && st.bore.fit(s.bore_tolerance, &self.engine.bore) > RESCAN_MOVE {
                remeasure_from = 0;
            }
        }
        st.blocks.measure(
            remeasure_from,
            &st.xs,
            &st.ys,
            inv_c,
            &st.bore,
            errors.noise,
        );
        texture
    }

    /// The decision stage: the debounced class and the outputs of this analysis.
    fn report(
        &mut self,
        verdict: Verdict,
        paper: OrbitClass,
        cues: &Cues,
        spec: &SpectralCues,
        errors: SensorErrors,
    ) {
        let s = &self.settings;
        let c = s.clearance;
        let st = &mut self.state;
        let d = &mut st.decision;
        let raw = verdict.class;
        d.ready = true;
        // The first analysis sets the class: there is no established class to protect yet.
        let class = if d.analyses == 0 {
            raw
        } else {
            st.debounce.update(st.window_class, raw, s.hysteresis)
        };
        if class != st.window_class {
            st.window_before = st.window_class;
            st.window_class = class;
            st.window_since = st.samples;
        }
        d.raw_class = raw;
        d.paper_class = paper;
        d.mean_radius_ratio = cues.mean_radius;
        d.dominant_frequency = if cues.x_line.significant {
            cues.x_line.frequency
        } else {
            0.0
        };
        d.whirl_frequency = cues.z_line.whirl().unwrap_or(0.0);
        d.horizontal_amplitude_ratio = cues.amplitude;
        d.centroid_ratio = cues.centroid;
        d.shortfall_ratio = cues.shortfall;
        d.noise_std = spec.noise_variance.sqrt();
        d.full_rub_score = verdict.full_rub_score;
        d.texture = cues.texture;
        d.envelope_share = cues.envelope_share;
        d.fast_motion = cues.fast_motion;
        d.runout = errors.runout * c;
        d.bore = st.bore.estimate(c);
        let conf = verdict.confidence;
        st.window_confidence = if raw == st.window_class {
            conf
        } else {
            1.0 - conf
        }
        .clamp(0.0, 1.0);
        d.analyses += 1;
    }
}

#[cfg(test)]
mod tests;
