//! Every reference scenario is a valid plant and shows its documented responses in
//! `orbit_truth`.

use fixtures::scenarios;
use rotor_dynamics::{OrbitClass, Plant, PlantParams};

#[test]
fn each_scenario_shows_its_expected_responses() {
    for sc in scenarios::all() {
        let mut plant = Plant::new(sc.params()).unwrap();
        let dt = 1e-3;
        let n = (sc.stop_time / dt).round() as usize;
        let mut truth: Vec<(f64, OrbitClass)> = Vec::with_capacity(n);
        for i in 1..=n {
            let t = i as f64 * dt;
            plant
                .advance_to(t)
                .unwrap_or_else(|e| panic!("{}: {e}", sc.name));
            truth.push((t, plant.outputs().orbit_truth));
        }
        for span in &sc.expected {
            let inside: Vec<_> = truth
                .iter()
                .filter(|(t, _)| *t >= span.from && *t <= span.to)
                .collect();
            let hits = inside.iter().filter(|(_, c)| *c == span.response).count();
            let share = hits as f64 / inside.len() as f64;
            assert!(
                share >= 0.9,
                "{}: {} expected in [{}, {}] s but only {:.0} % of the samples show it",
                sc.name,
                span.response,
                span.from,
                span.to,
                share * 100.0
            );
        }
    }
}

#[test]
fn every_scenario_is_a_valid_plant_for_its_identifier_clearance() {
    for sc in scenarios::all() {
        let params: PlantParams = sc.params();
        params
            .validate()
            .unwrap_or_else(|e| panic!("{}: {e}", sc.name));
        assert_eq!(sc.identifier_clearance, params.clearance, "{}", sc.name);
    }
}
