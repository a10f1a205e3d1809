//! Real-time factor of the plant on each reference scenario (criterion).
//!
//! `cargo bench -p rotor-dynamics` — each iteration simulates the scenario's first second
//! with a 1 ms communication step at default tolerances; the real-time factor is
//! 1 s / (reported time per iteration). The `scenario --rtf` example prints the factors
//! directly.

use criterion::{Criterion, criterion_group, criterion_main};
use fixtures::scenarios;
use rotor_dynamics::{Plant, PlantParams};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("one_second_drop");
    group.sample_size(10);
    for sc in scenarios::all() {
        let params: PlantParams = sc.params();
        group.bench_function(sc.name.as_str(), |b| {
            b.iter(|| {
                let mut plant = Plant::new(params.clone()).unwrap();
                for i in 1..=1000 {
                    plant.advance_to(i as f64 * 1e-3).unwrap();
                    std::hint::black_box(plant.outputs());
                }
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
