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

/// Rotor centres of `params` at 0.1 ms communication points up to `t_end`, with the orbit
/// truth there.
fn centres(params: PlantParams, t_end: f64) -> Vec<(f64, f64, OrbitClass)> {
    let mut plant = Plant::new(params).unwrap();
    let n = (t_end / 1e-4).round() as usize;
    (1..=n)
        .map(|i| {
            plant.advance_to(i as f64 * 1e-4).unwrap();
            let o = plant.outputs();
            (o.x_true, o.y_true, o.orbit_truth)
        })
        .collect()
}

/// Largest distance between the rotor centres of two runs.
fn largest_distance(a: &[(f64, f64, OrbitClass)], b: &[(f64, f64, OrbitClass)]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a.0 - b.0).hypot(a.1 - b.1))
        .fold(0.0, f64::max)
}

#[test]
fn the_dense_output_agrees_with_stepping_to_every_point_within_the_tolerance() {
    // Over the first impacts (20 ms) the dense-output run is as far from the run that ends a
    // step on every point as that run is from itself at a tenth of the tolerances (three
    // times, or ten abs_tol when that is more); afterwards the chaotic responses part, and the
    // orbit truth agrees at 99 % of the points over the whole scenario.
    for sc in scenarios::all() {
        let params: PlantParams = sc.params();
        let land = PlantParams {
            dense_output: false,
            ..params.clone()
        };
        let tight = PlantParams {
            rel_tol: params.rel_tol / 10.0,
            abs_tol: params.abs_tol / 10.0,
            ..land.clone()
        };
        let first_impacts = 0.02;
        let reference = centres(land.clone(), first_impacts);
        let own = largest_distance(&reference, &centres(tight, first_impacts));
        let dense = largest_distance(&reference, &centres(params.clone(), first_impacts));
        let allowed = (3.0 * own).max(10.0 * params.abs_tol);
        assert!(
            dense <= allowed,
            "{}: dense output {dense:e} m from stepping to every point, allowed {allowed:e} m \
             (the tolerance's own {own:e} m)",
            sc.name
        );
        let (a, b) = (centres(params, sc.stop_time), centres(land, sc.stop_time));
        let agree = a.iter().zip(&b).filter(|(a, b)| a.2 == b.2).count();
        let share = agree as f64 / a.len() as f64;
        assert!(share >= 0.99, "{}: truth agrees at {share}", sc.name);
    }
}

/// No reference scenario comes within 10 times of the default work bound
/// (`max_steps_per_communication_step`), even at a 10 ms communication step; each
/// communication step's work is counted in integrator steps (accepted plus rejected).
#[test]
fn every_scenario_stays_ten_times_below_the_work_bound_at_10_ms() {
    let bound = u64::from(PlantParams::default().max_steps_per_communication_step);
    for sc in scenarios::all() {
        let mut plant = Plant::new(sc.params()).unwrap();
        let dt = 1e-2;
        let n = (sc.stop_time / dt).round() as usize;
        let (mut most, mut before) = (0, 0);
        for i in 1..=n {
            plant
                .advance_to(i as f64 * dt)
                .unwrap_or_else(|e| panic!("{}: {e}", sc.name));
            let s = plant.step_stats();
            most = most.max(s.accepted + s.rejected - before);
            before = s.accepted + s.rejected;
        }
        assert!(most > 0, "{}", sc.name);
        assert!(
            10 * most <= bound,
            "{}: {most} integrator steps in one 10 ms communication step, within 10 times of the bound {bound}",
            sc.name
        );
    }
}
