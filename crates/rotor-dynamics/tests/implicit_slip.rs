//! The slip's implicit steps (`implicit_slip`, `docs/model.md`, section "Stiff slip") against
//! the all-explicit integration of the same equations: a scripted load ramp that takes a
//! rolling race into sliding and back, the study's full-rub corner, and the saved state across
//! a change of method.

use rotor_dynamics::{Outputs, Plant, PlantParams};

/// Communication step \[s\].
const STEP: f64 = 1e-4;
/// Press, ease, press: the AMB force (down is negative) of the three phases \[N\]. Pressed,
/// the friction can carry 440 N; eased, 59 N.
const PRESS: f64 = -1000.0;
const EASE: f64 = -50.0;

/// The reference machine spinning at a constant 1250 rad/s at the bottom of the bore on its
/// light race, rolling, with a race drag that needs 100 N of friction to keep it rolling.
fn ramp_params() -> PlantParams {
    let p = PlantParams::default();
    let spin = 1250.0;
    let race_radius = p.journal_radius + p.clearance;
    PlantParams {
        friction_coefficient: 0.4,
        race_viscous_drag: 1e-3,
        constant_speed: true,
        unbalance: 1e-7,
        initial_speed: spin,
        initial_y: -0.999 * p.clearance,
        initial_race_speed: spin * p.journal_radius / race_radius,
        ..p
    }
}

/// The AMB force at time `t`: pressed down to 20 ms, eased (the friction can no longer drive
/// the race against its drag: it slides) by 25 ms and to 45 ms, pressed again by 50 ms.
fn amb_force(t: f64) -> f64 {
    let ramp = |t0: f64, a: f64, b: f64| a + (b - a) * ((t - t0) / 5e-3).clamp(0.0, 1.0);
    if t < 0.045 {
        ramp(0.02, PRESS, EASE)
    } else {
        ramp(0.045, EASE, PRESS)
    }
}

/// The ramp to `t_end` with the tolerances scaled by `scale`; every point's outputs and the
/// additive steps taken by each point.
fn ramp(implicit: bool, scale: f64, t_end: f64) -> (Vec<Outputs>, Vec<u64>) {
    let p = ramp_params();
    let mut plant = Plant::new(PlantParams {
        implicit_slip: implicit,
        rel_tol: p.rel_tol * scale,
        abs_tol: p.abs_tol * scale,
        ..p
    })
    .unwrap();
    let n = (t_end / STEP).round() as usize;
    let (mut out, mut additive) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 1..=n {
        plant.set_amb_force(0.0, amb_force((i - 1) as f64 * STEP));
        plant.advance_to(i as f64 * STEP).unwrap();
        out.push(plant.outputs());
        additive.push(plant.step_stats().additive);
    }
    (out, additive)
}

fn at(t: f64) -> usize {
    (t / STEP).round() as usize - 1
}

#[test]
fn rolling_sliding_rolling_on_a_load_ramp_follows_the_explicit_integration() {
    let t_end = 0.07;
    let (a, additive) = ramp(true, 1.0, t_end);
    let v0 = PlantParams::default().friction_regularization_velocity;
    // Rolling while pressed, sliding while eased, rolling again once pressed.
    for (t, rolling) in [(0.019, true), (0.04, false), (0.065, true)] {
        let slip = a[at(t)].slip_velocity.abs();
        assert_eq!(slip < v0, rolling, "t = {t} s: slip {slip} m/s");
        assert!(a[at(t)].in_contact, "t = {t} s");
    }
    // The rolling phases are stepped implicitly (the slip relaxes in microseconds under the
    // pressed load), the eased one, sliding with spells of sticking, mostly explicitly.
    let count = |t0: f64, t1: f64| additive[at(t1)] - additive[at(t0)];
    let (pressed, eased, again) = (
        count(0.005, 0.019),
        count(0.026, 0.044),
        count(0.051, 0.065),
    );
    assert!(
        pressed > 20 && again > 20,
        "pressed {pressed}, again {again}"
    );
    assert!(eased * 2 < pressed, "eased {eased}, pressed {pressed}");
    // Against the explicit integration at a hundredth of the tolerances: the implicit one is
    // close to it and converges to it with the tolerance (a tenth of the tolerances: at least
    // three times closer; a wrong linearisation or tableau converges to something else, or
    // not at all).
    let (reference, _) = ramp(false, 0.01, t_end);
    let (explicit, _) = ramp(false, 1.0, t_end);
    let (tighter, _) = ramp(true, 0.1, t_end);
    let distance = |x: &[Outputs]| {
        let mut d = [0.0f64; 2];
        for (p, q) in x.iter().zip(&reference) {
            d[0] = d[0].max((p.x_true - q.x_true).hypot(p.y_true - q.y_true));
            d[1] = d[1].max((p.inner_race_speed - q.inner_race_speed).abs());
        }
        d
    };
    let (d, de, dt) = (distance(&a), distance(&explicit), distance(&tighter));
    let c = PlantParams::default().clearance;
    // The orbit within a thousandth of the clearance; the race speed within 0.4 % (at the
    // changes between sticking and sliding it changes by up to 2e5 rad/s², and 5 rad/s is a
    // shift of such a change by 25 us).
    assert!(
        d[0] < 1e-3 * c && d[1] < 5.0,
        "implicit {d:?}, explicit {de:?}"
    );
    assert!(
        dt[0] < d[0] / 3.0 && dt[1] < d[1] / 3.0,
        "tighter {dt:?}, default {d:?}"
    );
}

#[test]
fn the_study_full_rub_corner_takes_a_twentieth_of_the_explicit_steps() {
    // The reference machine on its light race at friction 0.8 and 100 um of unbalance whirls
    // at the wall under kilonewtons; the explicit integration is held at its stability limit.
    let params = PlantParams {
        friction_coefficient: 0.8,
        unbalance: 100e-6,
        ..PlantParams::default()
    };
    let steps = |implicit: bool| {
        let mut plant = Plant::new(PlantParams {
            implicit_slip: implicit,
            ..params.clone()
        })
        .unwrap();
        for i in 1..=150 {
            plant.advance_to(i as f64 * 1e-3).unwrap();
        }
        let s = plant.step_stats();
        (s.accepted + s.rejected, s.additive, plant.outputs())
    };
    let (implicit, additive, a) = steps(true);
    let (explicit, none, b) = steps(false);
    assert_eq!(none, 0);
    assert!(additive > implicit / 2, "{additive} of {implicit}");
    assert!(20 * implicit < explicit, "{implicit} vs {explicit}");
    assert_eq!(
        (a.orbit_truth, b.orbit_truth),
        (b.orbit_truth, b.orbit_truth)
    );
    assert_eq!(a.orbit_truth.code(), 3, "full rub");
}

#[test]
fn a_restored_plant_continues_bit_for_bit_across_a_change_of_method() {
    // Saved at every point from sliding into rolling (the explicit steps give way to implicit
    // ones) and restored, it continues as the original through the next 3 ms.
    let p = ramp_params();
    let mut plant = Plant::new(p).unwrap();
    let advance = |plant: &mut Plant, i: usize| {
        plant.set_amb_force(0.0, amb_force((i - 1) as f64 * STEP));
        plant.advance_to(i as f64 * STEP).unwrap();
    };
    for i in 1..at(0.0455) {
        advance(&mut plant, i);
    }
    let first = plant.step_stats().additive;
    for i in at(0.0455)..at(0.0495) {
        advance(&mut plant, i);
        let mut original = plant.clone();
        let mut restored: Plant =
            serde_json::from_value(serde_json::to_value(&plant).unwrap()).unwrap();
        restored.check_restored().unwrap();
        for k in i + 1..i + 30 {
            advance(&mut original, k);
            advance(&mut restored, k);
            assert_eq!(
                serde_json::to_string(&restored).unwrap(),
                serde_json::to_string(&original).unwrap(),
                "saved at point {i}, compared at {k}"
            );
            assert_eq!(restored.outputs(), original.outputs());
        }
    }
    assert!(
        plant.step_stats().additive > first,
        "the method changed in the window"
    );
}
