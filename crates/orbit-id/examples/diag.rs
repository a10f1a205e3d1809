use orbit_id::{Detector, Settings, synth};
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let which = args.get(1).map(|s| s.as_str()).unwrap_or("light");
    let snr: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(99.0);
    let seed: u64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1000);
    let c = 0.25e-3;
    let fs = 10e3;
    let s = Settings::derived(c, fs);
    let fp = s.pendulum_frequency;
    let mut sig = match which {
        "light" => synth::bouncing(c, fs, 1.0, 0.12, 1),
        "bouncing" => synth::bouncing(c, fs, 1.0, 0.3, 1),
        "bounceoff" => {
            let b = synth::bouncing(c, fs, 2.0, 0.3, 3);
            synth::Signal {
                x: b.x.iter().map(|x| x + 0.1 * c).collect(),
                y: b.y.iter().map(|y| y - 0.1 * c).collect(),
                sample_rate: fs,
            }
        }
        "pendulum" => synth::pendulum(c, fs, 1.0, 0.25, 0.9 * fp),
        "wide" => synth::pendulum(c, fs, 1.0, 0.6, 0.8 * fp),
        "resting" => synth::resting(c, fs, 1.0),
        "whip" => synth::full_rub(c, fs, 1.0, -700.0, 1.0),
        "soft" => synth::soft_support_bouncing(c, fs, 1.0, 0.014, 0.006, 0.2, 0.06),
        _ => panic!(),
    };
    if snr < 90.0 {
        synth::add_noise_snr(&mut sig, snr, seed);
    }
    let mut det = Detector::new(s).unwrap();
    for (i, (&x, &y)) in sig.x.iter().zip(&sig.y).enumerate() {
        if det.push(x, y) {
            let d = det.decision();
            if d.analyses % 10 == 0 {
                let loc: Vec<String> = det
                    .bore()
                    .local_radii()
                    .iter()
                    .enumerate()
                    .filter(|(k, _)| det.bore().sectors()[*k].n > 8.0)
                    .map(|(k, r)| {
                        let (u, v) = det.bore().sectors()[k].mean();
                        format!("{k}:{r:.3}({u:.2},{v:.2})")
                    })
                    .collect();
                println!("   local {}", loc.join(" "));
            }
            println!(
                "{:.3} cls {} raw {} rho {:.3} short {:.3} tex {:.3} env {:.2} amp {:.2} cen {:.2} sc {:.2} R {:.3} c ({:.3},{:.3}) q {:.2} v {} sn {:.3} ro {:.3} fx {:.1} fz {:.1}",
                i as f64 / fs,
                d.class.code(),
                d.raw_class.code(),
                d.mean_radius_ratio,
                d.shortfall_ratio,
                d.texture,
                d.envelope_share,
                d.horizontal_amplitude_ratio,
                d.centroid_ratio,
                d.full_rub_score,
                d.bore.radius / c,
                d.bore.centre_x / c,
                d.bore.centre_y / c,
                d.bore.quality,
                d.bore.valid as u8,
                d.noise_std / c,
                d.runout / c,
                d.dominant_frequency,
                d.whirl_frequency
            );
        }
    }
}
// appended: nothing
