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
//! * `stepping`: every reference scenario over its stop time at 0.1 ms and 1 ms communication
//!   steps, reading the outputs at each point, with the dense output (`dense_output = true`,
//!   the default) and stepping to every point (`dense_output = false`), the runs of the two
//!   alternating: best wall time of each, real-time factor, integrator steps per simulated
//!   second and the ratio (stepping wall / dense wall);
//! * `implicit_slip`: every reference scenario over its stop time at 0.1 ms and 1 ms
//!   communication steps, reading the outputs at each point, with the slip's implicit steps
//!   (`implicit_slip = true`, the default) and every step explicit (`false`), alternating: best
//!   wall time of each, integrator steps and the ratio (explicit wall / implicit wall);
//! * `rtf`: the dense runs of `stepping` in the older layout (one row per scenario, both
//!   steps): wall time, real-time factor, steps;
//! * `outputs_cost`: the cost of one `outputs()` call at a fixed state (0.5 s into
//!   `pendulum_reference` and `bouncing_unbalanced`, 0.1 ms steps) against the integration
//!   per 0.1 ms communication step of the whole scenario (best wall without output reads /
//!   points), and their ratio;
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
    let mut best = (f64::INFINITY, 0);
    for _ in 0..reps {
        let (wall, steps) = run_once(params, stop, dt, outputs);
        best = (best.0.min(wall), steps);
    }
    best
}

/// The wall time of one run to `stop` with communication step `dt` (see [`timed_with`]) and
/// its integrator steps (accepted + rejected).
fn run_once(params: &PlantParams, stop: f64, dt: f64, outputs: bool) -> (f64, u64) {
    let n = (stop / dt).round() as usize;
    let mut plant = Plant::new(params.clone()).unwrap();
    let t0 = Instant::now();
    for i in 1..=n {
        plant.advance_to(i as f64 * dt).unwrap();
        if outputs {
            std::hint::black_box(plant.outputs());
        }
    }
    std::hint::black_box(plant.time());
    let wall = t0.elapsed().as_secs_f64();
    let s = plant.step_stats();
    (wall, s.accepted + s.rejected)
}

/// Best-of-`reps` wall times and steps of a run with the dense output and of the same run
/// stepping to every point (`dense_output = false`), reading the outputs at every point; the
/// runs of the two alternate, so that a change of the machine's load slows both alike.
fn timed_dense_and_stepping(
    params: &PlantParams,
    stop: f64,
    dt: f64,
    reps: usize,
) -> ((f64, u64), (f64, u64)) {
    let dense = PlantParams {
        dense_output: true,
        ..params.clone()
    };
    let stepping = PlantParams {
        dense_output: false,
        ..params.clone()
    };
    timed_pair(&dense, &stepping, stop, dt, reps)
}

/// Best-of-`reps` wall times and steps of two settings of the same run, reading the outputs
/// at every point; the runs of the two alternate, so that a change of the machine's load slows
/// both alike.
fn timed_pair(
    a: &PlantParams,
    b: &PlantParams,
    stop: f64,
    dt: f64,
    reps: usize,
) -> ((f64, u64), (f64, u64)) {
    let mut best = ((f64::INFINITY, 0), (f64::INFINITY, 0));
    for _ in 0..reps {
        let x = run_once(a, stop, dt, true);
        let y = run_once(b, stop, dt, true);
        best = ((best.0.0.min(x.0), x.1), (best.1.0.min(y.0), y.1));
    }
    best
}

/// Nanoseconds per `outputs()` call at a fixed state: the plant after `at` s at communication
/// step `dt`, then `calls` calls.
fn outputs_call_ns(params: &PlantParams, at: f64, dt: f64, calls: usize) -> f64 {
    let mut plant = Plant::new(params.clone()).unwrap();
    for i in 1..=(at / dt).round() as usize {
        plant.advance_to(i as f64 * dt).unwrap();
    }
    let t0 = Instant::now();
    for _ in 0..calls {
        std::hint::black_box(std::hint::black_box(&plant).outputs());
    }
    t0.elapsed().as_secs_f64() * 1e9 / calls as f64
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
    // Cost of one `outputs()` call (a read of the state, the contact and the truth-window
    // statistics the last step left).
    let outputs_ns = outputs_call_ns(&params, t_cmp.min(0.5), t_cmp.min(0.5), 200_000);
    let compare = json!({
        "scenario": name, "stop_time": t_cmp, "dt_out": dt_out,
        "wall_s": wall, "steps": steps, "wall_1ms_s": wall_1ms, "steps_1ms": steps_1ms,
        "wall_with_outputs_s": wall_out, "outputs_ns": outputs_ns,
        "columns": ["t", "x", "y", "vx", "vy", "speed", "race_speed", "penetration", "contact_force"],
        "trajectory": trajectory(&params, t_cmp, dt_out),
    });

    // Dense output against stepping to every point, per scenario and communication step.
    let mut stepping = Vec::new();
    let mut rtf = Vec::new();
    for s in scenarios::all() {
        let p: PlantParams = s.params();
        let [(w4, n4), (w3, n3)] = [1e-4, 1e-3].map(|dt| {
            let ((wd, nd), (ws, ns)) = timed_dense_and_stepping(&p, s.stop_time, dt, reps);
            stepping.push(json!({
                "scenario": s.name, "stop_time": s.stop_time, "step_s": dt,
                "points": (s.stop_time / dt).round() as u64,
                "wall_dense_s": wd, "steps_dense": nd, "rtf_dense": s.stop_time / wd,
                "steps_per_s_dense": nd as f64 / s.stop_time,
                "wall_stepping_s": ws, "steps_stepping": ns, "rtf_stepping": s.stop_time / ws,
                "steps_per_s_stepping": ns as f64 / s.stop_time,
                "ratio": ws / wd,
            }));
            (wd, nd)
        });
        rtf.push(json!({
            "scenario": s.name, "stop_time": s.stop_time,
            "wall_1ms_s": w3, "steps_1ms": n3, "rtf_1ms": s.stop_time / w3,
            "wall_01ms_s": w4, "steps_01ms": n4, "rtf_01ms": s.stop_time / w4,
        }));
    }

    // The slip's implicit steps (the default) against every step explicit, per scenario.
    let mut implicit_slip = Vec::new();
    for s in scenarios::all() {
        let p: PlantParams = s.params();
        let explicit = PlantParams {
            implicit_slip: false,
            ..p.clone()
        };
        for dt in [1e-4, 1e-3] {
            let ((wi, ni), (we, ne)) = timed_pair(&p, &explicit, s.stop_time, dt, reps);
            implicit_slip.push(json!({
                "scenario": s.name, "stop_time": s.stop_time, "step_s": dt,
                "wall_implicit_s": wi, "steps_implicit": ni,
                "wall_explicit_s": we, "steps_explicit": ne, "ratio": we / wi,
            }));
        }
    }

    // The cost of reading the outputs against the integration per communication step.
    let mut outputs_cost = Vec::new();
    for other in ["pendulum_reference", "bouncing_unbalanced"] {
        let sc = scenarios::by_name(other).unwrap();
        let p: PlantParams = sc.params();
        let dt = 1e-4;
        let points = (sc.stop_time / dt).round();
        let ns = outputs_call_ns(&p, 0.5, dt, 100_000);
        let (wall, steps) = timed_with(&p, sc.stop_time, dt, reps, false);
        let (wall_out, _) = timed(&p, sc.stop_time, dt, reps);
        let per_point_ns = wall * 1e9 / points;
        outputs_cost.push(json!({
            "scenario": other, "at_s": 0.5, "calls": 100_000, "outputs_ns": ns,
            "stop_time": sc.stop_time, "step_s": dt, "points": points as u64, "steps": steps,
            "wall_integration_s": wall, "integration_per_point_ns": per_point_ns,
            "wall_with_outputs_s": wall_out,
            "outputs_in_loop_ns": (wall_out - wall) * 1e9 / points,
            "percent": 100.0 * ns / per_point_ns,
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

    let out = json!({
        "compare": compare, "rtf": rtf, "stepping": stepping, "implicit_slip": implicit_slip,
        "outputs_cost": outputs_cost,
        "stiffness": stiff, "sim_time": sim,
    });
    std::fs::write(&args[0], serde_json::to_string(&out).unwrap())
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", args[0]));
}
