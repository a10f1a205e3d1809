//! The sensor model: what the two displacement sensors read (offset, gain, runout, noise),
//! `docs/model.md`, section "Sensors".

use super::*;

impl Plant {
    /// What the two displacement sensors read:
    /// `offset + gain · (true + runout) + noise` per axis, the runout vector
    /// `sensor_runout · (cos(θ_r + phase), sin(θ_r + phase))` turning with the rotor angle.
    /// A term at its neutral value (no runout, gain 1, offset 0) is skipped rather than
    /// applied, so that default sensors read exactly `true + noise`, signed zeros included.
    /// `docs/model.md`, section "Sensors".
    pub(super) fn sensor_readings(&self) -> (f64, f64) {
        let p = &self.settings.params;
        let y = self.y_now();
        let (mut sx, mut sy) = (y[IX], y[IY]);
        if p.sensor_runout != 0.0 {
            let (s, c) = (y[ITH] + p.sensor_runout_phase).sin_cos();
            sx += p.sensor_runout * c;
            sy += p.sensor_runout * s;
        }
        let axis = |v: f64, offset: f64, gain: f64, noise: f64| {
            let v = if gain == 1.0 { v } else { gain * v };
            let v = if offset == 0.0 { v } else { offset + v };
            v + noise
        };
        (
            axis(sx, p.sensor_offset_x, p.sensor_gain_x, self.state.noise_x),
            axis(sy, p.sensor_offset_y, p.sensor_gain_y, self.state.noise_y),
        )
    }
}

#[cfg(test)]
mod sensor_and_wear_tests {
    //! The sensor imperfections change only `x` and `y`; the wear is a larger bore.
    use super::*;

    /// The bits of every output but the two sensor readings. Written as a full destructuring
    /// so that a new output field has to be listed here.
    fn physics_bits(o: &Outputs) -> Vec<u64> {
        let Outputs {
            x: _,
            y: _,
            x_true,
            y_true,
            vx,
            vy,
            speed,
            rotor_angle,
            inner_race_speed,
            contact_force,
            friction_force,
            slip_velocity,
            contact_angle,
            tdb_temperature,
            rotor_temperature,
            effective_clearance,
            in_contact,
            orbit_truth,
            tdb_x,
            tdb_y,
            penetration,
            friction_power,
            contact_duty,
            contact_angle_span,
            contact_angle_travel,
            model_validity,
        } = *o;
        let mut v: Vec<u64> = [
            x_true,
            y_true,
            vx,
            vy,
            speed,
            rotor_angle,
            inner_race_speed,
            contact_force,
            friction_force,
            slip_velocity,
            contact_angle,
            tdb_temperature,
            rotor_temperature,
            effective_clearance,
            tdb_x,
            tdb_y,
            penetration,
            friction_power,
            contact_duty,
            contact_angle_span,
            contact_angle_travel,
        ]
        .iter()
        .map(|f| f.to_bits())
        .collect();
        v.push(in_contact as u64);
        v.push(orbit_truth.code() as u64);
        v.push(model_validity as u64);
        v
    }

    fn all_bits(o: &Outputs) -> Vec<u64> {
        let mut v = physics_bits(o);
        v.extend([o.x.to_bits(), o.y.to_bits()]);
        v
    }

    /// A drop of the reference machine with sensor noise, through a few contacts and into
    /// the pendulum (0.15 s, 500 communication points).
    fn drop_params() -> PlantParams {
        PlantParams {
            sensor_noise_std: 2e-6,
            noise_seed: 7,
            unbalance: 5e-6,
            ..Default::default()
        }
    }

    /// Steps both plants to the same communication points and hands each pair of outputs to
    /// `check`.
    fn run_pair(a: PlantParams, b: PlantParams, mut check: impl FnMut(&Plant, &Plant)) {
        let mut pa = Plant::new(a).unwrap();
        let mut pb = Plant::new(b).unwrap();
        check(&pa, &pb);
        let mut contacts = 0;
        for k in 1..=500 {
            let t = k as f64 * 3e-4;
            pa.advance_to(t).unwrap();
            pb.advance_to(t).unwrap();
            contacts += pa.outputs().in_contact as u32;
            check(&pa, &pb);
        }
        assert!(contacts > 10, "the run must reach the bearing ({contacts})");
    }

    #[test]
    fn sensor_imperfections_change_only_the_readings_and_follow_the_formula() {
        let plain = drop_params();
        let imperfect = PlantParams {
            sensor_offset_x: 1.3e-4,
            sensor_offset_y: -2.1e-4,
            sensor_gain_x: 1.15,
            sensor_gain_y: 0.85,
            sensor_runout: 2e-5,
            sensor_runout_phase: 0.7,
            ..plain.clone()
        };
        run_pair(imperfect.clone(), plain, |pi, pp| {
            let (oi, op) = (pi.outputs(), pp.outputs());
            assert_eq!(physics_bits(&oi), physics_bits(&op), "t = {}", pi.time());
            assert_eq!(pi.step_stats(), pp.step_stats());
            // The same noise draws.
            let (nx, ny) = (pi.state.noise_x, pi.state.noise_y);
            assert_eq!((nx.to_bits(), ny.to_bits()), {
                let s = &pp.state;
                (s.noise_x.to_bits(), s.noise_y.to_bits())
            });
            let p = &imperfect;
            let phase = oi.rotor_angle + p.sensor_runout_phase;
            let rx = p.sensor_runout * phase.cos();
            let ry = p.sensor_runout * phase.sin();
            let x = p.sensor_offset_x + p.sensor_gain_x * (oi.x_true + rx) + nx;
            let y = p.sensor_offset_y + p.sensor_gain_y * (oi.y_true + ry) + ny;
            assert_eq!(oi.x.to_bits(), x.to_bits(), "x at t = {}", pi.time());
            assert_eq!(oi.y.to_bits(), y.to_bits(), "y at t = {}", pi.time());
        });
    }

    #[test]
    fn the_runout_turns_with_the_rotor_during_the_coast_down() {
        // Rotor held off the bearing by an AMB force balancing gravity: x, y stay at the
        // centre, so the readings are the runout alone, at the (decaying) spin speed.
        let params = PlantParams {
            unbalance: 0.0,
            rotor_drag_coefficient: 2e-2,
            sensor_runout: 1e-5,
            sensor_runout_phase: -0.4,
            ..Default::default()
        };
        let mut p = Plant::new(params.clone()).unwrap();
        p.set_amb_force(0.0, params.rotor_mass * params.gravity);
        p.advance_to(0.5).unwrap();
        let o = p.outputs();
        assert!(
            o.speed < 0.8 * params.initial_speed,
            "coasting: {}",
            o.speed
        );
        let a = o.rotor_angle + params.sensor_runout_phase;
        assert!((o.x - 1e-5 * a.cos()).abs() < 1e-12, "{} {}", o.x, a.cos());
        assert!((o.y - 1e-5 * a.sin()).abs() < 1e-12, "{} {}", o.y, a.sin());
        assert!(o.x_true.abs() < 1e-12 && o.y_true.abs() < 1e-12);
    }

    #[test]
    fn wear_is_the_same_physics_as_a_larger_nominal_clearance() {
        let (c, w) = (2.5e-4, 5e-5);
        let worn = PlantParams {
            clearance: c,
            clearance_wear: w,
            ..drop_params()
        };
        let larger = PlantParams {
            clearance: c + w,
            clearance_wear: 0.0,
            ..drop_params()
        };
        {
            let (a, b) = (
                Plant::new(worn.clone()).unwrap(),
                Plant::new(larger.clone()).unwrap(),
            );
            assert_eq!(a.settings.model, b.settings.model);
            assert_eq!(a.settings.h_switch.to_bits(), b.settings.h_switch.to_bits());
            assert_eq!(a.settings.tolerances, b.settings.tolerances);
            assert_eq!(a.outputs().effective_clearance, c + w);
            assert_eq!(a.params().clearance, c, "the nominal clearance is kept");
        }
        run_pair(worn, larger, |a, b| {
            assert_eq!(
                all_bits(&a.outputs()),
                all_bits(&b.outputs()),
                "t = {}",
                a.time()
            );
            assert_eq!(a.step_stats(), b.step_stats());
        });
        // The wear does change the physics: the first contact comes later.
        let first_contact = |p: PlantParams| {
            let mut plant = Plant::new(p).unwrap();
            (1..).find(|k| {
                plant.advance_to(*k as f64 * 1e-4).unwrap();
                plant.outputs().in_contact
            })
        };
        assert!(
            first_contact(drop_params())
                < first_contact(PlantParams {
                    clearance_wear: w,
                    ..drop_params()
                })
        );
    }

    #[test]
    fn an_initial_position_in_the_worn_bore_is_accepted() {
        let p = PlantParams {
            initial_y: -2.8e-4,
            ..Default::default()
        };
        assert!(
            Plant::new(p.clone())
                .unwrap_err()
                .expected
                .contains("< clearance =")
        );
        let worn = PlantParams {
            clearance_wear: 5e-5,
            ..p
        };
        Plant::new(worn.clone()).unwrap();
        let e = Plant::new(PlantParams {
            initial_y: -3.1e-4,
            ..worn
        })
        .unwrap_err();
        assert!(e.expected.contains("clearance + clearance_wear"), "{e}");
    }

    #[test]
    fn the_defaults_read_exactly_as_before() {
        // The reading before the sensor parameters existed was `x_true + noise`; the default
        // plant and one with every new field spelled out at its default still read that, bit
        // for bit (signed zeros included: the rotor starts at x = -0), with the same physics.
        let base = PlantParams {
            initial_x: -0.0,
            ..drop_params()
        };
        let spelled = PlantParams {
            clearance_wear: 0.0,
            sensor_offset_x: 0.0,
            sensor_offset_y: 0.0,
            sensor_gain_x: 1.0,
            sensor_gain_y: 1.0,
            sensor_runout: 0.0,
            sensor_runout_phase: 0.0,
            ..base.clone()
        };
        assert_eq!(spelled, base);
        let d = PlantParams::default();
        assert_eq!(
            (d.clearance_wear, d.sensor_offset_x, d.sensor_offset_y),
            (0.0, 0.0, 0.0)
        );
        assert_eq!((d.sensor_gain_x, d.sensor_gain_y), (1.0, 1.0));
        assert_eq!((d.sensor_runout, d.sensor_runout_phase), (0.0, 0.0));
        let mut checked_zero = false;
        run_pair(base.clone(), spelled, |a, b| {
            let (oa, ob) = (a.outputs(), b.outputs());
            assert_eq!(all_bits(&oa), all_bits(&ob));
            let s = &a.state;
            let y = a.y_now();
            assert_eq!(oa.x.to_bits(), (y[IX] + s.noise_x).to_bits());
            assert_eq!(oa.y.to_bits(), (y[IY] + s.noise_y).to_bits());
            checked_zero |= oa.x_true.to_bits() == (-0.0f64).to_bits();
        });
        assert!(checked_zero, "the -0 start was read");
        let quiet = Plant::new(PlantParams {
            sensor_noise_std: 0.0,
            ..base.clone()
        })
        .unwrap();
        let s = &quiet.state;
        assert_eq!(quiet.outputs().x.to_bits(), (-0.0 + s.noise_x).to_bits());
        // The model's clearance is the parameter itself, not a sum that could round.
        let plant = Plant::new(base.clone()).unwrap();
        assert_eq!(plant.settings.model.c.to_bits(), base.clearance.to_bits());
    }
}
