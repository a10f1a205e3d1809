//! `advance_to` and `outputs` allocate nothing (counted with a global counting allocator).

use fixtures::scenarios;
use rotor_dynamics::Plant;

#[test]
fn advance_to_does_not_allocate() {
    // The counter works: a boxed value is one allocation.
    let probe = allocation_counter::measure(|| {
        std::hint::black_box(Box::new(1u64));
    });
    assert_eq!(probe.count_total, 1);
    for sc in scenarios::all() {
        let mut plant = Plant::new(sc.params()).unwrap();
        plant.set_amb_force(1.0, 2.0);
        let info = allocation_counter::measure(|| {
            for i in 1..=300 {
                plant.advance_to(i as f64 * 1e-3).unwrap();
                std::hint::black_box(plant.outputs());
            }
            plant.set_amb_force(0.0, 0.0);
            plant.advance_to(0.31).unwrap();
        });
        assert_eq!(info.count_total, 0, "{}: {info:?}", sc.name);
    }
}
