//! The short analyses: the `touchdown` edge, the early classes and their snapshots.

use fixtures::synth::{self, Signal};
use orbit_class::OrbitClass;

use crate::settings::{STANDARD_GRAVITY, Settings};
use crate::{Decision, Detector};

const C: f64 = 0.25e-3;
const FS: f64 = 10e3;

/// A levitated rotor (a 0.1 c synchronous orbit) for `hold` s, then a free fall from the
/// centre that meets the bottom of the bore and rests there; returns the signal and the index
/// of the first sample in contact.
fn drop_onto_the_bottom(hold: f64, rest: f64) -> (Signal, usize) {
    let lev = synth::levitated(C, FS, hold, 0.1, 150.0);
    let (mut x, mut y) = (lev.x.clone(), lev.y.clone());
    let (x0, y0) = (*x.last().unwrap(), *y.last().unwrap());
    let mut k = 0usize;
    let contact = loop {
        let t = k as f64 / FS;
        let yk = y0 - 0.5 * STANDARD_GRAVITY * t * t;
        if x0.hypot(yk) >= C {
            break x.len();
        }
        x.push(x0);
        y.push(yk);
        k += 1;
    };
    let s = (C * C - x0 * x0).sqrt();
    for _ in 0..(rest * FS) as usize {
        x.push(x0);
        y.push(-s);
    }
    (
        Signal {
            x,
            y,
            sample_rate: FS,
        },
        contact,
    )
}

/// The decision after each sample.
fn decisions(sig: &Signal, s: &Settings) -> Vec<Decision> {
    let mut det = Detector::new(s.clone()).unwrap();
    sig.x
        .iter()
        .zip(&sig.y)
        .map(|(&x, &y)| {
            det.push(x, y);
            *det.decision()
        })
        .collect()
}

fn touchdown_series(sig: &Signal, s: &Settings) -> Vec<bool> {
    decisions(sig, s).iter().map(|d| d.touchdown).collect()
}

#[test]
fn touchdown_rises_at_the_first_contact_of_a_drop() {
    let s = Settings::derived(C, FS);
    for hold in [0.0005, 0.03, 0.2] {
        let (sig, contact) = drop_onto_the_bottom(hold, 0.3);
        let td = touchdown_series(&sig, &s);
        let first = td.iter().position(|&b| b).expect("touchdown");
        // Within 1 ms of the contact either way (the threshold sits 4 % inside the wall).
        let delay = (first as f64 - contact as f64) / FS;
        assert!(
            delay.abs() <= 1e-3,
            "hold {hold} s: touchdown {delay:e} s from contact"
        );
        assert!(
            td[first..].iter().all(|&b| b),
            "touchdown stays up while resting"
        );
    }
}

#[test]
fn touchdown_under_noise_is_late_by_its_averaging_only() {
    let s = Settings::derived(C, FS);
    let (mut sig, contact) = drop_onto_the_bottom(0.2, 0.3);
    synth::add_noise_snr(&mut sig, 10.0, 3);
    let td = touchdown_series(&sig, &s);
    let first = td.iter().position(|&b| b).expect("touchdown");
    let delay = (first as f64 - contact as f64) / FS;
    assert!(
        (-2e-3..=10e-3).contains(&delay),
        "touchdown {delay:e} s from contact"
    );
}

/// SNR 10 dB on c²/2 per axis (σ = 0.22 c), on orbits about a magnetic centre 0.15 c below
/// the bore centre. (An orbit reaching 0.5 c from the bore centre at this noise is taken by the
/// bore estimator itself for contact with a bore `bore_tolerance` smaller, and the
/// analyses report bouncing: a limit of the estimator, docs/model.md.)
#[test]
fn no_touchdown_on_a_levitated_rotor_at_10_db() {
    let s = Settings::derived(C, FS);
    for (seed, orbit) in [(1, 0.05), (2, 0.15), (3, 0.25)] {
        let mut sig = synth::levitated(C, FS, 2.0, orbit, 173.0);
        for v in &mut sig.y {
            *v -= 0.15 * C;
        }
        synth::add_noise(&mut sig, C * (0.5f64 / 10.0).sqrt(), seed);
        let td = touchdown_series(&sig, &s);
        assert!(
            !td.iter().any(|&b| b),
            "orbit {orbit} c: a false touchdown at sample {:?}",
            td.iter().position(|&b| b)
        );
    }
}

#[test]
fn a_window_without_contact_ends_the_touchdown() {
    let s = Settings::derived(C, FS);
    let (drop, _) = drop_onto_the_bottom(0.05, 0.1);
    let lift = drop.len();
    let sig = drop.then(&synth::levitated(C, FS, 0.3, 0.1, 150.0));
    let td = touchdown_series(&sig, &s);
    assert!(td[lift - 1]);
    // Held for a whole window (the first samples of the levitated orbit are its start
    // at 0.1 c, far from the wall), then released.
    let release = td[lift..].iter().position(|&b| !b).expect("released") + lift;
    let after = (release - lift) as f64;
    assert!(
        (after - s.window_len as f64).abs() <= 2.0,
        "released after {after} samples"
    );
    assert!(td[release..].iter().all(|&b| !b));
}

/// The class the detector reports after each sample.
fn classes(sig: &Signal, s: &Settings) -> Vec<OrbitClass> {
    decisions(sig, s).iter().map(|d| d.class).collect()
}

#[test]
fn a_full_rub_is_reported_within_a_turn_and_the_single_window_waits() {
    let mut s = Settings::derived(C, FS);
    for whirl in [-700.0, 120.0] {
        let sig = synth::full_rub(C, FS, 0.3, whirl, 1.02);
        let cl = classes(&sig, &s);
        let first = cl.iter().position(|&c| c == OrbitClass::FullRub).unwrap();
        let turn = FS / f64::abs(whirl);
        assert!(
            (first as f64) <= 0.9 * turn + 10.0,
            "whirl {whirl} Hz: full rub after {first} samples, a turn is {turn}"
        );
        assert!(cl[first..].iter().all(|&c| c == OrbitClass::FullRub));
    }
    s.early_decision = false;
    let sig = synth::full_rub(C, FS, 0.3, -700.0, 1.02);
    let cl = classes(&sig, &s);
    let first = cl.iter().position(|&c| c == OrbitClass::FullRub).unwrap();
    assert!(
        first >= s.window_len - 1,
        "single window: after {first} samples"
    );
}

#[test]
fn a_swing_is_reported_after_half_a_period_and_bouncing_at_the_first_impact() {
    let s = Settings::derived(C, FS);
    let period = FS / s.pendulum_frequency;
    let sig = synth::pendulum(C, FS, 0.4, 0.5, 0.95 * s.pendulum_frequency);
    let cl = classes(&sig, &s);
    let first = cl.iter().position(|&c| c == OrbitClass::Pendulum).unwrap();
    assert!(
        (first as f64) <= 0.5 * period + 10.0,
        "pendulum after {first} samples"
    );
    assert!(cl[first..].iter().all(|&c| c == OrbitClass::Pendulum));
    // Levitated for 5 ms, then bouncing from the bottom: the first contact is an impact.
    let bounce =
        synth::levitated(C, FS, 0.005, 0.05, 150.0).then(&synth::bouncing(C, FS, 0.4, 0.5, 4));
    let cl = classes(&bounce, &s);
    let first = cl
        .iter()
        .position(|&c| c == OrbitClass::RubBouncing)
        .unwrap();
    assert!((50..=52).contains(&first), "bouncing after {first} samples");
    assert!(cl[first..].iter().all(|&c| c == OrbitClass::RubBouncing));
}

/// A snapshot taken anywhere in a short analysis (in a contact run, between impacts, before
/// the window has filled) continues bit for bit.
#[test]
fn snapshots_in_the_middle_of_a_short_analysis_continue_bit_for_bit() {
    let s = Settings::derived(C, FS);
    let (drop, _) = drop_onto_the_bottom(0.02, 0.02);
    let mut sig = drop
        .then(&synth::bouncing(C, FS, 0.1, 0.4, 9))
        .then(&synth::full_rub(C, FS, 0.1, -300.0, 1.0));
    synth::add_noise_snr(&mut sig, 25.0, 5);
    let mut det = Detector::new(s).unwrap();
    let mut snaps = 0;
    for i in 0..sig.len() {
        det.push(sig.x[i], sig.y[i]);
        if i % 97 == 13 && !det.analysis_pending() {
            let bytes = postcard::to_stdvec(&det).unwrap();
            let mut back: Detector = postcard::from_bytes(&bytes).unwrap();
            let mut orig = det.clone();
            for j in i + 1..(i + 300).min(sig.len()) {
                orig.push(sig.x[j], sig.y[j]);
                back.push(sig.x[j], sig.y[j]);
                let (a, b) = (orig.decision(), back.decision());
                assert_eq!(a, b);
                assert_eq!(a.confidence.to_bits(), b.confidence.to_bits());
            }
            assert_eq!(orig.state(), back.state());
            snaps += 1;
        }
    }
    assert!(snaps > 20);
}

/// A swing that becomes a whirl is reported as full rub within about a turn of the whirl,
/// long before the window has moved on, and stays so.
#[test]
fn a_swing_becoming_a_whirl_is_a_full_rub_within_a_turn() {
    let s = Settings::derived(C, FS);
    let swing = synth::pendulum(C, FS, 0.3, 0.5, 0.95 * s.pendulum_frequency);
    let start = swing.len();
    let sig = swing.then(&synth::full_rub(C, FS, 0.3, -150.0, 1.0));
    let cl = classes(&sig, &s);
    assert_eq!(cl[start - 1], OrbitClass::Pendulum);
    let first = cl[start..]
        .iter()
        .position(|&c| c == OrbitClass::FullRub)
        .unwrap();
    let turn = FS / 150.0;
    assert!(
        (first as f64) <= 1.5 * turn,
        "full rub {first} samples into the whirl"
    );
    assert!(
        cl[start + first..]
            .iter()
            .all(|&c| c == OrbitClass::FullRub)
    );
}
