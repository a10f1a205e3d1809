//! Family 6: the project's own plant on randomised parameters, so that a corpus test can
//! compare the identifier on the plant with it on the other families.

use core::f64::consts::TAU;

use rotor_dynamics::{Plant, PlantParams};

use crate::rng::Rng;
use crate::{Family, GRAVITY, Record};

/// Sample rate of the plant records, Hz.
const SAMPLE_RATE: f64 = 10e3;
/// Duration of the plant records, s.
const DURATION: f64 = 0.5;
/// Draws tried before giving up (a plant failing on a valid draw would be a plant bug).
const ATTEMPTS: usize = 8;

/// The reference machine with the randomised values (crate documentation, family 6).
fn draw(rng: &mut Rng) -> PlantParams {
    let d = PlantParams::default();
    let mass_scale = rng.log_range(0.5, 5.0);
    PlantParams {
        rotor_mass: d.rotor_mass * mass_scale,
        rotor_polar_inertia: d.rotor_polar_inertia * mass_scale,
        clearance: rng.log_range(1e-4, 1e-3),
        unbalance: rng.log_range(1e-6, 60e-6),
        friction_coefficient: rng.range(0.05, 0.4),
        support_stiffness: rng.log_range(3e7, 1e9),
        race_seized: rng.chance(0.15),
        initial_speed: TAU * rng.range(60.0, 250.0),
        initial_rotor_angle: rng.angle(),
        gravity: GRAVITY,
        thermal_growth: false,
        ..d
    }
}

/// Simulates a draw, sampling at every `k / SAMPLE_RATE`; `None` if the plant fails.
fn simulate(params: &PlantParams, rec: &mut Record) -> Option<()> {
    let mut plant = Plant::new(params.clone()).ok()?;
    let n = (DURATION * SAMPLE_RATE).round() as usize;
    rec.x.clear();
    rec.y.clear();
    rec.truth.clear();
    rec.in_contact.clear();
    for k in 0..n {
        if k > 0 {
            plant.advance_to(k as f64 / SAMPLE_RATE).ok()?;
        }
        let o = plant.outputs();
        rec.x.push(o.x_true);
        rec.y.push(o.y_true);
        rec.in_contact.push(o.in_contact);
        rec.truth.push(o.orbit_truth);
    }
    Some(())
}

/// One plant record: draws, and draws again from the same generator if the plant fails.
pub(crate) fn plant(seed: u64, rng: &mut Rng) -> Record {
    for attempt in 0..ATTEMPTS {
        let p = draw(rng);
        let mut rec = Record {
            family: Family::Plant,
            kind: if p.race_seized {
                "plant_seized_race"
            } else {
                "plant"
            },
            seed,
            params: vec![
                ("clearance", p.clearance),
                ("sample_rate", SAMPLE_RATE),
                ("spin_frequency", p.initial_speed / TAU),
                ("duration", DURATION),
                ("rotor_mass", p.rotor_mass),
                ("rotor_polar_inertia", p.rotor_polar_inertia),
                ("unbalance", p.unbalance),
                (
                    "unbalance_ratio",
                    p.unbalance * p.initial_speed.powi(2) / GRAVITY,
                ),
                ("friction", p.friction_coefficient),
                ("support_stiffness", p.support_stiffness),
                ("race_seized", f64::from(u8::from(p.race_seized))),
                ("initial_rotor_angle", p.initial_rotor_angle),
                ("attempt", attempt as f64),
            ],
            clearance: p.clearance,
            sample_rate: SAMPLE_RATE,
            spin_frequency: p.initial_speed / TAU,
            x: Vec::new(),
            y: Vec::new(),
            truth: Vec::new(),
            in_contact: Vec::new(),
        };
        if simulate(&p, &mut rec).is_some() {
            let largest = rec
                .x
                .iter()
                .zip(&rec.y)
                .fold(0.0f64, |m, (x, y)| m.max(x.hypot(*y)));
            rec.params.push(("max_radius_ratio", largest / p.clearance));
            return rec;
        }
    }
    panic!("plant family: {ATTEMPTS} draws in a row failed for seed {seed}");
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate;
    use orbit_class::OrbitClass;

    #[test]
    fn plant_records_take_the_plant_truth() {
        for seed in [1, 2] {
            let rec = generate(Family::Plant, seed);
            assert_eq!(rec.len(), 5000);
            assert_eq!(rec.truth.len(), rec.len());
            assert_eq!(rec.in_contact.len(), rec.len());
            // Dropped from the centre: free fall before the first contact.
            assert_eq!(rec.truth[0], OrbitClass::NoTouchdown);
            assert!(rec.x[0].hypot(rec.y[0]) < 1e-12);
            let k = rec.first_contact().expect("the rotor lands");
            assert!(rec.x[k].hypot(rec.y[k]) > 0.9 * rec.clearance);
            assert!(rec.truth[k + 10] != OrbitClass::NoTouchdown);
            let ratio = rec.param("unbalance_ratio").unwrap();
            assert!(ratio > 0.0 && ratio.is_finite());
        }
    }
}
