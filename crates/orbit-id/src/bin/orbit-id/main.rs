//! `orbit-id`: the orbit identifier on measured rig data. See `orbit-id --help`.

mod args;
mod table;

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::path::Path;
use std::process::ExitCode;

use orbit_id::{Decision, Detector, OrbitClass, Settings};
use serde::Serialize;

use args::{Args, Command, Format};
use table::{Sampling, Table};

fn main() -> ExitCode {
    let argv: Vec<String> = std::env::args().skip(1).collect();
    match args::parse(&argv) {
        Ok(Command::Help) => {
            print!("{}", args::USAGE);
            ExitCode::SUCCESS
        }
        Ok(Command::Version) => {
            println!("orbit-id {}", env!("CARGO_PKG_VERSION"));
            ExitCode::SUCCESS
        }
        Ok(Command::Run(a)) => match run(&a) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("orbit-id: error: {e}");
                ExitCode::from(1)
            }
        },
        Err(e) => {
            eprintln!("orbit-id: {e}");
            ExitCode::from(2)
        }
    }
}

/// One row of the class timeline: the decision after one analysis.
#[derive(Debug, Serialize)]
struct Row {
    /// Time of the sample that completed the analysis, s.
    time: f64,
    class: i32,
    class_name: &'static str,
    raw_class: i32,
    paper_class: i32,
    mean_radius_ratio: f64,
    dominant_frequency: f64,
    whirl_frequency: f64,
    horizontal_amplitude_ratio: f64,
    centroid_ratio: f64,
    shortfall_ratio: f64,
    noise_std: f64,
    full_rub_score: f64,
    confidence: f64,
}

impl Row {
    fn new(time: f64, d: &Decision) -> Row {
        Row {
            time,
            class: d.class.code(),
            class_name: d.class.name(),
            raw_class: d.raw_class.code(),
            paper_class: d.paper_class.code(),
            mean_radius_ratio: d.mean_radius_ratio,
            dominant_frequency: d.dominant_frequency,
            whirl_frequency: d.whirl_frequency,
            horizontal_amplitude_ratio: d.horizontal_amplitude_ratio,
            centroid_ratio: d.centroid_ratio,
            shortfall_ratio: d.shortfall_ratio,
            noise_std: d.noise_std,
            full_rub_score: d.full_rub_score,
            confidence: d.confidence,
        }
    }
}

const CSV_HEADER: &str = "time,class,class_name,raw_class,paper_class,mean_radius_ratio,dominant_frequency,whirl_frequency,horizontal_amplitude_ratio,centroid_ratio,shortfall_ratio,noise_std,full_rub_score,confidence";

#[derive(Debug, Serialize)]
struct ClassSummary {
    class: i32,
    name: &'static str,
    /// Share of the record's duration reported in this class (identifier, debounced).
    share: f64,
    /// Same for the paper's rule alone.
    paper_share: f64,
    /// Time of the first analysis that reported this class, s.
    first_detection: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Summary {
    samples: usize,
    start: f64,
    end: f64,
    sample_rate: f64,
    sample_rate_source: &'static str,
    uniform_sampling: bool,
    max_step_deviation: f64,
    analyses: usize,
    /// Share of the duration before the first analysis (window filling).
    not_ready_share: f64,
    classes: Vec<ClassSummary>,
    notes: Vec<String>,
}

#[derive(Serialize)]
struct JsonOut<'a> {
    settings: &'a Settings,
    summary: &'a Summary,
    timeline: &'a [Row],
}

fn read_input(path: &str) -> Result<String, String> {
    if path == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| format!("reading standard input: {e}"))?;
        Ok(s)
    } else {
        std::fs::read_to_string(path).map_err(|e| format!("reading '{path}': {e}"))
    }
}

fn run(a: &Args) -> Result<(), String> {
    let text = read_input(&a.input)?;
    let table = table::read(
        &text,
        a.time_col.as_ref(),
        a.x_col.as_ref(),
        a.y_col.as_ref(),
    )
    .map_err(|e| format!("{}: {e}", a.input))?;
    let sampling = Sampling::of(&table);
    let mut notes = Vec::new();
    let (rate, source) = match a.sample_rate {
        Some(fs) => {
            if (sampling.rate - fs).abs() > 0.01 * fs {
                notes.push(format!(
                    "the time column gives {:.6} Hz, but --sample-rate {fs} Hz was given: using {fs} Hz",
                    sampling.rate
                ));
            }
            (fs, "given")
        }
        None => (sampling.rate, "inferred from the time column"),
    };
    if !sampling.uniform() {
        notes.push(format!(
            "sampling is not uniform: steps from {:.6e} s to {:.6e} s, the largest deviation {:.1} % from the mean step at line {}; samples are used as if uniform at {rate:.6} Hz",
            sampling.dt_min,
            sampling.dt_max,
            100.0 * sampling.max_deviation,
            sampling.worst_line
        ));
    }

    let clearance = a.clearance.metres(a.units);
    if clearance > 1.0 {
        return Err(format!(
            "--clearance: {clearance} m, expected a clearance in metres ≤ 1 m (was it given in mm or µm? write the unit, e.g. 0.25mm)"
        ));
    }
    let mut settings = Settings::derived(clearance, rate);
    if let Some(w) = a.window {
        settings.window_len = w;
        if a.hop.is_none() {
            settings.hop = (w / 6).max(1);
        }
    }
    if let Some(h) = a.hop {
        settings.hop = h;
    }
    if let Some(k) = a.hysteresis {
        settings.hysteresis = k;
    }
    let mut det = Detector::new(settings.clone()).map_err(|e| e.to_string())?;
    if table.t.len() < settings.window_len {
        notes.push(format!(
            "the record has {} samples, fewer than one analysis window of {}: no class can be identified",
            table.t.len(),
            settings.window_len
        ));
    }

    let scale = a.units.metres();
    let mut rows = Vec::new();
    for i in 0..table.t.len() {
        if det.push(table.x[i] * scale, table.y[i] * scale) {
            rows.push(Row::new(table.t[i], det.decision()));
        }
    }
    if let Some(&t_end) = table.t.last()
        && det.flush()
    {
        rows.push(Row::new(t_end, det.decision()));
    }
    let summary = summarise(&table, &rows, rate, source, &sampling, notes);

    let mut out = String::new();
    match a.format {
        Format::Csv => {
            out.push_str(CSV_HEADER);
            out.push('\n');
            for r in &rows {
                let _ = writeln!(
                    out,
                    "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                    r.time,
                    r.class,
                    r.class_name,
                    r.raw_class,
                    r.paper_class,
                    r.mean_radius_ratio,
                    r.dominant_frequency,
                    r.whirl_frequency,
                    r.horizontal_amplitude_ratio,
                    r.centroid_ratio,
                    r.shortfall_ratio,
                    r.noise_std,
                    r.full_rub_score,
                    r.confidence
                );
            }
        }
        Format::Json => {
            let j = JsonOut {
                settings: &settings,
                summary: &summary,
                timeline: &rows,
            };
            out = serde_json::to_string_pretty(&j).map_err(|e| e.to_string())?;
            out.push('\n');
        }
    }
    let text = if a.quiet {
        None
    } else {
        Some(summary_text(&a.input, &summary, &settings, a))
    };
    match &a.output {
        Some(path) => {
            write_atomically(path, out.as_bytes())?;
            if let Some(t) = text {
                print!("{t}");
                println!(
                    "timeline: {} analyses written to {}",
                    rows.len(),
                    path.display()
                );
            }
        }
        None => {
            std::io::stdout()
                .write_all(out.as_bytes())
                .map_err(|e| format!("writing standard output: {e}"))?;
            if let Some(t) = text {
                eprint!("{t}");
            }
        }
    }
    Ok(())
}

/// Writes to a temporary file beside `path` and renames it into place, so that `path` never
/// holds a partial result.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let name = path
        .file_name()
        .ok_or_else(|| format!("output '{}' is not a file name", path.display()))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".{}.tmp", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("writing '{}': {e}", path.display())
    })
}

fn summarise(
    table: &Table,
    rows: &[Row],
    rate: f64,
    source: &'static str,
    sampling: &Sampling,
    notes: Vec<String>,
) -> Summary {
    let start = table.t[0];
    let end = *table.t.last().unwrap_or(&start);
    // Each reported class holds from its analysis to the next one (the last to the end).
    let total = (end - start).max(f64::MIN_POSITIVE);
    let mut share = [0.0; 4];
    let mut paper = [0.0; 4];
    let mut first = [None; 4];
    for (i, r) in rows.iter().enumerate() {
        let until = rows.get(i + 1).map_or(end, |n| n.time);
        let dt = until - r.time;
        share[r.class as usize] += dt / total;
        paper[r.paper_class as usize] += dt / total;
        if first[r.class as usize].is_none() {
            first[r.class as usize] = Some(r.time);
        }
    }
    let not_ready = rows.first().map_or(end, |r| r.time) - start;
    Summary {
        samples: table.t.len(),
        start,
        end,
        sample_rate: rate,
        sample_rate_source: source,
        uniform_sampling: sampling.uniform(),
        max_step_deviation: sampling.max_deviation,
        analyses: rows.len(),
        not_ready_share: not_ready / total,
        classes: OrbitClass::ALL
            .iter()
            .map(|c| ClassSummary {
                class: c.code(),
                name: c.name(),
                share: share[c.code() as usize],
                paper_share: paper[c.code() as usize],
                first_detection: first[c.code() as usize],
            })
            .collect(),
        notes,
    }
}

fn summary_text(input: &str, s: &Summary, settings: &Settings, a: &Args) -> String {
    let mut t = String::new();
    let _ = writeln!(
        t,
        "units: x, y in {}; clearance {} {}",
        a.units.name(),
        a.clearance.value,
        a.clearance.unit.unwrap_or(a.units).name()
    );
    let _ = writeln!(
        t,
        "{input}: {} samples from {} s to {} s",
        s.samples, s.start, s.end
    );
    let _ = writeln!(
        t,
        "sampling: {:.6} Hz ({}); {}",
        s.sample_rate,
        s.sample_rate_source,
        if s.uniform_sampling {
            format!(
                "uniform (steps within {:.3} % of the mean)",
                100.0 * s.max_step_deviation
            )
        } else {
            format!(
                "NOT uniform (a step deviates {:.1} % from the mean)",
                100.0 * s.max_step_deviation
            )
        }
    );
    let _ = writeln!(
        t,
        "settings: clearance {:e} m, window {} samples, hop {}, hysteresis {}, pendulum frequency {:.2} Hz, split {:.2} Hz",
        settings.clearance,
        settings.window_len,
        settings.hop,
        settings.hysteresis,
        settings.pendulum_frequency,
        settings.split_frequency
    );
    let _ = writeln!(
        t,
        "{} analyses; window filling (not ready): {:.1} % of the time",
        s.analyses,
        100.0 * s.not_ready_share
    );
    let _ = writeln!(
        t,
        "{:<28} {:>8} {:>12} {:>16}",
        "class", "share", "paper rule", "first detected"
    );
    for c in &s.classes {
        let name = OrbitClass::from_code(c.class).map_or("?", |k| k.description());
        let first = c
            .first_detection
            .map_or("-".to_string(), |f| format!("{f} s"));
        let _ = writeln!(
            t,
            "{:<28} {:>7.1}% {:>11.1}% {:>16}",
            format!("{} {}", c.class, name),
            100.0 * c.share,
            100.0 * c.paper_share,
            first
        );
    }
    for n in &s.notes {
        let _ = writeln!(t, "note: {n}");
    }
    t
}
