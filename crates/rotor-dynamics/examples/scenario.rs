//! Runs a reference scenario and writes its outputs as CSV, or reports real-time factors.
//!
//! ```text
//! cargo run --release -p rotor-dynamics --example scenario -- <name> <out.csv> [sample_dt_s] [json_overrides]
//! cargo run --release -p rotor-dynamics --example scenario -- --list
//! cargo run --release -p rotor-dynamics --example scenario -- --rtf [communication_step_s]
//! cargo run --release -p rotor-dynamics --example scenario -- --summary [name] [json_overrides]
//! cargo run --release -p rotor-dynamics --example scenario -- --work [communication_step_s ...]
//! ```
//!
//! `--summary` runs each scenario (or the one named, with the parameters of the JSON object
//! given merged over its own) at 0.1 ms communication points and prints the extremes the
//! scenario pages quote: the largest housing travel on its support, measured rotor radius,
//! penetration and contact force, with their times, the whirl frequency (contact-angle
//! travel over the truth window) at the largest force, and the `model_validity` bits seen
//! with the first time one was.

use std::io::Write;
use std::process::ExitCode;
use std::time::Instant;

use fixtures::scenarios;
use rotor_dynamics::{Plant, PlantParams};

fn run_csv(name: &str, out: &str, dt: f64, overrides: Option<&str>) -> Result<(), String> {
    let sc = scenarios::by_name(name).ok_or_else(|| {
        format!(
            "unknown scenario `{name}`; expected one of {:?}",
            scenarios::names()
        )
    })?;
    let mut plant = Plant::new(scenario_params(&sc, overrides)?).map_err(|e| e.to_string())?;
    let file = std::fs::File::create(out).map_err(|e| format!("cannot create {out}: {e}"))?;
    let mut w = std::io::BufWriter::new(file);
    writeln!(
        w,
        "t,x,y,x_true,y_true,vx,vy,speed,inner_race_speed,contact_force,friction_force,slip_velocity,contact_angle,tdb_temperature,rotor_temperature,effective_clearance,in_contact,orbit_truth,contact_duty,contact_angle_span,contact_angle_travel,tdb_x,tdb_y"
    )
    .map_err(|e| e.to_string())?;
    let n = (sc.stop_time / dt).round() as usize;
    for i in 0..=n {
        if i > 0 {
            plant
                .advance_to(i as f64 * dt)
                .map_err(|e| format!("{name}: {e}"))?;
        }
        let o = plant.outputs();
        writeln!(
            w,
            "{:.6},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.4},{:.4},{:.4},{:.4},{:.6e},{:.5},{:.4},{:.4},{:.6e},{},{},{:.4},{:.4},{:.4},{:.6e},{:.6e}",
            plant.time(),
            o.x,
            o.y,
            o.x_true,
            o.y_true,
            o.vx,
            o.vy,
            o.speed,
            o.inner_race_speed,
            o.contact_force,
            o.friction_force,
            o.slip_velocity,
            o.contact_angle,
            o.tdb_temperature,
            o.rotor_temperature,
            o.effective_clearance,
            o.in_contact as u8,
            o.orbit_truth.code(),
            o.contact_duty,
            o.contact_angle_span,
            o.contact_angle_travel,
            o.tdb_x,
            o.tdb_y
        )
        .map_err(|e| e.to_string())?;
    }
    w.flush().map_err(|e| e.to_string())?;
    Ok(())
}

/// Best of three wall times of the scenario at communication step `step`, reading the outputs
/// at every point, and the integrator steps taken. (The plant step of `scripts/bench` measures
/// the same at 0.1 and 1 ms for docs/benchmarks.md: `benches/reference_compare.rs`, section
/// `stepping`.)
fn timed(sc: &scenarios::Scenario, dense_output: bool, step: f64) -> Result<(f64, u64), String> {
    let mut best = f64::INFINITY;
    let mut steps = 0;
    for _ in 0..3 {
        let params = PlantParams {
            dense_output,
            ..sc.params()
        };
        let mut plant = Plant::new(params).map_err(|e| e.to_string())?;
        let n = (sc.stop_time / step).round() as usize;
        let t0 = Instant::now();
        for i in 1..=n {
            plant
                .advance_to(i as f64 * step)
                .map_err(|e| format!("{}: {e}", sc.name))?;
            std::hint::black_box(plant.outputs());
        }
        best = best.min(t0.elapsed().as_secs_f64());
        let s = plant.step_stats();
        steps = s.accepted + s.rejected;
    }
    Ok((best, steps))
}

fn rtf(step: f64) -> Result<(), String> {
    println!(
        "communication step {step} s; real-time factor = simulated time / wall time, with the \
         dense output (the default) and with every point ending a step (dense_output = false)"
    );
    println!(
        "{:<30} {:>8} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8}",
        "scenario", "sim [s]", "wall [ms]", "RTF", "steps/s", "RTF land", "steps/s", "ratio"
    );
    for sc in scenarios::all() {
        let (dense, dense_steps) = timed(&sc, true, step)?;
        let (land, land_steps) = timed(&sc, false, step)?;
        let per_s = |n: u64| n as f64 / sc.stop_time;
        println!(
            "{:<30} {:>8.2} {:>10.2} {:>10.0} {:>10.0} {:>10.0} {:>10.0} {:>8.2}",
            sc.name,
            sc.stop_time,
            dense * 1e3,
            sc.stop_time / dense,
            per_s(dense_steps),
            sc.stop_time / land,
            per_s(land_steps),
            land / dense
        );
    }
    Ok(())
}

/// The scenario's parameters, with the keys of the JSON object `overrides` replacing its own.
fn scenario_params(
    sc: &scenarios::Scenario,
    overrides: Option<&str>,
) -> Result<PlantParams, String> {
    let Some(o) = overrides else {
        return Ok(sc.params());
    };
    let mut v: serde_json::Value =
        serde_json::from_str(sc.params_json).map_err(|e| e.to_string())?;
    let extra: serde_json::Value =
        serde_json::from_str(o).map_err(|e| format!("json_overrides: {e}"))?;
    let (Some(obj), Some(add)) = (v.as_object_mut(), extra.as_object()) else {
        return Err("json_overrides: expected a JSON object".into());
    };
    obj.extend(add.clone());
    serde_json::from_value(v).map_err(|e| format!("json_overrides: {e}"))
}

/// The extremes of one run, sampled at every communication point.
#[derive(Default)]
struct Extremes {
    travel: (f64, f64),
    radius: (f64, f64),
    penetration: (f64, f64),
    force: (f64, f64),
    /// Whirl frequency over the truth window at the largest force \[Hz\].
    whirl_at_peak: f64,
    /// `model_validity` bits seen, and the first time any was.
    validity: u8,
    first_invalid: Option<f64>,
}

fn keep_max(slot: &mut (f64, f64), value: f64, t: f64) {
    if value > slot.0 {
        *slot = (value, t);
    }
}

fn summary(only: Option<&str>, overrides: Option<&str>) -> Result<(), String> {
    let dt = 1e-4;
    println!(
        "{:<30} {:>16} {:>16} {:>16} {:>16} {:>9} {:>9}",
        "scenario",
        "travel/c @ t",
        "radius/c @ t",
        "penetr./c @ t",
        "force kN @ t",
        "whirl Hz",
        "validity"
    );
    for sc in scenarios::all() {
        if only.is_some_and(|n| n != sc.name) {
            continue;
        }
        let params = scenario_params(&sc, overrides)?;
        let c = params.worn_clearance();
        let mut plant = Plant::new(params).map_err(|e| e.to_string())?;
        let mut ex = Extremes::default();
        let n = (sc.stop_time / dt).round() as usize;
        for i in 1..=n {
            let t = i as f64 * dt;
            plant
                .advance_to(t)
                .map_err(|e| format!("{}: {e}", sc.name))?;
            let o = plant.outputs();
            keep_max(&mut ex.travel, o.tdb_x.hypot(o.tdb_y) / c, t);
            keep_max(&mut ex.radius, o.x_true.hypot(o.y_true) / c, t);
            keep_max(&mut ex.penetration, o.penetration / c, t);
            if o.contact_force / 1e3 > ex.force.0 {
                let window = plant.params().truth_window.min(t);
                ex.whirl_at_peak = o.contact_angle_travel / (std::f64::consts::TAU * window);
            }
            keep_max(&mut ex.force, o.contact_force / 1e3, t);
            if o.model_validity != 0 && ex.first_invalid.is_none() {
                ex.first_invalid = Some(t);
            }
            ex.validity |= o.model_validity;
        }
        let cell = |(v, t): (f64, f64)| format!("{v:>8.3} @ {t:<5.3}");
        let validity = match ex.first_invalid {
            Some(t) => format!("{} @ {t:.3}", ex.validity),
            None => "0".into(),
        };
        println!(
            "{:<30} {:>16} {:>16} {:>16} {:>16} {:>9.0} {:>9}",
            sc.name,
            cell(ex.travel),
            cell(ex.radius),
            cell(ex.penetration),
            cell(ex.force),
            ex.whirl_at_peak,
            validity
        );
    }
    Ok(())
}

/// The full-rub corner of the example study that costs the most steps today: the reference
/// machine on its free light race at friction 0.8 with 100 µm unbalance, 0.6 s.
const FULL_RUB_CORNER: (&str, &str, f64) = (
    "full_rub_light_race_mu0.8_e100um",
    r#"{"friction_coefficient": 0.8, "unbalance": 1e-4}"#,
    0.6,
);

/// The most integrator steps (accepted plus rejected) one communication step of `step` needs,
/// the time it ends at, and the steps per simulated second over the whole run.
fn work(params: PlantParams, stop_time: f64, step: f64) -> Result<(u64, f64, f64), String> {
    let mut plant = Plant::new(params).map_err(|e| e.to_string())?;
    let n = (stop_time / step).round() as usize;
    let (mut most, mut at) = (0, 0.0);
    let mut before = 0;
    for i in 1..=n {
        let t = i as f64 * step;
        plant.advance_to(t).map_err(|e| e.to_string())?;
        let s = plant.step_stats();
        let total = s.accepted + s.rejected;
        if total - before > most {
            (most, at) = (total - before, t);
        }
        before = total;
    }
    Ok((most, at, before as f64 / (n as f64 * step)))
}

/// Prints, per scenario (and the costliest full-rub corner) and communication step, the most
/// integrator steps any one communication step needs: what `max_steps_per_communication_step`
/// is measured against (`docs/model.md`, section "Integration").
fn work_table(steps: &[f64]) -> Result<(), String> {
    println!(
        "{:<34} {:>10} {:>12} {:>10} {:>12}",
        "case", "comm [s]", "most steps", "at [s]", "steps/s"
    );
    let mut cases: Vec<(String, PlantParams, f64)> = scenarios::all()
        .into_iter()
        .map(|sc| (sc.name.clone(), sc.params(), sc.stop_time))
        .collect();
    let (name, json, stop) = FULL_RUB_CORNER;
    let params = serde_json::from_str(json).map_err(|e| e.to_string())?;
    cases.push((name.into(), params, stop));
    let mut worst = 0;
    for (name, params, stop) in cases {
        for &step in steps {
            let (most, at, per_s) = work(params.clone(), stop, step)?;
            worst = worst.max(most);
            println!("{name:<34} {step:>10.0e} {most:>12} {at:>10.4} {per_s:>12.0}");
        }
    }
    println!("most steps in one communication step: {worst}");
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("--list") => {
            for s in scenarios::all() {
                println!("{}\t{}\t{}", s.name, s.stop_time, s.description);
            }
            Ok(())
        }
        Some("--rtf") => {
            let step = args.get(1).map_or(Ok(1e-3), |s| s.parse::<f64>());
            step.map_err(|e| format!("communication step: {e}"))
                .and_then(rtf)
        }
        Some("--summary") => summary(
            args.get(1).map(String::as_str),
            args.get(2).map(String::as_str),
        ),
        Some("--work") => {
            let steps: Result<Vec<f64>, _> = args[1..].iter().map(|s| s.parse::<f64>()).collect();
            match steps {
                Ok(s) if s.is_empty() => work_table(&[1e-4, 1e-3, 1e-2]),
                Ok(s) => work_table(&s),
                Err(e) => Err(format!("communication step: {e}")),
            }
        }
        Some(name) if args.len() >= 2 => {
            let dt = args.get(2).map_or(Ok(1e-4), |s| s.parse::<f64>());
            dt.map_err(|e| format!("sample_dt_s: {e}"))
                .and_then(|dt| run_csv(name, &args[1], dt, args.get(3).map(String::as_str)))
        }
        _ => Err(
            "usage: scenario <name> <out.csv> [sample_dt_s] [json_overrides] | --list | --rtf [communication_step_s] \
             | --summary [name] [json_overrides] | --work [communication_step_s ...]"
                .into(),
        ),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
