//! Physics sanity tests of the plant through its public API.

use rotor_dynamics::{OrbitClass, Plant, PlantError, PlantParams};

fn run(p: &mut Plant, t_end: f64, dt: f64, mut f: impl FnMut(&Plant)) {
    let n = (t_end / dt).round() as usize;
    for i in 1..=n {
        p.advance_to(i as f64 * dt).unwrap();
        f(p);
    }
}

#[test]
fn free_fall_matches_parabola_until_contact() {
    let params = PlantParams {
        unbalance: 0.0,
        ..Default::default()
    };
    let c = params.clearance;
    let g = params.gravity;
    let t_contact = (2.0 * c / g).sqrt();
    let mut p = Plant::new(params).unwrap();
    let mut t = 0.0;
    while t + 2e-4 < t_contact {
        t += 2e-4;
        p.advance_to(t).unwrap();
        let o = p.outputs();
        assert_eq!(p.time(), t);
        assert!(
            (o.y_true + 0.5 * g * t * t).abs() < 1e-11,
            "t {t}: y {}",
            o.y_true
        );
        assert!((o.vy + g * t).abs() < 1e-8, "t {t}: vy {}", o.vy);
        assert!(o.x_true.abs() < 1e-15);
        assert!(!o.in_contact);
        assert_eq!(o.orbit_truth, OrbitClass::NoTouchdown);
    }
    p.advance_to(t_contact + 2e-4).unwrap();
    assert!(
        p.outputs().in_contact,
        "contact expected just after {t_contact} s"
    );
}

#[test]
fn energy_is_conserved_through_impacts_without_friction_and_damping() {
    let params = PlantParams {
        unbalance: 1e-5,
        initial_speed: 100.0,
        friction_coefficient: 0.0,
        restitution: 1.0,
        support_damping: 0.0,
        rotor_drag_coefficient: 0.0,
        race_viscous_drag: 0.0,
        race_load_drag_coefficient: 0.0,
        initial_vx: 0.02,
        rel_tol: 1e-10,
        abs_tol: 1e-13,
        ..Default::default()
    };
    let scale = params.rotor_mass * params.gravity * params.clearance;
    let mut p = Plant::new(params).unwrap();
    let e0 = p.mechanical_energy();
    let mut impacts = 0;
    let mut was = false;
    let mut worst: f64 = 0.0;
    run(&mut p, 0.2, 1e-4, |p| {
        let o = p.outputs();
        if o.in_contact && !was {
            impacts += 1;
        }
        was = o.in_contact;
        worst = worst.max((p.mechanical_energy() - e0).abs());
    });
    assert!(impacts >= 5, "only {impacts} impacts");
    assert!(
        worst < 1e-4 * scale,
        "energy drift {worst} J vs m g c = {scale} J"
    );
}

#[test]
fn impact_rebounds_with_the_restitution_ratio() {
    for cr in [0.9, 0.7, 0.5] {
        let v_in = 0.05;
        let params = PlantParams {
            unbalance: 0.0,
            initial_speed: 0.0,
            friction_coefficient: 0.0,
            gravity: 0.0,
            rigid_support: true,
            restitution: cr,
            initial_y: -2.4e-4,
            initial_vy: -v_in,
            rel_tol: 1e-9,
            abs_tol: 1e-12,
            ..Default::default()
        };
        let mut p = Plant::new(params).unwrap();
        let mut touched = false;
        let mut t = 0.0;
        loop {
            t += 1e-6;
            p.advance_to(t).unwrap();
            let o = p.outputs();
            touched |= o.in_contact;
            if touched && !o.in_contact {
                let ratio = o.vy / v_in;
                assert!((ratio - cr).abs() < 0.02 * cr, "c_r {cr}: ratio {ratio}");
                break;
            }
            assert!(t < 0.01, "no rebound");
        }
    }
}

#[test]
fn friction_spins_up_a_free_race_and_slip_vanishes() {
    let params = PlantParams::default();
    let (r, c) = (params.journal_radius, params.clearance);
    let mut p = Plant::new(params).unwrap();
    p.advance_to(0.005).unwrap();
    assert!(p.outputs().inner_race_speed.abs() < 1.0);
    p.advance_to(0.4).unwrap();
    let o = p.outputs();
    let rolling = o.speed * r / (r + o.effective_clearance);
    assert!(
        (o.inner_race_speed - rolling).abs() < 0.01 * rolling,
        "race {} rad/s vs rolling {rolling} rad/s",
        o.inner_race_speed
    );
    assert!(o.slip_velocity.abs() < 0.02, "slip {} m/s", o.slip_velocity);
    assert!(o.x_true.hypot(o.y_true) > 0.9 * c);
}

#[test]
fn seized_race_with_high_friction_whirls_backward() {
    let params = PlantParams {
        race_seized: true,
        friction_coefficient: 0.4,
        ..Default::default()
    };
    let mut p = Plant::new(params).unwrap();
    // In communication steps of 1 ms: the whip drives the housing into its stop, where the
    // steps are short, and one call of 0.3 s would pass the work bound.
    for k in 1..=300 {
        p.advance_to(k as f64 * 1e-3).unwrap();
    }
    let o = p.outputs();
    assert_eq!(o.inner_race_speed, 0.0);
    assert_eq!(o.orbit_truth, OrbitClass::FullRub, "{:?}", p.window_stats());
    assert!(
        o.contact_angle_travel < -10.0 * std::f64::consts::TAU,
        "travel {} rad",
        o.contact_angle_travel
    );
}

#[test]
fn amb_force_levitates_the_rotor() {
    let params = PlantParams {
        unbalance: 0.0,
        ..Default::default()
    };
    let w = params.rotor_mass * params.gravity;
    let mut p = Plant::new(params).unwrap();
    p.set_amb_force(0.0, w);
    p.advance_to(0.1).unwrap();
    let o = p.outputs();
    assert!(o.y_true.abs() < 1e-12 && !o.in_contact);
    assert_eq!(o.orbit_truth, OrbitClass::NoTouchdown);
}

#[test]
fn noise_is_deterministic_and_snapshot_is_complete() {
    let params = PlantParams {
        sensor_noise_std: 1e-6,
        noise_seed: 42,
        ..Default::default()
    };
    let mut a = Plant::new(params.clone()).unwrap();
    let mut b = Plant::new(params).unwrap();
    a.advance_to(0.02).unwrap();
    b.advance_to(0.02).unwrap();
    assert_eq!(a.outputs(), b.outputs());
    let o = a.outputs();
    assert!(o.x != o.x_true && (o.x - o.x_true).abs() < 1e-5);
    let snap = a.clone();
    a.advance_to(0.05).unwrap();
    let mut c = snap.clone();
    c.advance_to(0.05).unwrap();
    assert_eq!(a.outputs(), c.outputs());
    // Serialised snapshot restores as well.
    let s = serde_json::to_string(&snap).unwrap();
    let mut d: Plant = serde_json::from_str(&s).unwrap();
    d.advance_to(0.05).unwrap();
    assert_eq!(a.outputs(), d.outputs());
}

#[test]
fn time_handling_errors_say_what_happened() {
    let mut p = Plant::new(PlantParams::default()).unwrap();
    p.advance_to(0.01).unwrap();
    assert_eq!(p.time(), 0.01);
    let e = p.advance_to(0.005).unwrap_err();
    assert!(matches!(e, PlantError::TimeBackwards { .. }));
    let s = e.to_string();
    assert!(s.contains("0.005") && s.contains("0.01"), "{s}");
    assert!(p.advance_to(f64::NAN).is_err());
    p.set_amb_force(f64::INFINITY, 0.0);
    let e = p.advance_to(0.02).unwrap_err();
    assert!(e.to_string().contains("amb_force_x"), "{e}");
}

#[test]
fn race_seizes_at_the_given_time() {
    let params = PlantParams {
        race_seize_time: 0.1,
        ..Default::default()
    };
    let mut p = Plant::new(params).unwrap();
    p.advance_to(0.09).unwrap();
    assert!(!p.race_locked() && p.outputs().inner_race_speed > 100.0);
    p.advance_to(0.11).unwrap();
    assert!(p.race_locked());
    assert_eq!(p.outputs().inner_race_speed, 0.0);
}

#[test]
fn heating_shrinks_the_clearance() {
    let params = PlantParams {
        race_seized: true,
        friction_coefficient: 0.3,
        ..Default::default()
    };
    let c = params.clearance;
    let mut p = Plant::new(params).unwrap();
    p.advance_to(0.1).unwrap();
    let o = p.outputs();
    assert!(o.tdb_temperature > 293.15 + 1.0, "{}", o.tdb_temperature);
    assert!(o.rotor_temperature > 293.15);
    assert!(o.effective_clearance < c);
}

#[test]
fn constant_speed_drive_holds_the_spin_and_growth_switch_works() {
    let params = PlantParams {
        constant_speed: true,
        race_seized: true,
        friction_coefficient: 0.2,
        thermal_growth: false,
        ..Default::default()
    };
    let (w0, c) = (params.initial_speed, params.clearance);
    let mut p = Plant::new(params).unwrap();
    p.advance_to(0.2).unwrap();
    let o = p.outputs();
    assert_eq!(o.speed, w0);
    assert!(
        o.tdb_temperature > 294.0,
        "sliding contact must heat the race"
    );
    assert_eq!(o.effective_clearance, c);
}

#[test]
fn an_input_change_at_a_communication_point_acts_exactly_from_that_point() {
    // Free fall from the centre without unbalance, then an AMB force lifting at 2 g from
    // t_k = 4.05 ms (inside an integrator step when the dense output reads the points): the
    // rotor centre follows the two parabolas joined at t_k to rounding. A force that acted
    // from the start of the step covering t_k, or only from the next step, would be 1e-9 m off
    // or more.
    let params = PlantParams {
        unbalance: 0.0,
        ..Default::default()
    };
    let (g, m) = (params.gravity, params.rotor_mass);
    let t_k = 4.05e-3;
    let lift = 3.0 * m * g;
    let exact = |t: f64| {
        if t <= t_k {
            -0.5 * g * t * t
        } else {
            let (y_k, v_k, s) = (-0.5 * g * t_k * t_k, -g * t_k, t - t_k);
            y_k + v_k * s + 0.5 * (lift / m - g) * s * s
        }
    };
    for dense_output in [true, false] {
        let mut p = Plant::new(PlantParams {
            dense_output,
            ..params.clone()
        })
        .unwrap();
        let mut went_past = false;
        for k in 1..=120 {
            let t = k as f64 * 1e-4 - 5e-5;
            if (p.time() - t_k).abs() < 1e-12 {
                went_past |= p.integration_time() > p.time();
                p.set_amb_force(0.0, lift);
            }
            p.advance_to(t).unwrap();
            let o = p.outputs();
            assert!(!o.in_contact);
            assert!(
                (o.y_true - exact(t)).abs() < 1e-13,
                "dense_output {dense_output}, t {t}: y {} expected {}",
                o.y_true,
                exact(t)
            );
        }
        assert_eq!(went_past, dense_output, "a step was pending at t_k");
    }
}

/// A hard drop onto a soft support with a close stop: frictionless, elastic contact, no
/// support or stop damping.
fn stop_drop(support_travel: f64) -> PlantParams {
    PlantParams {
        unbalance: 1e-5,
        initial_speed: 100.0,
        friction_coefficient: 0.0,
        restitution: 1.0,
        support_stiffness: 1e6,
        support_damping: 0.0,
        support_travel,
        support_stop_stiffness: 1e9,
        support_stop_damping: 0.0,
        rotor_drag_coefficient: 0.0,
        race_viscous_drag: 0.0,
        race_load_drag_coefficient: 0.0,
        initial_vx: 0.05,
        initial_vy: -0.3,
        rel_tol: 1e-10,
        abs_tol: 1e-13,
        ..Default::default()
    }
}

/// The largest housing travel of a 0.1 s run, and the worst energy drift of it.
fn travel_and_drift(params: PlantParams) -> (f64, f64) {
    let mut p = Plant::new(params).unwrap();
    let e0 = p.mechanical_energy();
    let (mut travel, mut drift): (f64, f64) = (0.0, 0.0);
    run(&mut p, 0.1, 1e-5, |p| {
        let o = p.outputs();
        travel = travel.max(o.tdb_x.hypot(o.tdb_y));
        drift = drift.max((p.mechanical_energy() - e0).abs());
    });
    (travel, drift)
}

#[test]
fn a_drop_into_the_housing_stop_stays_bounded_and_keeps_its_energy() {
    let s = 2e-5;
    let params = stop_drop(s);
    let scale = params.rotor_mass * params.gravity * params.clearance;
    // Without the stop the housing goes far beyond it …
    let (free, _) = travel_and_drift(stop_drop(1.0));
    assert!(
        free > 5.0 * s,
        "the drop must drive the housing beyond {s} m: {free} m"
    );
    // … with it, it stays at the stop, indenting it by little more than the rotor's kinetic
    // energy allows, and the stop's spring keeps the energy balance closed.
    let (travel, drift) = travel_and_drift(params.clone());
    let v2 = 0.05f64.powi(2) + 0.3f64.powi(2);
    let bound = s + (params.rotor_mass * v2 / params.support_stop_stiffness).sqrt();
    assert!(travel > s, "the housing must reach its stop: {travel} m");
    assert!(travel < bound, "travel {travel} m beyond {bound} m");
    assert!(
        drift < 1e-4 * scale,
        "energy drift {drift} J vs m g c = {scale} J"
    );
    // With damping the stop takes energy out, never puts any in.
    let mut p = Plant::new(PlantParams {
        support_stop_damping: 2e4,
        ..params
    })
    .unwrap();
    let mut last = p.mechanical_energy();
    let mut stop_hits = 0;
    run(&mut p, 0.1, 1e-5, |p| {
        let e = p.mechanical_energy();
        assert!(e <= last + 1e-7 * scale, "energy rose by {} J", e - last);
        last = e;
        stop_hits = p.validity_excursion(rotor_dynamics::validity::STOP).count;
    });
    assert!(stop_hits >= 1);
}
