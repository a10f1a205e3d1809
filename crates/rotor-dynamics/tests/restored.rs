//! The saved state of a plant: what evolves, and nothing derived from the parameters; a
//! restored plant continues bit for bit, and one whose bytes were altered is refused.

use rotor_dynamics::{Plant, PlantParams, RestoreError, SNAPSHOT_FORMAT};
use serde_json::{Value, json};

/// A drop with sensor noise and unbalance whose race seizes at 40 ms.
fn params() -> PlantParams {
    PlantParams {
        sensor_noise_std: 1e-6,
        noise_seed: 3,
        unbalance: 5e-6,
        race_seize_time: 0.04,
        ..Default::default()
    }
}

fn running(t: f64) -> Plant {
    let mut plant = Plant::new(params()).unwrap();
    plant.set_amb_force(1.0, -2.0);
    plant.advance_to(t).unwrap();
    plant
}

fn keys(v: &Value) -> Vec<&str> {
    let mut k: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    k.sort_unstable();
    k
}

#[test]
fn the_saved_state_is_the_parameters_and_what_evolves() {
    let saved = serde_json::to_value(running(0.01)).unwrap();
    assert_eq!(keys(&saved), ["format", "params", "state"]);
    assert_eq!(saved["format"], json!(SNAPSHOT_FORMAT));
    assert_eq!(saved["params"], serde_json::to_value(params()).unwrap());
    let state = &saved["state"];
    assert_eq!(
        keys(state),
        [
            "angle", "disc", "inputs", "noise_x", "noise_y", "pending", "rng", "stepper", "truth",
            "validity"
        ]
    );
    assert_eq!(keys(&state["stepper"]), ["err_old", "h", "stats", "t", "y"]);
    assert_eq!(keys(&state["truth"]), ["bins", "current"]);
    assert_eq!(keys(&state["validity"]), ["excursions", "now", "since"]);
    // The first call ends a step on its time (the inputs changed); the next reads its time
    // from a step that goes past it, and that step is saved with the control at its start.
    assert_eq!(state["pending"], Value::Null);
    let mut plant = running(0.01);
    plant.advance_to(0.0101).unwrap();
    assert!(plant.integration_time() > plant.time());
    let saved = serde_json::to_value(&plant).unwrap();
    let pending = &saved["state"]["pending"];
    assert_eq!(keys(pending), ["control", "step", "t", "y"]);
    assert_eq!(keys(&pending["step"]), ["h", "r", "t0"]);
    assert_eq!(keys(&pending["control"]), ["err_old", "h"]);
}

/// Steps `plant` by 0.1 ms to `t_end`, changing the AMB force at the times in `changes`; gives
/// the plant after each step.
fn steps(plant: &mut Plant, t_end: f64, changes: &[(f64, [f64; 2])]) -> Vec<Plant> {
    let mut seen = Vec::new();
    let mut k = (plant.time() / 1e-4).round() as u32;
    while plant.time() < t_end {
        k += 1;
        let t = k as f64 * 1e-4;
        for (at, [fx, fy]) in changes {
            if (plant.time() - at).abs() < 1e-9 {
                plant.set_amb_force(*fx, *fy);
            }
        }
        plant.advance_to(t).unwrap();
        seen.push(plant.clone());
    }
    seen
}

#[test]
fn a_restored_plant_with_a_step_pending_continues_bit_for_bit() {
    // At 0.1 ms communication steps, saved at every point: with a step pending or not, the
    // restored plant continues as the original, also when the inputs change just after.
    let changes = [(0.0153, [40.0, 0.0]), (0.0207, [0.0, 0.0])];
    let mut plant = running(0.0);
    let mut pending = 0;
    for saved in steps(&mut plant, 0.03, &[]) {
        pending += u32::from(saved.integration_time() > saved.time());
        let mut original = saved.clone();
        let mut restored: Plant =
            serde_json::from_value(serde_json::to_value(&saved).unwrap()).unwrap();
        restored.check_restored().unwrap();
        assert_eq!(restored.outputs(), original.outputs());
        let t_end = saved.time() + 2e-3;
        let a = steps(&mut original, t_end, &changes);
        let b = steps(&mut restored, t_end, &changes);
        // The outputs and the saved state at every point (the stages a restored plant has not
        // evaluated again yet are not part of either).
        let seen = |p: &[Plant]| -> Vec<_> {
            p.iter()
                .map(|p| {
                    (
                        format!("{:?}", p.outputs()),
                        serde_json::to_string(p).unwrap(),
                    )
                })
                .collect()
        };
        assert!(seen(&a) == seen(&b), "restored at {} s", saved.time());
    }
    assert!(pending > 200, "steps pending at {pending} of 300 points");
}

#[test]
fn a_restored_plant_continues_bit_for_bit() {
    for t in [0.0, 0.012, 0.04] {
        let mut original = running(t);
        let mut restored: Plant =
            serde_json::from_value(serde_json::to_value(&original).unwrap()).unwrap();
        restored.check_restored().unwrap();
        assert_eq!(restored.outputs(), original.outputs(), "t = {t}");
        // Through the seizure and many contacts; after the first step even the stages the
        // restored plant evaluated again are the same bits.
        for k in 1..=60 {
            let t_next = t + k as f64 * 1e-3;
            original.advance_to(t_next).unwrap();
            restored.advance_to(t_next).unwrap();
            assert_eq!(restored, original, "from {t} s to {t_next} s");
        }
        assert!(original.race_locked());
    }
}

#[test]
fn another_snapshot_format_is_refused() {
    let mut saved = serde_json::to_value(running(0.01)).unwrap();
    saved["format"] = json!(1);
    let e = serde_json::from_value::<Plant>(saved).unwrap_err();
    assert!(
        e.to_string().contains(&format!(
            "plant snapshot format 1 is not supported, expected {SNAPSHOT_FORMAT}"
        )),
        "{e}"
    );
}

/// The saved plant with `alter` applied, decoded (it must decode) and checked.
fn check_altered(alter: impl FnOnce(&mut Value)) -> Result<(), RestoreError> {
    let mut saved = serde_json::to_value(running(0.01)).unwrap();
    alter(&mut saved);
    let plant: Plant = serde_json::from_value(saved).expect("decodes");
    plant.check_restored()
}

fn refused_state(alter: impl FnOnce(&mut Value)) -> (&'static str, String) {
    match check_altered(alter) {
        Err(e @ RestoreError::State { name, .. }) => (name, e.to_string()),
        other => panic!("expected a refused state, got {other:?}"),
    }
}

#[test]
fn an_altered_state_is_refused_with_what_does_not_fit() {
    assert_eq!(check_altered(|_| {}), Ok(()));
    // Parameters: the plant's own validation names the parameter.
    let e = check_altered(|s| s["params"]["initial_y"] = json!(-3e-4)).unwrap_err();
    assert!(
        matches!(&e, RestoreError::Params(p) if p.name == "initial_x"),
        "{e}"
    );
    assert!(e.to_string().contains("clearance"), "{e}");
    let (name, message) = refused_state(|s| s["state"]["stepper"]["t"] = json!(-1.0));
    assert_eq!(name, "t");
    assert!(
        message.contains("-1") && message.contains(">= 0 s"),
        "{message}"
    );
    let (name, _) = refused_state(|s| s["state"]["stepper"]["h"] = json!(0.0));
    assert_eq!(name, "proposed step");
    let (name, _) = refused_state(|s| s["state"]["disc"]["impact_velocity"] = json!(1e-9));
    assert_eq!(name, "impact velocity");
    // The race is free until its seizure at 40 ms: locked at 10 ms it belongs to another
    // plant; seized from the start, it must be locked.
    let (name, message) = refused_state(|s| s["state"]["disc"]["race_locked"] = json!(true));
    assert_eq!(name, "race locked");
    assert!(message.contains("race_seize_time = 0.04"), "{message}");
    let (name, _) = refused_state(|s| s["params"]["race_seized"] = json!(true));
    assert_eq!(name, "race locked");
    let (name, _) = refused_state(|s| {
        s["params"]["race_seized"] = json!(true);
        s["state"]["disc"]["race_locked"] = json!(true);
    });
    assert_eq!(name, "inner_race_speed");
    // Bins of the 0.1 s truth window read as those of a 1 s one: the newest lies after the
    // time.
    let (name, _) = refused_state(|s| s["params"]["truth_window"] = json!(1.0));
    assert_eq!(name, "truth window bin");
    // A validity bit no reason has.
    let (name, _) = refused_state(|s| s["state"]["validity"]["since"] = json!(8));
    assert_eq!(name, "validity since");
}

#[test]
fn a_restored_plant_continues_bit_for_bit_across_an_excursion() {
    use rotor_dynamics::validity::HERTZ;
    // A Hertz range that the drop's first impacts leave (about 1.5 kN at 8 ms): saved at
    // every 0.1 ms point from before the first impact to after the third, the restored plant
    // goes on as the original, its validity output and its excursions included.
    let limited = PlantParams {
        contact_load_limit: 300.0,
        ..params()
    };
    let mut plant = Plant::new(limited).unwrap();
    let mut seen_invalid = 0;
    for saved in steps(&mut plant, 0.02, &[]) {
        if saved.time() < 0.006 {
            continue;
        }
        seen_invalid += u32::from(saved.outputs().model_validity & HERTZ != 0);
        let mut original = saved.clone();
        let mut restored: Plant =
            serde_json::from_value(serde_json::to_value(&saved).unwrap()).unwrap();
        restored.check_restored().unwrap();
        assert_eq!(restored.outputs(), original.outputs());
        let t_end = saved.time() + 1e-3;
        let a = steps(&mut original, t_end, &[]);
        let b = steps(&mut restored, t_end, &[]);
        for (a, b) in a.iter().zip(&b) {
            assert_eq!(a.outputs(), b.outputs(), "restored at {} s", saved.time());
            assert_eq!(a.validity_excursion(HERTZ), b.validity_excursion(HERTZ));
            assert_eq!(
                serde_json::to_string(a).unwrap(),
                serde_json::to_string(b).unwrap()
            );
        }
    }
    assert!(
        seen_invalid > 3,
        "the run must leave the Hertz range ({seen_invalid} points)"
    );
    assert!(plant.validity_excursion(HERTZ).count >= 2);
}

#[test]
fn an_altered_pending_step_is_refused() {
    let mut plant = running(0.01);
    plant.advance_to(0.0101).unwrap();
    let check = |alter: &dyn Fn(&mut Value)| {
        let mut saved = serde_json::to_value(&plant).unwrap();
        alter(&mut saved);
        let restored: Plant = serde_json::from_value(saved).expect("decodes");
        match restored.check_restored() {
            Err(e @ RestoreError::State { name, .. }) => (name, e.to_string()),
            other => panic!("expected a refused state, got {other:?}"),
        }
    };
    let front = plant.integration_time();
    let (name, message) = check(&|s| s["state"]["pending"]["t"] = json!(front));
    assert_eq!(name, "t");
    assert!(message.contains("in the pending step"), "{message}");
    let (name, _) = check(&|s| s["state"]["pending"]["step"]["h"] = json!(-1e-4));
    assert_eq!(name, "pending step length");
    let (name, _) = check(&|s| s["state"]["pending"]["step"]["h"] = json!(1.0));
    assert_eq!(name, "pending step length");
    let (name, _) = check(&|s| s["state"]["pending"]["control"]["h"] = json!(0.0));
    assert_eq!(name, "proposed step");
    let (name, _) = check(&|s| s["state"]["pending"]["step"]["t0"] = json!(0.0102));
    assert_eq!(name, "t");
}
