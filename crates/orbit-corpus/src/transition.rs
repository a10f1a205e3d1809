//! Family 4: records whose response changes during the run.

use core::f64::consts::{FRAC_PI_2, TAU};

use orbit_class::OrbitClass;

use crate::impact::{self, Flight};
use crate::kinematic::{self, LevitatedOrbit, Swing, from_bottom};
use crate::rng::Rng;
use crate::{Base, Family, GRAVITY, Record, pendulum_frequency};

/// Degrees to radians.
const DEG: f64 = core::f64::consts::PI / 180.0;

/// One of the three kinds, a third each.
pub(crate) fn transition(seed: u64, rng: &mut Rng) -> Record {
    let u = rng.uniform();
    if u < 1.0 / 3.0 {
        drop_bouncing(seed, rng)
    } else if u < 2.0 / 3.0 {
        pendulum_to_whirl(seed, rng)
    } else {
        bouncing_to_pendulum(seed, rng)
    }
}

/// `drop_bouncing`: levitated for 0.05–0.15 s, then the impact model from the state the
/// levitated orbit has then.
fn drop_bouncing(seed: u64, rng: &mut Rng) -> Record {
    let mut base = Base::draw(rng);
    let chatter = rng.chance(0.5);
    let p = if chatter {
        impact::draw_chatter(rng, &mut base)
    } else {
        impact::draw_bouncing(rng, &base)
    };
    let orbit = LevitatedOrbit::draw(rng, base.clearance, base.spin_frequency);
    let t_drop = rng.range(0.05, 0.15);
    let (p0, v0) = orbit.state(t_drop);
    let mut rec = base.record(Family::Transition, "drop_bouncing", seed);
    rec.params
        .push(("impact_kind", if chatter { 1.0 } else { 2.0 }));
    rec.params.push(("drop_time", t_drop));
    rec.params.extend(orbit.params());
    let first = (t_drop * base.sample_rate).ceil() as usize;
    rec.fill(first, |t| {
        let ([x, y], _) = orbit.state(t);
        (x, y, OrbitClass::NoTouchdown, false)
    });
    let start = Flight { t0: t_drop, p0, v0 };
    impact::run_into(&mut rec, &p, &start, first, base.samples());
    rec
}

/// `pendulum_to_whirl`: a swing without decay for 0.15–0.3 s, blending over 20–50 ms into a
/// whirl round the bore.
///
/// With `s(u) = 3u² − 2u³` the smoothstep of `u = (t − T₁)/T_b` on [0, 1], the contact angle
/// from the bottom is `φ = (1 − s) φ_swing(t) + ω_w T_b (u³ − u⁴/2)` during the blend (the
/// second term is `ω_w ∫ s dt`) and `φ = ω_w (t − T₁ − T_b/2)` after it: continuous, with a
/// continuous rate.
fn pendulum_to_whirl(seed: u64, rng: &mut Rng) -> Record {
    let mut base = Base::draw(rng);
    let c = base.clearance;
    let fp = pendulum_frequency(c);
    let swing = Swing {
        amplitude: rng.range(6.0, 50.0) * DEG,
        decay_time: f64::INFINITY,
        frequency: fp * rng.range(0.85, 1.0),
        phase: rng.angle(),
    };
    let t_start = rng.range(0.15, 0.3);
    let t_blend = rng.range(0.02, 0.05);
    let fw = kinematic::draw_whirl_frequency(rng, base.spin_frequency, fp);
    let penetration = rng.range(0.0, 3e-6);
    // Leave at least 0.1 s of whirl.
    base.duration = base.duration.max(t_start + t_blend + 0.1);
    let w = TAU * fw;
    let angle = move |t: f64| -> f64 {
        if t <= t_start {
            swing.angle(t)
        } else if t < t_start + t_blend {
            let u = (t - t_start) / t_blend;
            let s = u * u * (3.0 - 2.0 * u);
            (1.0 - s) * swing.angle(t) + w * t_blend * (u * u * u - 0.5 * u * u * u * u)
        } else {
            w * (t - t_start - 0.5 * t_blend)
        }
    };
    let mut rec = base.record(Family::Transition, "pendulum_to_whirl", seed);
    rec.params.extend([
        ("swing_amplitude", swing.amplitude),
        ("swing_frequency", swing.frequency),
        ("swing_phase", swing.phase),
        ("whirl_start", t_start),
        ("blend_time", t_blend),
        ("whirl_frequency", fw),
        ("penetration", penetration),
    ]);
    let mut whirling = false;
    rec.fill(base.samples(), |t| {
        let phi = angle(t);
        whirling |= t > t_start && phi.abs() > FRAC_PI_2;
        let (x, y) = from_bottom(c + penetration, phi);
        let truth = if whirling {
            OrbitClass::FullRub
        } else {
            OrbitClass::Pendulum
        };
        (x, y, truth, true)
    });
    rec
}

/// `bouncing_to_pendulum`: the impact model with a small unbalance, launched sideways.
fn bouncing_to_pendulum(seed: u64, rng: &mut Rng) -> Record {
    let base = Base::draw(rng);
    let c = base.clearance;
    let p = impact::ImpactParams {
        clearance: c,
        spin_frequency: base.spin_frequency,
        unbalance_ratio: rng.range(0.0, 0.3),
        unbalance_phase: rng.angle(),
        restitution: rng.range(0.3, 0.6),
        friction: rng.range(0.05, 0.3),
        slip_speed: impact::draw_slip_speed(rng, &base),
    };
    let (r, a) = (0.5 * c * rng.uniform().sqrt(), rng.angle());
    let v_ref = (2.0 * GRAVITY * c).sqrt();
    let start = Flight {
        t0: 0.0,
        p0: [r * a.cos(), r * a.sin()],
        v0: [
            rng.sign() * rng.range(0.5, 1.5) * v_ref,
            rng.range(-0.5, 0.5) * v_ref,
        ],
    };
    let mut rec = base.record(Family::Transition, "bouncing_to_pendulum", seed);
    impact::run_into(&mut rec, &p, &start, 0, base.samples());
    rec.kind = match rec.truth.last() {
        Some(OrbitClass::FullRub) => "bouncing_to_whirl",
        Some(OrbitClass::Pendulum) => "bouncing_to_pendulum",
        _ => "bouncing_persists",
    };
    rec
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;

    #[test]
    fn every_kind_has_its_truth_sequence() {
        let mut seen = std::collections::BTreeMap::new();
        for seed in 0..24 {
            let rec = generate(Family::Transition, seed);
            let c = rec.clearance;
            *seen.entry(rec.kind).or_insert(0) += 1;
            assert_eq!(rec.truth.len(), rec.len());
            for k in 0..rec.len() {
                assert!(rec.x[k].hypot(rec.y[k]) <= c + 3e-6 + 1e-12, "seed {seed}");
            }
            let onsets = rec.onsets();
            let classes: Vec<_> = onsets.iter().map(|&k| rec.truth[k]).collect();
            match rec.kind {
                "drop_bouncing" => {
                    let t_drop = rec.param("drop_time").unwrap();
                    let k_drop = (t_drop * rec.sample_rate).ceil() as usize;
                    assert_eq!(classes[0], OrbitClass::NoTouchdown);
                    assert_eq!(classes[1], OrbitClass::RubBouncing, "seed {seed}");
                    assert!(onsets[1] > k_drop);
                    // No contact, and inside half the clearance, while levitated.
                    assert!(rec.in_contact[..k_drop].iter().all(|&b| !b));
                    assert_eq!(rec.first_contact(), Some(onsets[1]));
                    for k in 0..k_drop {
                        assert!(rec.x[k].hypot(rec.y[k]) < 0.5 * c);
                    }
                }
                "pendulum_to_whirl" => {
                    assert_eq!(classes, [OrbitClass::Pendulum, OrbitClass::FullRub]);
                    let t_whirl = onsets[1] as f64 / rec.sample_rate;
                    let t_start = rec.param("whirl_start").unwrap();
                    let t_blend = rec.param("blend_time").unwrap();
                    assert!(t_whirl > t_start && t_whirl < t_start + t_blend + 0.05);
                    let k = onsets[1];
                    assert!(rec.y[k] > -1e-3 * c && rec.y[k - 1] <= 1e-3 * c);
                    assert!(rec.in_contact.iter().all(|&b| b));
                }
                "bouncing_to_pendulum" | "bouncing_to_whirl" | "bouncing_persists" => {
                    assert_eq!(classes[0], OrbitClass::NoTouchdown);
                    assert_eq!(classes[1], OrbitClass::RubBouncing);
                    let end = match rec.kind {
                        "bouncing_to_pendulum" => OrbitClass::Pendulum,
                        "bouncing_to_whirl" => OrbitClass::FullRub,
                        _ => OrbitClass::RubBouncing,
                    };
                    assert_eq!(*classes.last().unwrap(), end, "seed {seed}");
                    let ratio = rec.param("unbalance_ratio").unwrap();
                    assert!((0.0..=0.3).contains(&ratio));
                }
                other => panic!("unknown kind {other}"),
            }
        }
        for kind in ["drop_bouncing", "pendulum_to_whirl", "bouncing_to_pendulum"] {
            assert!(seen.get(kind).copied().unwrap_or(0) >= 3, "{seen:?}");
        }
    }
}
