//! The plant with the slip's implicit steps (`implicit_slip = true`, the default) against the
//! all-explicit reference (`false`) on the same runs: the seven reference scenarios and the
//! full-rub corner of the example study (the reference machine, friction 0.4–0.8, unbalance
//! 30–100 µm). Per run: integrator steps and CPU time of both, and the differences of the
//! orbit, race speed, contact force, temperatures and `orbit_truth` at every communication
//! point; and the differences of each from a reference run, explicit at a hundredth of both
//! tolerances.
//!
//! ```text
//! cargo run --release -p rotor-dynamics --example implicit_slip -- [out.json] [--series DIR] [--only TEXT]
//! ```
//!
//! `--only TEXT` keeps the runs whose name contains `TEXT`.
//!
//! With `out.json` the table is also written as JSON (`scripts/plot_implicit_slip.py` draws
//! docs/model/implicit_slip.png from it and from the series that `--series DIR` writes as CSV).

use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use fixtures::scenarios;
use rotor_dynamics::{Outputs, Plant, PlantParams};

/// Communication step of the comparison \[s\]: the example study's.
const STEP: f64 = 1e-4;
/// The reference run: explicit steps at this fraction of both tolerances.
const REFERENCE_TOLERANCE: f64 = 0.01;

struct Run {
    name: String,
    params: PlantParams,
    stop_time: f64,
}

/// The seven reference scenarios and the study's full-rub corner.
fn runs() -> Vec<Run> {
    let mut v: Vec<Run> = scenarios::all()
        .into_iter()
        .map(|sc| Run {
            name: sc.name.clone(),
            params: sc.params(),
            stop_time: sc.stop_time,
        })
        .collect();
    let base: PlantParams = scenarios::by_name("pendulum_reference")
        .expect("pendulum_reference is a reference scenario")
        .params();
    for mu in [0.4, 0.8] {
        for e in [30e-6, 100e-6] {
            v.push(Run {
                name: format!("study corner mu {mu} e {:.0} um", e * 1e6),
                params: PlantParams {
                    friction_coefficient: mu,
                    unbalance: e,
                    ..base.clone()
                },
                stop_time: 0.6,
            });
        }
    }
    v
}

/// Every communication point's outputs, the steps taken and the CPU time.
/// Both tolerances are multiplied by `scale`.
fn simulate(run: &Run, implicit: bool, scale: f64) -> Result<(Vec<Outputs>, u64, f64), String> {
    let params = PlantParams {
        implicit_slip: implicit,
        rel_tol: run.params.rel_tol * scale,
        abs_tol: run.params.abs_tol * scale,
        ..run.params.clone()
    };
    let mut plant = Plant::new(params).map_err(|e| format!("{}: {e}", run.name))?;
    let n = (run.stop_time / STEP).round() as usize;
    let mut out = Vec::with_capacity(n + 1);
    out.push(plant.outputs());
    let t0 = Instant::now();
    for i in 1..=n {
        plant
            .advance_to(i as f64 * STEP)
            .map_err(|e| format!("{}: {e}", run.name))?;
        out.push(plant.outputs());
    }
    let cpu = t0.elapsed().as_secs_f64();
    let s = plant.step_stats();
    Ok((out, s.accepted + s.rejected, cpu))
}

struct Row {
    name: String,
    stop_time: f64,
    steps: [u64; 2],
    cpu: [f64; 2],
    /// Largest distance of the rotor centres / clearance, over the first 20 ms and in all.
    orbit_early: f64,
    orbit: f64,
    race_speed: f64,
    race_speed_scale: f64,
    force: f64,
    force_scale: f64,
    temperature: f64,
    truth_agreement: f64,
}

fn compare(run: &Run, a: &[Outputs], b: &[Outputs], steps: [u64; 2], cpu: [f64; 2]) -> Row {
    let c = run.params.clearance + run.params.clearance_wear;
    let early = (0.02 / STEP).round() as usize;
    let mut row = Row {
        name: run.name.clone(),
        stop_time: run.stop_time,
        steps,
        cpu,
        orbit_early: 0.0,
        orbit: 0.0,
        race_speed: 0.0,
        race_speed_scale: 0.0,
        force: 0.0,
        force_scale: 0.0,
        temperature: 0.0,
        truth_agreement: 0.0,
    };
    let mut agree = 0usize;
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        let d = (p.x_true - q.x_true).hypot(p.y_true - q.y_true) / c;
        row.orbit = row.orbit.max(d);
        if i <= early {
            row.orbit_early = row.orbit_early.max(d);
        }
        row.race_speed = row
            .race_speed
            .max((p.inner_race_speed - q.inner_race_speed).abs());
        row.race_speed_scale = row.race_speed_scale.max(q.inner_race_speed.abs());
        row.force = row.force.max((p.contact_force - q.contact_force).abs());
        row.force_scale = row.force_scale.max(q.contact_force.abs());
        row.temperature = row
            .temperature
            .max((p.tdb_temperature - q.tdb_temperature).abs())
            .max((p.rotor_temperature - q.rotor_temperature).abs());
        agree += usize::from(p.orbit_truth == q.orbit_truth);
    }
    row.truth_agreement = agree as f64 / a.len() as f64;
    row
}

fn write_series(dir: &str, run: &Run, a: &[Outputs], b: &[Outputs]) -> Result<(), String> {
    let file = format!("{dir}/{}.csv", run.name.replace([' ', '.'], "_"));
    let mut w = std::io::BufWriter::new(
        std::fs::File::create(&file).map_err(|e| format!("cannot create {file}: {e}"))?,
    );
    let io = |e: std::io::Error| e.to_string();
    writeln!(
        w,
        "t,x,y,x_ref,y_ref,race,race_ref,force,force_ref,truth,truth_ref"
    )
    .map_err(io)?;
    for (i, (p, q)) in a.iter().zip(b).enumerate() {
        writeln!(
            w,
            "{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.3},{:.3},{},{}",
            i as f64 * STEP,
            p.x_true,
            p.y_true,
            q.x_true,
            q.y_true,
            p.inner_race_speed,
            q.inner_race_speed,
            p.contact_force,
            q.contact_force,
            p.orbit_truth.code(),
            q.orbit_truth.code()
        )
        .map_err(io)?;
    }
    w.flush().map_err(io)
}

fn json(rows: &[(Row, Row, Row)]) -> String {
    let items: Vec<String> = rows
        .iter()
        .map(|(r, o, t)| {
            format!(
                "  {{\"name\": \"{}\", \"stop_time\": {}, \"steps_implicit\": {}, \"steps_explicit\": {}, \
                 \"cpu_implicit_s\": {:.6}, \"cpu_explicit_s\": {:.6}, \"orbit_first_20ms_c\": {:.3e}, \
                 \"orbit_c\": {:.3e}, \"race_speed_rad_s\": {:.3e}, \"race_speed_max_rad_s\": {:.3e}, \
                 \"contact_force_n\": {:.3e}, \"contact_force_max_n\": {:.3e}, \"temperature_k\": {:.3e}, \
                 \"truth_agreement\": {:.5}, \"steps_reference\": {}, \"implicit_vs_reference_orbit_c\": {:.3e}, \"implicit_vs_reference_truth\": {:.5}, \"explicit_vs_reference_orbit_c\": {:.3e}, \"explicit_vs_reference_truth\": {:.5}}}",
                r.name,
                r.stop_time,
                r.steps[0],
                r.steps[1],
                r.cpu[0],
                r.cpu[1],
                r.orbit_early,
                r.orbit,
                r.race_speed,
                r.race_speed_scale,
                r.force,
                r.force_scale,
                r.temperature,
                r.truth_agreement,
                o.steps[1],
                o.orbit,
                o.truth_agreement,
                t.orbit,
                t.truth_agreement
            )
        })
        .collect();
    format!("[\n{}\n]\n", items.join(",\n"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let series = args
        .iter()
        .position(|a| a == "--series")
        .and_then(|i| args.get(i + 1).cloned());
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1).cloned())
        .unwrap_or_default();
    let out = args.iter().find(|a| a.ends_with(".json")).cloned();
    println!(
        "{:<34} {:>9} {:>9} {:>7} {:>9} {:>9} {:>9} {:>9} {:>8}",
        "run", "steps imp", "steps exp", "ratio", "orbit/c", "20ms/c", "race", "force", "truth"
    );
    let mut rows = Vec::new();
    for run in runs().into_iter().filter(|r| r.name.contains(&only)) {
        let result = simulate(&run, true, 1.0).and_then(|a| {
            let b = simulate(&run, false, 1.0)?;
            Ok((a, b, simulate(&run, false, REFERENCE_TOLERANCE)?))
        });
        let ((a, sa, ca), (b, sb, cb), (c, sc, cc)) = match result {
            Ok(r) => r,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        };
        if let Some(dir) = &series
            && let Err(e) = write_series(dir, &run, &a, &b)
        {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
        let row = compare(&run, &a, &b, [sa, sb], [ca, cb]);
        let own = compare(&run, &a, &c, [sa, sc], [ca, cc]);
        let spread = compare(&run, &b, &c, [sb, sc], [cb, cc]);
        println!(
            "{:<34} {:>9} {:>9} {:>7.2} {:>9.2e} {:>9.2e} {:>9.2e} {:>9.2e} {:>8.4}",
            row.name,
            sa,
            sb,
            sb as f64 / sa as f64,
            row.orbit,
            row.orbit_early,
            row.race_speed,
            row.force,
            row.truth_agreement
        );
        for (label, r) in [
            ("  implicit vs reference", &own),
            ("  explicit vs reference", &spread),
        ] {
            println!(
                "{:<34} {:>9} {:>9} {:>7} {:>9.2e} {:>9.2e} {:>9.2e} {:>9.2e} {:>8.4}",
                label, "", sc, "", r.orbit, r.orbit_early, r.race_speed, r.force, r.truth_agreement
            );
        }
        rows.push((row, own, spread));
    }
    if let Some(path) = out
        && let Err(e) = std::fs::write(&path, json(&rows))
    {
        eprintln!("cannot write {path}: {e}");
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
