"""The coupled runs of the validation study and their scores.

Every run couples ONE RotorTdb to THREE OrbitIdentifier instances in the one loop of
touchdown.cosim: one as shipped (bore_estimation and early_decision true), one with
bore_estimation = false (every cue measured against the clearance parameter and the sensor
zero) and one with early_decision = false (the analysis window's class alone, the
single-window path). Each run is scored in its worker process with the definitions of
touchdown.scoring; the identifier's analysis window follows from its parameters as the
identifier derives it (touchdown.reference.orbit_id_numpy.Settings.from_parameters, on the
FMU's own start values), the plant's truth window is the run's `truth_window` (the FMU's
start value unless the scenario sets it).
"""
from __future__ import annotations

import functools
import hashlib
import math
import shutil
import time
import zipfile
from pathlib import Path

import numpy as np

from .. import scoring
from ..cosim import System
from ..fmu import parameters, variables
from ..paths import FMU_DIR, IDENTIFIER_FMU, PLANT_FMU
from ..reference.orbit_id_numpy import Settings
from ..scenarios import load_scenario, noise_std_for_snr
from .conditions import CONDITIONS, STEP

BORE_OUTPUTS = ["bore_centre_x", "bore_centre_y", "bore_radius", "bore_quality", "bore_valid"]
PLANT_RECORD = ["x", "y", "penetration", "x_true", "y_true", "orbit_truth"]
CLASSES = [("on", "orbit_class"), ("raw", "raw_class"), ("paper", "paper_class"), ("off", "off_class"),
           ("single", "single_class")]
TIMED = [("identifier", "orbit_class"), ("single window", "single_class"), ("paper", "paper_class")]


def analysis_window(identifier_values: dict, fmu_dir: Path) -> float:
    """The identifier's analysis window [s] for the parameters it is given, over the FMU's
    start values."""
    return Settings.from_parameters({**parameters(fmu_dir / IDENTIFIER_FMU), **identifier_values}).window_seconds


def truth_window(plant_values: dict, fmu_dir: Path) -> float:
    """The plant's truth window [s]: the start values' `truth_window`, or the FMU's default."""
    return float(plant_values.get("truth_window", parameters(fmu_dir / PLANT_FMU)["truth_window"]))


@functools.lru_cache(maxsize=None)
def _system(fmu_dir: Path) -> System:
    """The worker process's RotorTdb and three OrbitIdentifiers, made once and reused from run to
    run through fmi2Reset (unpacked inside the study's copy of the FMUs, removed with it)."""
    return System(("identifier_on", "identifier_off", "identifier_single"), fmu_dir,
                  unzipdir=fmu_dir / "instances")


def dual_run(values: dict, clearance: float, stop: float, fmu_dir: Path, tail: float):
    """ONE RotorTdb coupled to THREE OrbitIdentifiers (as shipped, bore_estimation false,
    early_decision false). Records
    the lean columns per communication point, and at the end the bore estimate, the plant's
    effective clearance and the radius traced in contact over the last `tail` seconds."""
    common = {"clearance": clearance, "sample_rate": 1.0 / STEP}
    s = _system(fmu_dir)
    s.start(stop, values, [{**common, "bore_estimation": True}, {**common, "bore_estimation": False},
                           {**common, "early_decision": False}])
    on, off, single = s.identifiers
    tr = s.run(stop, STEP, record={s.plant: PLANT_RECORD,
                                  on: ["orbit_class", "raw_class", "paper_class", "touchdown"],
                                  off: ["orbit_class"], single: ["orbit_class"]})
    end = on.get(BORE_OUTPUTS)
    end.update(s.plant.get(["effective_clearance"]))
    s.terminate()
    p = tr[s.plant]
    # The radius the journal centre traces while in contact over the last truth window (true
    # displacement, about the nominal bore centre: the bore plus the housing's own motion).
    last = (tr.time >= stop - tail) & (p["penetration"] > 0)
    end["traced_radius"] = float(np.mean(np.hypot(p["x_true"][last], p["y_true"][last]))) if last.any() else math.nan
    cols = {"time": tr.time, "x": p["x"], "y": p["y"], "penetration": p["penetration"],
            "orbit_truth": p["orbit_truth"], **tr[on], "off_class": tr[off]["orbit_class"],
            "single_class": tr[single]["orbit_class"]}
    return cols, end, tr.wall_time


def one_run(job):
    """A coupled run, scored in the worker; returns the scores (picklable) and, for the
    noise-free ideal runs, the series the plots need."""
    name, ckey, snr, seed, stop, warmup, fmu_dir = job
    fmu_dir = Path(fmu_dir)
    cond = CONDITIONS[ckey]
    values, entry = load_scenario(name)
    c = entry["identifier_clearance"]
    values = dict(values)
    values.update(cond.plant_values(c))
    values["sensor_noise_std"] = 0.0 if snr is None else noise_std_for_snr(snr, c)
    values["noise_seed"] = seed
    c_id = cond.identifier_clearance(c)
    tw = truth_window(values, fmu_dir)
    cols, end, wall = dual_run(values, c_id, stop or entry["stop_time"], fmu_dir, tw)
    window = analysis_window({"clearance": c_id, "sample_rate": 1.0 / STEP}, fmu_dir)
    t, truth = cols["time"], cols["orbit_truth"]
    mask = scoring.scored_mask(t, truth, warmup, tw, window)
    score = {key: scoring.accuracy(cols[col], truth, mask) for key, col in CLASSES}
    lats = scoring.latencies(t, truth, cols["orbit_class"], window)
    held = {name: scoring.held_latencies(t, truth, cols[col]) for name, col in TIMED}
    touchdown = scoring.first_delay(t, cols["penetration"] > 0, cols["touchdown"] > 0.5)
    after = scoring.after(t, warmup)
    out = {"score": score, "lat": lats, "held": held, "touchdown_delay": touchdown,
           "window": window, "truth_window": tw, "end": end,
           "scored": int(mask.sum()),
           "max_gap": float(max(0.0, -cols["penetration"][after].min()) / c) if after.any() else 0.0}
    if ckey in ("ideal", "explicit") and snr is None:
        out["series"] = {k: cols[k] for k in ("time", "x", "y", "orbit_truth", "orbit_class", "paper_class", "off_class")}
    return job[:4], out, wall


def snapshot_fmus(dest: Path) -> dict:
    """Copies both FMUs (a rebuild may replace them during the study), checks the copies are
    whole zip files (retrying while a build is writing them) and returns their digests."""
    src = FMU_DIR
    info = {}
    for name in (PLANT_FMU, IDENTIFIER_FMU):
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
    names = set(variables(dest / IDENTIFIER_FMU))
    missing = [n for n in ["bore_estimation", "early_decision", "touchdown"] + BORE_OUTPUTS if n not in names]
    if missing:
        raise SystemExit(f"validation: OrbitIdentifier.fmu lacks {', '.join(missing)}; rebuild it (scripts/build-fmus)")
    return info
