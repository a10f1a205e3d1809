//! Cost of the detector at the default settings (c = 0.25 mm, 10 kHz): mean per sample over
//! 10k samples (with ~31 analyses), the two halves of an analysis hop (the hop push with the
//! FFT, the next push with spectra and decision) and both together, and an ordinary push. The worst-case latency per
//! sample (max and p99) is measured by `cargo run --release -p orbit-id --example latency`.

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use fixtures::synth;
use orbit_id::{Detector, Settings};

const C: f64 = 0.25e-3;
const FS: f64 = 10e3;

fn signal() -> synth::Signal {
    let mut s = synth::full_rub(C, FS, 1.0, -700.0, 1.0)
        .then(&synth::pendulum(C, FS, 1.0, 0.3, 31.5))
        .then(&synth::bouncing(C, FS, 1.0, 0.3, 1));
    synth::add_noise_snr(&mut s, 20.0, 1);
    s
}

fn bench(c: &mut Criterion) {
    let sig = signal();
    let settings = Settings::derived(C, FS);
    let mut det = Detector::new(settings.clone()).unwrap();
    for (&x, &y) in sig.x.iter().zip(&sig.y).take(settings.window_len) {
        det.push(x, y);
    }

    let mut g = c.benchmark_group("detector");
    let n = 10_000;
    g.throughput(Throughput::Elements(n as u64));
    let mut i = 0usize;
    g.bench_function("push_10k_samples", |b| {
        b.iter(|| {
            for _ in 0..n {
                i = (i + 1) % sig.len();
                black_box(det.push(black_box(sig.x[i]), black_box(sig.y[i])));
            }
        })
    });
    // The same build with the bore estimator off: the baseline of its cost.
    let off = Settings {
        bore_estimation: false,
        ..settings.clone()
    };
    let mut det_off = Detector::new(off).unwrap();
    for (&x, &y) in sig.x.iter().zip(&sig.y).take(settings.window_len) {
        det_off.push(x, y);
    }
    let mut j = 0usize;
    g.bench_function("push_10k_samples_without_bore_estimation", |b| {
        b.iter(|| {
            for _ in 0..n {
                j = (j + 1) % sig.len();
                black_box(det_off.push(black_box(sig.x[j]), black_box(sig.y[j])));
            }
        })
    });
    g.throughput(Throughput::Elements(1));

    // A detector one sample before its next hop.
    let mut before_hop = Detector::new(settings.clone()).unwrap();
    let mut k = 0;
    while before_hop.decision().analyses < 5 {
        before_hop.push(sig.x[k], sig.y[k]);
        k += 1;
    }
    while {
        let mut probe = before_hop.clone();
        probe.push(sig.x[k], sig.y[k]);
        !probe.analysis_pending()
    } {
        before_hop.push(sig.x[k], sig.y[k]);
        k += 1;
    }
    let (hx, hy) = (sig.x[k], sig.y[k]);
    let mut after_hop = before_hop.clone();
    after_hop.push(hx, hy);
    assert!(after_hop.analysis_pending());
    let (nx, ny) = (sig.x[k + 1], sig.y[k + 1]);

    // The hop push: copy the window, taper, one FFT of 2048 points.
    g.bench_function("hop_push_copy_and_fft", |b| {
        b.iter_batched_ref(
            || before_hop.clone(),
            |d| d.push(black_box(hx), black_box(hy)),
            BatchSize::SmallInput,
        )
    });
    // The next push: spectra, noise floor, cues, decision, then its own sample.
    g.bench_function("next_push_spectra_and_decision", |b| {
        b.iter_batched_ref(
            || after_hop.clone(),
            |d| assert!(d.push(black_box(nx), black_box(ny))),
            BatchSize::SmallInput,
        )
    });
    // Both halves: the whole cost of one analysis hop.
    g.bench_function("analysis_hop_both_halves", |b| {
        b.iter_batched_ref(
            || before_hop.clone(),
            |d| {
                d.push(black_box(hx), black_box(hy));
                assert!(d.push(black_box(nx), black_box(ny)));
            },
            BatchSize::SmallInput,
        )
    });
    // An ordinary push (no analysis work).
    g.bench_function("ordinary_push", |b| {
        b.iter_batched_ref(
            || {
                let mut d = before_hop.clone();
                d.reset();
                d
            },
            |d| d.push(black_box(hx), black_box(hy)),
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
