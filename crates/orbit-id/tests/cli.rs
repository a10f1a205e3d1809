//! Runs the `orbit-id` binary on small generated files.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use fixtures::synth;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("orbit-id-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_orbit-id"))
}

/// Pendulum for 1 s, then backward full rub for 1 s, x and y in mm, with a header.
fn rig_file(path: &PathBuf, header: &str, sep: &str) {
    let c = 0.25e-3;
    let fs = 10e3;
    let fp = orbit_id::pendulum_frequency(c, orbit_id::STANDARD_GRAVITY);
    let mut sig =
        synth::pendulum(c, fs, 1.0, 0.3, fp).then(&synth::full_rub(c, fs, 1.0, -700.0, 1.0));
    synth::add_noise_snr(&mut sig, 20.0, 4);
    let mut s = String::from("# generated test record\n");
    s.push_str(header);
    s.push('\n');
    for i in 0..sig.len() {
        let _ = writeln!(
            s,
            "{}{sep}{}{sep}{}",
            i as f64 / fs,
            sig.x[i] * 1e3,
            sig.y[i] * 1e3
        );
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn json_timeline_and_summary_on_a_rig_record() {
    let d = dir("json");
    let input = d.join("run.csv");
    rig_file(&input, "time,x,y", ",");
    let out = d.join("timeline.json");
    let res = bin()
        .args(["--clearance", "0.25mm", "--units", "mm", "-o"])
        .arg(&out)
        .arg(&input)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&res.stdout);
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    assert!(
        stdout.contains("inferred from the time column") && stdout.contains("uniform"),
        "{stdout}"
    );
    assert!(
        stdout.contains("2 pendulum vibration") && stdout.contains("3 full rub"),
        "{stdout}"
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let classes = v["summary"]["classes"].as_array().unwrap();
    let pend = classes[2]["share"].as_f64().unwrap();
    let rub = classes[3]["share"].as_f64().unwrap();
    assert!(pend > 0.3 && rub > 0.3, "{pend} {rub}");
    let first_rub = classes[3]["first_detection"].as_f64().unwrap();
    assert!(first_rub > 1.0 && first_rub < 1.3, "{first_rub}");
    let tl = v["timeline"].as_array().unwrap();
    assert!(
        tl.iter()
            .any(|r| r["whirl_frequency"].as_f64().unwrap() < -600.0)
    );
    assert!((v["settings"]["clearance"].as_f64().unwrap() - 0.25e-3).abs() < 1e-15);
    // No temporary file is left beside the output.
    let left: Vec<_> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn csv_to_stdout_with_selected_columns_in_micrometres() {
    let d = dir("csv");
    let input = d.join("run.txt");
    // Whitespace separated, named columns, values in mm but declared as µm ×1000 below.
    let c = 0.25e-3;
    let sig = synth::full_rub(c, 5e3, 0.6, 300.0, 1.0);
    let mut s = String::from("t_rel   pos_x   pos_y\n");
    for i in 0..sig.len() {
        let _ = writeln!(
            s,
            "{} {} {}",
            i as f64 / 5e3,
            sig.x[i] * 1e6,
            sig.y[i] * 1e6
        );
    }
    std::fs::write(&input, s).unwrap();
    let res = bin()
        .args([
            "--clearance",
            "250",
            "--units",
            "um",
            "--time-col",
            "t_rel",
            "--x-col",
            "pos_x",
            "--y-col",
            "3",
            "--sample-rate",
            "5000",
        ])
        .arg(&input)
        .output()
        .unwrap();
    assert!(
        res.status.success(),
        "{}",
        String::from_utf8_lossy(&res.stderr)
    );
    let stdout = String::from_utf8_lossy(&res.stdout);
    let mut lines = stdout.lines();
    assert!(lines.next().unwrap().starts_with("time,class,class_name"));
    let last = stdout.lines().last().unwrap();
    assert_eq!(last.split(',').nth(2), Some("full_rub"), "{last}");
    assert!(String::from_utf8_lossy(&res.stderr).contains("(given)"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Runs the tool on a file of `content` in `d` with `--clearance clearance` and output `out`;
/// checks that it failed (exit code 1) and wrote nothing; gives its standard error.
fn refused(d: &Path, clearance: &str, content: &str, out: &Path) -> String {
    let input = d.join("input.csv");
    std::fs::write(&input, content).unwrap();
    let res = bin()
        .args(["--clearance", clearance, "-o"])
        .arg(out)
        .arg(&input)
        .output()
        .unwrap();
    assert_eq!(res.status.code(), Some(1));
    assert!(!out.exists(), "a partial output was written");
    String::from_utf8_lossy(&res.stderr).into_owned()
}

#[test]
fn bad_files_fail_naming_the_line_and_write_nothing() {
    let d = dir("bad");
    let out = d.join("timeline.csv");
    for (content, want) in [
        ("time,x,y\n0,0,0\n0.1,0,nan\n", "line 3"),
        ("time,x,y\n0,0,0\n0.1,0,x1\n", "'x1' is not a number"),
        ("time,x,y\n0,0,0\n0.1,0\n", "is missing"),
        ("time,x,y\n0,0,0\n0.1,0,0\n0.05,0,0\n", "line 4"),
        ("time,a,y\n0,0,0\n", "no x column"),
    ] {
        let err = refused(&d, "0.25mm", content, &out);
        assert!(err.contains(want), "{want}: {err}");
    }
    // A clearance without its unit, read in metres: refused with a hint, nothing written.
    let err = refused(&d, "250", "time,x,y\n0,0,0\n0.1,0,0\n", &out);
    assert!(err.contains("250 m") && err.contains("mm or µm"), "{err}");
    let res = bin().arg("--clearance").output().unwrap();
    assert_eq!(res.status.code(), Some(2));
    let res = bin().arg("--help").output().unwrap();
    assert!(res.status.success() && String::from_utf8_lossy(&res.stdout).contains("--clearance"));
    std::fs::remove_dir_all(&d).unwrap();
}
