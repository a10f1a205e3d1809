//! What one window says about the bore geometry: its own circle and its *texture* (how far
//! its path is from a smooth contact curve), and how its new samples may teach the bore
//! estimator. See `docs/model.md`, section "The identifier", subsection "Bore estimation", and
//! [`crate::bore`].

use super::spectra::SensorErrors;
use crate::bore::{BoreState, CONTACT_TEXTURE, CircleFit, ENVELOPE_MAX_NOISE, Moments, Update};
use crate::settings::Settings;

/// Allowance of the contact texture per unit of noise (the texture's noise correction is
/// uncertain by a fraction of the noise).
const CONTACT_TEXTURE_NOISE: f64 = 0.1;
/// Allowance of the contact texture per unit of runout.
const CONTACT_TEXTURE_RUNOUT: f64 = 0.4;
/// Noise per axis (clearances) above which the texture alone does not prove contact
/// (an SNR of about 23 dB, the definition of docs/validation.md).
const TEXTURE_RELIABLE_NOISE: f64 = 0.05;
/// Mean resultant length below which the window's points cover most of the circle.
const LONG_ARC_RESULTANT: f64 = 0.5;
/// Largest texture of a contact window that covers most of the circle (an ellipse of axes
/// within ±10 % of each other leaves about 0.07).
const LONG_ARC_TEXTURE: f64 = 0.1;
/// Largest texture of a window in contact on a curve a circle does not fit (the ellipse of
/// unequal gains, ±10 %, over a swing of up to ±60° leaves about 0.03), taken when the swing's
/// radius moves only slowly.
const SLOW_SWING_TEXTURE: f64 = 0.05;
/// Moves of the geometry (clearances) beyond which every block's geometry sums are recomputed.
pub(super) const RESCAN_MOVE: f64 = 0.002;

/// The window's own circle, from the moments `wm` of its samples (clearances) with the noise
/// (`noise` per axis) taken out. Two circles: the free fit (a long arc tells its radius) and
/// the fit with the bore's radius held (a short arc does not; a free fit would curl round a
/// cloud of points). The one with the smaller residual counts, a free circle only when it is
/// a plausible bore (within `tolerance`, plus the noise, of the prior).
pub(super) fn window_circle(
    wm: &Moments,
    noise: f64,
    tolerance: f64,
    bore: &BoreState,
) -> Option<CircleFit> {
    let s2 = noise * noise;
    let free = wm.circle_fit(s2).filter(|f| {
        (f.radius - 1.0).abs() <= tolerance + 2.0 * noise
            && f.cu.hypot(f.cv) <= tolerance + 2.0 * noise
    });
    let (cu, cv) = bore.centre();
    let held = wm.circle_fit_with_radius(s2, bore.radius(), cu, cv);
    match (free, held) {
        (Some(a), Some(b)) => Some(if residual(&a) <= residual(&b) { a } else { b }),
        (a, b) => a.or(b),
    }
}

/// RMS residual of the points of a fit from its circle, clearances.
fn residual(f: &CircleFit) -> f64 {
    f.texture * f.radius
}

/// The window's texture, clearances: the residual of its own circle `fit`, or, when smaller,
/// the spread of `r/R_local` of the window's older blocks against the current map (`older`:
/// their samples, Σ r/R_local and Σ (r/R_local)², see
/// [`ratio_sums`](super::blocks::Blocks::ratio_sums)), which follows a contact curve the
/// circle cannot (an ellipse from unequal gains). The noise and the runout's share of the
/// radial variance (`a²/2`) are taken out of both. `radius` is the bore's, clearances.
pub(super) fn texture(
    fit: Option<&CircleFit>,
    older: (f64, f64, f64),
    errors: SensorErrors,
    radius: f64,
) -> f64 {
    let runout = errors.runout;
    let own = fit.map_or(0.0, |f| {
        let t = residual(f);
        (t * t - 0.5 * runout * runout).max(0.0).sqrt()
    });
    let (n, t1, t2) = older;
    if n > 0.0 {
        let (sb, ab) = (errors.noise / radius, runout / radius);
        let var_t = t2 / n - (t1 / n) * (t1 / n) - sb * sb - 0.5 * ab * ab;
        own.min(var_t.max(0.0).sqrt() * radius)
    } else {
        own
    }
}

/// What the spectrum says about the motion, for the learning mode.
#[derive(Debug, Clone, Copy)]
pub(super) struct Motion {
    /// A coherent line stands out (the swing or a whirl).
    pub coherent: bool,
    /// The swing stands out and the radius moves only slowly (no fast radial motion).
    pub slow_swing: bool,
}

/// How the new samples of this analysis may teach the bore estimator. A window at a plausible
/// wall whose texture is smooth (at most [`CONTACT_TEXTURE`] clearances, or
/// [`LONG_ARC_TEXTURE`] when it covers most of the circle, plus allowances for the noise and
/// the runout) is in permanent contact — under heavy noise only if a `coherent` spectral line
/// confirms it; so is a window at low noise whose swing moves the radius only slowly, up to
/// [`SLOW_SWING_TEXTURE`]; else, at low noise, its envelope counts; else nothing.
pub(super) fn learning_mode(
    fit: Option<&CircleFit>,
    texture: f64,
    wm: &Moments,
    errors: SensorErrors,
    motion: Motion,
    bore: &BoreState,
    s: &Settings,
) -> Update {
    let (sn, runout) = (errors.noise, errors.runout);
    let tol = s.bore_tolerance;
    let Some(f) = fit else {
        return Update::None;
    };
    let (cu, cv) = bore.centre();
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
        CONTACT_TEXTURE
    };
    // The runout correction of the texture (a²/2) is not exact: what it leaves is allowed for.
    let smooth = texture <= limit + CONTACT_TEXTURE_NOISE * sn + CONTACT_TEXTURE_RUNOUT * runout;
    let slow = motion.slow_swing && sn <= TEXTURE_RELIABLE_NOISE && texture <= SLOW_SWING_TEXTURE;
    if (smooth && (sn <= TEXTURE_RELIABLE_NOISE || motion.coherent)) || slow {
        Update::Contact
    } else if smooth {
        Update::None
    } else if sn <= ENVELOPE_MAX_NOISE {
        Update::Envelope
    } else {
        Update::None
    }
}
