//! After construction the per-sample path never touches the heap.

use fixtures::synth;
use orbit_id::{Detector, Settings};

#[test]
fn pushing_100k_samples_allocates_nothing() {
    let c = 0.25e-3;
    let fs = 10e3;
    let s = Settings::derived(c, fs);
    // Signals are generated before the measurement: the detector alone is measured.
    let mut sig = synth::pendulum(c, fs, 2.5, 0.3, s.pendulum_frequency)
        .then(&synth::full_rub(c, fs, 2.5, -700.0, 1.0))
        .then(&synth::bouncing(c, fs, 2.5, 0.3, 1))
        .then(&synth::levitated(c, fs, 2.5, 0.1, 200.0));
    synth::add_noise_snr(&mut sig, 10.0, 2);
    assert_eq!(sig.len(), 100_000);
    let mut det = Detector::new(s).unwrap();
    let mut analyses = 0u64;
    let info = allocation_counter::measure(|| {
        for (&x, &y) in sig.x.iter().zip(&sig.y) {
            if det.push(x, y) {
                analyses += 1;
            }
            std::hint::black_box(det.decision());
        }
        det.push(f64::NAN, 0.0);
        det.flush();
        det.reset();
        for (&x, &y) in sig.x.iter().zip(&sig.y).take(5000) {
            det.push(x, y);
        }
    });
    assert!(analyses > 300, "{analyses} analyses");
    assert_eq!(info.count_total, 0, "{info:?}");
}
