"""Co-simulation benchmark: RotorTdb -> OrbitIdentifier under three masters, and memory.

    touchdown-bench cosim TOUCHDOWN_COSIM_BINARY OUT.json [--quick]

* fmpy master: `touchdown.cosim.run` (the demo's master; records 25 outputs per step), the
  same loop recording what the Rust master records, read as it reads it, and the same loop
  recording nothing, only exchanging x, y and stepping both units (the floor of an fmpy
  master);
* Rust-native master: the `touchdown-cosim` binary (fmi crate);
* fmpy.ssp: `touchdown.ssp.simulate` on the SSP of the same system.
At 1, 10 and 100 kHz communication rate (the identifier samples at the same rate). The
fixed cost (unpacking, instantiation) of the Rust master and of fmpy.ssp is removed by
also running 10 steps and taking the difference. A cProfile of the fmpy master at 10 kHz
says where its time goes and counts the FMI calls per step. Memory: the Rust master's RSS
sampled from /proc during a long run, and the RSS of a lean fmpy loop over the same span.
"""
from __future__ import annotations

import cProfile
import json
import pstats
import re
import subprocess
import tempfile
import time
from pathlib import Path

from .. import cosim, ssp as build_ssp
from ..cosim import System
from ..scenarios import load_scenario

SCENARIO = "pendulum_reference"
MIRROR_REALS = ["mean_radius_ratio", "dominant_frequency", "whirl_frequency"]


def rss_kib(pid: int | str = "self") -> tuple[int, int]:
    """(VmRSS, VmHWM) of a process in KiB."""
    text = Path(f"/proc/{pid}/status").read_text()
    rss = int(re.search(r"VmRSS:\s+(\d+)", text).group(1))
    hwm = int(re.search(r"VmHWM:\s+(\d+)", text).group(1))
    return rss, hwm


def rust_master(binary: str, stop: float, step: float, reps: int = 3) -> float:
    """Best wall time of a whole run of the Rust master process (start, opening the FMUs,
    the run, exit), timed from outside."""
    best = float("inf")
    for _ in range(reps):
        t0 = time.perf_counter()
        subprocess.run([binary, "--scenario", SCENARIO, "--stop-time", repr(stop), "--step", repr(step)],
                       check=True, capture_output=True)
        best = min(best, time.perf_counter() - t0)
    return best


def lean_fmpy(values: dict, clearance: float, stop: float, step: float, rss_every: int = 0, mirror: bool = False):
    """The smallest fmpy master: the loop of touchdown.cosim recording nothing (per step get
    x, y; set them; two doStep calls). `mirror` records what the Rust master records per step
    (plant x, y and orbit_truth; identifier orbit_class and three Reals; 4 more FMI calls, x
    and y read again rather than taken from the coupling), so the loop is the Rust master's,
    call for call, in Python. `rss_every` samples the process's memory every that many steps."""
    samples = []
    with System() as s:
        s.start(stop, values, [{"clearance": clearance, "sample_rate": 1.0 / step}])
        ident = s.identifiers[0]
        record = {s.plant: ["x", "y", "orbit_truth"], ident: ["orbit_class", *MIRROR_REALS]} if mirror else None
        t0 = time.perf_counter()

        def sample(k: int):
            samples.append(((k + 1) * step, time.perf_counter() - t0, *rss_kib()))

        tr = s.run(stop, step, record=record, feed_from_record=False, every=max(rss_every, 1),
                   on_step=sample if rss_every else None)
    return tr.wall_time, samples


def profile_fmpy(values: dict, clearance: float, stop: float, step: float) -> dict:
    prof = cProfile.Profile()
    prof.enable()
    cosim.run(values, clearance, stop, step)
    prof.disable()
    st = pstats.Stats(prof)
    n = int(round(stop / step))
    rows = []
    total = 0.0
    for (file, line, func), (cc, nc, tt, ct, callers) in st.stats.items():
        total += tt
        rows.append({"function": f"{Path(file).name}:{func}", "calls": nc, "tottime_s": tt, "cumtime_s": ct})
    rows.sort(key=lambda r: -r["tottime_s"])
    fmi = {}
    for r in rows:
        name = r["function"]
        if name.startswith("fmi2.py:") or name.startswith("fmi1.py:"):
            fmi[name.split(":", 1)[1]] = {"per_step": r["calls"] / n, "cumtime_s": r["cumtime_s"]}

    def cum(pattern: str) -> float:
        return sum(r["cumtime_s"] for r in rows if re.fullmatch(pattern, r["function"]))

    return {"steps": n, "total_tottime_s": total, "top": rows[:15], "fmi_calls": fmi,
            "doStep_cumtime_s": cum(r"fmi2\.py:doStep"),
            "record_cumtime_s": cum(r"cosim\.py:take")}


def perf_rust(binary: str, stop: float, step: float) -> dict | None:
    """Share of the Rust master's samples per shared object (perf record), if perf works here."""
    import shutil

    if not shutil.which("perf"):
        return None
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "perf.data"
        r = subprocess.run(["perf", "record", "-q", "-o", str(data), "-F", "2999", binary, "--scenario", SCENARIO,
                            "--stop-time", repr(stop), "--step", repr(step)], capture_output=True, text=True)
        if r.returncode != 0 or not data.exists():
            return None
        rep = subprocess.run(["perf", "report", "-i", str(data), "--stdio", "--no-children", "--sort", "dso"],
                             capture_output=True, text=True).stdout
    shares = {}
    for line in rep.splitlines():
        mm = re.match(r"\s*([0-9.]+)%\s+(\S+)", line)
        if mm:
            shares[mm.group(2)] = float(mm.group(1))
    return {"stop_time": stop, "step": step, "dso_percent": shares}


def run(binary: str, out_path: Path, quick: bool) -> int:
    values, entry = load_scenario(SCENARIO)
    clearance = entry["identifier_clearance"]
    rates = {1e3: 2.0, 1e4: 1.0, 1e5: 0.2} if not quick else {1e3: 0.5, 1e4: 0.2, 1e5: 0.03}
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for rate, stop in rates.items():
            step = 1.0 / rate
            n = int(round(stop / step))
            row = {"rate_hz": rate, "step_s": step, "stop_time": stop, "steps": n}
            reps = 2 if quick else 3
            row["fmpy_s"] = min(cosim.run(values, clearance, stop, step).wall_time for _ in range(reps))
            row["fmpy_lean_s"] = min(lean_fmpy(values, clearance, stop, step)[0] for _ in range(reps))
            row["fmpy_mirror_s"] = min(lean_fmpy(values, clearance, stop, step, mirror=True)[0] for _ in range(reps))
            # The Rust master runs 10 times as long (for timing resolution), scaled back to n steps.
            long_, short = rust_master(binary, 10 * stop, step), rust_master(binary, 10 * step, step)
            row["rust_total_s"] = long_
            row["rust_s"] = max(long_ - short, 1e-9) * n / (10 * n - 10)
            ssp = Path(tmp) / f"{SCENARIO}_{int(rate)}.ssp"
            build_ssp.build(SCENARIO, ssp, step)
            # At least 5000 steps, so that the per-step time stands out of the fixed cost.
            ssp_stop = max(stop, 5000 * step)
            n_ssp = int(round(ssp_stop / step))
            ssp_long = ssp_short = float("inf")
            for _ in range(reps):
                t0 = time.perf_counter()
                build_ssp.simulate(ssp, ssp_stop, step)
                ssp_long = min(ssp_long, time.perf_counter() - t0)
                t0 = time.perf_counter()
                build_ssp.simulate(ssp, 10 * step, step)
                ssp_short = min(ssp_short, time.perf_counter() - t0)
            row["ssp_total_s"] = ssp_long
            row["ssp_stop_time"] = ssp_stop
            row["ssp_s"] = max(ssp_long - ssp_short, 1e-9) * n / (n_ssp - 10)
            for k in ("fmpy", "fmpy_lean", "fmpy_mirror", "rust", "ssp"):
                row[f"{k}_us_per_step"] = 1e6 * row[f"{k}_s"] / n
            row["ratio_fmpy_over_rust"] = row["fmpy_s"] / row["rust_s"]
            row["ratio_lean_over_rust"] = row["fmpy_lean_s"] / row["rust_s"]
            row["ratio_mirror_over_rust"] = row["fmpy_mirror_s"] / row["rust_s"]
            row["ratio_ssp_over_rust"] = row["ssp_s"] / row["rust_s"]
            print(f"cosim {rate:>8.0f} Hz: fmpy {row['fmpy_us_per_step']:.1f} us/step, lean fmpy "
                  f"{row['fmpy_lean_us_per_step']:.1f}, Rust {row['rust_us_per_step']:.2f}, ssp "
                  f"{row['ssp_us_per_step']:.1f}", flush=True)
            results.append(row)

    prof = profile_fmpy(values, clearance, 0.2 if quick else 0.5, 1e-4)
    rust_prof = perf_rust(binary, 2.0 if quick else 5.0, 1e-4)

    # Memory: the Rust master over a long run, RSS sampled from /proc.
    mem_stop = 10.0 if quick else 60.0
    mem_step = 1e-4
    proc = subprocess.Popen([binary, "--scenario", SCENARIO, "--stop-time", repr(mem_stop), "--step", repr(mem_step)],
                            stdout=subprocess.PIPE, text=True)
    samples = []
    t0 = time.perf_counter()
    while proc.poll() is None:
        try:
            samples.append((time.perf_counter() - t0, *rss_kib(proc.pid)))
        except (FileNotFoundError, AttributeError, ProcessLookupError):
            break
        time.sleep(0.01)
    out = proc.communicate()[0]
    rust_wall = float(re.search(r"in ([0-9.eE+-]+) s wall time", out).group(1))
    # Peak RSS as /usr/bin/time -v reports it (the process's high-water mark, from wait4).
    peak = None
    if Path("/usr/bin/time").exists():
        r = subprocess.run(["/usr/bin/time", "-v", binary, "--scenario", SCENARIO, "--stop-time", repr(mem_stop),
                            "--step", repr(mem_step)], capture_output=True, text=True)
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
        peak = int(m.group(1)) if m else None
    lean_stop = 10.0 if quick else 60.0
    every = int(round(0.5 / mem_step))
    lean_wall, lean_samples = lean_fmpy(values, clearance, lean_stop, mem_step, rss_every=every)
    memory = {
        "stop_time": mem_stop, "step": mem_step, "steps": int(round(mem_stop / mem_step)),
        "rust_wall_s": rust_wall, "rust_samples": samples, "rust_peak_rss_kib_time_v": peak,
        "trace_bytes_per_step": 8 * 3 + 4 * 2 + 8 * 3,
        "lean_fmpy_stop_time": lean_stop, "lean_fmpy_wall_s": lean_wall, "lean_fmpy_samples": lean_samples,
    }
    out_path.write_text(json.dumps({"scenario": SCENARIO, "rates": results, "profile": prof, "rust_profile": rust_prof, "memory": memory,
                                    "fmpy_version": __import__("fmpy").__version__}, indent=1))
    return 0
