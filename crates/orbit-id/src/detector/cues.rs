//! The cues of one analysis window: every quantity the classification reads, measured
//! against the bore geometry and corrected for the sensor noise and runout. See
//! `docs/model.md`, section "The identifier", subsections "Noise correction" and "Cues".

use core::f64::consts::{PI, TAU};

use super::State;
use super::spectra::{SensorErrors, SpectralCues, XLine, ZLine};
use crate::settings::Settings;

/// Every cue of one analysis. Lengths are over the bore radius `R` (the estimated one, or the
/// clearance with the estimator off) unless said otherwise; all are dimensionless (1) except
/// the frequencies of the lines.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cues {
    /// ρ: mean radius about the bore centre over the local bore radius, corrected for the
    /// upward (Rice) bias of the noise. 1 in permanent contact, below 1 when the rotor flies.
    pub mean_radius: f64,
    /// The paper's mean radius: about the sensor zero, over the clearance, uncorrected.
    pub paper_mean_radius: f64,
    /// The dominant line of `x`.
    pub x_line: XLine,
    /// The dominant line of `z = x + i·y`.
    pub z_line: ZLine,
    /// Horizontal amplitude `sqrt(2(var x − σ²))/R`: 1 for a whirl round the bore,
    /// `sqrt(1 − J₀(2φ₀))`, a little more than `sin φ₀`, for a pendulum swinging by ±φ₀.
    pub amplitude: f64,
    /// Distance of the orbit centre (the window mean of `z`) from the bore centre over `R`:
    /// `J₀(φ₀) ≥ 0.47` for a pendulum swinging by ±φ₀ (1 at rest), ≈ 0 for a whirl.
    pub centroid: f64,
    /// Mean shortfall of the radius below the bore, `mean(max(0, 1 − r/R_local))`, less what
    /// noise and runout add at the wall: 0 in permanent contact, the depth × duration of the
    /// flights when bouncing.
    pub shortfall: f64,
    /// RMS residual of the window's path from a smooth contact curve over `R`, noise and
    /// runout corrected: a few per cent in contact, more when the rotor flies between impacts.
    pub texture: f64,
    /// Share of the samples at the contact circle (within the noise band of `R_local`),
    /// [0, 1]. Reported; the rule does not read it.
    pub envelope_share: f64,
    /// Standard deviation of the noise per axis over `R`.
    pub noise: f64,
    /// RMS amplitude of the fast motion (above the split frequency, besides the sensor line
    /// and the swing's harmonics) over `R`: 0 for a journal on the wall, the impacts' harmonics
    /// when it bounces, the whirl in a full rub.
    pub fast_motion: f64,
}

impl Cues {
    /// The cues of the window in `st` (its blocks measured against the current bore
    /// geometry), with the spectral cues `spec`, the sensor errors and the window's texture
    /// (clearances) from the geometry stage.
    pub fn measure(
        st: &State,
        s: &Settings,
        spec: &SpectralCues,
        errors: SensorErrors,
        texture: f64,
    ) -> Cues {
        let c = s.clearance;
        let lf = s.window_len as f64;
        let w = st.blocks.sums();
        let n = w.n.max(1.0);
        let (cu, cv) = st.bore.centre();
        let radius = st.bore.radius();
        // Noise per axis relative to the bore.
        let sb = errors.noise / radius;
        let mean_t = w.ratio / n;
        // Rice: E[r] ≈ s + σ²/(2s) for a point at radius s under 2-D noise σ per axis;
        // inverted, s = (E + sqrt(E² − 2σ²))/2.
        let rho = 0.5 * (mean_t + (mean_t * mean_t - 2.0 * sb * sb).max(0.0).sqrt());
        let mx = st.sums.x / lf;
        let my = st.sums.y / lf;
        let var_x = (st.sums.xx / lf - mx * mx).max(0.0);
        let amplitude = (2.0 * (var_x - spec.noise_variance).max(0.0)).sqrt() / (c * radius);
        let centroid = (mx / c - cu).hypot(my / c - cv) / radius;
        // Radial noise σ on a point at the wall adds E[(−n)⁺] = σ/√(2π) to the shortfall, a
        // runout of amplitude a adds a/π (the mean of the negative half of a cosine); the two
        // together are taken as the root sum of squares, exact at either limit.
        let ab = errors.runout / radius;
        let bias = (sb * sb / TAU + ab * ab / (PI * PI)).sqrt();
        Cues {
            mean_radius: rho,
            paper_mean_radius: w.r0 / n,
            x_line: spec.x_line,
            z_line: spec.z_line,
            amplitude,
            centroid,
            shortfall: (w.short / n - bias).max(0.0),
            texture: texture / radius,
            envelope_share: w.at_envelope / n,
            noise: sb,
            fast_motion: spec.fast_motion / (c * radius),
        }
    }
}
