//! Streaming identification of the orbit response of a horizontal rotor that has dropped onto
//! its touchdown bearings (TDB), from the two displacement signals `x` (horizontal) and `y`
//! (vertical, up), in m relative to the bearing centre.
//!
//! ```
//! use orbit_id::{Detector, OrbitClass, Settings};
//! let c = 0.25e-3; // radial clearance, m
//! let mut det = Detector::new(Settings::derived(c, 10e3)).unwrap();
//! let sig = fixtures::synth::full_rub(c, 10e3, 0.5, -700.0, 1.0);
//! for (&x, &y) in sig.x.iter().zip(&sig.y) {
//!     det.push(x, y);
//! }
//! let d = det.decision();
//! assert_eq!(d.class, OrbitClass::FullRub);
//! assert!(d.whirl_frequency < 0.0); // backward whirl
//! ```
//!
//! # Method
//!
//! In brief here; in full, with the derivations, in `docs/model.md`, section "The identifier".
//!
//! Every sample enters a ring buffer of `window_len` samples and O(1) running sums (Σx, Σy,
//! Σx², Σy²). Once the window is full, every `hop` samples one analysis runs (its work is
//! bounded by the window and the hop, not by the history):
//!
//! 1. The window is copied oldest first, its mean removed, multiplied by the taper (Hann by
//!    default) and zero padded to the FFT size `N` (next power of two ≥ `window_len`).
//! 2. **One** complex FFT of `z = x + i·y` gives the full spectrum `Z`, and the spectrum of
//!    `x` follows as `X_k = (Z_k + conj Z_{N−k})/2`.
//! 3. Noise floor: the iterated clipped mean of `|Z_k|²` outside the DC main lobe (robust to
//!    the few bins that carry lines) gives the white-noise power per bin and so the noise
//!    standard deviation per axis `σ̂` (`E|Z_k|² = 2σ²Σw²`).
//! 4. The hop's new samples become a *block*: their moments (for circle fits) and their
//!    sums against the bore geometry. The [`bore`] estimator learns the contact circle from
//!    them (centre, radius and a local radius per direction, with the clearance parameter as
//!    the prior; see the module), and when it moves every block of the window is measured
//!    again. Every cue below is measured against that geometry: radii about the estimated
//!    centre, over the local radius; with `bore_estimation` off, against a circle of radius
//!    `clearance` about the sensor zero.
//! 5. The sensors' own line: the strongest sharp single tone of `Z` above `split_frequency`
//!    (no ladder of harmonics, not a harmonic of the swing) whose radial amplitude — from its
//!    two sides and their relative phase, so that a turning runout vector and the symmetric
//!    1× ripple of an out-of-round target count and a rocking along the wall does not — is
//!    0.5–10 % of the clearance is taken as runout `a`; its share is taken out of the texture
//!    (`a²/2`) and of the shortfall (`a/π`). The same FFT gives the *fast radial motion*: the
//!    RMS of the radial projection of the orbit above a few swing frequencies, besides that
//!    line, the strongest fast line and the swing's harmonics, noise removed.
//! 6. Cues: the noise-corrected mean radius ratio `ρ` (Rice bias `E[r] ≈ s + σ²/2s`
//!    inverted); the dominant line of `x` and the dominant line of `Z` (either sign), each
//!    kept only if its power exceeds `peak_threshold` times the floor and its amplitude
//!    `min_line_amplitude`; the direction of the `Z` line (a whirl when the power at `+f`
//!    and `−f` differ by more than a factor 2); the horizontal amplitude ratio
//!    `A_h = sqrt(2(var x − σ̂²))/R`; the orbit-centre ratio `|mean z − centre|/R`; the mean
//!    shortfall of the radius below the bore `mean(max(0, 1 − r/R_local))` (less what noise
//!    and runout add at the wall, `sqrt(σ̂²/2π + a²/π²)`); the *texture*, the RMS residual of
//!    the window's own circle (geometry free, see [`bore`]); and the share of samples at the
//!    envelope.
//!
//! # Decision rule
//!
//! Step 1 (the paper's, on the noise-corrected mean, plus the shortfall and the texture): `ρ <
//! no_touchdown_ratio` → no touchdown (0); `ρ < contact_ratio`, or (unless the contact cues
//! vote for a whirl) shortfall above `shortfall_ratio` or texture above `0.04 + 0.15·σ̂/R` →
//! combined rub and bouncing (1) — the shortfall catches bouncing on a soft support, where
//! impacts push `r` above `c` and keep the mean near `c`, the texture catches flights whatever
//! the ruler (it needs no geometry), and fast radial motion above twice `min_line_amplitude`
//! catches the impacts of chatter at the bottom whose shallow flights the bore estimate would
//! absorb; otherwise the rotor is in permanent contact and step 2
//! separates pendulum (2) from full rub (3) by a vote of up to four cues, each in [−1, 1]
//! (positive: full rub), averaged with equal weights:
//!
//! * the line of `x` (if significant): `tanh(1.5·log₂(f/split_frequency))`;
//! * the line of `Z` (if significant): the same on `|f|` when it is directional (a whirl),
//!   −0.9 when it is planar (forward and backward equal: a swing, not a whirl);
//! * the horizontal amplitude: `tanh((A_h − amplitude_split)/0.1)`;
//! * the orbit centre: `tanh((centroid_split − |mean z|/c)/0.1)`.
//!
//! The score `S` (mean vote, [`Decision::full_rub_score`]) decides full rub when `S > 0`.
//! The frequency cues are the paper's; the two geometric cues do not depend on any spectral
//! line, so they still decide when the noise buries the lines, and they decide the rotor
//! resting at the bottom of the bore (no line at all) as a pendulum of zero amplitude: it is
//! in permanent contact at the bottom, not whirling.
//!
//! Confidence of one analysis: step 1 contributes `0.5 + 0.5·tanh(d/0.02)`, `d` the distance
//! of `ρ` from the nearest threshold; in contact it is multiplied by `0.5 + 0.5·|S|`. The
//! reported [`Decision::confidence`] is that value when the latest analysis agrees with the
//! reported class and one minus it when it does not (the debounce is holding the class).
//!
//! Debounce: the analyses' class changes only when a new class wins `hysteresis` consecutive
//! analyses (the first analysis sets it). Latency from a change to that class: about
//! `window_len + (hysteresis − 1)·hop` samples (7/6 of a window at the defaults).
//!
//! # Early decisions
//!
//! Every sample also feeds short analyses (docs/model.md, "Early decisions"): the squared
//! radius against the bore, averaged over as few samples as the noise allows, tells contact
//! and flights; the direction is followed in octants. [`Decision::touchdown`] is true from the
//! first contact until a whole window without one. They decide what needs less than a window:
//! a full rub once the contact has travelled 315° at the wall in one contact run (over the top
//! of the bore), bouncing at two impacts within a pendulum period (once the wall is learnt), and —
//! only while no analysis has seen the touchdown — bouncing at the first contact and, for a
//! journal that did not arrive by impacts, a pendulum after half a period of sustained
//! contact. The reported class is theirs while the
//! analyses cannot have seen their evidence, the analyses' otherwise
//! ([`Decision::early`] says which); `early_decision = false` restores the single-window path.
//!
//! # Defaults and their derivation
//!
//! [`Settings::derived`] takes the clearance `c` and the sample rate `f_s`:
//!
//! * `pendulum_frequency` `f_p = sqrt(g/c)/2π` (31.5 Hz at c = 0.25 mm);
//! * `window_len = ceil(3 f_s/f_p)`: three pendulum periods, so that the Hann main lobe around
//!   DC (±2/T_w) ends at `2f_p/3`, below the lowest pendulum frequency `sqrt(2g/3c)`; 952
//!   samples (95 ms) at 10 kHz and c = 0.25 mm, FFT 1024;
//! * `hop = window_len/6`: with `hysteresis = 2` the latency is 7/6 of a window (target: two);
//! * `no_touchdown_ratio = 0.5`: ISO 14839-2 zone C/D limit of a levitated rotor (half the
//!   minimum clearance);
//! * `contact_ratio = 0.96`: in contact `r ≥ c`; 4 % margin > five standard errors of the mean
//!   at SNR 10 dB, and above the bouncing of the reference scenarios (0.73–0.91; the
//!   shallow flights of micro_bouncing, at 0.985, are caught by the shortfall);
//! * `split_frequency = 2 f_p`: a whirl that stays in contact round the bore needs
//!   `c ω² ≥ g`, i.e. `|f| ≥ f_p`, while a pendulum swings at ≤ `f_p`; an octave above
//!   `f_p` separates them with margin;
//! * `shortfall_ratio = 0.01`: bouncing means out of contact ≥ 10 % of the time; flights
//!   averaging 0.1 c deep for 10 % of the time give a mean shortfall of 0.01 c;
//! * `amplitude_split = sin 60°`: full rub gives `A_h ≥ 1`, a pendulum swinging by ±φ₀
//!   `sqrt(1 − J₀(2φ₀))`, which reaches 0.866 at φ₀ ≈ 56° (0.78 at the 49° of the widest
//!   reference scenario);
//! * `centroid_split = J0(π/2)/2 ≈ 0.236`: the centre of a pendulum arc of amplitude
//!   φ₀ ≤ 90° lies `c·J0(φ₀) ≥ 0.47 c` below the bore centre, that of a whirl at 0;
//! * `peak_threshold = ln(N/10⁻³)`: white-noise periodogram bins are exponential, so all `N`
//!   bins stay below the threshold with probability 1 − 10⁻³;
//! * `min_line_amplitude = 10⁻³ c`; `hysteresis = 2` (false switch ∝ p²);
//! * `bore_estimation = true`, `bore_tolerance = 0.3`: clearance tolerance, wear and heat
//!   (±10–20 %) and sensor zero offsets (5–15 % of the clearance), with margin.
//!
//! # Known limits
//!
//! * See also [`bore`]: under heavy noise (10 dB) the estimator cannot tell shallow hops at the
//!   bottom from a pendulum on a slightly smaller bore.
//! * Chatter whose flights are under about 1 % of the clearance (high spin speed, where the
//!   forced motion is that small) moves the radius nearly sinusoidally: its impacts' harmonics
//!   stay below the fast-motion allowance and it is taken for a pendulum with a sensor line.
//! * Bouncing hidden by a soft support (mean radius ≥ `contact_ratio`) is caught only through
//!   the shortfall; its noise correction `σ̂/√(2π)` is 0.09 c at SNR 10 dB, so flights that
//!   average less than that (shallow, short hops) are then taken as permanent contact.
//! * A change the short analyses cannot see (bouncing settling into a swing, flights shallower
//!   than 22.5 % of the clearance) is reported about one window late (7/6 of a window with
//!   the debounce); short episodes (a few separations at the onset of a whip) are averaged
//!   away.
//!
//! # Samples that are not numbers
//!
//! [`Detector::push`] counts and ignores a sample whose `x` or `y` is NaN, infinite or larger
//! than [`MAX_ABS_RATIO`] clearances: it does not enter the window, the hop counter does not
//! advance, and [`Detector::rejected`] tells how many there were.
//!
//! # Real time
//!
//! [`Detector::new`] allocates everything (window, FFT plan, scratch, spectra, the short
//! analyses' ring); `push`,
//! `flush`, `decision` and `reset` never allocate. An ordinary push costs a few tens of
//! nanoseconds. To bound the worst case, an analysis is split over two pushes: the hop push
//! copies the window and runs the FFT; the next push evaluates the spectra, the cues and the
//! decision before taking its own sample, and returns true. The decision therefore appears one
//! sample after the hop; [`Detector::flush`] completes a pending analysis at the end of a
//! record. The window statistics are O(1) running sums, re-anchored every `window_len`
//! samples by sums accumulated afresh, so rounding never accumulates.
//!
//! `Clone` is a complete snapshot; serialisation (serde) carries the settings and the state and
//! rebuilds the FFT plan and work buffers when deserialised (a pending FFT is recomputed from
//! the unchanged window, and the bore geometry is refitted from the contact-point map it was
//! fitted to, so a restored detector continues bit-identically). A snapshot of another format
//! ([`SNAPSHOT_FORMAT`]) is refused by its number.
#![forbid(unsafe_code)]

pub mod bore;
mod detector;
pub mod paper;
mod settings;

pub use detector::{Decision, Detector, MAX_ABS_RATIO, SNAPSHOT_FORMAT, State};
pub use orbit_class::OrbitClass;
pub use paper::{paper_classify_window, paper_rule};
pub use settings::{
    LINE_FALSE_ALARM, MAX_WINDOW, MIN_WINDOW, SPLIT_OVER_PENDULUM, STANDARD_GRAVITY, Settings,
    SettingsError, Taper, WINDOW_PENDULUM_PERIODS, pendulum_frequency,
};
