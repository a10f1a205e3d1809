use rotor_dynamics::{Plant, PlantParams};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut params = PlantParams::default();
    if args.len() > 1 {
        params = serde_json::from_str(&args[1]).unwrap();
    }
    let t_end: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let dt: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(0.01);
    let mut p = Plant::new(params).unwrap();
    let t0 = std::time::Instant::now();
    let n = (t_end / dt).round() as usize;
    for i in 1..=n {
        p.advance_to(i as f64 * dt).unwrap();
        let o = p.outputs();
        println!(
            "t {:.4} r/c {:.3} ang {:.2} ic {} Fn {:.1} slip {:.4} w {:.1} wi {:.1} Ti {:.2} truth {:?} duty {:.2} span {:.2} trav {:.1} steps {:?}",
            p.time(),
            o.x_true.hypot(o.y_true) / p.params().clearance,
            o.contact_angle,
            o.in_contact as u8,
            o.contact_force,
            o.slip_velocity,
            o.speed,
            o.inner_race_speed,
            o.tdb_temperature,
            o.orbit_truth,
            o.contact_duty,
            o.contact_angle_span,
            o.contact_angle_travel,
            p.step_stats()
        );
    }
    eprintln!(
        "wall {:.3} s, RTF {:.1}",
        t0.elapsed().as_secs_f64(),
        t_end / t0.elapsed().as_secs_f64()
    );
}
