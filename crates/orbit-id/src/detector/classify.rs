//! The decision of one analysis from its cues and the settings alone: no signal, no state.
//! The rule is described in `docs/model.md`, section "The identifier", subsection
//! "Classification and debounce", and in the crate documentation ("Decision rule").

use orbit_class::OrbitClass;

use super::cues::Cues;
use super::spectra::ZLine;
use crate::paper::paper_rule;
use crate::settings::Settings;

/// Width of the soft transition of the mean-radius test used for the confidence, 1.
const RADIUS_MARGIN_WIDTH: f64 = 0.02;
/// Width of the soft transitions of the amplitude and centre votes, 1.
const SHAPE_VOTE_WIDTH: f64 = 0.1;
/// Gain of the frequency votes per octave away from `split_frequency`.
const FREQ_VOTE_GAIN: f64 = 1.5;
/// Vote of a significant but planar (non-directional) line: no whirl, so not a full rub.
const PLANAR_VOTE: f64 = -0.9;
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

/// Fast radial motion, in smallest line amplitudes (`min_line_amplitude`, 10⁻³ of the
/// clearance by default), that a journal on the wall may have: its Hertz deflection under the
/// weight is about 1 % of the clearance on the reference machine, and the unbalance and the
/// support's own vibration change it by a fraction of that, of which up to about 0.1 % of the
/// clearance lies above a few swing frequencies (the plant's pendulums stay below 0.0015).
const FAST_OVER_LINE_AMPLITUDE: f64 = 2.0;

/// The decision of one analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Verdict {
    pub class: OrbitClass,
    /// Confidence in `class`, [0, 1].
    pub confidence: f64,
    /// The full-rub score ([`full_rub_score`]) when the rotor is in permanent contact by its
    /// mean radius, else 0.
    pub full_rub_score: f64,
}

/// The full identifier's class of one window. Step 1 on the mean radius `ρ`: below
/// `no_touchdown_ratio` no touchdown, below `contact_ratio` combined rub and bouncing. In
/// contact, a positive [`full_rub_score`] is a full rub (unless the path is far rougher than
/// any contact and falls short of the wall: a rotor thrown round the bore from impact to
/// impact); otherwise a shortfall or a texture above its threshold is bouncing, and the rest
/// is pendulum vibration. The confidence is the margin `0.5 + 0.5·tanh(d/0.02)` of the distance
/// `d` to the nearest threshold of the decision, for a full rub times `(1 + S)/2` and for a
/// pendulum times `(1 − S)/2` (`S` the score).
pub(super) fn classify(c: &Cues, s: &Settings) -> Verdict {
    let rho = c.mean_radius;
    // The contact cues vote first (they are needed for the whirl exception of the shortfall
    // test).
    let score = full_rub_score(c, s);
    let short_d = shortfall_distance(c.shortfall, s);
    let tex_d = texture_distance(c, s).max(fast_distance(c, s));
    let verdict = |class, confidence, full_rub_score| Verdict {
        class,
        confidence,
        full_rub_score,
    };
    if rho < s.no_touchdown_ratio {
        verdict(
            OrbitClass::NoTouchdown,
            margin(s.no_touchdown_ratio - rho),
            0.0,
        )
    } else if rho < s.contact_ratio {
        let d = (rho - s.no_touchdown_ratio).min(s.contact_ratio - rho);
        verdict(OrbitClass::RubBouncing, margin(d), 0.0)
    } else if score > 0.0
        && !(c.texture > WHIRL_TEXTURE + TEXTURE_BOUNCE_NOISE * c.noise
            && short_d > 0.0
            && rho < WHIRL_TEXTURE_MAX_RATIO)
    {
        // A whirl round the bore: the shortfall is not a flight here, the race and its
        // support orbit with the rotor, and the housing-fixed sensor sees r < c.
        let conf = margin(rho - s.contact_ratio) * (0.5 + 0.5 * score);
        verdict(OrbitClass::FullRub, conf, score)
    } else if short_d > 0.0 || tex_d > 0.0 {
        let conf = margin(short_d.max(tex_d).min(rho - s.no_touchdown_ratio));
        verdict(OrbitClass::RubBouncing, conf, score)
    } else {
        let d = (rho - s.contact_ratio).min(-short_d).min(-tex_d);
        let conf = margin(d) * (0.5 - 0.5 * score);
        verdict(OrbitClass::Pendulum, conf, score)
    }
}

/// The paper's rule on the same window: its uncorrected mean radius about the sensor zero,
/// then the arg-max frequency of the spectrum of `x` (no noise tests, no other cue).
pub(super) fn paper_class(c: &Cues, s: &Settings) -> OrbitClass {
    paper_rule(c.paper_mean_radius, c.x_line.frequency, s)
}

/// The vote of the contact cues for full rub, in [−1, 1] (positive: full rub): the mean of
/// the votes of the line of `x` (if significant), the line of `z` (if significant: its
/// frequency vote when it is a whirl, [`PLANAR_VOTE`] when planar), the horizontal amplitude
/// against `amplitude_split` and the orbit centre against `centroid_split`.
pub(super) fn full_rub_score(c: &Cues, s: &Settings) -> f64 {
    let mut votes = 0.0;
    let mut count = 0.0;
    if c.x_line.significant {
        votes += freq_vote(c.x_line.frequency, s.split_frequency);
        count += 1.0;
    }
    match c.z_line {
        ZLine::Whirl { frequency } => {
            votes += freq_vote(frequency, s.split_frequency);
            count += 1.0;
        }
        ZLine::Planar => {
            votes += PLANAR_VOTE;
            count += 1.0;
        }
        ZLine::Absent => {}
    }
    votes += ((c.amplitude - s.amplitude_split) / SHAPE_VOTE_WIDTH).tanh();
    votes += ((s.centroid_split - c.centroid) / SHAPE_VOTE_WIDTH).tanh();
    count += 2.0;
    votes / count
}

/// Signed distance of the shortfall above its threshold, scaled to the width of the radius
/// margin (the shortfall threshold is half as wide): > 0 bouncing.
fn shortfall_distance(shortfall: f64, s: &Settings) -> f64 {
    (shortfall - s.shortfall_ratio) * (RADIUS_MARGIN_WIDTH / (0.5 * s.shortfall_ratio))
}

/// Signed distance of the texture above its bouncing threshold `0.04 + 0.15·σ/R`, scaled to
/// the width of the radius margin: > 0 bouncing. −∞ with the bore estimator off, where the
/// mean radius and the shortfall alone decide bouncing.
fn texture_distance(c: &Cues, s: &Settings) -> f64 {
    if s.bore_estimation {
        (c.texture - (TEXTURE_BOUNCE + TEXTURE_BOUNCE_NOISE * c.noise))
            * (RADIUS_MARGIN_WIDTH / TEXTURE_BOUNCE)
    } else {
        f64::NEG_INFINITY
    }
}

/// Signed distance of the fast radial motion beyond [`FAST_OVER_LINE_AMPLITUDE`] times the
/// smallest line amplitude that counts (`min_line_amplitude`, over the clearance), scaled to
/// the width of the radius margin: > 0 bouncing. A journal on the wall moves radially only by
/// the change of its contact deflection with the load; what moves faster, a whirl ruled out,
/// is the impacts' harmonics. −∞ with the bore estimator off.
fn fast_distance(c: &Cues, s: &Settings) -> f64 {
    if s.bore_estimation {
        let floor = fast_floor(s);
        (c.fast_motion - floor) * (RADIUS_MARGIN_WIDTH / floor)
    } else {
        f64::NEG_INFINITY
    }
}

/// The fast radial motion a journal on the wall may have, clearances (see
/// [`FAST_OVER_LINE_AMPLITUDE`]).
pub(super) fn fast_floor(s: &Settings) -> f64 {
    FAST_OVER_LINE_AMPLITUDE * s.min_line_amplitude / s.clearance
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

#[cfg(test)]
mod tests;
