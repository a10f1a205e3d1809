//! Decision tests on the RotorTdb reference scenarios, through the library: the plant
//! (`rotor-dynamics`) is sampled at 10 kHz, its sensor signals pushed into the detector, and
//! the reported class compared with the plant's own `orbit_truth`.
//!
//! Two figures per scenario: the share of samples after the first window where the class
//! equals the truth, and the same share leaving out the samples around every change of the
//! truth — from one truth window before it (the truth is decided over a trailing window of its
//! own, so it changes late) to one analysis window after it (the identifier cannot report a
//! response before a window of it has been seen).

use orbit_id::{Detector, Settings};
use rotor_dynamics::{Plant, scenarios};

const FS: f64 = 10e3;

struct Score {
    after_first_window: f64,
    outside_transitions: f64,
}

fn score(name: &str) -> Score {
    let sc = scenarios::by_name(name).expect("scenario exists");
    let truth_window = sc.params.truth_window;
    let mut plant = Plant::new(sc.params.clone()).expect("valid scenario");
    let settings = Settings::derived(sc.identifier_clearance, FS);
    let window = settings.window_len as f64 / FS;
    let mut det = Detector::new(settings).unwrap();
    let n = (sc.stop_time * FS).round() as usize;
    let mut trace = Vec::with_capacity(n);
    for k in 1..=n {
        let t = k as f64 / FS;
        plant.advance_to(t).unwrap();
        let o = plant.outputs();
        det.push(o.x, o.y);
        trace.push((t, o.orbit_truth, det.decision().class));
    }
    let changes: Vec<f64> = trace
        .windows(2)
        .filter(|w| w[0].1 != w[1].1)
        .map(|w| w[1].0)
        .collect();
    // Around a change both estimates lag: the truth by up to its trailing window, the
    // identifier by up to one analysis window.
    let near_change = |t: f64| {
        changes
            .iter()
            .any(|&c| t >= c - truth_window && t < c + window)
    };
    let share = |keep: &dyn Fn(f64) -> bool| {
        let kept: Vec<_> = trace.iter().filter(|(t, _, _)| keep(*t)).collect();
        kept.iter()
            .filter(|(_, truth, class)| truth == class)
            .count() as f64
            / kept.len() as f64
    };
    Score {
        after_first_window: share(&|t| t >= window),
        outside_transitions: share(&|t| t >= window && !near_change(t)),
    }
}

#[test]
fn every_reference_scenario_agrees_with_the_truth() {
    let mut failures = Vec::new();
    for name in scenarios::names() {
        let s = score(&name);
        println!(
            "{name}: {:.1} % after the first window, {:.1} % away from truth changes",
            100.0 * s.after_first_window,
            100.0 * s.outside_transitions
        );
        if s.outside_transitions < 0.99 || s.after_first_window < 0.93 {
            failures.push(name);
        }
    }
    assert!(failures.is_empty(), "below the floors: {failures:?}");
}
