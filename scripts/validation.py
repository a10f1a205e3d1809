#!/usr/bin/env python3
"""Regenerates docs/validation.md and its plots from scratch: the coupled FMUs (RotorTdb ->
OrbitIdentifier under fmpy) on the reference scenarios of scenarios/index.json, noise-free and
with white Gaussian sensor noise, the paper's rule against the full identifier, detection
latency, and the robustness study "Real installation" (clearance parameter error, TDB wear,
sensor zero offset, sensor gains, runout, and their combinations).

    scripts/validation.py                     # the full study (616 coupled runs, about 2 min on 2 cores)
    scripts/validation.py --quick             # shorter runs, fewer cases (what the test runs, ~30 s)
    scripts/validation.py --no-robustness     # without the robustness study
    scripts/validation.py --robustness-only   # only the robustness study, spliced into the
                                              # existing document and summary.json

Every run couples ONE RotorTdb to TWO OrbitIdentifier instances in the same loop (Jacobi, as
cosim.run: the identifiers get the plant outputs of the end of the previous step): one with
bore_estimation = true (the default, the identifier as shipped) and one with
bore_estimation = false (every cue measured against the clearance parameter and the sensor
zero). The FMUs are copied from target/fmu (or TOUCHDOWN_FMU_DIR) once at the start, so a
rebuild during the study does not mix two builds.

Definitions used throughout (also stated in the generated document):
- accuracy: the share of communication points where the identified class equals the plant's
  orbit_truth, counted after the warm-up (the first `warmup` seconds) and away from every
  change of the truth: from one truth window (0.1 s) before it, since the truth is itself a
  trailing-window estimate, to one analysis window after it, since the identifier cannot know a
  new response before a window of it has been seen;
- SNR: 10 log10(P_s / sigma^2) with P_s = c^2 / 2, the power per axis of the displacement of a
  rotor on its bearing (|x + i y| = c, c the scenario's true clearance), sigma the noise
  standard deviation per axis;
- latency: for every established response (a stretch of constant truth lasting two analysis
  windows or more), the time from its start (from the drop for the first one) to the instant
  after which the identified class equals it until the stretch ends;
- analysis window: the identifier's, derived from its clearance parameter (three pendulum
  periods of sqrt(g / clearance)).
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
import multiprocessing as mp
import os
import shutil
import sys
import tempfile
import time
import zipfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import cosim  # noqa: E402

SNRS = [40, 30, 20, 10, 5, 0]
STEP = 1e-4
NAMES = cosim.CLASS_NAMES
TRUTH_WINDOW = 0.1  # RotorTdb's default truth_window [s]; no scenario changes it

# Robustness study.
ROBUST_SNRS = [None, 20, 10]
ROBUST_SEED = 1
OFFSET = 0.15  # sensor zero offset, in clearances
RUNOUT = 0.05  # sensor runout, in clearances
EPS = [-0.2, -0.1, 0.1, 0.2]
WEAR = [0.1, 0.2]
DIRECTIONS = [0, 45, 90, 135, 180, 225, 270, 315]
GAINS = [(0.9, 1.1), (1.1, 0.9), (0.9, 0.9), (1.1, 1.1)]
COMBINED = [(-0.2, 45), (0.2, 135), (-0.2, 225), (0.2, 315)]
COMBINED_GAINS = (0.9, 1.1)
CLASSIFIERS = [("on", "estimator on"), ("off", "estimator off"), ("paper", "paper rule")]
GROUPS = [
    ("ideal", "ideal"),
    ("clearance", "clearance parameter error"),
    ("wear", "TDB wear"),
    ("offset", "sensor zero offset"),
    ("gains", "sensor gains"),
    ("runout", "runout"),
    ("combined", "all combined"),
]


def floor_for(snr) -> float | None:
    """The accuracy target at a noise level (None: noise-free); None when there is none."""
    if snr is None or snr >= 20:
        return 0.99
    if snr >= 10:
        return 0.95
    return None


def snr_label(snr) -> str:
    return "noise-free" if snr is None else f"{snr} dB"


def snr_key(snr) -> str:
    return "clean" if snr is None else str(snr)


@dataclass(frozen=True)
class Condition:
    """An installation: imperfections of the plant's sensors and bore, and the clearance the
    identifier is given, all lengths in units of the scenario's true clearance c."""

    key: str
    group: str
    label: str
    eps: float = 0.0  # identifier clearance = (1 + eps) c
    wear: float = 0.0  # plant clearance_wear / c
    direction: float | None = None  # sensor zero offset direction [deg], magnitude OFFSET
    gains: tuple = (1.0, 1.0)
    runout: float = 0.0  # plant sensor_runout / c (phase 0)

    def plant_values(self, c: float) -> dict:
        v = {}
        if self.wear:
            v["clearance_wear"] = self.wear * c
        if self.direction is not None:
            ox, oy = self.offset()
            v["sensor_offset_x"] = ox * c
            v["sensor_offset_y"] = oy * c
        if self.gains != (1.0, 1.0):
            v["sensor_gain_x"], v["sensor_gain_y"] = self.gains
        if self.runout:
            v["sensor_runout"] = self.runout * c
            v["sensor_runout_phase"] = 0.0
        return v

    def offset(self) -> tuple[float, float]:
        """The true bore centre in the sensors' frame, in clearances."""
        if self.direction is None:
            return 0.0, 0.0
        a = math.radians(self.direction)
        return OFFSET * math.cos(a), OFFSET * math.sin(a)

    def identifier_clearance(self, c: float) -> float:
        return (1.0 + self.eps) * c

    def equivalent_eps(self) -> float:
        """The clearance error the identifier makes against the bore the rotor meets."""
        return (1.0 + self.eps) / (1.0 + self.wear) - 1.0


def all_conditions() -> list[Condition]:
    out = [Condition("ideal", "ideal", "ideal")]
    out += [Condition(f"eps{100 * e:+.0f}", "clearance", f"clearance {100 * e:+.0f} %", eps=e) for e in EPS]
    out += [Condition(f"wear{w:g}", "wear", f"wear {w:g} c", wear=w) for w in WEAR]
    out += [Condition(f"offset{d:03d}", "offset", f"offset {d}°", direction=d) for d in DIRECTIONS]
    out += [Condition(f"gains{gx:g}x{gy:g}", "gains", f"gains {gx:g}/{gy:g}", gains=(gx, gy)) for gx, gy in GAINS]
    out += [Condition(f"runout{RUNOUT:g}", "runout", f"runout {RUNOUT:g} c", runout=RUNOUT)]
    out += [Condition(f"combined{100 * e:+.0f}@{d:03d}", "combined", f"{100 * e:+.0f} % @ {d}°",
                      eps=e, direction=d, gains=COMBINED_GAINS, runout=RUNOUT) for e, d in COMBINED]
    return out


CONDITIONS = {c.key: c for c in all_conditions()}
QUICK_CONDITIONS = ["ideal", "eps-20", "eps+20", "offset045", "offset225", "gains0.9x1.1",
                    f"runout{RUNOUT:g}", "combined-20@045"]


def window_seconds(clearance: float, fs: float = 1 / STEP) -> float:
    """Analysis window of the identifier at its derived defaults: three pendulum periods."""
    fp = np.sqrt(9.80665 / clearance) / (2 * np.pi)
    return np.ceil(3 * fs / fp) / fs


def scored_mask(t: np.ndarray, truth: np.ndarray, warmup: float, grace: float) -> np.ndarray:
    """Points that count: after the warm-up and away from changes of the truth, from one truth
    window before a change (the truth is a trailing-window estimate and changes late) to one
    analysis window after it (the identifier needs a window of the new response)."""
    mask = t >= warmup
    changes = t[1:][truth[1:] != truth[:-1]]
    for tc in changes:
        mask &= ~((t >= tc - TRUTH_WINDOW) & (t < tc + grace))
    return mask


def latencies(t: np.ndarray, truth: np.ndarray, ident: np.ndarray, window: float):
    """Detection latency of every established response.

    A stretch of constant truth lasting at least two analysis windows is an established
    response; its latency runs from its start (from the drop, t = 0, for the first one) to the
    instant after which the identified class equals it until the stretch ends (None: never).
    Shorter stretches are transients (the first impacts before a response settles); they are
    returned with latency "transient"."""
    out = []
    edges = np.flatnonzero(truth[1:] != truth[:-1]) + 1
    starts = np.r_[0, edges]
    ends = np.r_[edges, len(t)]
    first = True
    for s, e in zip(starts, ends):
        if truth[s] == 0:
            continue
        if t[e - 1] - t[s] < 2 * window:
            out.append((float(t[s]), int(truth[s]), "transient"))
            continue
        origin = 0 if first else s
        first = False
        wrong = np.flatnonzero(ident[s:e] != truth[s])
        if len(wrong) == 0:
            settled = s
            # Already right at the start of the stretch: when did it become right?
            while settled > origin and ident[settled - 1] == truth[s]:
                settled -= 1
        elif wrong[-1] == e - s - 1:
            out.append((float(t[origin]), int(truth[s]), None))
            continue
        else:
            settled = s + wrong[-1] + 1
        out.append((float(t[origin]), int(truth[s]), float(t[settled] - t[origin])))
    return out


def established(lats):
    return [l for (_, _, l) in lats if l != "transient"]


def latency_ratio(lats, window: float) -> float:
    """Slowest established response over its two-window target (inf: one never reported, 0: no
    established response)."""
    est = established(lats)
    if any(l is None for l in est):
        return math.inf
    return max((l / (2 * window) for l in est), default=0.0)


BORE_OUTPUTS = ["bore_centre_x", "bore_centre_y", "bore_radius", "bore_quality", "bore_valid"]


def dual_run(values: dict, clearance: float, stop: float, fmu_dir: Path):
    """ONE RotorTdb coupled to TWO OrbitIdentifiers (bore_estimation true and false), Jacobi as
    cosim.run. Records the lean columns per communication point and the bore estimate and the
    plant's effective clearance at the end."""
    plant = cosim.Unit(fmu_dir / "RotorTdb.fmu", "plant")
    on = cosim.Unit(fmu_dir / "OrbitIdentifier.fmu", "identifier_on")
    off = cosim.Unit(fmu_dir / "OrbitIdentifier.fmu", "identifier_off")
    units = (plant, on, off)
    try:
        for u in units:
            u.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        plant.set_start_values(values)
        common = {"clearance": clearance, "sample_rate": 1.0 / STEP}
        on.set_start_values({**common, "bore_estimation": True})
        off.set_start_values({**common, "bore_estimation": False})
        for u in units:
            u.fmu.enterInitializationMode()
            u.fmu.exitInitializationMode()
            u.initialized = True
        p_real = [plant.vars[k].valueReference for k in ("x", "y", "penetration", "x_true", "y_true")]
        p_truth = [plant.vars["orbit_truth"].valueReference]
        x_in = [on.vars[k].valueReference for k in ("x", "y")]
        on_int = [on.vars[k].valueReference for k in ("orbit_class", "raw_class", "paper_class")]
        off_int = [off.vars["orbit_class"].valueReference]
        n = int(round(stop / STEP))
        real = np.zeros((n + 1, 5))
        ints = np.zeros((n + 1, 5), dtype=np.int8)  # truth, on class, on raw, paper, off class

        def record(k: int):
            real[k] = plant.fmu.getReal(p_real)
            ints[k, 0] = plant.fmu.getInteger(p_truth)[0]
            ints[k, 1:4] = on.fmu.getInteger(on_int)
            ints[k, 4] = off.fmu.getInteger(off_int)[0]

        record(0)
        t_wall = time.perf_counter()
        for k in range(n):
            t = k * STEP
            xy = list(real[k, :2])
            on.fmu.setReal(x_in, xy)
            off.fmu.setReal(x_in, xy)
            # fmpy raises an FMICallException when a step fails.
            for u in units:
                u.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=STEP)
            record(k + 1)
        wall = time.perf_counter() - t_wall
        end = on.get(on.refs(BORE_OUTPUTS))
        end["effective_clearance"] = plant.get(plant.refs(["effective_clearance"]))["effective_clearance"]
    finally:
        for u in units:
            u.free()
    # The radius the journal centre traces while in contact over the last truth window (true
    # displacement, about the nominal bore centre: the bore plus the housing's own motion).
    tail = (np.arange(n + 1) * STEP >= stop - TRUTH_WINDOW) & (real[:, 2] > 0)
    end["traced_radius"] = float(np.mean(np.hypot(real[tail, 3], real[tail, 4]))) if tail.any() else math.nan
    cols = {"time": np.arange(n + 1) * STEP, "x": real[:, 0], "y": real[:, 1], "penetration": real[:, 2],
            "orbit_truth": ints[:, 0], "orbit_class": ints[:, 1], "raw_class": ints[:, 2],
            "paper_class": ints[:, 3], "off_class": ints[:, 4]}
    return cols, end, wall


def one_run(job):
    """A coupled run, scored in the worker; returns the scores (picklable) and, for the
    noise-free ideal runs, the series the plots need."""
    name, ckey, snr, seed, stop, warmup, fmu_dir = job
    cond = CONDITIONS[ckey]
    values, entry = cosim.load_scenario(name)
    c = entry["identifier_clearance"]
    values = dict(values)
    values.update(cond.plant_values(c))
    values["sensor_noise_std"] = 0.0 if snr is None else cosim.noise_std_for_snr(snr, c)
    values["noise_seed"] = seed
    c_id = cond.identifier_clearance(c)
    cols, end, wall = dual_run(values, c_id, stop or entry["stop_time"], Path(fmu_dir))
    window = float(window_seconds(c_id))
    t, truth = cols["time"], cols["orbit_truth"]
    mask = scored_mask(t, truth, warmup, window)
    score = {}
    for key, col in (("on", "orbit_class"), ("raw", "raw_class"), ("paper", "paper_class"), ("off", "off_class")):
        score[key] = float(np.mean(cols[col][mask] == truth[mask])) if mask.any() else math.nan
    lats = latencies(t, truth, cols["orbit_class"], window)
    after = t >= warmup
    out = {"score": score, "lat": lats, "window": window, "end": end, "scored": int(mask.sum()),
           "max_gap": float(max(0.0, -cols["penetration"][after].min()) / c) if after.any() else 0.0}
    if ckey == "ideal" and snr is None:
        out["series"] = {k: cols[k] for k in ("time", "x", "y", "orbit_truth", "orbit_class", "paper_class", "off_class")}
    return job[:4], out, wall


def snapshot_fmus(dest: Path) -> dict:
    """Copies both FMUs (a rebuild may replace them during the study), checks the copies are
    whole zip files (retrying while a build is writing them) and returns their digests."""
    src = cosim.FMU_DIR
    info = {}
    for name in ("RotorTdb.fmu", "OrbitIdentifier.fmu"):
        for attempt in range(10):
            if not (src / name).exists():
                raise SystemExit(f"validation: {src / name} not found; build the FMUs first (scripts/build-fmus)")
            shutil.copy2(src / name, dest / name)
            try:
                with zipfile.ZipFile(dest / name) as z:
                    if z.testzip() is None:
                        break
            except zipfile.BadZipFile:
                pass
            time.sleep(3)
        else:
            raise SystemExit(f"validation: {src / name} is not a complete FMU (is a build running?)")
        data = (dest / name).read_bytes()
        info[name] = {"sha256": hashlib.sha256(data).hexdigest()[:12],
                      "built": time.strftime("%Y-%m-%d %H:%M", time.localtime((src / name).stat().st_mtime))}
    from fmpy import read_model_description

    names = {v.name for v in read_model_description(str(dest / "OrbitIdentifier.fmu")).modelVariables}
    missing = [n for n in ["bore_estimation"] + BORE_OUTPUTS if n not in names]
    if missing:
        raise SystemExit(f"validation: OrbitIdentifier.fmu lacks {', '.join(missing)}; rebuild it (scripts/build-fmus)")
    return info


def finite(v: float):
    """v, or None (JSON null) when it is infinite: a response never reported."""
    return None if math.isinf(v) else v


def pct(v: float) -> str:
    return "n/a" if v is None or math.isnan(v) else f"{100 * v:.1f}"


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true",
                   help="1 seed, noise-free and 20 dB only, 0.6 s runs, a reduced robustness set")
    p.add_argument("--seeds", type=int, default=3, help="noise seeds of the SNR sweep (default 3)")
    p.add_argument("--out", type=Path, default=ROOT / "docs")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--warmup", type=float, default=0.25, help="warm-up excluded from accuracy [s]")
    p.add_argument("--scenarios", help="comma-separated subset of the scenarios (development)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--no-robustness", action="store_true", help="skip the robustness study")
    g.add_argument("--robustness-only", action="store_true",
                   help="only the robustness study: replaces the 'Real installation' section of an existing "
                        "<out>/validation.md and the robustness part of its summary.json")
    a = p.parse_args(argv)

    index = json.loads((cosim.SCENARIOS / "index.json").read_text())["scenarios"]
    if a.scenarios:
        wanted = a.scenarios.split(",")
        unknown = set(wanted) - {e["name"] for e in index}
        if unknown:
            raise SystemExit(f"validation: unknown scenario(s) {', '.join(sorted(unknown))}")
        index = [e for e in index if e["name"] in wanted]
    names = [e["name"] for e in index]
    entries = {e["name"]: e for e in index}
    snrs = [20] if a.quick else SNRS
    seeds = list(range(1, 2 if a.quick else a.seeds + 1))
    stop = 0.6 if a.quick else None
    robust = not a.no_robustness
    legacy = not a.robustness_only
    rsnrs = [None, 20] if a.quick else ROBUST_SNRS
    conds = [CONDITIONS[k] for k in QUICK_CONDITIONS] if a.quick else all_conditions()

    # Jobs: (scenario, condition, snr, seed); the ideal runs are shared by both parts.
    keys = []
    if legacy:
        keys += [(n, "ideal", None, 1) for n in names]
        keys += [(n, "ideal", s, k) for n in names for s in snrs for k in seeds]
    if robust:
        keys += [(n, c.key, s, ROBUST_SEED) for s in rsnrs for c in conds for n in names]
    keys = list(dict.fromkeys(keys))

    tmp = Path(tempfile.mkdtemp(prefix="validation-fmus-"))
    try:
        fmus = snapshot_fmus(tmp)
        jobs = [k + (stop, a.warmup, str(tmp)) for k in keys]
        t0 = time.perf_counter()
        results = {}
        with mp.get_context("spawn").Pool(a.workers) as pool:
            for i, (key, out, wall) in enumerate(pool.imap_unordered(one_run, jobs), 1):
                results[key] = out
                el = time.perf_counter() - t0
                sys.stderr.write(f"\r  {i}/{len(jobs)} coupled runs, {el:.0f} s, about {el / i * (len(jobs) - i):.0f} s to go  ")
                sys.stderr.flush()
        sys.stderr.write("\n")
        elapsed = time.perf_counter() - t0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    figs = a.out / "validation"
    figs.mkdir(parents=True, exist_ok=True)
    grace = {n: window_seconds(entries[n]["identifier_clearance"]) for n in names}
    cpu_h = f"{len(jobs)} coupled co-simulations, {elapsed:.0f} s wall time on {a.workers} worker(s)"
    fmu_line = ("FMUs: OrbitIdentifier.fmu sha256 {0[sha256]} (built {0[built]}), RotorTdb.fmu sha256 {1[sha256]} "
                "(built {1[built]})").format(fmus["OrbitIdentifier.fmu"], fmus["RotorTdb.fmu"])

    # Documented limits: ideal cells with noise that every classifier misses while the flights
    # of the noise-free run are smaller than the noise standard deviation.
    limits = find_limits(results, names, sorted({s for s in (snrs if legacy else []) + rsnrs if s is not None}, reverse=True),
                         seeds if legacy else [ROBUST_SEED])
    limited = {(l["scenario"], l["snr"]) for l in limits}

    summary = {"scenarios": names, "quick": a.quick, "fmus": fmus, "limits": limits}
    md = header(a, fmu_line, cpu_h)
    if legacy:
        md += legacy_section(a, results, names, entries, grace, snrs, seeds, figs, limits, limited, summary)
    if robust:
        rob_md, rob_summary = robustness_section(a, results, names, entries, rsnrs, conds, figs, limits, limited,
                                                 len([k for k in keys if k[2] in rsnrs and k[3] == ROBUST_SEED]),
                                                 elapsed if not legacy else None)
        summary["robustness"] = rob_summary
    if legacy:
        if robust:
            md += rob_md
        md += compute_cost()
    doc = a.out / "validation.md"
    sum_path = figs / "summary.json"
    if legacy:
        text = "\n".join(md) + "\n"
    else:
        old = doc.read_text() if doc.exists() else ""
        text = splice(old, "\n".join(rob_md) + "\n", "\n".join(md) + "\n")
        if sum_path.exists():
            prev = json.loads(sum_path.read_text())
            prev.update({"robustness": summary["robustness"], "fmus_robustness": fmus,
                         "limits": merge_limits(prev.get("limits", []), limits)})
            summary = prev
    doc.write_text(text)
    sum_path.write_text(json.dumps(summary, indent=1, default=float))
    print(text)
    print(f"validation: {cpu_h}; wrote {doc} and {figs}/", file=sys.stderr)
    return 0


BEGIN, END = "<!-- robustness -->", "<!-- /robustness -->"


def splice(old: str, section: str, fresh_header: str) -> str:
    """Replaces the robustness section of an existing document (between the markers), or
    appends it; with no document, the header and the section alone."""
    if BEGIN in old and END in old:
        head, rest = old.split(BEGIN, 1)
        return head + section.strip("\n") + rest.split(END, 1)[1]
    if old:
        return old.rstrip("\n") + "\n\n" + section
    return fresh_header + "\n" + section


def merge_limits(old, new):
    snrs = {l["snr"] for l in new}
    return [l for l in old if l["snr"] not in snrs] + new


def find_limits(results, names, snrs, seeds):
    out = []
    for n in names:
        clean = results.get((n, "ideal", None, 1)) or results.get((n, "ideal", None, ROBUST_SEED))
        if clean is None:
            continue
        gap = clean["max_gap"]
        for s in snrs:
            floor = floor_for(s)
            runs = [results[(n, "ideal", s, k)] for k in seeds if (n, "ideal", s, k) in results]
            if floor is None or not runs:
                continue
            acc = {k: float(np.mean([r["score"][k] for r in runs])) for k, _ in CLASSIFIERS}
            sigma = 1.0 / math.sqrt(2.0 * 10 ** (s / 10.0))  # noise std per axis, in clearances
            if max(acc.values()) < floor and gap < sigma:
                out.append({"scenario": n, "snr": s, "accuracy": acc, "max_gap": gap, "noise_std": sigma,
                            "floor": floor})
    return out


def limit_sentence(l) -> str:
    acc = l["accuracy"]
    return (f"{l['scenario']} at {l['snr']} dB is missed by every classifier in the perfect installation "
            f"(estimator on {pct(acc['on'])} %, off {pct(acc['off'])} %, paper rule {pct(acc['paper'])} %, "
            f"target {100 * l['floor']:.0f} %): its flights lift the journal at most {100 * l['max_gap']:.1f} % "
            f"of c off the race (largest gap after the warm-up of the noise-free run), less than the noise "
            f"standard deviation there ({100 * l['noise_std']:.1f} % of c per axis), so the bouncing is buried "
            f"in the noise — a limit of the measurement, recorded as such; the targets give the worst figure "
            f"with and apart from it.")


def header(a, fmu_line, cpu_h):
    return ["# Validation of the orbit identifier", "",
            "Generated by `scripts/validation.py`" + (" --quick" if a.quick else "") +
            f" on {time.strftime('%Y-%m-%d')}: {cpu_h}; each run couples one RotorTdb to two OrbitIdentifier "
            f"instances under fmpy (Jacobi, communication step {STEP:g} s, identifiers sampling at "
            f"{1 / STEP:g} Hz, default identifier settings apart from `bore_estimation`). {fmu_line}. "
            "Regenerate with `scripts/validation.py`; do not edit by hand.", "",
            "**Definitions.** *Accuracy*: share of communication points where the identified class "
            "equals the plant's `orbit_truth` (decided from the plant's contact physics, never from "
            f"spectra), counted after the first {a.warmup:g} s and away from every change of the truth "
            f"(from one truth window, {TRUTH_WINDOW:g} s, before it — the truth is itself a trailing-window "
            "estimate — to one analysis window after it). *SNR*: 10·log10(P_s/σ²) with "
            "P_s = c²/2, the power per axis of the displacement of a rotor on its bearing (c the scenario's "
            "true clearance, `identifier_clearance` of `scenarios/index.json`), σ the "
            "white Gaussian noise standard deviation per axis (`sensor_noise_std` of RotorTdb). "
            "*Latency*: for every established response (a stretch of constant truth lasting two "
            "analysis windows or more), the time from its start — from the drop for the first one — "
            "to the instant after which the identified class equals it until the stretch ends; "
            "shorter stretches (the first impacts before a response settles) are transients. The "
            "*analysis window* is the identifier's, three pendulum periods derived from its `clearance` "
            "parameter. *Estimator on*: the identifier as shipped (`orbit_class`, `bore_estimation` = true: "
            "it estimates the bore's centre and radius from the orbit and measures every cue against "
            "them); *estimator off*: the same identifier with `bore_estimation` = false (every cue "
            "measured against a circle of radius `clearance` about the sensor zero); "
            "*paper rule*: the source paper's method alone on the same window — mean radial "
            "displacement against the clearance, then the dominant frequency of `x` "
            "(`paper_class` of the estimator-on instance, not debounced); *raw*: the full identifier "
            "on one analysis, not debounced.", "",
            "**Imperfections** (section *Real installation*; lengths in units of c). *Clearance parameter "
            "error* ε: the identifier's `clearance` is (1+ε)·c, what the user believes. *Wear* w: RotorTdb's "
            "`clearance_wear` = w·c, the bore the rotor meets is (1+w)·c while the identifier is given c "
            "(equivalent to ε = 1/(1+w) − 1). *Sensor zero offset*: `sensor_offset_x`, `sensor_offset_y` "
            f"of magnitude {OFFSET:g} c in a direction φ (the sensors are zeroed off the bore centre, which "
            "then sits at the offset in the sensors' frame). *Gains* (g_x, g_y): `sensor_gain_x`, "
            "`sensor_gain_y`, the bore reads as an ellipse of semi-axes g_x·c, g_y·c. *Runout*: "
            f"`sensor_runout` = {RUNOUT:g} c (phase 0), a line at the spin frequency turning with the rotor. "
            "The sensor reads offset + gain·(true displacement + runout) + noise; the SNR stays defined "
            "from the true c.", ""]


def legacy_section(a, results, names, entries, grace, snrs, seeds, figs, limits, limited, summary):
    rows_clean = []
    for n in names:
        r = results[(n, "ideal", None, 1)]
        rows_clean.append((n, r["score"]["on"], r["score"]["raw"], r["score"]["off"], r["score"]["paper"], r["lat"]))
    noisy = {}  # (name, snr) -> (identifier mean, min over seeds, paper mean)
    for n in names:
        for s in snrs:
            acc = [results[(n, "ideal", s, k)]["score"]["on"] for k in seeds]
            pap = [results[(n, "ideal", s, k)]["score"]["paper"] for k in seeds]
            noisy[(n, s)] = (float(np.mean(acc)), float(np.min(acc)), float(np.mean(pap)))

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(names), 1, figsize=(8, 1.6 * len(names)), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for ax, n in zip(axes, names):
        r = results[(n, "ideal", None, 1)]["series"]
        ax.step(r["time"], r["orbit_truth"], where="post", lw=3, alpha=0.45, label="truth")
        ax.step(r["time"], r["orbit_class"], where="post", lw=1.2, label="identifier (estimator on)")
        ax.step(r["time"], r["off_class"], where="post", lw=1.0, ls="--", label="estimator off")
        ax.step(r["time"], r["paper_class"], where="post", lw=0.8, ls=":", label="paper rule")
        ax.set_yticks([0, 1, 2, 3], ["none", "bounce", "pend.", "rub"], fontsize=7)
        ax.set_ylim(-0.3, 3.3)
        ax.set_title(n, fontsize=9, loc="left")
    axes[0].legend(fontsize=7, ncol=4, loc="lower right")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(figs / "timelines.png", dpi=110)
    plt.close(fig)

    ncol = min(4, len(names))
    nrow = math.ceil(len(names) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(2.6 * ncol, 2.7 * nrow + 0.5), squeeze=False)
    for ax in axes.flat[len(names):]:
        ax.set_visible(False)
    for ax, n in zip(axes.flat, names):
        r = results[(n, "ideal", None, 1)]["series"]
        c = entries[n]["identifier_clearance"]
        u = np.linspace(0, 2 * np.pi, 200)
        ax.plot(np.cos(u), np.sin(u), "k--", lw=0.7)
        tail = r["time"] > 0.5 * r["time"][-1]
        ax.plot(r["x"][tail] / c, r["y"][tail] / c, lw=0.4)
        ax.set_xlim(-1.6, 1.6)
        ax.set_ylim(-1.6, 1.6)
        ax.set_aspect("equal")
        ax.set_title(n, fontsize=8)
    fig.suptitle("orbits, second half of each run (axes in clearances)")
    fig.tight_layout()
    fig.savefig(figs / "orbits.png", dpi=110)
    plt.close(fig)

    if not a.quick:
        fig, ax = plt.subplots(figsize=(7, 4))
        for i, n in enumerate(names):
            ax.plot(snrs, [100 * noisy[(n, s)][0] for s in snrs], "o-", color=f"C{i}", label=n)
            ax.plot(snrs, [100 * noisy[(n, s)][2] for s in snrs], "x:", color=f"C{i}", alpha=0.6)
        ax.set_xlabel("SNR [dB]")
        ax.set_ylabel("accuracy after warm-up [%]")
        ax.set_title("full identifier (o, solid) and paper rule alone (x, dotted)")
        ax.invert_xaxis()
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(figs / "noise.png", dpi=110)
        plt.close(fig)

    md = ["## Noise-free", "",
          "| scenario | purpose | identifier | raw | estimator off | paper rule | latency per truth stretch |",
          "| --- | --- | --- | --- | --- | --- | --- |"]

    def show(lat):
        if lat is None:
            return "never"
        if lat == "transient":
            return "transient, shorter than two windows"
        return f"{1e3 * lat:.0f} ms"

    for n, acc, raw, off, pap, lats in rows_clean:
        lat = "; ".join(f"{NAMES[k]} (from {s:.2f} s): {show(l)}" for s, k, l in lats)
        md.append(f"| {n} | {entries[n]['purpose']} | {pct(acc)} % | {pct(raw)} % | {pct(off)} % | "
                  f"{pct(pap)} % | {lat} |")
    md += ["", "Two analysis windows are "
           + ", ".join(f"{1e3 * 2 * grace[n]:.0f} ms ({n})" for n in names) + ".", "",
           "![class timelines](validation/timelines.png)", "", "![orbits](validation/orbits.png)", "",
           "## With sensor noise", "",
           f"Accuracy of the identifier, mean over {len(seeds)} seed(s) (worst seed in brackets), "
           "and of the paper rule alone (mean), per scenario and SNR.", "",
           "| scenario | " + " | ".join(f"{s} dB" for s in snrs) + " |",
           "| --- | " + " | ".join("---" for _ in snrs) + " |"]
    for n in names:
        cells = [f"{pct(noisy[(n, s)][0])} ({pct(noisy[(n, s)][1])}) / paper {pct(noisy[(n, s)][2])}"
                 for s in snrs]
        md.append(f"| {n} | " + " | ".join(cells) + " |")
    if not a.quick:
        md += ["", "![accuracy against SNR](validation/noise.png)"]
    mine = [l for l in limits if l["snr"] in snrs]
    for l in mine:
        md += ["", limit_sentence(l)]
    md += ["", "## Targets", ""]
    for s, floor in [(40, 0.99), (30, 0.99), (20, 0.99), (10, 0.95)]:
        if s in snrs:
            worst, where = min((noisy[(n, s)][1], n) for n in names)
            line = (f"- {s} dB: worst scenario and seed {pct(worst)} % in {where} "
                    f"(target ≥ {100 * floor:.0f} %): {'met' if worst >= floor else 'MISSED'}")
            rest = [(noisy[(n, s)][1], n) for n in names if (n, s) not in limited]
            if len(rest) < len(names) and rest:
                w2, n2 = min(rest)
                line += (f"; apart from the documented limit ({', '.join(n for n in names if (n, s) in limited)}): "
                         f"worst {pct(w2)} % in {n2}, {'met' if w2 >= floor else 'MISSED'}")
            md.append(line)
    if 0 in snrs:
        md.append(f"- 0 dB: worst {pct(min(noisy[(n, 0)][1] for n in names))} %, "
                  f"mean {pct(np.mean([noisy[(n, 0)][0] for n in names]))} % (no target; stated)")
    worst_clean, where = min((r[1], r[0]) for r in rows_clean)
    md.append(f"- noise-free: worst scenario {pct(worst_clean)} % in {where} "
              f"(target ≥ 99 %): {'met' if worst_clean >= 0.99 else 'MISSED'}")
    est = [(n, l) for n, *_, lats in rows_clean for l in established(lats)]
    missed = [n for n, l in est if l is None]
    timed = [(l / (2 * grace[n]), n, l) for n, l in est if l is not None]
    line = (f"- latency: {len(est) - len(missed)} of {len(est)} established responses identified"
            + (f" (never: {', '.join(missed)})" if missed else ""))
    if timed:
        worst = max(timed)
        line += (f"; the slowest {1e3 * worst[2]:.0f} ms in {worst[1]}, {worst[0]:.2f} of its two-window target "
                 + ("(met)" if worst[0] <= 1 and not missed else "(MISSED)"))
    md.append(line)
    md.append("")
    summary["clean"] = {n: acc for n, acc, *_ in rows_clean}
    summary["clean_off"] = {n: off for n, _, _, off, *_ in rows_clean}
    summary["noisy"] = {f"{n}@{s}": v for (n, s), v in noisy.items()}
    summary["latency"] = {n: lats for n, *_, lats in rows_clean}
    return md


def compute_cost():
    md = ["## Compute cost", ""]
    bench = ROOT / "docs" / "benchmarks" / "results.json"
    if bench.exists():
        b = json.loads(bench.read_text())
        rust = b["identifier"]["rust"]
        lat = rust["latency"]["all"]
        md.append(f"From the identifier benchmark (`scripts/bench`, [benchmarks.md](benchmarks.md), measured "
                  f"{b['date']}): {rust['per_sample_ns']:.0f} ns per sample on average at the default settings "
                  f"({rust['settings']['window_len']}-sample window, FFT {rust['settings']['fft_len']}, hop "
                  f"{rust['settings']['hop']}), p99 {lat['p99_ns'] / 1e3:.1f} µs per sample: "
                  f"{100 * rust['per_sample_ns'] / 100e3:.2f} % of a 100 µs (10 kHz) control cycle on average. "
                  "The benchmark may predate the identifier measured above (see its date and the FMU build).")
    else:
        md.append("Run `scripts/bench` for the identifier's cost per sample (docs/benchmarks.md).")
    md.append("")
    return md


def robustness_section(a, results, names, entries, rsnrs, conds, figs, limits, limited, nruns, elapsed):
    """The 'Real installation' section (markdown lines) and its summary."""
    cell = {}  # (snr, cond key, name) -> dict(on, off, paper, lat_ratio, lat)
    for s in rsnrs:
        for c in conds:
            for n in names:
                r = results[(n, c.key, s, ROBUST_SEED)]
                cell[(s, c.key, n)] = {**{k: r["score"][k] for k, _ in CLASSIFIERS},
                                       "latency_ratio": latency_ratio(r["lat"], r["window"]),
                                       "latencies": r["lat"], "window": r["window"]}
    lim_here = [l for l in limits if l["snr"] in rsnrs]
    in_limit = lambda s, n: (n, s) in limited  # noqa: E731

    md = [BEGIN, "## Real installation", "",
          f"The identifier on a real machine: every scenario under {len(conds)} installations — "
          + "; ".join(f"{lab}: " + ", ".join(c.label for c in conds if c.group == g)
                      for g, lab in GROUPS if any(c.group == g for c in conds))
          + f" (the combinations each with gains {COMBINED_GAINS[0]:g}/{COMBINED_GAINS[1]:g}, "
          f"offset {OFFSET:g} c and runout {RUNOUT:g} c) — "
          + ", ".join(snr_label(s) for s in rsnrs)
          + f" (noise seed {ROBUST_SEED}), each run scored for the three classifiers "
          f"(*estimator on* / *estimator off* / *paper rule*, definitions above): {nruns} coupled runs"
          + (f", {elapsed:.0f} s wall time" if elapsed is not None else "") + ". "
          "A † marks a cell in which an established response was reported later than two analysis "
          "windows, or never, by the estimator-on identifier.", ""]
    if lim_here and not a.robustness_only:
        md += ["**Documented limits** (stated under *With sensor noise*): "
               + ", ".join(f"{l['scenario']} at {l['snr']} dB" for l in lim_here)
               + " — every classifier misses there in the perfect installation, the flights being smaller "
                 "than the noise.", ""]
    elif lim_here:
        md += ["**Documented limits.** " + " ".join(limit_sentence(l) for l in lim_here), ""]

    # Targets.
    targets = []
    md += ["### Targets", ""]

    def worst_of(pred, key="on"):
        items = [(v[key], s, ck, n) for (s, ck, n), v in cell.items() if pred(s, ck, n)]
        return min(items, key=lambda x: (x[0], str(x[1]))) if items else None

    def where(s, ck, n):
        return f"{n}, {CONDITIONS[ck].label}, {snr_label(s)}"

    for levels, floor, text in [([None, 20], 0.99, "noise-free and 20 dB"), ([10], 0.95, "10 dB")]:
        levels = [s for s in levels if s in rsnrs]
        if not levels:
            continue
        w = worst_of(lambda s, ck, n: s in levels)
        ok = w[0] >= floor
        line = (f"- every scenario in every installation (the perfect one included), {text}: ≥ {100 * floor:.0f} % — "
                f"{'met' if ok else 'MISSED'}: worst {pct(w[0])} % ({where(*w[1:])})")
        t = {"target": f"imperfections {text} >= {100 * floor:.0f} %", "met": ok, "worst": w[0], "where": where(*w[1:])}
        if any(in_limit(s, n) for s in levels for n in names):
            w2 = worst_of(lambda s, ck, n: s in levels and not in_limit(s, n))
            if w2:
                ok2 = w2[0] >= floor
                line += (f"; apart from the documented limits {'met' if ok2 else 'MISSED'}: worst {pct(w2[0])} % "
                         f"({where(*w2[1:])})")
                t.update(met_apart_from_limits=ok2, worst_apart_from_limits=w2[0], where_apart_from_limits=where(*w2[1:]))
        md.append(line)
        targets.append(t)
    levels = [s for s in rsnrs if s is None or s >= 20]
    w = worst_of(lambda s, ck, n: ck == "ideal" and s in levels)
    ok = w[0] >= 1.0
    line = (f"- the perfect installation 100 % down to 20 dB — {'met' if ok else 'MISSED'}: worst {pct(w[0])} % "
            f"({where(*w[1:])})")
    t = {"target": "ideal 100 % down to 20 dB", "met": ok, "worst": w[0], "where": where(*w[1:])}
    if any(in_limit(s, n) for s in levels for n in names):
        w2 = worst_of(lambda s, ck, n: ck == "ideal" and s in levels and not in_limit(s, n))
        if w2:
            ok2 = w2[0] >= 1.0
            line += f"; apart from the documented limits {'met' if ok2 else 'MISSED'}: worst {pct(w2[0])} % ({where(*w2[1:])})"
            t.update(met_apart_from_limits=ok2, worst_apart_from_limits=w2[0], where_apart_from_limits=where(*w2[1:]))
    md.append(line)
    targets.append(t)

    def latency_figures(pred):
        est = [(l, v["window"], s, ck, n) for (s, ck, n), v in cell.items() if pred(s, ck, n)
               for l in established(v["latencies"])]
        never = [(s, ck, n) for l, _, s, ck, n in est if l is None]
        late = [(s, ck, n) for l, wnd, s, ck, n in est if l is not None and l > 2 * wnd]
        timed = [(l / (2 * wnd), s, ck, n) for l, wnd, s, ck, n in est if l is not None]
        text = f"{len(est) - len(never) - len(late)} of {len(est)} in time"
        for what, items in (("never reported", never), ("late", late)):
            if items:
                per = {n: sum(1 for x in items if x[2] == n) for n in names}
                text += f", {len(items)} {what} (" + ", ".join(f"{n} {k}" for n, k in per.items() if k) + ")"
        wr = max(timed, key=lambda x: x[0]) if timed else None
        if wr:
            text += f"; the slowest {wr[0]:.2f} of its target ({where(*wr[1:])})"
        return not never and not late, text, {"established": len(est), "never": len(never), "late": len(late),
                                               "worst_ratio": wr[0] if wr else 0.0,
                                               "where": where(*wr[1:]) if wr else None}

    ok, text, fig = latency_figures(lambda s, ck, n: True)
    line = f"- every established response reported within two analysis windows — {'met' if ok else 'MISSED'}: {text}"
    t = {"target": "latency within two windows", "met": ok, **fig}
    if any(in_limit(s, n) for s in rsnrs for n in names):
        ok2, text2, fig2 = latency_figures(lambda s, ck, n: not in_limit(s, n))
        line += f"; apart from the documented limits {'met' if ok2 else 'MISSED'}: {text2}"
        t.update(met_apart_from_limits=ok2, apart_from_limits=fig2)
    md.append(line)
    targets.append(t)

    margins = [(v["on"] - v["paper"], s, ck, n) for (s, ck, n), v in cell.items()]
    worse = [m for m in margins if m[0] < 0]
    better = [m for m in margins if m[0] > 0]
    wm = min(margins, key=lambda x: x[0])
    ok = not worse
    line = (f"- better than the paper's rule under every imperfection (estimator on never below the paper rule "
            f"in a cell) — {'met' if ok else 'MISSED'}: better in {len(better)}, equal in "
            f"{len(margins) - len(better) - len(worse)}, worse in {len(worse)} of {len(margins)} cells")
    if worse:
        line += f"; the largest shortfall {100 * -wm[0]:.1f} points ({where(*wm[1:])})"
    md.append(line)
    targets.append({"target": "on >= paper in every cell", "met": ok, "better": len(better), "worse": len(worse),
                    "cells": len(margins), "worst_margin": wm[0], "where": where(*wm[1:])})
    om = [(v["on"] - v["off"], s, ck, n) for (s, ck, n), v in cell.items()]
    ow = [m for m in om if m[0] < 0]
    ob = [m for m in om if m[0] > 0]
    line = (f"- (no target) the estimator against `bore_estimation` = false: better in {len(ob)}, equal in "
            f"{len(om) - len(ob) - len(ow)}, worse in {len(ow)} of {len(om)} cells")
    if ow:
        m = min(om, key=lambda x: x[0])
        line += f"; the largest loss {100 * -m[0]:.1f} points ({where(*m[1:])})"
    if ob:
        m = max(om, key=lambda x: x[0])
        line += f"; the largest gain {100 * m[0]:.1f} points ({where(*m[1:])})"
    md += [line, ""]

    # Worst cell per condition group and noise level.
    md += ["### Worst cell per condition group", "",
           "The lowest accuracy of each classifier over the scenarios and the conditions of each group"
           + (", and in brackets apart from the documented limits" if lim_here else "") + ".", "",
           "| group | noise | estimator on | estimator off | paper rule |", "| --- | --- | --- | --- | --- |"]
    worst_groups = []
    for g, glab in GROUPS:
        keys = [c.key for c in conds if c.group == g]
        if not keys:
            continue
        for s in rsnrs:
            cells = []
            entry = {"group": g, "snr": snr_key(s)}
            for k, _ in CLASSIFIERS:
                w = worst_of(lambda s2, ck, n: s2 == s and ck in keys, k)
                if w[0] >= 1.0:
                    txt = f"{pct(w[0])} % (every cell)"
                else:
                    txt = f"{pct(w[0])} % ({w[3]}" + ("" if len(keys) == 1 else f", {CONDITIONS[w[2]].label}") + ")"
                entry[k] = {"worst": w[0], "scenario": w[3], "condition": w[2]}
                if any(in_limit(s, n) for n in names):
                    w2 = worst_of(lambda s2, ck, n: s2 == s and ck in keys and not in_limit(s, n), k)
                    if w2:
                        entry[k].update(worst_apart_from_limits=w2[0], scenario_apart=w2[3], condition_apart=w2[2])
                    if w2 and w2[0] >= 1.0:
                        txt += f" [{pct(w2[0])} %]"
                    elif w2:
                        txt += (f" [{pct(w2[0])} % ({w2[3]}"
                                + ("" if len(keys) == 1 else f", {CONDITIONS[w2[2]].label}") + ")]")
                cells.append(txt)
            worst_groups.append(entry)
            md.append(f"| {glab} | {snr_label(s)} | " + " | ".join(cells) + " |")
    md += [""]

    plots_robustness(results, names, rsnrs, conds, cell, figs)
    md += ["### Plots", "",
           "![accuracy against the clearance error](validation/robustness_clearance.png)", "",
           "Accuracy against the clearance error ε (the identifier given (1+ε)·c; ε = 0 is the perfect "
           "installation): solid lines with dots the estimator on, dashed with hollow squares off, dotted with "
           "crosses the paper rule, one colour per scenario; the wear points (diamonds: filled on, hollow off, thin paper rule) sit at their "
           "equivalent ε = 1/(1+w) − 1 (−9.1 % for 0.1 c, −16.7 % for 0.2 c). Points of different "
           "scenarios are spread slightly along x so that equal values stay visible.", "",
           "![accuracy against the offset direction](validation/robustness_offset.png)", "",
           f"Accuracy against the direction of a {OFFSET:g} c sensor zero offset (0° = +x, 90° = up), per "
           "scenario: blue dots the estimator on, thick pale orange with hollow squares off, green crosses the "
           "paper rule; solid noise-free, dashed 20 dB, dotted 10 dB, the noise levels spread by a few degrees "
           "so that equal curves stay visible.", ""]

    # Tables per noise level.
    for s in rsnrs:
        md += [f"### Accuracy, {snr_label(s)}", "",
               "Accuracy % as *estimator on / estimator off / paper rule*.", "",
               "| condition | " + " | ".join(names) + " |", "| --- | " + " | ".join("---" for _ in names) + " |"]
        for c in conds:
            row = []
            for n in names:
                v = cell[(s, c.key, n)]
                mark = " †" if v["latency_ratio"] > 1 else ""
                row.append(f"{pct(v['on'])} / {pct(v['off'])} / {pct(v['paper'])}{mark}")
            md.append(f"| {c.label} | " + " | ".join(row) + " |")
        md.append("")

    # The bore estimate at the end of the noise-free combined runs.
    bore = []
    comb = [c for c in conds if c.group == "combined"]
    if comb and None in rsnrs:
        md += ["### Bore estimate at the end of the noise-free combined runs", "",
               "The estimator-on identifier's `bore_centre_x`, `bore_centre_y` and `bore_radius` at the end "
               "of the run, in units of c, against the truth in brackets: the centre is the sensor zero "
               "offset, the radius the effective "
               "clearance of the bore the rotor meets (thermal growth included) times the sensor gain, "
               "g_x·c_eff / g_y·c_eff for the x and y semi-axes of the ellipse the sensors see. "
               "The identifier was given (1+ε)·c. A rotor resting at the bottom of the bore (pendulum, "
               "bouncing) traces only an arc of that ellipse, whose local radius of curvature there is "
               f"g_x²/g_y·c_eff = {COMBINED_GAINS[0] ** 2 / COMBINED_GAINS[1]:.2f} c_eff, so a circle fitted "
               "to that arc is expected between that and g_y·c_eff, with its centre correspondingly "
               "displaced in y. The TDB housing moves on its support too, so the circle the journal "
               "centre actually traces is not exactly the bore: *traced* is the mean true distance of the "
               f"journal centre from the nominal bore centre while in contact over the last {TRUTH_WINDOW:g} s "
               "(no sensor imperfections; – when not in contact then), wider than c_eff where the contact force "
               "is large (full rub).", "",
               "| scenario | combination | centre x | centre y | radius | traced | bore_valid | bore_quality |",
               "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for c in comb:
            ox, oy = c.offset()
            for n in names:
                r = results[(n, c.key, None, ROBUST_SEED)]
                cl = entries[n]["identifier_clearance"]
                e = r["end"]
                ce = e["effective_clearance"] / cl
                gx, gy = c.gains
                row = {"scenario": n, "condition": c.key, "centre_x": e["bore_centre_x"] / cl, "true_x": ox,
                       "centre_y": e["bore_centre_y"] / cl, "true_y": oy, "radius": e["bore_radius"] / cl,
                       "true_radius": [gx * ce, gy * ce], "valid": bool(e["bore_valid"]),
                       "quality": e["bore_quality"], "traced_radius": e["traced_radius"] / cl}
                bore.append(row)
                md.append(f"| {n} | {c.label} | {row['centre_x']:+.3f} ({ox:+.3f}) | {row['centre_y']:+.3f} ({oy:+.3f}) | "
                          f"{row['radius']:.3f} ({gx * ce:.3f} / {gy * ce:.3f}) | "
                          + ("–" if math.isnan(row["traced_radius"]) else f"{row['traced_radius']:.3f}")
                          + f" | {'yes' if row['valid'] else 'no'} | "
                          f"{row['quality']:.2f} |")
        md.append("")
    md.append(END)
    md.append("")

    summary = {
        "snrs": [snr_key(s) for s in rsnrs],
        "seed": ROBUST_SEED,
        "conditions": [{"key": c.key, "group": c.group, "label": c.label} for c in conds],
        "cells": {snr_key(s): {c.key: {n: {**{k: cell[(s, c.key, n)][k] for k, _ in CLASSIFIERS},
                                           "latency_ratio": finite(cell[(s, c.key, n)]["latency_ratio"])}
                                       for n in names} for c in conds} for s in rsnrs},
        "targets": targets,
        "worst": worst_groups,
        "bore": bore,
    }
    return md, summary


def plots_robustness(results, names, rsnrs, conds, cell, figs):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D

    keys = {c.key for c in conds}
    eps_conds = [c for c in conds if c.group in ("ideal", "clearance")]
    wear_conds = [c for c in conds if c.group == "wear"]
    # Coincident classifiers stay visible: a filled dot (on) inside a hollow square (off) under a
    # cross (paper rule); the thick pale line under the thin ones is the estimator off.
    styles = {"on": dict(ls="-", lw=1.4), "off": dict(ls="--", lw=1.1), "paper": dict(ls=":", lw=1.2)}
    marks = {"on": dict(marker="o", ms=3.5), "off": dict(marker="s", ms=7, mfc="none", mew=1.0),
             "paper": dict(marker="x", ms=6, mew=1.0)}
    spread = 0.6  # % of eps between scenarios
    fig, axes = plt.subplots(1, len(rsnrs), figsize=(5.4 * len(rsnrs), 6.2), sharey=True, squeeze=False)
    for ax, s in zip(axes[0], rsnrs):
        for i, n in enumerate(names):
            dx = (i - (len(names) - 1) / 2) * spread
            col = f"C{i}"
            xs = [100 * c.eps + dx for c in eps_conds]
            order = np.argsort(xs)
            for k, _ in CLASSIFIERS:
                ys = [100 * cell[(s, c.key, n)][k] for c in eps_conds]
                ax.plot(np.array(xs)[order], np.array(ys)[order], color=col, alpha=0.9 if k == "on" else 0.75,
                        **styles[k], **marks[k])
            for c in wear_conds:
                x = 100 * c.equivalent_eps() + dx
                ax.plot([x], [100 * cell[(s, c.key, n)]["on"]], "D", color=col, ms=6)
                ax.plot([x], [100 * cell[(s, c.key, n)]["off"]], "D", mfc="none", color=col, ms=7, mew=1.2)
                ax.plot([x], [100 * cell[(s, c.key, n)]["paper"]], "d", mfc="none", color=col, ms=5, mew=0.7)
        ax.set_title(snr_label(s))
        ax.set_xlabel("clearance error ε [%] (identifier given (1+ε)·c)")
        ax.set_ylim(-3, 103)
        ax.grid(alpha=0.3)
        ax.axvline(0, color="k", lw=0.5, alpha=0.4)
    axes[0][0].set_ylabel("accuracy [%]")
    handles = [Line2D([], [], color=f"C{i}", lw=2, label=n) for i, n in enumerate(names)]
    handles += [Line2D([], [], color="k", label=lab, **styles[k], **marks[k]) for k, lab in CLASSIFIERS]
    if wear_conds:
        handles += [Line2D([], [], color="k", marker="D", ls="none", label="wear (equivalent ε): on"),
                    Line2D([], [], color="k", marker="D", mfc="none", ls="none", label="wear: off"),
                    Line2D([], [], color="k", marker="d", mfc="none", ls="none", label="wear: paper")]
    fig.legend(handles=handles, loc="lower center", ncol=min(len(handles), 6), fontsize=8, frameon=False)
    fig.suptitle("accuracy against the clearance parameter error (and TDB wear)")
    fig.tight_layout(rect=(0, 0.05 + 0.035 * math.ceil(len(handles) / 6), 1, 1))
    fig.savefig(figs / "robustness_clearance.png", dpi=110)
    plt.close(fig)

    off_conds = sorted([c for c in conds if c.group == "offset"], key=lambda c: c.direction)
    ncol = 4
    nrow = math.ceil((len(names) + 1) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.3 * ncol, 2.9 * nrow), sharex=True, sharey=True, squeeze=False)
    lss = {None: "-", 20: "--", 10: ":"}
    colors = {"on": "C0", "off": "C1", "paper": "C2"}
    widths = {"on": 1.3, "off": 3.0, "paper": 0.9}
    alphas = {"on": 0.95, "off": 0.45, "paper": 0.95}
    order = ["off", "on", "paper"]  # drawn bottom to top
    nudge = {None: -6.0, 20: 0.0, 10: 6.0}  # deg, so that equal curves of two noise levels stay visible
    for ax, n in zip(axes.flat, names):
        for s in rsnrs:
            d = [c.direction + nudge.get(s, 0.0) for c in off_conds]
            for k in order:
                ax.plot(d, [100 * cell[(s, c.key, n)][k] for c in off_conds], color=colors[k], ls=lss.get(s, "-."),
                        lw=widths[k], alpha=alphas[k], **marks[k])
        ax.set_title(n, fontsize=9)
        ax.set_xticks([c.direction for c in off_conds])
        ax.tick_params(labelsize=7)
        ax.set_ylim(-3, 103)
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("offset direction [°]", fontsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel("accuracy [%]", fontsize=8)
    legend_ax = axes.flat[len(names)]
    for ax in axes.flat[len(names) + 1:]:
        ax.set_visible(False)
    legend_ax.axis("off")
    h = [Line2D([], [], color=colors[k], lw=widths[k], alpha=alphas[k], label=lab, **marks[k]) for k, lab in CLASSIFIERS]
    h += [Line2D([], [], color="k", ls=lss.get(s, "-."), label=snr_label(s)) for s in rsnrs]
    legend_ax.legend(handles=h, loc="center", fontsize=9, frameon=False)
    fig.suptitle(f"accuracy against the direction of a {OFFSET:g} c sensor zero offset")
    fig.tight_layout()
    fig.savefig(figs / "robustness_offset.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main())
