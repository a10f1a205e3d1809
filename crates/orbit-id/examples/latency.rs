//! Worst-case latency of `Detector::push` at the default settings (c = 0.25 mm, 10 kHz):
//! times every push of 2 million samples and prints mean, p50, p99, p99.9 and max, for all
//! samples, for the pushes that start an analysis (copy + FFT) and for those that finish it
//! (spectra, noise floor, cues, decision).
//!
//! `cargo run --release -p orbit-id --example latency`

use std::time::Instant;

use fixtures::synth;
use orbit_id::{Detector, Settings};

fn main() {
    let c = 0.25e-3;
    let fs = 10e3;
    let mut sig = synth::full_rub(c, fs, 2.0, -700.0, 1.0)
        .then(&synth::pendulum(c, fs, 2.0, 0.3, 31.5))
        .then(&synth::bouncing(c, fs, 2.0, 0.3, 1));
    synth::add_noise_snr(&mut sig, 20.0, 1);
    let settings = Settings::derived(c, fs);
    let mut det = Detector::new(settings.clone()).unwrap();
    let total = 2_000_000;
    let mut all = Vec::with_capacity(total);
    let mut hops = Vec::with_capacity(total / settings.hop + 1);
    let mut finishes = Vec::with_capacity(total / settings.hop + 1);
    // Warm up caches and branch predictors.
    for i in 0..50_000 {
        det.push(sig.x[i % sig.len()], sig.y[i % sig.len()]);
    }
    let overhead = {
        let t0 = Instant::now();
        for _ in 0..100_000 {
            std::hint::black_box(Instant::now());
        }
        t0.elapsed().as_nanos() as f64 / 100_000.0
    };
    for i in 0..total {
        let j = i % sig.len();
        let (x, y) = (sig.x[j], sig.y[j]);
        let t0 = Instant::now();
        let finished = det.push(std::hint::black_box(x), std::hint::black_box(y));
        let dt = t0.elapsed().as_nanos() as f64;
        all.push(dt);
        if finished {
            finishes.push(dt);
        }
        if det.analysis_pending() {
            hops.push(dt);
        }
    }
    println!(
        "settings: window {} samples, FFT {}, hop {}; {} pushes, {} analyses; timer overhead ≈ {overhead:.0} ns (included below)",
        settings.window_len,
        settings.fft_len(),
        settings.hop,
        all.len(),
        hops.len()
    );
    report("every push", &mut all);
    report("hop: copy + FFT", &mut hops);
    report("next: spectra + decision", &mut finishes);
}

fn report(name: &str, v: &mut [f64]) {
    v.sort_by(f64::total_cmp);
    let q = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    println!(
        "{name:<26} mean {mean:>8.1} ns  p50 {:>8.0} ns  p99 {:>8.0} ns  p99.9 {:>8.0} ns  max {:>8.0} ns",
        q(0.5),
        q(0.99),
        q(0.999),
        v[v.len() - 1]
    );
}
