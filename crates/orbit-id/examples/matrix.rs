//! Tuning matrix (scratch): scenarios x installation imperfections x noise, identifier with and
//! without the bore estimator and the paper rule, scored as docs/validation.md scores.
use orbit_id::{Detector, OrbitClass, Settings};
use rotor_dynamics::{Plant, scenarios};

struct Cond {
    name: String,
    cf: f64,
    ox: f64,
    oy: f64,
    gx: f64,
    gy: f64,
    ro: f64,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let only: Option<&str> = args.get(1).map(|s| s.as_str()).filter(|s| *s != "all");
    let conds_sel: Option<&str> = args.get(2).map(|s| s.as_str()).filter(|s| *s != "all");
    let noises: Vec<Option<f64>> = match args.get(3).map(|s| s.as_str()) {
        Some("clean") => vec![None],
        Some("20") => vec![Some(20.0)],
        Some("10") => vec![Some(10.0)],
        _ => vec![None, Some(20.0), Some(10.0)],
    };
    let trace = args.get(4).is_some();
    let fs = 10e3;
    let mut conds = vec![Cond {
        name: "ideal".into(),
        cf: 1.0,
        ox: 0.0,
        oy: 0.0,
        gx: 1.0,
        gy: 1.0,
        ro: 0.0,
    }];
    for cf in [0.8, 0.9, 1.1, 1.2] {
        conds.push(Cond {
            name: format!("clr{cf}"),
            cf,
            ox: 0.0,
            oy: 0.0,
            gx: 1.0,
            gy: 1.0,
            ro: 0.0,
        });
    }
    for k in 0..8 {
        let a = std::f64::consts::TAU * k as f64 / 8.0;
        conds.push(Cond {
            name: format!("off{}", k * 45),
            cf: 1.0,
            ox: 0.15 * a.cos(),
            oy: 0.15 * a.sin(),
            gx: 1.0,
            gy: 1.0,
            ro: 0.0,
        });
    }
    for (gx, gy) in [(0.9, 1.1), (1.1, 0.9), (0.9, 0.9), (1.1, 1.1)] {
        conds.push(Cond {
            name: format!("gain{gx}/{gy}"),
            cf: 1.0,
            ox: 0.0,
            oy: 0.0,
            gx,
            gy,
            ro: 0.0,
        });
    }
    conds.push(Cond {
        name: "runout".into(),
        cf: 1.0,
        ox: 0.0,
        oy: 0.0,
        gx: 1.0,
        gy: 1.0,
        ro: 0.05,
    });
    for (cf, k) in [(0.8, 1), (1.2, 3), (0.8, 5), (1.2, 7)] {
        let a = std::f64::consts::TAU * k as f64 / 8.0;
        conds.push(Cond {
            name: format!("comb{cf}/{}", k * 45),
            cf,
            ox: 0.15 * a.cos(),
            oy: 0.15 * a.sin(),
            gx: 0.9,
            gy: 1.1,
            ro: 0.05,
        });
    }
    let mut worst: std::collections::BTreeMap<String, (f64, f64, f64)> = Default::default();
    for sc in scenarios::all() {
        if only.is_some_and(|o| !sc.name.contains(o)) {
            continue;
        }
        let c = sc.identifier_clearance;
        for cond in &conds {
            if conds_sel.is_some_and(|o| !cond.name.contains(o)) {
                continue;
            }
            for &snr in &noises {
                let mut p = sc.params.clone();
                p.sensor_offset_x = cond.ox * c;
                p.sensor_offset_y = cond.oy * c;
                p.sensor_gain_x = cond.gx;
                p.sensor_gain_y = cond.gy;
                p.sensor_runout = cond.ro * c;
                p.sensor_noise_std =
                    snr.map_or(0.0, |s| (c * c / 2.0 / 10f64.powf(s / 10.0)).sqrt());
                let mut plant = Plant::new(p).unwrap();
                let s_on = Settings::derived(cond.cf * c, fs);
                let mut s_off = s_on.clone();
                s_off.bore_estimation = false;
                let window = s_on.window_len as f64 / fs;
                let mut on = Detector::new(s_on).unwrap();
                let mut off = Detector::new(s_off).unwrap();
                let n = (sc.stop_time * fs).round() as usize;
                let mut tr = Vec::with_capacity(n);
                for k in 1..=n {
                    let t = k as f64 / fs;
                    let o = plant.outputs();
                    let fin = on.push(o.x, o.y);
                    off.push(o.x, o.y);
                    plant.advance_to(t).unwrap();
                    let d = on.decision();
                    if trace && fin && d.analyses % 2 == 0 {
                        println!(
                            "  {t:.3} truth {} cls {} raw {} rho {:.3} sh {:.3} tex {:.3} env {:.2} amp {:.2} cen {:.2} sc {:.2} R {:.3} c ({:.3},{:.3}) q {:.2} v {} sn {:.3} fx {:.0} fz {:.0} ro {:.3}",
                            o.orbit_truth.code(),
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
                            d.dominant_frequency,
                            d.whirl_frequency,
                            d.runout / c
                        );
                    }
                    if trace && fin && d.analyses % 16 == 0 {
                        let secs: Vec<String> = on
                            .bore()
                            .sectors()
                            .iter()
                            .enumerate()
                            .filter(|(_, s)| s.n > 8.0)
                            .map(|(k, s)| {
                                let (u, v) = s.mean();
                                format!("{k}:{:.0}@({u:.2},{v:.2})", s.n)
                            })
                            .collect();
                        println!("     sectors {}", secs.join(" "));
                        let loc: Vec<String> = on
                            .bore()
                            .local_radii()
                            .iter()
                            .enumerate()
                            .filter(|(k, _)| on.bore().sectors()[*k].n > 8.0)
                            .map(|(k, r)| format!("{k}:{r:.3}"))
                            .collect();
                        println!("     local {}", loc.join(" "));
                    }
                    tr.push((
                        t,
                        o.orbit_truth,
                        d.class,
                        off.decision().class,
                        d.paper_class,
                    ));
                }
                let changes: Vec<f64> = tr
                    .windows(2)
                    .filter(|w| w[0].1 != w[1].1)
                    .map(|w| w[1].0)
                    .collect();
                let keep = |t: f64| {
                    t >= 0.25 && !changes.iter().any(|&tc| t >= tc - 0.1 && t < tc + window)
                };
                let kept: Vec<_> = tr.iter().filter(|r| keep(r.0)).collect();
                let acc =
                    |f: &dyn Fn(&(f64, OrbitClass, OrbitClass, OrbitClass, OrbitClass)) -> bool| {
                        kept.iter().filter(|r| f(r)).count() as f64 / kept.len() as f64
                    };
                let a_on = acc(&|r| r.2 == r.1);
                let a_off = acc(&|r| r.3 == r.1);
                let a_pap = acc(&|r| r.4 == r.1);
                let key = format!("{}", snr.map_or("clean".into(), |s| format!("{s}dB")));
                let w = worst.entry(key.clone()).or_insert((1.0, 1.0, 1.0));
                w.0 = w.0.min(a_on);
                w.1 = w.1.min(a_off);
                w.2 = w.2.min(a_pap);
                let flag = if a_on < 0.99 { " <<<" } else { "" };
                println!(
                    "{:<30} {:<14} {:>6}  on {:5.1}  off {:5.1}  paper {:5.1}{flag}",
                    sc.name,
                    cond.name,
                    key,
                    100.0 * a_on,
                    100.0 * a_off,
                    100.0 * a_pap
                );
            }
        }
    }
    for (k, w) in worst {
        println!(
            "worst {k}: on {:.1} off {:.1} paper {:.1}",
            100.0 * w.0,
            100.0 * w.1,
            100.0 * w.2
        );
    }
}
