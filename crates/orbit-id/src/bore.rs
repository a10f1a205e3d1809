//! The bore-geometry estimator: where the contact circle is in the sensors' frame, and how
//! large it is, measured from the orbit itself. The method with its equations:
//! `docs/model.md`, section "The identifier", subsection "Bore estimation".
//!
//! On a real machine the displacement sensors are zeroed on the magnetic centre the AMB holds,
//! not on the centre of the touchdown bearing; the clearance is known to a tolerance and
//! changes with wear and heat; each axis has its own gain. Every cue of the identifier is a
//! length compared with the bore, so the detector measures the bore instead of trusting the
//! numbers it was given. The clearance parameter `c₀` is the *prior*: the starting value and
//! the plausibility bound (`bore_tolerance`, ±30 % by default) of the estimate.
//!
//! # Why the orbit tells the bore
//!
//! A journal in permanent contact (pendulum vibration, full rub) moves on the contact circle:
//! every sample is a point of it. A full rub traces the whole circle; a pendulum traces an arc
//! at the bottom, which gives the lowest point and, through its curvature, the radius. A
//! bouncing rotor is inside the circle except at its impacts, so only the outer envelope of
//! its orbit is on the circle. A levitated rotor sits near the magnetic centre and says nothing
//! about the bore.
//!
//! # How
//!
//! All lengths are in units of `c₀`, relative to the sensor zero. Per analysis (every hop),
//! the detector feeds the hop's new samples in; the work is bounded by the hop and by the
//! [`SECTORS`] sectors, nothing is done per sample beyond the window's running sums.
//!
//! 1. **Which samples lie on the circle.** The window's moments ([`Moments`]) give two
//!    algebraic circle fits, with the sensor noise (estimated from the spectrum) taken out of
//!    the moments: a free (Kåsa) fit, which tells the radius of a long arc, and a fit with the
//!    current bore radius held, which a cloud of points off a short arc cannot turn into a
//!    small circle. The smaller RMS residual of the two (a free circle counting only when it is
//!    a plausible bore), and the spread of `r/R_local` against the current map, less the share
//!    of a runout line (`a²/2`), is the window's *texture*: zero for a journal on a smooth
//!    contact curve, the RMS depth of the flights for a rotor that hops. A window whose
//!    texture is at most [`CONTACT_TEXTURE`] (0.1 for a window that covers most of the
//!    circle, where unequal gains leave an ellipse), plus an allowance for the uncertainty of
//!    the noise correction, is a *contact window*: all its new samples at a plausible wall are
//!    contact points. Under heavy noise (an SNR below about 23 dB) a coherent spectral line (the
//!    swing or the whirl) must also be present. A window that is not in contact, at low noise
//!    ([`ENVELOPE_MAX_NOISE`]), gives its *envelope*: per sector, the samples within a band of
//!    the outermost sample the sector has seen (kept across analyses and shrunk by
//!    [`ENVELOPE_DECAY`] per visit), and not more than [`ENVELOPE_REACH`] inside the current
//!    local radius — a sector visited only by flights does not take them for the wall. Samples
//!    nearer the centre than half the smallest plausible radius (levitated, centred) or beyond
//!    the largest never count.
//! 2. **Memory by direction.** The points are accumulated in [`SECTORS`] sectors of direction
//!    about the current centre estimate, as noise-free moments (weights `1/(σ² + σ_floor²)`).
//!    A sector forgets only when new points arrive in it: its old sums are multiplied by
//!    [`SECTOR_DECAY`] (0.7, a memory of about three visits) or, for contact points, by
//!    [`CONTACT_DECAY`]. A long pendulum phase therefore refreshes the bottom sectors and
//!    leaves what a full rub measured at the top untouched, and a bouncing rotor under noise,
//!    whose flights never enter the map, does not make it drift.
//! 3. **The circle.** A weighted Kåsa fit through the moments of all observed sectors (each
//!    capped at the weight of a point known to [`SECTOR_FLOOR`]) and of [`PRIOR_POINTS`] pseudo
//!    points on the prior circle (each known to ±[`PRIOR_STD`]). With no data the prior is the
//!    answer; a short arc fixes the circle where the arc is and leaves the poorly observed
//!    direction (the radius, for an arc) partly to the prior; a full circle overrides the
//!    prior. The tolerance is a constraint: a radius beyond it is held at the bound and the
//!    centre refitted, a centre beyond it pulled back onto the bound.
//! 4. **The local radius.** The ruler of a sample is the local radius of its direction,
//!    interpolated between the two nearest sectors: the noise-free RMS distance of the
//!    sector's points from the centre, blended into the fitted radius as the noise grows
//!    ([`LOCAL_NOISE`]) — binning noisy points by their own direction biases it. Unequal sensor
//!    gains turn the circle into an ellipse in the sensors' frame; the local radius follows it.
//!
//! The estimate is *valid* when observed sectors cover at least [`VALID_ARC`] of the circle;
//! `quality` is the covered fraction of the circle.
//!
//! # Limits
//!
//! * Under heavy noise (10 dB and below) the texture cannot tell a rotor hopping a few per
//!   cent of the clearance deep at the bottom, and swinging as it hops, from a pendulum on a
//!   bore that much smaller: the estimator then follows the hops, where the identifier
//!   without it, trusting the clearance exactly, would not.
//! * Runout as large as the flights of a chattering rotor (a few per cent of the clearance)
//!   hides them: both are a line at the spin frequency.

use serde::{Deserialize, Serialize};

/// Sectors of direction in the contact-point map.
pub const SECTORS: usize = 32;
/// Factor on the old contact points of a sector when an analysis brings it new ones: its
/// memory is about `1/(1 − SECTOR_DECAY)` ≈ 3 analyses in which it was visited, half a window
/// at the default hop. Sectors not visited keep what they hold.
pub const SECTOR_DECAY: f64 = 0.7;
/// The same factor when the new points are contact points (a window in permanent contact):
/// they are the best evidence there is, and replace what envelopes of impacts (pressed deeper
/// by the impact forces) left in the sector within two analyses.
pub const CONTACT_DECAY: f64 = 0.4;
/// Pseudo points on the prior circle.
pub const PRIOR_POINTS: usize = 8;
/// Standard deviation of a prior pseudo point, in clearances.
pub const PRIOR_STD: f64 = 0.1;
/// Floor of the per-axis noise in the weights, in clearances (keeps noise-free weights finite
/// and models the contact's own wobble: penetration, support motion).
pub const NOISE_FLOOR: f64 = 0.005;
/// Largest texture (RMS residual of the window's circle fit over its radius, noise corrected)
/// of a contact window.
pub const CONTACT_TEXTURE: f64 = 0.006;
/// Largest noise standard deviation per axis, in clearances, at which the envelope of a
/// bouncing orbit is taken as contact points.
pub const ENVELOPE_MAX_NOISE: f64 = 0.01;
/// Width of the envelope band below the outermost radius of a sector, in clearances, plus
/// three noise standard deviations and twice the runout.
pub const ENVELOPE_BAND: f64 = 0.01;
/// How far inside the current local radius (clearances, plus three noise standard
/// deviations) an envelope point may lie: the envelope may push the bore outwards freely, but
/// the flights of a rotor that has not yet reached every sector must not pull it in.
pub const ENVELOPE_REACH: f64 = 0.1;
/// Relative shrink of a sector's outermost radius per analysis that visits it: an outlier
/// (a deep impact) stops counting after some hundred visits.
pub const ENVELOPE_DECAY: f64 = 0.01;
/// Smallest standard error of a sector's mean contact point in the fit, clearances: the
/// contact's own wobble (penetration and support deflection changing with the load, runout
/// left over, the selection of envelope points) does not average away with more samples.
pub const SECTOR_FLOOR: f64 = 0.01;
/// Noise (per axis, clearances) at which a sector's own radius counts half against the fitted
/// circle's: noisy points binned by their own direction are selected by their noise (a noisy
/// spot spreads into its neighbours' sectors with radii too large by about the square of the
/// tangential spread), so under noise the circle is the better ruler.
pub const LOCAL_NOISE: f64 = 0.05;
/// Arc (degrees of the circle covered by contact points) up to which the radius of the
/// estimate is the prior's; from there to half the circle it blends into the fitted one.
pub const RADIUS_ARC_DEG: f64 = 60.0;
/// Smallest weight (samples) of a sector that counts as observed.
pub const MIN_SECTOR_SAMPLES: f64 = 4.0;
/// Smallest arc covered by observed sectors for a valid estimate, rad (30°).
pub const VALID_ARC: f64 = core::f64::consts::PI / 6.0;

/// Sums of the moments of points `(u, v)` (in clearances), `q = u² + v²`: everything the
/// algebraic circle fit and its residual need.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    pub n: f64,
    pub u: f64,
    pub v: f64,
    pub uu: f64,
    pub vv: f64,
    pub uv: f64,
    pub uq: f64,
    pub vq: f64,
    pub q: f64,
    pub qq: f64,
}

/// An algebraic circle fit and what it says about its points.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleFit {
    /// Centre, clearances.
    pub cu: f64,
    pub cv: f64,
    /// Radius, clearances.
    pub radius: f64,
    /// RMS geometric residual of the points over the radius, noise corrected.
    pub texture: f64,
    /// Length of the mean unit vector from the centre to the points: 0 for a full circle,
    /// `sin φ/φ` for an arc of ±φ, 1 for a point.
    pub resultant: f64,
}

impl Moments {
    /// Adds the point `(u, v)` with weight `w`.
    #[inline]
    pub fn add(&mut self, u: f64, v: f64, w: f64) {
        let q = u * u + v * v;
        self.n += w;
        self.u += w * u;
        self.v += w * v;
        self.uu += w * u * u;
        self.vv += w * v * v;
        self.uv += w * u * v;
        self.uq += w * u * q;
        self.vq += w * v * q;
        self.q += w * q;
        self.qq += w * q * q;
    }

    /// Multiplies every sum by `f`.
    pub fn scale(&mut self, f: f64) {
        self.n *= f;
        self.u *= f;
        self.v *= f;
        self.uu *= f;
        self.vv *= f;
        self.uv *= f;
        self.uq *= f;
        self.vq *= f;
        self.q *= f;
        self.qq *= f;
    }

    /// Adds the sums of `other`.
    pub fn merge(&mut self, o: &Moments) {
        self.n += o.n;
        self.u += o.u;
        self.v += o.v;
        self.uu += o.uu;
        self.vv += o.vv;
        self.uv += o.uv;
        self.uq += o.uq;
        self.vq += o.vq;
        self.q += o.q;
        self.qq += o.qq;
    }

    /// Whether every sum is finite.
    pub fn is_finite(&self) -> bool {
        [
            self.n, self.u, self.v, self.uu, self.vv, self.uv, self.uq, self.vq, self.q, self.qq,
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    /// Mean squared distance of the points from `(cu, cv)`.
    pub fn mean_square_distance(&self, cu: f64, cv: f64) -> f64 {
        (self.q - 2.0 * cu * self.u - 2.0 * cv * self.v) / self.n + cu * cu + cv * cv
    }

    /// The moments of the noise-free points, for white noise of variance `s2` per axis
    /// (clearances²): with `p = p₀ + (e, f)`, `E[u²] = u₀² + s²`, `E[u q] = u₀ q₀ + 4 s² u₀`,
    /// `E[q] = q₀ + 2 s²`, `E[q²] = q₀² + 8 s² q₀ + 8 s⁴`.
    pub fn without_noise(&self, s2: f64) -> Moments {
        let n = self.n;
        let q = self.q - 2.0 * n * s2;
        Moments {
            n,
            u: self.u,
            v: self.v,
            uu: self.uu - n * s2,
            vv: self.vv - n * s2,
            uv: self.uv,
            uq: self.uq - 4.0 * s2 * self.u,
            vq: self.vq - 4.0 * s2 * self.v,
            q,
            qq: self.qq - 8.0 * s2 * q - 8.0 * n * s2 * s2,
        }
    }

    /// `Σ (q − 2 c·p + |c|² − r²)²` for the circle of centre `c` and radius `r`: the sum of
    /// squared algebraic residuals, `≈ 4r² Σ ε²` for points at geometric distances `ε`.
    fn algebraic_residual(&self, cu: f64, cv: f64, r: f64) -> f64 {
        let k = cu * cu + cv * cv - r * r;
        self.qq - 4.0 * cu * self.uq - 4.0 * cv * self.vq
            + 2.0 * k * self.q
            + 4.0 * cu * cu * self.uu
            + 4.0 * cv * cv * self.vv
            + 8.0 * cu * cv * self.uv
            - 4.0 * k * (cu * self.u + cv * self.v)
            + k * k * self.n
    }

    fn describe(&self, cu: f64, cv: f64, radius: f64) -> CircleFit {
        let n = self.n;
        let e2 = (self.algebraic_residual(cu, cv, radius) / n / (4.0 * radius * radius)).max(0.0);
        let resultant = ((self.u / n - cu).hypot(self.v / n - cv) / radius).min(1.0);
        CircleFit {
            cu,
            cv,
            radius,
            texture: e2.sqrt() / radius,
            resultant,
        }
    }

    /// Kåsa fit: minimises `Σ (q + D u + E v + F)²` over the noise-free moments (see
    /// [`without_noise`](Self::without_noise)), so the radius is not inflated by noise of
    /// variance `s2` per axis, and the texture is that of the noise-free points. None when the
    /// points do not determine a circle (fewer than three, or collinear).
    pub fn circle_fit(&self, s2: f64) -> Option<CircleFit> {
        let m = self.without_noise(s2);
        let n = m.n;
        if n < 3.0 {
            return None;
        }
        // Solve [uu uv u; uv vv v; u v n] (D, E, F) = −(uq, vq, q) by centring: with means
        // removed the first two rows decouple from F.
        let (mu, mv) = (m.u / n, m.v / n);
        let a11 = m.uu - m.u * mu;
        let a22 = m.vv - m.v * mv;
        let a12 = m.uv - m.u * mv;
        let b1 = -(m.uq - m.u * m.q / n);
        let b2 = -(m.vq - m.v * m.q / n);
        let det = a11 * a22 - a12 * a12;
        let scale = (a11 * a22).abs().max(a12 * a12);
        if !(det.is_finite() && det > 1e-12 * scale && scale > 0.0) {
            return None;
        }
        let d = (b1 * a22 - b2 * a12) / det;
        let e = (a11 * b2 - a12 * b1) / det;
        let f = -(m.q + d * m.u + e * m.v) / n;
        let (cu, cv) = (-0.5 * d, -0.5 * e);
        let r2 = cu * cu + cv * cv - f;
        if !(r2.is_finite() && r2 > 0.0) {
            return None;
        }
        Some(m.describe(cu, cv, r2.sqrt()))
    }

    /// The circle of the given `radius` that fits the points best (algebraically), by
    /// Gauss–Newton from the centre `(cu, cv)`; noise of variance `s2` per axis is taken out
    /// as in [`circle_fit`](Self::circle_fit). A short arc tells its position far better than
    /// its radius: with the radius held, a cloud of points off an arc cannot pass for a small
    /// circle.
    pub fn circle_fit_with_radius(
        &self,
        s2: f64,
        radius: f64,
        cu: f64,
        cv: f64,
    ) -> Option<CircleFit> {
        let m = self.without_noise(s2);
        let n = m.n;
        if n < 3.0 {
            return None;
        }
        let (mut cu, mut cv) = (cu, cv);
        for _ in 0..FIXED_RADIUS_ITERATIONS {
            let k = cu * cu + cv * cv - radius * radius;
            let sf = m.q - 2.0 * cu * m.u - 2.0 * cv * m.v + k * n;
            let sfu = m.uq - 2.0 * cu * m.uu - 2.0 * cv * m.uv + k * m.u;
            let sfv = m.vq - 2.0 * cu * m.uv - 2.0 * cv * m.vv + k * m.v;
            let (gu, gv) = (sfu - cu * sf, sfv - cv * sf);
            let huu = m.uu - 2.0 * cu * m.u + n * cu * cu;
            let hvv = m.vv - 2.0 * cv * m.v + n * cv * cv;
            let huv = m.uv - cu * m.v - cv * m.u + n * cu * cv;
            let det = huu * hvv - huv * huv;
            if !(det.is_finite() && det > 0.0) {
                return None;
            }
            let du = 0.5 * (hvv * gu - huv * gv) / det;
            let dv = 0.5 * (huu * gv - huv * gu) / det;
            cu += du;
            cv += dv;
            if du.abs().max(dv.abs()) < 1e-9 {
                break;
            }
        }
        (cu.is_finite() && cv.is_finite()).then(|| m.describe(cu, cv, radius))
    }
}

/// Gauss–Newton iterations of the fixed-radius circle fit.
const FIXED_RADIUS_ITERATIONS: usize = 8;

/// The position of the direction `(du, dv)` (not both zero) in sector units, `[0, SECTORS)`:
/// sectors of equal "diamond angle" `d ∈ [0, 4)` (0 at +u, 1 at +v, 2 at −u, 3 at −v), a
/// monotonic function of the angle that needs one division instead of an `atan2`.
#[inline]
pub fn sector_position(du: f64, dv: f64) -> f64 {
    let p = dv / (du.abs() + dv.abs());
    let d = if du >= 0.0 {
        if dv >= 0.0 { p } else { 4.0 + p }
    } else {
        2.0 - p
    };
    d * (SECTORS as f64 / 4.0)
}

/// The index of the sector of the direction `(du, dv)` (not both zero): the integer part of
/// [`sector_position`].
#[inline]
pub fn sector_of(du: f64, dv: f64) -> usize {
    (sector_position(du, dv) as usize).min(SECTORS - 1)
}

/// The accumulated contact points of one sector.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Sector {
    /// Weight in samples (decayed like the rest).
    pub n: f64,
    /// Σ w·s²: the weighted noise variance of the points.
    pub ss: f64,
    /// Moments of the points with their inverse-variance weights `w` (`m.n` is Σw), the noise
    /// taken out: what the circle fit uses, so that noisy points binned by their own
    /// direction do not bias it.
    pub m: Moments,
    /// The outermost sample seen in the sector (clearances), the reference of the envelope;
    /// (0, 0) before any.
    pub eu: f64,
    pub ev: f64,
}

impl Sector {
    /// Multiplies every sum (not the envelope point) by `f`.
    pub fn scale(&mut self, f: f64) {
        self.n *= f;
        self.ss *= f;
        self.m.scale(f);
    }

    /// Whether the sector holds enough points to count in the fit.
    fn observed(&self) -> bool {
        self.n >= MIN_SECTOR_SAMPLES
    }

    /// Adds a point of unit weight (the weight is applied when the sector is merged).
    #[inline]
    fn add(&mut self, u: f64, v: f64) {
        self.n += 1.0;
        self.m.add(u, v, 1.0);
    }
}

/// How the new samples of an analysis enter the map.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Update {
    /// Permanent contact: every sample at the wall is a contact point.
    Contact,
    /// Not in permanent contact, low noise: the envelope of each sector.
    Envelope,
    /// Nothing to learn (levitated, centred, or bouncing under noise).
    None,
}

/// The persistent estimate: the sector map and the geometry fitted through it. All lengths in
/// clearances of the prior, relative to the sensor zero.
///
/// The map is the estimator's memory; the geometry is what [`fit`](Self::fit) makes of it and
/// the tolerance. A snapshot (serde) therefore carries the map alone and
/// [`restore`](Self::restore) refits the geometry, with one exception: when the latest refit
/// found no circle in the map, the geometry of the map before is kept and travels with it.
#[derive(Debug, Clone, PartialEq)]
pub struct BoreState {
    sectors: Vec<Sector>,
    geometry: Geometry,
    /// The latest refit found no circle in the map and kept the geometry it had: the geometry
    /// is then not the fit of the map and cannot be rebuilt from it.
    kept: bool,
}

/// The geometry fitted through the map (see [`BoreState::fit`]), clearances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Geometry {
    /// The local radius of each sector, or the radius where the sector is not observed.
    local: Vec<f64>,
    /// Centre of the circle.
    cu: f64,
    cv: f64,
    radius: f64,
    /// Fraction of the sectors observed.
    quality: f64,
    /// The observed sectors cover at least [`VALID_ARC`].
    valid: bool,
}

/// The prior: the clearance circle about the sensor zero, nothing observed.
impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            local: vec![1.0; SECTORS],
            cu: 0.0,
            cv: 0.0,
            radius: 1.0,
            quality: 0.0,
            valid: false,
        }
    }
}

/// What a snapshot of a [`BoreState`] holds: the map, and the geometry only when it is kept.
#[derive(Serialize)]
struct SnapshotRef<'a> {
    sectors: &'a [Sector],
    kept: Option<&'a Geometry>,
}

#[derive(Deserialize)]
struct Snapshot {
    sectors: Vec<Sector>,
    kept: Option<Geometry>,
}

impl Serialize for BoreState {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        SnapshotRef {
            sectors: &self.sectors,
            kept: self.kept.then_some(&self.geometry),
        }
        .serialize(serializer)
    }
}

/// The geometry of a deserialised state is the kept one or the prior until
/// [`restore`](BoreState::restore) refits it.
impl<'de> Deserialize<'de> for BoreState {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let snap = Snapshot::deserialize(deserializer)?;
        Ok(BoreState {
            sectors: snap.sectors,
            kept: snap.kept.is_some(),
            geometry: snap.kept.unwrap_or_default(),
        })
    }
}

/// The public view of the estimate, in metres.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct BoreEstimate {
    /// Centre of the contact circle in the sensors' frame, m.
    pub centre_x: f64,
    pub centre_y: f64,
    /// Radius of the contact circle, m.
    pub radius: f64,
    /// Fraction of the circle covered by contact points, [0, 1].
    pub quality: f64,
    /// The estimate rests on contact points covering at least [`VALID_ARC`]; until then it is
    /// (mostly) the prior.
    pub valid: bool,
}

impl Default for BoreState {
    fn default() -> Self {
        BoreState {
            sectors: vec![Sector::default(); SECTORS],
            geometry: Geometry::default(),
            kept: false,
        }
    }
}

/// Work buffers of the estimator (not part of the state).
#[derive(Debug, Clone)]
pub struct BoreScratch {
    new: Vec<Sector>,
    rmax: Vec<f64>,
    /// The moments of the prior's pseudo points (constant).
    prior: Moments,
}

impl Default for BoreScratch {
    fn default() -> Self {
        let mut prior = Moments::default();
        let wp = 1.0 / (PRIOR_STD * PRIOR_STD);
        for i in 0..PRIOR_POINTS {
            let a = core::f64::consts::TAU * i as f64 / PRIOR_POINTS as f64;
            prior.add(a.cos(), a.sin(), wp);
        }
        BoreScratch {
            new: vec![Sector::default(); SECTORS],
            rmax: vec![0.0; SECTORS],
            prior,
        }
    }
}

impl BoreState {
    /// Back to the prior, without allocating.
    pub fn reset(&mut self) {
        self.sectors.fill(Sector::default());
        let g = &mut self.geometry;
        g.local.fill(1.0);
        g.cu = 0.0;
        g.cv = 0.0;
        g.radius = 1.0;
        g.quality = 0.0;
        g.valid = false;
        self.kept = false;
    }

    /// Checks a state restored from bytes: the map, and the geometry against the tolerance.
    pub fn check(&self, tolerance: f64) -> Result<(), String> {
        self.check_map()?;
        self.check_geometry(tolerance)
    }

    /// Completes a state restored from bytes. Checks the map; unless the snapshot kept the
    /// geometry, refits it from the map, which repeats the last fit on the same map bit for
    /// bit (the prior while no sector has taken points: a sector that has keeps a weight of at
    /// least one sample, and every map that took points was fitted); checks the geometry.
    pub fn restore(&mut self, tolerance: f64, scratch: &BoreScratch) -> Result<(), String> {
        self.check_map()?;
        if !self.kept {
            self.geometry = Geometry::default();
            if self.sectors.iter().any(|s| s.n > 0.0) {
                self.fit(tolerance, scratch);
                if self.kept {
                    return Err(
                        "the bore map determines no circle, and no geometry was kept with it"
                            .into(),
                    );
                }
            }
        }
        self.check_geometry(tolerance)
    }

    fn check_map(&self) -> Result<(), String> {
        if self.sectors.len() != SECTORS {
            return Err(format!(
                "bore map of {} sectors, expected {SECTORS}",
                self.sectors.len()
            ));
        }
        let finite = self.sectors.iter().all(|s| {
            [s.n, s.ss, s.eu, s.ev].iter().all(|v| v.is_finite())
                && s.m.is_finite()
                && s.n >= 0.0
                && s.m.n >= 0.0
        });
        if !finite {
            return Err("non-finite or negative value in the bore map".into());
        }
        Ok(())
    }

    fn check_geometry(&self, tolerance: f64) -> Result<(), String> {
        let g = &self.geometry;
        if g.local.len() != SECTORS {
            return Err(format!(
                "bore geometry of {} local radii, expected {SECTORS}",
                g.local.len()
            ));
        }
        if !g.local.iter().all(|r| r.is_finite() && *r > 0.0) {
            return Err("non-finite or negative local radius in the bore geometry".into());
        }
        let lo = 1.0 - tolerance;
        let hi = 1.0 + tolerance;
        if !(g.radius >= lo && g.radius <= hi && g.cu.hypot(g.cv) <= tolerance) {
            return Err(format!(
                "bore estimate (centre {}, {}; radius {}) outside the tolerance {tolerance} of the prior",
                g.cu, g.cv, g.radius
            ));
        }
        Ok(())
    }

    /// The centre, clearances.
    #[inline]
    pub fn centre(&self) -> (f64, f64) {
        (self.geometry.cu, self.geometry.cv)
    }

    /// The fitted radius, clearances.
    #[inline]
    pub fn radius(&self) -> f64 {
        self.geometry.radius
    }

    /// The local radius (clearances) of the direction `(du, dv)` from the centre: linear
    /// between the radii of the two nearest sector middles, so that a smooth non-circular
    /// contact curve (an ellipse from unequal gains) is followed within a sector too.
    #[inline]
    pub fn local_radius(&self, du: f64, dv: f64) -> f64 {
        let pos = sector_position(du, dv) - 0.5;
        let fl = pos.floor();
        let f = pos - fl;
        let k0 = (fl as isize).rem_euclid(SECTORS as isize) as usize;
        let k1 = if k0 + 1 == SECTORS { 0 } else { k0 + 1 };
        let local = &self.geometry.local;
        local[k0] + f * (local[k1] - local[k0])
    }

    /// The estimate in metres for a prior clearance `c0`.
    pub fn estimate(&self, c0: f64) -> BoreEstimate {
        let g = &self.geometry;
        BoreEstimate {
            centre_x: g.cu * c0,
            centre_y: g.cv * c0,
            radius: g.radius * c0,
            quality: g.quality,
            valid: g.valid,
        }
    }

    /// Feeds the new samples `points` (clearances, relative to the sensor zero) into the map
    /// the way `mode` says, with the noise standard deviation `s` per axis, the runout
    /// amplitude `runout` by which the envelope band is widened (clearances), and the
    /// plausibility bound `tolerance`. Returns true if
    /// the map changed.
    #[allow(clippy::too_many_arguments)]
    pub fn learn<I>(
        &mut self,
        points: I,
        mode: Update,
        s: f64,
        runout: f64,
        tolerance: f64,
        scratch: &mut BoreScratch,
    ) -> bool
    where
        I: Iterator<Item = (f64, f64)> + Clone,
    {
        if mode == Update::None {
            return false;
        }
        let (cu, cv) = self.centre();
        // Samples nearer the centre than half the smallest plausible radius are levitated or
        // centred; samples beyond the largest plausible radius (plus the noise) are not on a
        // plausible bore either (a whip that drags the housing far out on its support).
        let r_min = 0.5 * (1.0 - tolerance);
        let r_min2 = r_min * r_min;
        let r_max = 1.0 + tolerance + 4.0 * s;
        let r_max2 = r_max * r_max;
        // The sector and squared distance from the centre of a sample at a plausible wall.
        let at_wall = |u: f64, v: f64| {
            let (du, dv) = (u - cu, v - cv);
            let r2 = du * du + dv * dv;
            (r_min2..=r_max2)
                .contains(&r2)
                .then(|| (sector_of(du, dv), r2))
        };
        scratch.new.fill(Sector::default());
        let w = 1.0 / (s * s + NOISE_FLOOR * NOISE_FLOOR);
        match mode {
            Update::Contact => {
                for (u, v) in points {
                    if let Some((k, _)) = at_wall(u, v) {
                        scratch.new[k].add(u, v);
                    }
                }
            }
            Update::Envelope => {
                // The outermost point of each sector, kept across analyses (slowly shrunk):
                // a sector visited only by flights in this hop must not take them for the wall.
                scratch.rmax.fill(0.0);
                let mut far = [(0.0f64, 0.0f64); SECTORS];
                for (u, v) in points.clone() {
                    let Some((k, r2)) = at_wall(u, v) else {
                        continue;
                    };
                    if r2 > scratch.rmax[k] {
                        scratch.rmax[k] = r2;
                        far[k] = (u, v);
                    }
                }
                for (k, sec) in self.sectors.iter_mut().enumerate() {
                    if scratch.rmax[k] == 0.0 {
                        continue;
                    }
                    let old = if sec.eu == 0.0 && sec.ev == 0.0 {
                        0.0
                    } else {
                        (sec.eu - cu).hypot(sec.ev - cv) * (1.0 - ENVELOPE_DECAY)
                    };
                    let new = scratch.rmax[k].sqrt();
                    if new >= old {
                        (sec.eu, sec.ev) = far[k];
                        scratch.rmax[k] = new;
                    } else {
                        // Shrink the stored point radially to the decayed radius.
                        let f = old / (sec.eu - cu).hypot(sec.ev - cv);
                        sec.eu = cu + (sec.eu - cu) * f;
                        sec.ev = cv + (sec.ev - cv) * f;
                        scratch.rmax[k] = old;
                    }
                }
                let band = ENVELOPE_BAND + 3.0 * s + 2.0 * runout;
                for (u, v) in points {
                    let Some((k, r2)) = at_wall(u, v) else {
                        continue;
                    };
                    let lim = (scratch.rmax[k] - band)
                        .max(self.geometry.local[k] - ENVELOPE_REACH - 3.0 * s)
                        .max(0.0);
                    if r2 >= lim * lim {
                        scratch.new[k].add(u, v);
                    }
                }
            }
            Update::None => return false,
        }
        let mut changed = false;
        for (old, new) in self.sectors.iter_mut().zip(scratch.new.iter()) {
            if new.n == 0.0 {
                continue;
            }
            changed = true;
            old.scale(if mode == Update::Contact {
                CONTACT_DECAY
            } else {
                SECTOR_DECAY
            });
            // The unit-weight sums of the new points, weighted by w and the noise taken out.
            let mut m = new.m;
            m.scale(w);
            old.n += new.n;
            old.ss += m.n * s * s;
            old.m.merge(&m.without_noise(s * s));
        }
        changed
    }

    /// Fits the circle through the sectors' points and the prior, within `tolerance` of the
    /// prior, and the local radius of each sector. Returns how far the geometry moved
    /// (clearances: the largest change of the centre coordinates and the radius, and half the
    /// largest change of a local radius). The new geometry depends on the map, the tolerance
    /// and the prior alone. When the moments determine no circle (they are noise corrected,
    /// so not always those of real points) the geometry is kept as it was and 0 returned.
    pub fn fit(&mut self, tolerance: f64, scratch: &BoreScratch) -> f64 {
        let mut data = Moments::default();
        let mut observed = 0usize;
        let cap = 1.0 / (SECTOR_FLOOR * SECTOR_FLOOR);
        for sec in &self.sectors {
            if sec.observed() {
                let mut sm = sec.m;
                sm.scale((cap / sec.m.n).min(1.0));
                data.merge(&sm);
                observed += 1;
            }
        }
        let mut m = scratch.prior;
        m.merge(&data);
        let Some(free) = m.circle_fit(0.0) else {
            self.kept = true;
            return 0.0;
        };
        self.kept = false;
        // An arc tells where it is far better than its curvature: up to RADIUS_ARC_DEG of the
        // circle the radius is the prior's, then it blends into the data's until the points
        // cover half the circle; the centre is then fitted with that radius held (the prior
        // decides only the directions the data leaves open, such as along a resting spot).
        let coverage = observed as f64 / SECTORS as f64;
        let w = ((coverage * 360.0 - RADIUS_ARC_DEG) / (180.0 - RADIUS_ARC_DEG)).clamp(0.0, 1.0);
        let (lo, hi) = (1.0 - tolerance, 1.0 + tolerance);
        let radius = (1.0 + w * (free.radius - 1.0)).clamp(lo, hi);
        let mut f = m
            .circle_fit_with_radius(0.0, radius, free.cu, free.cv)
            .unwrap_or(free);
        f.radius = radius;
        let off = f.cu.hypot(f.cv);
        if off > tolerance {
            f.cu *= tolerance / off;
            f.cv *= tolerance / off;
        }
        let g = &mut self.geometry;
        let mut moved = (f.cu - g.cu)
            .abs()
            .max((f.cv - g.cv).abs())
            .max((f.radius - g.radius).abs());
        g.cu = f.cu;
        g.cv = f.cv;
        g.radius = f.radius;
        for (loc, sec) in g.local.iter_mut().zip(&self.sectors) {
            let r = if sec.observed() && sec.m.n > 0.0 {
                // RMS distance of the sector's points from the centre, noise taken out; it
                // follows a non-circular contact curve, but noisy points binned by their own
                // direction bias it, so it counts in proportion to how clean they are.
                let r2 = sec.m.mean_square_distance(g.cu, g.cv);
                let noise2 = sec.ss / sec.m.n;
                let clean = 1.0 / (1.0 + noise2 / (LOCAL_NOISE * LOCAL_NOISE));
                (g.radius + clean * (r2.max(0.0).sqrt() - g.radius)).clamp(lo, hi)
            } else {
                g.radius
            };
            // Local radii count for half: they follow every visit's noise.
            moved = moved.max(0.5 * (r - *loc).abs());
            *loc = r;
        }
        g.quality = coverage;
        g.valid = coverage * core::f64::consts::TAU >= VALID_ARC;
        moved
    }
}

#[cfg(test)]
mod snapshot_tests;

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{PI, TAU};

    /// The direction at the middle of sector `k`, rad.
    fn sector_angle(k: usize) -> f64 {
        let d = (k as f64 + 0.5) * 4.0 / SECTORS as f64;
        // Inverse of the diamond angle.
        let (q, p) = (d.floor(), d - d.floor());
        let (u, v) = match q as i32 {
            0 => (1.0 - p, p),
            1 => (-p, 1.0 - p),
            2 => (p - 1.0, -p),
            _ => (p, p - 1.0),
        };
        v.atan2(u)
    }

    #[test]
    fn sectors_follow_the_angle() {
        let mut last = 0;
        for i in 0..3600 {
            let a = TAU * i as f64 / 3600.0;
            let k = sector_of(a.cos(), a.sin());
            assert!(k >= last, "{a}: {k} < {last}");
            last = k;
        }
        assert_eq!(last, SECTORS - 1);
        for k in 0..SECTORS {
            let a = sector_angle(k);
            assert_eq!(sector_of(a.cos(), a.sin()), k, "{k}");
        }
    }

    #[test]
    fn a_restored_map_with_any_non_finite_sum_is_refused() {
        assert!(BoreState::default().check(0.3).is_ok());
        for k in 0..10 {
            let mut b = BoreState::default();
            let m = &mut b.sectors[3].m;
            let f = [
                &mut m.n, &mut m.u, &mut m.v, &mut m.uu, &mut m.vv, &mut m.uv, &mut m.uq,
                &mut m.vq, &mut m.q, &mut m.qq,
            ];
            *f.into_iter().nth(k).unwrap() = f64::NAN;
            assert!(b.check(0.3).is_err(), "sum {k}");
        }
    }

    #[test]
    fn kasa_fit_of_a_noisy_circle_is_unbiased() {
        let mut rng = fixtures::synth::Rng::new(7);
        let s = 0.05;
        let mut m = Moments::default();
        for i in 0..20000 {
            let a = TAU * i as f64 / 20000.0 * 7.0;
            m.add(
                0.1 + 1.1 * a.cos() + s * rng.gaussian(),
                -0.05 + 1.1 * a.sin() + s * rng.gaussian(),
                1.0,
            );
        }
        let f = m.circle_fit(s * s).unwrap();
        assert!((f.radius - 1.1).abs() < 2e-3, "{f:?}");
        assert!(
            (f.cu - 0.1).abs() < 2e-3 && (f.cv + 0.05).abs() < 2e-3,
            "{f:?}"
        );
        assert!(f.texture < 0.01, "{f:?}");
        assert!(f.resultant < 0.01, "{f:?}");
    }

    #[test]
    fn arc_fit_gives_its_circle_and_resultant() {
        let mut m = Moments::default();
        let phi: f64 = 30f64.to_radians();
        for i in 0..=1000 {
            let a = -0.5 * PI + phi * (2.0 * i as f64 / 1000.0 - 1.0);
            m.add(0.8 * a.cos() + 0.1, 0.8 * a.sin() + 0.1, 1.0);
        }
        let f = m.circle_fit(0.0).unwrap();
        assert!((f.radius - 0.8).abs() < 1e-9, "{f:?}");
        assert!((f.resultant - phi.sin() / phi).abs() < 1e-3, "{f:?}");
        assert!(f.texture < 1e-6, "{f:?}");
    }
}
