//! An orbit corpus that no single model dominates, for the tests and the validation of the
//! touchdown identifier.
//!
//! Each [`Record`] holds the true journal-centre displacements of one run, sampled, with a
//! truth per sample. The records come in six [`Family`]s written three different ways
//! (orbits written down as functions of time, an independent rigid-impact model, and the
//! project's own plant), so that an identifier tuned against any one of them is still tested
//! against the others. [`measure()`] then turns a record into what a real installation would
//! hand the identifier: clearance error, sensor offsets and gains, 1× runout and noise
//! ([`Installation::extremes`] lists the worst cases).
//!
//! # Conventions
//!
//! SI throughout: m, s, Hz, rad. `x` is horizontal, `y` vertical up, both relative to the
//! true centre of the touchdown bearing (TDB) bore; gravity [`GRAVITY`] pulls towards −y.
//! The clearance `c` is the radius of the circle the journal centre meets in contact (bore
//! radius minus journal radius). The contact angle φ "from the bottom" is measured from −y,
//! positive counter-clockwise (`x = r sin φ`, `y = −r cos φ`); the angle θ is measured from
//! +x (`x = r cos θ`). The rotor spins counter-clockwise, so a forward whirl turns at
//! positive θ̇ and a backward whirl at negative θ̇. The pendulum frequency is
//! `f_p = sqrt(g/c)/2π` ([`pendulum_frequency`]).
//!
//! Unless a family says otherwise, every record draws: clearance 0.1–1 mm log-uniform,
//! sample rate 5–20 kHz uniform (whole hertz), spin 60–250 Hz uniform and duration 0.4–0.6 s
//! uniform, so a record has at most 12 000 samples. Every draw comes from the crate's own
//! SplitMix64 generator, seeded by the record's seed and its family: the same seed gives
//! the same record, bit for bit.
//!
//! # The families
//!
//! 1. **Pendulum** (kinematic). The journal swings on the wall at the bottom of the bore:
//!    `φ(t) = φ₀ e^(−t/τ) sin(2π f t + ϕ)`, φ₀ 6–50° uniform, τ 0.3–5 s log-uniform,
//!    `f = f_p · (0.85–1.0)`, ϕ uniform. Radius `r = c + δ`, δ 0–3 µm (in half the records
//!    `δ cos φ`, lighter up the arc). Kind `pendulum_ripple` (≈ 45 %) adds the symmetric 1×
//!    ripple of an out-of-round target, `a_r cos(2π f_spin t + ψ)` with `a_r` 1–3 % of c, as
//!    far beyond the wall as inside it; kind `resting` (≈ 10 %) has φ₀ below 1°, the rotor
//!    at rest at the bottom; kind `pendulum` (≈ 45 %) is the plain swing.
//!    Truth: `Pendulum` at every sample, in contact throughout.
//! 2. **FullRub** (kinematic). The contact travels round the wall:
//!    `θ(t) = 2π f_w t + θ₀ + w sin(2π f_wob t + χ)`, `f_w = ±(0.5–5)·f_spin` (log-uniform
//!    ratio, sign drawn: kinds `forward_whirl`, `backward_whirl`), redrawn until
//!    `|f_w| ≥ 1.5 f_p` and clamped there after 16 tries; wobble `w` 0–0.2 rad at
//!    `f_wob` 1–20 Hz (the angle never turns back). Radius `c + δ`, δ 0–5 µm, with in half
//!    the records a 1× radial ripple of 0–1 % of c. Truth: `FullRub`, in contact throughout.
//! 3. **Levitated** (kinematic). The AMB holds the rotor: an orbit about the magnetic centre
//!    (offset 0–0.15 c from the bore centre in any direction): a synchronous ellipse at
//!    f_spin with semi-axes 0.01–0.3 c log-uniform, any orientation, forward in 80 % of the
//!    records; a forward 2× circle of 0–30 % of the larger semi-axis; a slow wander of
//!    0–0.05 c at 0.5–5 Hz per axis. When the parts could add up to more than 0.49 c, the
//!    ellipse and its 2× circle are scaled down together, so the orbit stays inside 0.5 c.
//!    Truth: `NoTouchdown`, never in contact.
//! 4. **Transition**, one of three set-ups per record (a third each):
//!    - `drop_bouncing`: levitated (as 3) for 0.05–0.15 s, then the AMB lets go and the
//!      journal falls from where it is with the velocity it has, continuing as the impact
//!      model (5) with its parameters drawn as for `chatter` or `bouncing` (half each,
//!      recorded as `impact_kind` 1 or 2). Truth: the impact labelling, so `NoTouchdown`
//!      until the first impact.
//!    - `pendulum_to_whirl`: a pendulum (as 1, no decay, δ 0–3 µm static) for 0.15–0.3 s;
//!      then over 20–50 ms the swing blends smoothly (a smoothstep weight) into a whirl
//!      round the whole bore, forward or backward with `|f_w|` drawn as in 2, staying on the
//!      wall. Truth: `Pendulum`, then `FullRub` from the first sample at which the contact
//!      angle lies beyond ±90° from the bottom (the swing never reaches 90°; the whirl goes
//!      on past it). In contact throughout. The duration is lengthened where needed to leave
//!      at least 0.1 s after the blend.
//!    - `bouncing_to_pendulum`: the impact model with a small unbalance (F_u/W 0–0.3),
//!      restitution 0.3–0.6, μ 0.05–0.3, s_r as in 5, started in flight from a point within
//!      0.5 c with a sideways speed of 0.5–1.5 `sqrt(2 g c)` (vertical ±0.5 of it): it
//!      bounces, the impacts die out, it settles on the wall and swings there. Truth: the
//!      impact labelling. The kind is named after what the physics did: in most records
//!      it ends swinging (`bouncing_to_pendulum`); when the friction has pumped the swing up
//!      into a backward whirl it is `bouncing_to_whirl`, and when the swing grew so wide
//!      that the journal leaves the wall at its ends it is `bouncing_persists`.
//! 5. **Impact**: an independent impact-physics model (the private `impact` module), sharing
//!    no code and no contact law with the plant: a point journal in a rigid circular bore of
//!    radius c, under gravity and an unbalance force `F_u = ratio · m g` turning at
//!    `Ω = 2π f_spin` (direction `Ω t + ψ`, ψ drawn). Free flight has a closed form, which
//!    the records sample exactly at the sample times; impacts are located by stepping (never
//!    further than the journal could move in the gap left) and bisection to 1e-10 s, and are
//!    rigid: `v_n⁺ = −e v_n⁻` and a Coulomb impulse on the tangential velocity
//!    `Δv_t = −sign(slip) · min(μ (1 + e) v_n⁻, |slip|)`, which never reverses the slip. The
//!    slip is the tangential velocity of the centre plus a journal surface slip speed `s_r`
//!    (the rotor surface sliding over a race that does not quite keep up), drawn 0–2 m/s
//!    uniform but at most `2π · 5 f_spin · c`: with `s_r > 0` friction drives the journal
//!    backwards round the bore, towards the rolling whirl `−s_r/(2π c)`, which the cap keeps
//!    within the 5 f_spin of the FullRub family. A rebound whose apex would stay under 1 nm
//!    (`e v_n < sqrt(2 (g + F_u/m) · 1 nm)`), or 25 impacts within 1 ms (Zeno), turns into
//!    sustained contact when the wall pushes: the journal slides on `r = c` with
//!    `c φ̈ = a_t − μ (N/m) tanh(slip / 1 mm/s)` and `N/m = c φ̇² + a_n` (`a` gravity plus
//!    unbalance per unit mass, `a_t` its tangential and `a_n` its outward component,
//!    `N ≥ 0` the wall's inward push), integrated by RK4 at steps of at most 20 µs and
//!    `1/(20 f_spin)` (shorter near stick, where the regularised friction is a stiff damping,
//!    and at fast whirl), until N turns negative, found by bisecting the step; a flight starts
//!    from there. Start at rest; two draws, half each:
//!    - the chatter draw: F_u/W 1.2–3 log-uniform, e 0.35–0.75, μ 0.05–0.3, s_r as above;
//!      dropped from the bore centre or (half of these) from a point within 0.5 c. So that
//!      the unbalance lifts the journal off the bottom instead of throwing it round the bore,
//!      the free unbalance orbit `F_u/(m Ω²)` is kept at or below 0.25 c by raising the spin
//!      (uniform between the lowest spin that allows it and 250 Hz). The rigid model does
//!      not always chatter on these draws, so the kind says what it did: `chatter` (time in
//!      sustained contact 0.1–0.9 of the time since the first impact), `sustained_bouncing`
//!      (below 0.1: the unbalance keeps the journal flying, like a ball on a shaking table),
//!      `chatter_to_rest` (above 0.9) or `chatter_to_whirl` (it ends in full rub, the
//!      friction having driven it into the backward whirl).
//!    - `bouncing`: F_u/W 0.3–1.2 uniform, the same e, μ, s_r, dropped from the centre: large
//!      flights first, then whatever the physics does (often it settles and swings).
//!
//!    The records list `contact_duty` (that time fraction) and `impacts` with the drawn
//!    values.
//! 6. **Plant**: the project's own plant, `rotor_dynamics::Plant`, on the reference machine
//!    with randomised parameters: rotor mass ×(0.5–5) log-uniform (polar inertia scaled
//!    alike), clearance 0.1–1 mm log-uniform, unbalance 1–60 µm log-uniform, friction
//!    0.05–0.4 uniform, support stiffness 3e7–1e9 N/m log-uniform, race seized in 15 % of the
//!    records (kind `plant_seized_race`, else `plant`), initial spin 60–250 Hz uniform
//!    (`spin_frequency = initial_speed/2π`; the plant coasts down from it), unbalance angle
//!    drawn; gravity set to [`GRAVITY`] and thermal growth off, so the bore the journal meets
//!    is exactly `c`. 0.5 s sampled at 10 kHz by advancing the plant to each sample time;
//!    `x`, `y`, `in_contact` and the truth are the plant's `x_true`, `y_true`, `in_contact`
//!    and `orbit_truth`. The positions are in the machine frame, centred on the TDB at rest:
//!    the TDB moves on its support, so the journal sits beyond `c` by the support's
//!    deflection, and in the onset of dry whip on a seized race (as in the plant's own
//!    `full_rub_seized_race` scenario) it swings out by many clearances (`max_radius_ratio`
//!    in the parameters). No cap on the ranges was needed: a record costs at most about
//!    0.15 s of plant time. If the plant failed on a draw, the draw would be repeated from
//!    the same generator (`attempt`).
//!
//! # Truth
//!
//! The truth of every record comes from the generator's own physics, never from the cues an
//! identifier reads (mean radius, spectra, whirl direction): the kinematic families are
//! the response they were written to be; the impact model labels each sample from its own
//! contact history; the plant uses its own `orbit_truth`. The impact labelling, used for
//! every record whose truth comes from the impact model (Impact, `drop_bouncing`,
//! `bouncing_to_pendulum`), looks back over a trailing window of `max(1/f_p, 4/f_spin)`
//! ([`truth_window`]): `NoTouchdown` before the first impact; `RubBouncing` when the time in
//! sustained contact is below 0.9 of the window; otherwise `FullRub` when the unwrapped
//! contact angle has travelled at least a full turn over the window, else `Pendulum`.
//! Deriving the truth from the cues would test the identifier against itself; deriving it
//! from the physics makes a record that fools the cues count as the identifier's miss.
//!
//! `in_contact` is the generator's own contact state: on the wall at the sample time, or,
//! for the impact model, having struck it since the previous sample (impacts are
//! instantaneous).
#![forbid(unsafe_code)]

mod impact;
mod kinematic;
mod measure;
mod plant_family;
mod rng;
mod transition;

use core::f64::consts::TAU;

pub use measure::{Installation, measure, noise_sigma};
pub use orbit_class::OrbitClass;
use serde::Serialize;

use crate::rng::{Rng, derive_seed};

/// Gravity of every record \[m/s²\], the standard value, towards −y.
pub const GRAVITY: f64 = 9.80665;

/// The pendulum frequency `f_p = sqrt(g/c)/2π` \[Hz\] of a journal on a wall of clearance
/// `clearance` \[m\].
pub fn pendulum_frequency(clearance: f64) -> f64 {
    (GRAVITY / clearance).sqrt() / TAU
}

/// The trailing window of the impact model's truth labelling, `max(1/f_p, 4/f_spin)` \[s\],
/// for a clearance \[m\] and a spin frequency \[Hz\] (a spin of 0 leaves the pendulum period).
pub fn truth_window(clearance: f64, spin_frequency: f64) -> f64 {
    let pendulum = 1.0 / pendulum_frequency(clearance);
    if spin_frequency > 0.0 {
        pendulum.max(4.0 / spin_frequency)
    } else {
        pendulum
    }
}

/// The six families of the corpus (see the crate documentation for each one's ranges and
/// truth rule).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// Kinematic pendulum vibration on the wall (truth `Pendulum`).
    Pendulum,
    /// Kinematic full rub round the wall (truth `FullRub`).
    FullRub,
    /// Kinematic levitated orbit inside 0.5 c (truth `NoTouchdown`).
    Levitated,
    /// A response that changes: drop into bouncing, pendulum into whirl, bouncing into
    /// pendulum.
    Transition,
    /// The independent rigid-impact model: chatter and bouncing.
    Impact,
    /// The project's plant `rotor_dynamics::Plant` on randomised parameters.
    Plant,
}

impl Family {
    /// All families, in declaration order.
    pub const ALL: [Family; 6] = [
        Family::Pendulum,
        Family::FullRub,
        Family::Levitated,
        Family::Transition,
        Family::Impact,
        Family::Plant,
    ];

    /// A short machine-friendly name: `pendulum`, `full_rub`, `levitated`, `transition`,
    /// `impact`, `plant`.
    pub fn name(&self) -> &'static str {
        match self {
            Family::Pendulum => "pendulum",
            Family::FullRub => "full_rub",
            Family::Levitated => "levitated",
            Family::Transition => "transition",
            Family::Impact => "impact",
            Family::Plant => "plant",
        }
    }

    /// A salt mixed into the seed so that the families draw unrelated streams.
    fn salt(self) -> u64 {
        match self {
            Family::Pendulum => 0x7065_6E64,
            Family::FullRub => 0x7275_6221,
            Family::Levitated => 0x6C65_7669,
            Family::Transition => 0x7472_616E,
            Family::Impact => 0x696D_7061,
            Family::Plant => 0x706C_616E,
        }
    }
}

/// One record of the corpus: the true journal centre, sampled, with its truth.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Record {
    /// The family the record belongs to.
    pub family: Family,
    /// Its sub-kind, e.g. `pendulum_ripple`, `chatter`, `pendulum_to_whirl`.
    pub kind: &'static str,
    /// The seed it was generated from: `generate(family, seed)` gives it again.
    pub seed: u64,
    /// The drawn parameters by name, SI (m, s, Hz, rad, m/s; ratios bare), for listing the
    /// worst records.
    pub params: Vec<(&'static str, f64)>,
    /// The true clearance c \[m\].
    pub clearance: f64,
    /// Sample rate \[Hz\]; sample `k` is at `k / sample_rate` s.
    pub sample_rate: f64,
    /// Rotor spin frequency \[Hz\] (0 when not meaningful); for the plant, the initial spin.
    pub spin_frequency: f64,
    /// True horizontal position of the journal centre \[m\]: noise-free, perfect sensors.
    pub x: Vec<f64>,
    /// True vertical (up) position of the journal centre \[m\].
    pub y: Vec<f64>,
    /// The orbit class at each sample, from the generator's own physics.
    pub truth: Vec<OrbitClass>,
    /// At each sample: the journal touching the wall (the generator's own contact state).
    pub in_contact: Vec<bool>,
}

impl Record {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// True when the record has no samples.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Duration `len / sample_rate` \[s\].
    pub fn duration(&self) -> f64 {
        self.len() as f64 / self.sample_rate
    }

    /// Sample indices where a response starts: 0, and every index where `truth` changes
    /// (empty for an empty record).
    pub fn onsets(&self) -> Vec<usize> {
        let mut out = Vec::new();
        for (k, t) in self.truth.iter().enumerate() {
            if k == 0 || self.truth[k - 1] != *t {
                out.push(k);
            }
        }
        out
    }

    /// First sample in contact, if any.
    pub fn first_contact(&self) -> Option<usize> {
        self.in_contact.iter().position(|&b| b)
    }

    /// The drawn parameter called `name`, if the record has it (SI, see [`Record::params`]).
    pub fn param(&self, name: &str) -> Option<f64> {
        self.params.iter().find(|(n, _)| *n == name).map(|p| p.1)
    }

    /// Appends `n` samples from `f(t)` = (x m, y m, truth, in contact) at `t = k/fs` s.
    pub(crate) fn fill(
        &mut self,
        n: usize,
        mut f: impl FnMut(f64) -> (f64, f64, OrbitClass, bool),
    ) {
        self.x.reserve(n);
        self.y.reserve(n);
        self.truth.reserve(n);
        self.in_contact.reserve(n);
        for k in 0..n {
            let (x, y, truth, contact) = f(k as f64 / self.sample_rate);
            self.x.push(x);
            self.y.push(y);
            self.truth.push(truth);
            self.in_contact.push(contact);
        }
    }
}

/// The draws every family shares: clearance, sample rate, spin and duration.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Base {
    /// Clearance c, m: 0.1–1 mm log-uniform.
    pub clearance: f64,
    /// Sample rate, Hz: 5–20 kHz uniform, whole hertz.
    pub sample_rate: f64,
    /// Spin, Hz: 60–250 Hz uniform.
    pub spin_frequency: f64,
    /// Duration, s: 0.4–0.6 s uniform.
    pub duration: f64,
}

impl Base {
    /// Draws the shared values.
    pub(crate) fn draw(rng: &mut Rng) -> Base {
        Base {
            clearance: rng.log_range(1e-4, 1e-3),
            sample_rate: rng.range(5e3, 20e3).round(),
            spin_frequency: rng.range(60.0, 250.0),
            duration: rng.range(0.4, 0.6),
        }
    }

    /// Number of samples of the duration.
    pub(crate) fn samples(&self) -> usize {
        (self.duration * self.sample_rate).round() as usize
    }

    /// An empty record of these values, its parameter list started with them.
    pub(crate) fn record(&self, family: Family, kind: &'static str, seed: u64) -> Record {
        Record {
            family,
            kind,
            seed,
            params: vec![
                ("clearance", self.clearance),
                ("sample_rate", self.sample_rate),
                ("spin_frequency", self.spin_frequency),
                ("duration", self.duration),
            ],
            clearance: self.clearance,
            sample_rate: self.sample_rate,
            spin_frequency: self.spin_frequency,
            x: Vec::new(),
            y: Vec::new(),
            truth: Vec::new(),
            in_contact: Vec::new(),
        }
    }
}

/// One record of `family` from `seed`: its parameters drawn from the family's ranges (crate
/// documentation), deterministic for the seed.
///
/// # Panics
/// Only on a bug: every draw of every family is valid (the plant family redraws a plant that
/// fails, a bounded number of times).
pub fn generate(family: Family, seed: u64) -> Record {
    let mut rng = Rng::new(derive_seed(seed, family.salt()));
    match family {
        Family::Pendulum => kinematic::pendulum(seed, &mut rng),
        Family::FullRub => kinematic::full_rub(seed, &mut rng),
        Family::Levitated => kinematic::levitated(seed, &mut rng),
        Family::Transition => transition::transition(seed, &mut rng),
        Family::Impact => impact::family(seed, &mut rng),
        Family::Plant => plant_family::plant(seed, &mut rng),
    }
}

/// The seed of record `index` of a corpus from `base_seed`.
pub fn corpus_seed(base_seed: u64, index: usize) -> u64 {
    derive_seed(base_seed, index as u64)
}

/// `count` records of `family`, record `i` generated from [`corpus_seed`]`(base_seed, i)`.
pub fn corpus(family: Family, base_seed: u64, count: usize) -> Vec<Record> {
    (0..count)
        .map(|i| generate(family, corpus_seed(base_seed, i)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_onsets() {
        let names: Vec<_> = Family::ALL.iter().map(|f| f.name()).collect();
        assert_eq!(
            names,
            [
                "pendulum",
                "full_rub",
                "levitated",
                "transition",
                "impact",
                "plant"
            ]
        );
        let mut rec = Base {
            clearance: 2e-4,
            sample_rate: 1000.0,
            spin_frequency: 100.0,
            duration: 0.01,
        }
        .record(Family::Impact, "test", 0);
        rec.fill(10, |t| {
            let class = if t < 0.004 {
                OrbitClass::NoTouchdown
            } else if t < 0.007 {
                OrbitClass::RubBouncing
            } else {
                OrbitClass::Pendulum
            };
            (0.0, 0.0, class, t > 0.0045)
        });
        assert_eq!(rec.onsets(), vec![0, 4, 7]);
        assert_eq!(rec.first_contact(), Some(5));
        assert!((rec.duration() - 0.01).abs() < 1e-15);
        assert_eq!(rec.param("clearance"), Some(2e-4));
    }

    #[test]
    fn corpus_records_are_generated_from_their_seeds() {
        let c = corpus(Family::Levitated, 42, 3);
        assert_eq!(c.len(), 3);
        for (i, r) in c.iter().enumerate() {
            assert_eq!(r.seed, corpus_seed(42, i));
            assert_eq!(*r, generate(Family::Levitated, r.seed));
        }
        assert_ne!(c[0].x, c[1].x);
    }

    #[test]
    fn every_family_fills_every_sample() {
        for family in Family::ALL {
            if family == Family::Plant {
                continue; // the plant module's own tests, which are slower
            }
            for seed in 0..6 {
                let r = generate(family, seed);
                assert!(!r.is_empty());
                assert!(r.len() <= 15_000);
                assert_eq!(r.y.len(), r.len());
                assert_eq!(r.truth.len(), r.len());
                assert_eq!(r.in_contact.len(), r.len());
                assert!(r.x.iter().chain(&r.y).all(|v| v.is_finite()));
                assert!(r.params.iter().all(|p| p.1.is_finite()), "{:?}", r.params);
            }
        }
    }
}
