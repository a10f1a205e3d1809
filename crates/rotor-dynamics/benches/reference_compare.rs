//! The Rust side of the plant benchmarks in `scripts/bench` (not a criterion bench).
//!
//! ```text
//! cargo bench -p rotor-dynamics --bench reference_compare -- OUT.json SCENARIO T_COMPARE DT_OUT STIFFNESSES TIMES [REPS]
//! ```
//!
//! Writes to `OUT.json`:
//! * `compare`: `SCENARIO` over `[0, T_COMPARE]` s, `advance_to` every `DT_OUT` s (the grid
//!   the SciPy port is evaluated on): best wall time of `REPS` runs integrating only (as the
//!   SciPy port) and reading every output at each point (as the FMU), the same at 1 ms, the
//!   cost of one `outputs()` call, integrator steps, and the trajectory (t, x, y, vx, vy,
//!   spin, race speed, penetration, contact force);
//! * `rtf`: every reference scenario over its stop time at 1 ms and 0.1 ms communication
//!   steps, reading the outputs at each point: wall time, real-time factor, steps;
//! * `stiffness`: `SCENARIO` over 0.2 s at 1 ms steps (integration only) for each contact
//!   stiffness in the comma-separated `STIFFNESSES`;
//! * `sim_time`: `SCENARIO` and `full_rub_seized_race` for each simulated time in `TIMES`
//!   (1 ms steps, integration only).

use std::time::Instant;

use fixtures::scenarios;
use rotor_dynamics::{Plant, PlantParams};
use serde_json::{Value, json};

/// Best-of-`reps` wall time of a run to `stop` with communication step `dt` (reading all
/// outputs at every communication point, as the FMU does), and the integrator steps
/// (accepted + rejected) of the run.
fn timed(params: &PlantParams, stop: f64, dt: f64, reps: usize) -> (f64, u64) {
    timed_with(params, stop, dt, reps, true)
}

/// As [`timed`]; `outputs = false` only integrates (`advance_to`), like the SciPy port,
/// which evaluates no outputs.
fn timed_with(params: &PlantParams, stop: f64, dt: f64, reps: usize, outputs: bool) -> (f64, u64) {
    let mut best = f64::INFINITY;
    let mut steps = 0;
    let n = (stop / dt).round() as usize;
    for _ in 0..reps {
        let mut plant = Plant::new(params.clone()).unwrap();
        let t0 = Instant::now();
        for i in 1..=n {
            plant.advance_to(i as f64 * dt).unwrap();
            if outputs {
                std::hint::black_box(plant.outputs());
            }
        }
        std::hint::black_box(plant.time());
        best = best.min(t0.elapsed().as_secs_f64());
        let s = plant.step_stats();
        steps = s.accepted + s.rejected;
    }
    (best, steps)
}

fn trajectory(params: &PlantParams, stop: f64, dt: f64) -> Vec<Value> {
    let mut plant = Plant::new(params.clone()).unwrap();
    let n = (stop / dt).round() as usize;
    let mut rows = Vec::with_capacity(n + 1);
    for i in 0..=n {
        if i > 0 {
            plant.advance_to(i as f64 * dt).unwrap();
        }
        let o = plant.outputs();
        rows.push(json!([
            plant.time(),
            o.x_true,
            o.y_true,
            o.vx,
            o.vy,
            o.speed,
            o.inner_race_speed,
            o.penetration,
            o.contact_force
        ]));
    }
    rows
}

fn list(arg: Option<&String>) -> Vec<f64> {
    arg.map(|s| {
        s.split(',')
            .filter(|v| !v.is_empty())
            .map(|v| v.parse().expect("number"))
            .collect()
    })
    .unwrap_or_default()
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    if args.len() < 4 {
        eprintln!(
            "usage: reference_compare OUT.json SCENARIO T_COMPARE DT_OUT [STIFFNESSES] [TIMES] [REPS]"
        );
        std::process::exit(2);
    }
    let name = &args[1];
    let sc = scenarios::by_name(name).unwrap_or_else(|| panic!("unknown scenario {name}"));
    let params: PlantParams = sc.params();
    let t_cmp: f64 = args[2].parse().expect("T_COMPARE");
    let dt_out: f64 = args[3].parse().expect("DT_OUT");
    let stiffnesses = list(args.get(4));
    let times = list(args.get(5));
    let reps: usize = args.get(6).map_or(5, |r| r.parse().expect("REPS"));

    let (wall, steps) = timed_with(&params, t_cmp, dt_out, reps, false);
    let (wall_out, _) = timed_with(&params, t_cmp, dt_out, reps, true);
    let (wall_1ms, steps_1ms) = timed_with(&params, t_cmp, 1e-3, reps, false);
    // Cost of one `outputs()` call (contact evaluation and the truth-window statistics).
    let outputs_ns = {
        let mut plant = Plant::new(params.clone()).unwrap();
        plant.advance_to(t_cmp.min(0.5)).unwrap();
        let n = 200_000;
        let t0 = Instant::now();
        for _ in 0..n {
            std::hint::black_box(std::hint::black_box(&plant).outputs());
        }
        t0.elapsed().as_secs_f64() * 1e9 / n as f64
    };
    let compare = json!({
        "scenario": name, "stop_time": t_cmp, "dt_out": dt_out,
        "wall_s": wall, "steps": steps, "wall_1ms_s": wall_1ms, "steps_1ms": steps_1ms,
        "wall_with_outputs_s": wall_out, "outputs_ns": outputs_ns,
        "columns": ["t", "x", "y", "vx", "vy", "speed", "race_speed", "penetration", "contact_force"],
        "trajectory": trajectory(&params, t_cmp, dt_out),
    });

    let mut rtf = Vec::new();
    for s in scenarios::all() {
        let p: PlantParams = s.params();
        let (w3, n3) = timed(&p, s.stop_time, 1e-3, reps.min(3));
        let (w4, n4) = timed(&p, s.stop_time, 1e-4, reps.min(3));
        rtf.push(json!({
            "scenario": s.name, "stop_time": s.stop_time,
            "wall_1ms_s": w3, "steps_1ms": n3, "rtf_1ms": s.stop_time / w3,
            "wall_01ms_s": w4, "steps_01ms": n4, "rtf_01ms": s.stop_time / w4,
        }));
    }

    let mut stiff = Vec::new();
    for &k in &stiffnesses {
        let p = PlantParams {
            contact_stiffness: k,
            ..params.clone()
        };
        let (w, n) = timed_with(&p, 0.2, 1e-3, reps.min(3), false);
        stiff.push(json!({"contact_stiffness": k, "stop_time": 0.2, "wall_s": w, "steps": n}));
    }

    let mut sim = Vec::new();
    for other in [name.as_str(), "full_rub_seized_race"] {
        let p: PlantParams = scenarios::by_name(other).unwrap().params();
        for &t in &times {
            let (w, n) = timed_with(&p, t, 1e-3, reps.min(3), false);
            sim.push(json!({"scenario": other, "stop_time": t, "wall_s": w, "steps": n}));
        }
    }

    let out = json!({"compare": compare, "rtf": rtf, "stiffness": stiff, "sim_time": sim});
    std::fs::write(&args[0], serde_json::to_string(&out).unwrap())
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", args[0]));
}
