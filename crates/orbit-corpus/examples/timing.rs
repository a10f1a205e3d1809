//! Times `generate` for every family and summarises what the records hold.
//!
//! ```text
//! cargo run --release -p orbit-corpus --example timing -- [records_per_family]
//! ```

use std::collections::BTreeMap;
use std::time::Instant;

use orbit_corpus::{Family, corpus_seed, generate};

fn main() {
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(20);
    println!(
        "family       records  mean ms   max ms  samples  kinds (count)  classes (% of samples)"
    );
    for family in Family::ALL {
        let (mut total, mut worst, mut samples) = (0.0f64, 0.0f64, 0usize);
        let mut kinds = BTreeMap::new();
        let mut classes = [0usize; 4];
        let mut overshoot = f64::NEG_INFINITY;
        for i in 0..count {
            let seed = corpus_seed(1, i);
            let start = Instant::now();
            let rec = generate(family, seed);
            let dt = start.elapsed().as_secs_f64() * 1e3;
            total += dt;
            worst = worst.max(dt);
            samples += rec.len();
            *kinds.entry(rec.kind).or_insert(0) += 1;
            for t in &rec.truth {
                classes[t.code() as usize] += 1;
            }
            for (x, y) in rec.x.iter().zip(&rec.y) {
                overshoot = overshoot.max(x.hypot(*y) / rec.clearance - 1.0);
            }
        }
        let pct = classes.map(|c| (100.0 * c as f64 / samples as f64).round());
        println!(
            "{:12} {count:7} {:8.2} {worst:8.2} {:8} {kinds:?} {pct:?} max r/c − 1 = {overshoot:.2e}",
            family.name(),
            total / count as f64,
            samples / count,
        );
    }
}
