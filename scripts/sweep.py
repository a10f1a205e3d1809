#!/usr/bin/env python3
"""What-if studies of the coupled RotorTdb -> OrbitIdentifier system on Dask.

A study file (TOML) names a base scenario, the plant / identifier parameters to vary and how
(a full grid or a seeded Latin hypercube), the stop time, the step and the sensor noise. Every
point is a full coupled co-simulation (the Jacobi coupling of scripts/cosim.py); each finished
point is appended to one tidy CSV table at once, keyed by a hash of its inputs, so a re-run
resumes with the points still missing and never recomputes or rewrites a finished one.

    scripts/sweep.py studies/friction_unbalance.toml                 # local cluster, all cores
    scripts/sweep.py studies/friction_unbalance.toml --workers 1
    scripts/sweep.py studies/friction_unbalance.toml --scheduler tcp://10.0.0.5:8786
    scripts/sweep.py studies/friction_unbalance.toml --list           # the points, nothing run

Each Dask worker thread keeps one RotorTdb and one OrbitIdentifier instance and reuses them
through fmi2Reset between points. A point that fails (a refused parameter, a failed
initialisation or step, a worker that died) is recorded with its error; the rest go on.
The FMUs are shipped to the workers by the client, so a remote cluster needs only Python with
scripts/requirements.txt. See docs/studies.md for the study file format and the table.
"""
from __future__ import annotations

import argparse
import csv
import datetime as _dt
import hashlib
import io
import itertools
import json
import math
import os
import re
import socket
import sys
import threading
import time
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _use_venv(tool: str):
    """Run as a command by a Python without the packages: re-run under the project's venv."""
    try:
        import distributed, fmpy, numpy, tqdm  # noqa: F401
    except ImportError:
        venv = HERE.parent / ".venv"
        if (venv / "bin" / "python").exists() and Path(sys.prefix).resolve() != venv.resolve():
            os.execv(str(venv / "bin" / "python"), [str(venv / "bin" / "python"), sys.argv[0], *sys.argv[1:]])
        raise SystemExit(f"{tool}: needs the packages of scripts/requirements.txt: run scripts/setup")


if __name__ == "__main__":
    _use_venv("sweep")

import numpy as np  # noqa: E402
from distributed.diagnostics.plugin import WorkerPlugin  # noqa: E402

if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import cosim  # noqa: E402  (scripts/cosim.py: FMU location, Unit, scenarios, noise)

CLASS_KEYS = ["none", "bouncing", "pendulum", "full_rub"]
UNITS = ("plant", "identifier", "noise")
NOISE_KEYS = ("snr_db", "std")
STUDY_KEYS = {"name", "scenario", "stop_time", "step", "warmup", "output", "description"}
SAMPLING_KEYS = {"method", "points", "seed"}
PARAM_KEYS = {"min", "max", "points", "scale", "values"}

RESULT_COLUMNS = (
    ["truth_class"] + [f"truth_share_{k}" for k in CLASS_KEYS]
    + ["ident_class"] + [f"ident_share_{k}" for k in CLASS_KEYS]
    + ["accuracy", "truth_onset", "latency", "peak_contact_force", "peak_tdb_temperature",
       "final_speed", "final_inner_race_speed", "final_truth", "final_ident"]
)
TAIL_COLUMNS = ["status", "error", "sim_wall_time", "worker", "fmu_build", "finished_at"]


# --------------------------------------------------------------------------------------------
# Study files


class StudyError(Exception):
    """A mistake in a study file, located by file, line and field."""

    def __init__(self, path: Path | str, line: int | None, field_name: str, message: str):
        where = f"{path}:{line}" if line else f"{path}"
        super().__init__(f"{where}: {field_name}: {message}" if field_name else f"{where}: {message}")


@dataclass
class Param:
    unit: str  # plant, identifier or noise
    name: str  # FMU variable name (or snr_db / std for noise)
    kind: str  # Real, Integer or Boolean
    values: list | None = None  # explicit values
    lo: float | None = None
    hi: float | None = None
    points: int | None = None  # grid points
    scale: str = "linear"

    @property
    def column(self) -> str:
        return f"{self.unit}.{self.name}"

    def grid(self) -> list:
        if self.values is not None:
            return list(self.values)
        n = self.points
        if self.scale == "log":
            xs = np.geomspace(self.lo, self.hi, n) if n > 1 else np.array([self.lo])
        else:
            xs = np.linspace(self.lo, self.hi, n) if n > 1 else np.array([self.lo])
        return [self.convert(x) for x in xs]

    def from_unit(self, u: float):
        """Maps u in [0, 1) onto the parameter (Latin hypercube)."""
        if self.values is not None:
            return self.values[min(int(u * len(self.values)), len(self.values) - 1)]
        if self.scale == "log":
            x = math.exp(math.log(self.lo) + u * (math.log(self.hi) - math.log(self.lo)))
        else:
            x = self.lo + u * (self.hi - self.lo)
        return self.convert(x)

    def convert(self, x):
        if self.kind == "Integer":
            return int(round(float(x)))
        if self.kind == "Boolean":
            return bool(x)
        return float(x)


@dataclass
class Study:
    path: Path
    name: str
    scenario: str
    base: dict  # plant start values of the base scenario
    stop_time: float
    step: float
    warmup: float
    output: Path
    method: str
    points: int | None
    seed: int
    params: list[Param]
    fixed: dict = field(default_factory=lambda: {"plant": {}, "identifier": {}, "noise": {}})
    plant_defaults: dict = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)

    @property
    def param_columns(self) -> list[str]:
        return [p.column for p in self.params]

    @property
    def columns(self) -> list[str]:
        return ["point_id", "point"] + self.param_columns + RESULT_COLUMNS + TAIL_COLUMNS


def _locate(text: str, path: tuple[str, ...]) -> int | None:
    """Line (1-based) where a field of a TOML document is written, best effort."""
    lines = text.splitlines()

    def find(header: str, key: str | None) -> int | None:
        current = ""
        for i, raw in enumerate(lines, 1):
            s = raw.split("#", 1)[0].strip()
            if s.startswith("["):
                current = s.strip("[]").replace(" ", "").replace('"', "")
                if key is None and current == header:
                    return i
                continue
            if key is not None and current == header:
                k = s.split("=", 1)[0].strip().strip('"')
                if "=" in s and k == key:
                    return i
        return None

    for i in range(len(path), 0, -1):
        header, key = ".".join(path[: i - 1]), path[i - 1]
        line = find(header, key)
        if line:
            return line
        line = find(".".join(path[:i]), None)
        if line:
            return line
    return None


def _model_variables(fmu: Path) -> dict:
    from fmpy import read_model_description

    if not fmu.exists():
        raise SystemExit(f"sweep: {fmu} not found; build the FMUs first (scripts/build-fmus)")
    return {v.name: v for v in read_model_description(str(fmu)).modelVariables}


def load_study(path: Path | str, output: Path | str | None = None) -> Study:
    """Reads and checks a study file; every mistake names the file, line and field."""
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise StudyError(path, None, "", f"cannot read: {e.strerror}")
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = re.search(r"at line (\d+)", str(e))
        raise StudyError(path, int(m.group(1)) if m else None, "", f"not valid TOML: {e}")

    def err(fld: tuple[str, ...], msg: str) -> StudyError:
        return StudyError(path, _locate(text, fld), ".".join(fld), msg)

    def number(fld, value, positive=False, integer=False):
        ok = isinstance(value, int) if integer else isinstance(value, (int, float))
        if isinstance(value, bool) or not ok:
            raise err(fld, f"expected {'an integer' if integer else 'a number'}, got {value!r}")
        if not math.isfinite(value):
            raise err(fld, f"expected a finite number, got {value!r}")
        if positive and value <= 0:
            raise err(fld, f"must be positive, got {value!r}")
        return value

    for key in doc:
        if key not in ("study", "sampling", *UNITS):
            raise err((key,), "unknown section (expected study, sampling, plant, identifier, noise)")
    st = doc.get("study", {})
    if not isinstance(st, dict):
        raise err(("study",), "must be a table")
    for key in st:
        if key not in STUDY_KEYS:
            raise err(("study", key), f"unknown key (expected one of {', '.join(sorted(STUDY_KEYS))})")

    scen = st.get("scenario", "pendulum_reference")
    entry: dict = {}
    if not isinstance(scen, str):
        raise err(("study", "scenario"), "expected a scenario name or a JSON file of start values")
    if scen.endswith(".json"):
        f = (path.parent / scen) if not Path(scen).is_absolute() else Path(scen)
        try:
            base = json.loads(f.read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise err(("study", "scenario"), f"cannot read {scen}: {e}")
        if not isinstance(base, dict):
            raise err(("study", "scenario"), f"{scen} must hold a JSON object of start values")
    else:
        if scen not in cosim.scenario_names():
            raise err(("study", "scenario"), f"unknown scenario {scen!r} (known: {', '.join(cosim.scenario_names())})")
        base, entry = cosim.load_scenario(scen)

    stop = number(("study", "stop_time"), st.get("stop_time", entry.get("stop_time", 1.0)), positive=True)
    step = number(("study", "step"), st.get("step", 1e-4), positive=True)
    warmup = number(("study", "warmup"), st.get("warmup", min(0.2, stop / 2)))
    if step > stop:
        raise err(("study", "step"), f"step {step} is longer than stop_time {stop}")
    if not 0 <= warmup < stop:
        raise err(("study", "warmup"), f"must be in [0, stop_time = {stop}), got {warmup}")
    out = output or st.get("output") or f"out/studies/{path.stem}.csv"
    if not isinstance(out, (str, Path)):
        raise err(("study", "output"), "expected a path")
    name = st.get("name", path.stem)

    sm = doc.get("sampling", {})
    if not isinstance(sm, dict):
        raise err(("sampling",), "must be a table")
    for key in sm:
        if key not in SAMPLING_KEYS:
            raise err(("sampling", key), f"unknown key (expected one of {', '.join(sorted(SAMPLING_KEYS))})")
    method = sm.get("method", "grid")
    if method not in ("grid", "lhs"):
        raise err(("sampling", "method"), f"expected 'grid' or 'lhs', got {method!r}")
    seed = number(("sampling", "seed"), sm.get("seed", 1), integer=True)
    points = sm.get("points")
    if method == "lhs":
        if points is None:
            raise err(("sampling",), "a Latin hypercube needs points = N")
        number(("sampling", "points"), points, positive=True, integer=True)
    elif points is not None:
        raise err(("sampling", "points"), "a grid takes its size from the parameters' points; "
                  "give points per parameter (or method = 'lhs')")

    md = {
        "plant": _model_variables(cosim.FMU_DIR / "RotorTdb.fmu"),
        "identifier": _model_variables(cosim.FMU_DIR / "OrbitIdentifier.fmu"),
    }
    params: list[Param] = []
    fixed: dict = {"plant": {}, "identifier": {}, "noise": {}}
    warnings: list[str] = []
    for unit in UNITS:
        sec = doc.get(unit, {})
        if not isinstance(sec, dict):
            raise err((unit,), "must be a table")
        for vname, spec in sec.items():
            fld = (unit, vname)
            if unit == "noise":
                if vname == "seed":
                    fixed["noise"]["seed"] = number(fld, spec, integer=True)
                    continue
                if vname not in NOISE_KEYS:
                    raise err(fld, "unknown noise key (expected snr_db, std or seed)")
                kind, var = "Real", None
            else:
                var = md[unit].get(vname)
                if var is None:
                    fmu = "RotorTdb" if unit == "plant" else "OrbitIdentifier"
                    raise err(fld, f"{fmu} has no variable {vname!r}")
                if var.causality != "parameter":
                    raise err(fld, f"{vname!r} is an {var.causality}, not a parameter")
                kind = var.type
            if not isinstance(spec, dict):
                fixed[unit][vname] = _check_value(err, fld, kind, spec)
                _range_warning(warnings, fld, var, [fixed[unit][vname]])
                continue
            for key in spec:
                if key not in PARAM_KEYS:
                    raise err(fld + (key,), f"unknown key (expected one of {', '.join(sorted(PARAM_KEYS))})")
            p = Param(unit, vname, kind)
            if "values" in spec:
                if set(spec) - {"values"}:
                    raise err(fld, "give either values = [...] or min, max (and points, scale)")
                vals = spec["values"]
                if not isinstance(vals, list) or not vals:
                    raise err(fld + ("values",), "expected a non-empty list")
                p.values = [_check_value(err, fld + ("values",), kind, v) for v in vals]
            else:
                if kind == "Boolean":
                    raise err(fld, "a Boolean parameter takes values = [false, true]")
                for key in ("min", "max"):
                    if key not in spec:
                        raise err(fld, f"missing {key} (or give values = [...])")
                p.lo = float(number(fld + ("min",), spec["min"]))
                p.hi = float(number(fld + ("max",), spec["max"]))
                if p.hi < p.lo:
                    raise err(fld + ("max",), f"max {p.hi} is below min {p.lo}")
                p.scale = spec.get("scale", "linear")
                if p.scale not in ("linear", "log"):
                    raise err(fld + ("scale",), f"expected 'linear' or 'log', got {p.scale!r}")
                if p.scale == "log" and p.lo <= 0:
                    raise err(fld + ("min",), "a log scale needs min > 0")
                if method == "grid":
                    if "points" not in spec:
                        raise err(fld, "a grid parameter needs points = N")
                    p.points = number(fld + ("points",), spec["points"], positive=True, integer=True)
                elif "points" in spec:
                    raise err(fld + ("points",), "points per parameter is for a grid; a Latin "
                              "hypercube takes [sampling] points")
            params.append(p)
            _range_warning(warnings, fld, var, p.grid() if p.values is not None else [p.lo, p.hi])
    if not params:
        raise err(("plant",), "the study varies nothing: give at least one parameter a range "
                  "([plant.NAME] with min, max, points, or values)")
    noise_keys = set(fixed["noise"]) | {p.name for p in params if p.unit == "noise"}
    if {"snr_db", "std"} <= noise_keys:
        raise err(("noise",), "give the noise either as snr_db or as std, not both")
    if noise_keys & {"snr_db", "std"} and ("sensor_noise_std" in fixed["plant"]
                                            or any(p.column == "plant.sensor_noise_std" for p in params)):
        raise err(("noise",), "the noise is given both in [noise] and as plant.sensor_noise_std")

    out = Path(out)
    defaults = {n: v.start for n, v in md["plant"].items() if v.causality == "parameter"}
    return Study(path, name, scen, base, float(stop), float(step), float(warmup), out, method,
                 points, seed, params, fixed, defaults, warnings)


def _check_value(err, fld, kind, v):
    if kind == "Boolean":
        if not isinstance(v, bool):
            raise err(fld, f"expected true or false, got {v!r}")
        return v
    if kind == "Integer":
        if isinstance(v, bool) or not isinstance(v, int):
            raise err(fld, f"expected an integer, got {v!r}")
        return v
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise err(fld, f"expected a number, got {v!r}")
    return float(v)


def _range_warning(warnings: list, fld, var, values):
    if var is None or var.type not in ("Real", "Integer"):
        return
    lo = float(var.min) if var.min not in (None, "") else -math.inf
    hi = float(var.max) if var.max not in (None, "") else math.inf
    bad = [v for v in values if not lo <= float(v) <= hi]
    if bad:
        warnings.append(f"{'.'.join(fld)}: {', '.join(f'{v:g}' for v in bad)} outside the FMU's "
                        f"range [{lo:g}, {hi:g}]: those points will fail (recorded as errors)")


# --------------------------------------------------------------------------------------------
# Points


def points(study: Study) -> list[dict]:
    """Every point of the study: {column: value} for the varied parameters, in study order."""
    if study.method == "grid":
        grids = [p.grid() for p in study.params]
        return [dict(zip(study.param_columns, combo)) for combo in itertools.product(*grids)]
    rng = np.random.default_rng(study.seed)
    n = study.points
    u = np.empty((n, len(study.params)))
    for j in range(len(study.params)):
        u[:, j] = (rng.permutation(n) + rng.random(n)) / n
    return [{p.column: p.from_unit(u[i, j]) for j, p in enumerate(study.params)} for i in range(n)]


def resolve(study: Study, varied: dict) -> dict:
    """The full inputs of one point: plant and identifier start values, times."""
    plant = dict(study.base)
    plant.update(study.fixed["plant"])
    ident: dict = dict(study.fixed["identifier"])
    noise = dict(study.fixed["noise"])
    for col, v in varied.items():
        unit, name = col.split(".", 1)
        {"plant": plant, "identifier": ident, "noise": noise}[unit][name] = v
    plant_clearance = float(plant.get("clearance", study.plant_defaults.get("clearance", 2.5e-4)))
    ident.setdefault("clearance", plant_clearance)
    ident.setdefault("sample_rate", 1.0 / study.step)
    if "snr_db" in noise:
        plant["sensor_noise_std"] = cosim.noise_std_for_snr(noise["snr_db"], plant_clearance)
    elif "std" in noise:
        plant["sensor_noise_std"] = noise["std"]
    if "seed" in noise:
        plant["noise_seed"] = noise["seed"]
    return {"plant": plant, "identifier": ident, "stop_time": study.stop_time,
            "step": study.step, "warmup": study.warmup}


def point_id(inputs: dict) -> str:
    """Hash of everything that decides a point's results."""
    canon = json.dumps(inputs, sort_keys=True, separators=(",", ":"), default=repr)
    return hashlib.sha256(canon.encode()).hexdigest()[:16]


def tasks(study: Study) -> list[dict]:
    out, seen = [], set()
    for i, varied in enumerate(points(study)):
        inputs = resolve(study, varied)
        pid = point_id(inputs)
        if pid in seen:  # e.g. integer rounding made two grid points equal
            continue
        seen.add(pid)
        out.append({"point_id": pid, "point": i, "varied": varied, "inputs": inputs})
    return out


# --------------------------------------------------------------------------------------------
# Worker side: one FMU pair per worker thread, reused through fmi2Reset


class LoggedUnit(cosim.Unit):
    """cosim.Unit whose FMU log messages (warnings and errors) are kept for the results table."""

    def __init__(self, path: Path, name: str, log: list, unzipdir: Path | None = None):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2CallbackFunctions,
                               fmi2CallbackLoggerTYPE)

        self.md = read_model_description(str(path))
        if unzipdir is not None:  # inside the worker's directory, which goes with the worker
            import tempfile

            unzipdir.mkdir(parents=True, exist_ok=True)
            unzipdir = Path(tempfile.mkdtemp(prefix=f"{path.stem}-", dir=unzipdir))
        self.dir = extract(str(path), unzipdir=unzipdir)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)

        def logger(env, instance, status, category, message):
            if status >= 1:  # warning and worse
                log.append(f"{(instance or b'').decode(errors='replace')}: "
                           f"{(message or b'').decode(errors='replace')}")

        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = defaultCallbacks.allocateMemory
        cb.freeMemory = defaultCallbacks.freeMemory
        try:
            from fmpy.logging import addLoggerProxy
            from ctypes import byref

            addLoggerProxy(byref(cb))  # formats printf-style messages
        except Exception:
            pass
        self._callbacks = cb  # keep the ctypes callbacks alive
        self.fmu.instantiate(callbacks=cb)

    def free(self):
        import shutil

        try:
            self.fmu.freeInstance()
        except Exception:
            pass
        shutil.rmtree(self.dir, ignore_errors=True)


class FmuPair:
    """A RotorTdb and an OrbitIdentifier instance, reused point after point."""

    def __init__(self, plant_fmu: Path, ident_fmu: Path, tag: str, unzipdir: Path | None = None):
        self.log: list[str] = []
        self.plant = LoggedUnit(plant_fmu, f"plant-{tag}", self.log, unzipdir)
        self.ident = LoggedUnit(ident_fmu, f"identifier-{tag}", self.log, unzipdir)
        self.used = False
        self.points = 0
        self.p_refs = self.plant.refs(["orbit_truth", "contact_force", "tdb_temperature",
                                       "speed", "inner_race_speed"])
        self.p_int = [vr for _, vr in self.p_refs["Integer"]]  # orbit_truth
        self.p_real = [vr for _, vr in self.p_refs["Real"]]  # contact_force, tdb_temperature, speeds
        self.i_int = [self.ident.vars["orbit_class"].valueReference]
        self.i_bool = [self.ident.vars["ready"].valueReference]
        self.xy_out = [self.plant.vars["x"].valueReference, self.plant.vars["y"].valueReference]
        self.xy_in = [self.ident.vars["x"].valueReference, self.ident.vars["y"].valueReference]

    def free(self):
        self.plant.free()
        self.ident.free()

    def simulate(self, inputs: dict) -> dict:
        """One coupled run (the coupling of cosim.run); raises on an FMU failure."""
        stop, step = inputs["stop_time"], inputs["step"]
        units = (self.plant, self.ident)
        if self.used:
            for u in units:
                u.fmu.reset()
        self.used = True
        self.points += 1
        del self.log[:]
        for u in units:
            u.fmu.setupExperiment(startTime=0.0, stopTime=stop)
        self.plant.set_start_values(inputs["plant"])
        self.ident.set_start_values(inputs["identifier"])
        for u in units:
            u.fmu.enterInitializationMode()
            u.fmu.exitInitializationMode()
        n = int(round(stop / step))
        p_int, p_real, i_int, i_bool = self.p_int, self.p_real, self.i_int, self.i_bool
        truth = np.zeros(n + 1, dtype=np.int8)
        ident = np.zeros(n + 1, dtype=np.int8)
        ready = np.zeros(n + 1, dtype=bool)
        real = np.zeros((n + 1, len(p_real)))
        pl, idf = self.plant.fmu, self.ident.fmu

        def record(k):
            truth[k] = pl.getInteger(p_int)[0]
            real[k] = pl.getReal(p_real)
            ident[k] = idf.getInteger(i_int)[0]
            ready[k] = idf.getBoolean(i_bool)[0]

        record(0)
        for k in range(n):
            t = k * step
            idf.setReal(self.xy_in, pl.getReal(self.xy_out))
            pl.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            idf.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            record(k + 1)
        for u in units:
            u.fmu.terminate()
        names = [name for name, _ in self.p_refs["Real"]]
        cols = {name: real[:, j] for j, name in enumerate(names)}
        cols.update(orbit_truth=truth, orbit_class=ident, ready=ready,
                    time=np.arange(n + 1) * step)
        return cols


def metrics(cols: dict, warmup: float) -> dict:
    """The table's result columns from one run's time series."""
    t = cols["time"]
    truth, ident, ready = cols["orbit_truth"].astype(int), cols["orbit_class"].astype(int), cols["ready"]
    m = t >= warmup
    ts = np.bincount(truth[m], minlength=4)[:4] / m.sum()
    ids = np.bincount(ident[m], minlength=4)[:4] / m.sum()
    dominant = int(np.argmax(ts))
    onset = np.flatnonzero(truth == dominant)
    hit = np.flatnonzero(ready & (ident == dominant))
    row = {"truth_class": dominant, "ident_class": int(np.argmax(ids))}
    row.update({f"truth_share_{k}": float(ts[i]) for i, k in enumerate(CLASS_KEYS)})
    row.update({f"ident_share_{k}": float(ids[i]) for i, k in enumerate(CLASS_KEYS)})
    row.update(
        accuracy=float(np.mean(ident[m] == truth[m])),
        truth_onset=float(t[onset[0]]) if onset.size else math.nan,
        latency=float(t[hit[0]]) if hit.size else math.nan,
        peak_contact_force=float(np.max(cols["contact_force"])),
        peak_tdb_temperature=float(np.max(cols["tdb_temperature"])),
        final_speed=float(cols["speed"][-1]),
        final_inner_race_speed=float(cols["inner_race_speed"][-1]),
        final_truth=int(truth[-1]),
        final_ident=int(ident[-1]),
    )
    return row


class FmuPlugin(WorkerPlugin):
    """Dask worker plugin: receives the FMUs' bytes, writes them into the worker's directory and
    hands each worker thread its own FmuPair (created on first use, freed at teardown)."""

    idempotent = False

    def __init__(self, fmus: dict[str, bytes], key: str):
        self.fmus = fmus
        self.key = key

    def setup(self, worker):
        base = Path(getattr(worker, "local_directory", None) or os.getcwd()) / f"touchdown-fmus-{self.key}"
        base.mkdir(parents=True, exist_ok=True)
        self.base = base
        self.paths = {}
        for name, data in self.fmus.items():
            p = base / name
            if not p.exists() or p.stat().st_size != len(data):
                tmp = p.with_suffix(".part")
                tmp.write_bytes(data)
                tmp.replace(p)
            self.paths[name] = p
        name = getattr(worker, "name", None)
        self.worker_name = f"{socket.gethostname()}/{name if name is not None else os.getpid()}"
        self._local = threading.local()
        self._pairs: list[FmuPair] = []
        self._lock = threading.Lock()

    def pair(self) -> FmuPair:
        pair = getattr(self._local, "pair", None)
        if pair is None:
            tag = f"{self.worker_name}-{threading.get_ident()}"
            pair = FmuPair(self.paths["RotorTdb.fmu"], self.paths["OrbitIdentifier.fmu"], tag,
                           self.base / "instances")
            self._local.pair = pair
            with self._lock:
                self._pairs.append(pair)
        return pair

    def drop(self):
        """Forgets this thread's pair after a failure it may not recover from."""
        pair = getattr(self._local, "pair", None)
        if pair is not None:
            self._local.pair = None
            with self._lock:
                self._pairs.remove(pair)
            pair.free()

    def teardown(self, worker):
        for pair in list(self._pairs):
            pair.free()
        self._pairs.clear()


def run_task(task: dict, plugin_name: str) -> dict:
    """A Dask task: one point. Never raises; a failure becomes a row with status 'error'."""
    from distributed import get_worker

    t0 = time.perf_counter()
    row = {"point_id": task["point_id"], "point": task["point"], **task["varied"]}
    worker = get_worker()
    plugin = worker.plugins[plugin_name]
    row["worker"] = plugin.worker_name
    row["fmu_build"] = plugin.key
    pair = None
    try:
        pair = plugin.pair()
        cols = pair.simulate(task["inputs"])
        row.update(metrics(cols, task["inputs"]["warmup"]))
        row["status"] = "ok"
    except BaseException as e:  # noqa: BLE001 - the point is recorded, the study goes on
        if isinstance(e, KeyboardInterrupt):
            raise
        detail = "; ".join(pair.log[-3:]) if pair is not None else ""
        row["status"] = "error"
        row["error"] = f"{type(e).__name__}: {e}" + (f" [{detail}]" if detail else "")
        if pair is not None:
            try:  # an instance that cannot reset is replaced by a new pair on the next point
                for u in (pair.plant, pair.ident):
                    u.fmu.reset()
                pair.used = False
            except Exception:
                plugin.drop()
    row["sim_wall_time"] = time.perf_counter() - t0
    return row


# --------------------------------------------------------------------------------------------
# The table: one CSV row per finished point, appended and flushed at once


def _fmt(v, exact: bool = True) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        if math.isnan(v):
            return ""
        return repr(float(v)) if exact else f"{float(v):.10g}"
    return " ".join(str(v).split())  # one line, no stray separators of lines


class Table:
    """The study's CSV table. Rows are only appended, each written whole and fsynced; a trailing
    line without its newline (a write cut short) is not a finished row and is cut off on open."""

    def __init__(self, path: Path, columns: list[str]):
        self.path = path
        self.columns = columns
        self.done: dict[str, dict] = {}
        self.dropped_partial = False
        self.exact = {c for c in columns if "." in c}  # parameters exactly, results to 10 digits
        path.parent.mkdir(parents=True, exist_ok=True)
        self.f = open(path, "a+b")
        try:
            import fcntl

            fcntl.flock(self.f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except ImportError:
            pass
        except OSError:
            self.f.close()
            raise SystemExit(f"sweep: another sweep is writing {path}")
        self.f.seek(0)
        data = self.f.read()
        if data and not data.endswith(b"\n"):
            cut = data.rfind(b"\n") + 1
            self.f.truncate(cut)
            data = data[:cut]
            self.dropped_partial = True
        if not data:
            self._write(columns)
            return
        rows = list(csv.reader(io.StringIO(data.decode())))
        if rows[0] != columns:
            self.f.close()
            raise SystemExit(f"sweep: {path} holds a table with other columns (another study?): "
                             f"give another output (--out), or move that file away")
        for r in rows[1:]:
            if len(r) == len(columns):
                self.done[r[0]] = dict(zip(columns, r))

    def _write(self, values: list[str]):
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(values)
        self.f.seek(0, os.SEEK_END)
        self.f.write(buf.getvalue().encode())
        self.f.flush()
        os.fsync(self.f.fileno())

    def append(self, row: dict):
        row = dict(row, finished_at=_dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))
        self._write([_fmt(row.get(c), exact=c in self.exact) for c in self.columns])
        self.done[row["point_id"]] = row

    def close(self):
        self.f.close()


def read_table(path: Path | str) -> list[dict]:
    """The finished rows of a table (as strings), ignoring a trailing partial line."""
    data = Path(path).read_text()
    if data and not data.endswith("\n"):
        data = data[: data.rfind("\n") + 1]
    rows = list(csv.reader(io.StringIO(data)))
    if not rows:
        return []
    head = rows[0]
    return [dict(zip(head, r)) for r in rows[1:] if len(r) == len(head)]


# --------------------------------------------------------------------------------------------
# Client side


def _fmu_bytes() -> tuple[dict[str, bytes], str]:
    fmus = {}
    for name in ("RotorTdb.fmu", "OrbitIdentifier.fmu"):
        p = cosim.FMU_DIR / name
        if not p.exists():
            raise SystemExit(f"sweep: {p} not found; build the FMUs first (scripts/build-fmus)")
        fmus[name] = p.read_bytes()
    h = hashlib.sha256(b"".join(fmus.values())).hexdigest()[:12]
    return fmus, h


def _progress(total: int, initial: int, enabled: bool):
    """A tqdm bar on a terminal; elsewhere (a log file, CI) a line every tenth of the study."""
    if enabled and sys.stderr.isatty():
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, unit="pt", smoothing=0.1, dynamic_ncols=True)

    class Lines:
        def __init__(self):
            self.n, self.note, self.every = initial, "", max(1, total // 10)

        def update(self, k=1):
            self.n += k
            if enabled and (self.n % self.every == 0 or self.n == total):
                print(f"  {self.n}/{total} points{self.note}", file=sys.stderr, flush=True)

        def set_postfix_str(self, s):
            self.note = f", {s}"

        def close(self):
            pass

    return Lines()


def run_study(study: Study, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, max_points: int | None = None, log=print) -> dict:
    """Runs the points of `study` missing from its table. Returns counts and timings."""
    from distributed import Client, LocalCluster, as_completed

    all_tasks = tasks(study)
    table = Table(study.output, study.columns)
    if table.dropped_partial:
        log(f"sweep: dropped an unfinished last line of {study.output} (a write cut short)")
    known = {t["point_id"] for t in all_tasks}
    foreign = len(set(table.done) - known)
    missing = [t for t in all_tasks if t["point_id"] not in table.done]
    done_before = len(all_tasks) - len(missing)
    todo = missing[:max_points] if max_points is not None else missing
    log(f"sweep {study.name}: {len(all_tasks)} points ({study.method}), {done_before} already in "
        f"{study.output}, {len(todo)} to run" + (f"; {foreign} rows of other settings kept" if foreign else ""))
    summary = {"points": len(all_tasks), "already_done": done_before, "computed": 0, "failed": 0,
               "wall_time": 0.0, "workers": 0}
    if not todo:
        table.close()
        return summary

    cluster = None
    t_start = time.perf_counter()
    try:
        if scheduler:
            client = Client(scheduler)
        else:
            n = workers or (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                            else os.cpu_count() or 1)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        try:
            if scheduler:
                # Workers elsewhere get the two modules from here (workers of the local cluster
                # import them from this directory). Not loaded: a scheduler in this very process
                # must keep the modules it has.
                for f in (HERE / "cosim.py", HERE / "sweep.py"):
                    client.upload_file(str(f), load=False)
            fmus, key = _fmu_bytes()
            others = sum(1 for r in table.done.values() if r.get("fmu_build") not in (None, key))
            if others:
                log(f"  note: {others} finished rows were computed with another build of the FMUs "
                    f"(column fmu_build); this build is {key}")
            plugin_name = f"touchdown-fmus-{key}"
            client.register_plugin(FmuPlugin(fmus, key), name=plugin_name)
            nworkers = len(client.scheduler_info().get("workers", {}))
            summary["workers"] = nworkers
            log(f"  on {nworkers} worker(s) at {client.scheduler.address}"
                + ("" if nworkers else ": waiting for workers to join"))
            futures = [client.submit(run_task, t, plugin_name, pure=False, key=f"point-{t['point_id']}")
                       for t in todo]
            by_key = {f.key: t for f, t in zip(futures, todo)}
            bar = _progress(len(all_tasks), done_before, progress)
            t_first = time.perf_counter()
            try:
                for fut in as_completed(futures):
                    t = by_key[fut.key]
                    try:
                        row = fut.result()
                    except Exception as e:  # a worker died, the task was lost, ...
                        row = {"point_id": t["point_id"], "point": t["point"], **t["varied"],
                               "status": "error", "error": f"{type(e).__name__}: {e}", "fmu_build": key}
                    table.append(row)
                    summary["computed"] += 1
                    if row.get("status") != "ok":
                        summary["failed"] += 1
                        bar.set_postfix_str(f"{summary['failed']} failed")
                    bar.update(1)
                    fut.release()
            finally:
                bar.close()
            summary["wall_time"] = time.perf_counter() - t_first
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()
        table.close()
    summary["total_time"] = time.perf_counter() - t_start
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", type=Path, help="study file (TOML)")
    p.add_argument("--workers", type=int, help="workers of the local cluster (default: all cores)")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://host:8786)")
    p.add_argument("--out", type=Path, help="results table (default: the study's output)")
    p.add_argument("--max-points", type=int, help="run at most this many of the missing points")
    p.add_argument("--list", action="store_true", help="print the points (and whether done); run nothing")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--plots", action="store_true",
                   help="draw the maps (scripts/sweep_plots.py) beside the table at the end")
    a = p.parse_args(argv)
    if a.workers is not None and a.workers < 1:
        p.error("--workers must be at least 1")
    if a.workers and a.scheduler:
        p.error("--workers is for the local cluster; an existing cluster (--scheduler) has its own")
    try:
        study = load_study(a.study, a.out)
    except StudyError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2
    for w in study.warnings:
        print(f"sweep: warning: {w}", file=sys.stderr)
    if a.list:
        done = {r["point_id"] for r in read_table(study.output)} if study.output.exists() else set()
        print("\t".join(["point_id", "point", *study.param_columns, "done"]))
        for t in tasks(study):
            print("\t".join([t["point_id"], str(t["point"]), *(_fmt(v) for v in t["varied"].values()),
                             "yes" if t["point_id"] in done else "no"]))
        return 0
    try:
        s = run_study(study, a.workers, a.scheduler, progress=not a.no_progress, max_points=a.max_points)
    except KeyboardInterrupt:
        print(f"\nsweep: interrupted; the finished points are in {study.output}: "
              f"run the same command again to resume", file=sys.stderr)
        return 130
    if s["computed"]:
        rate = s["computed"] / s["wall_time"] if s["wall_time"] else float("nan")
        print(f"  computed {s['computed']} points ({s['failed']} failed) in {s['wall_time']:.1f} s "
              f"on {s['workers']} worker(s): {rate:.2f} points/s; table {study.output}")
    else:
        print(f"  nothing to compute; table {study.output}")
    if a.plots:
        import sweep_plots

        return sweep_plots.main([str(a.study), "--table", str(study.output)])
    return 0


if __name__ == "__main__":
    # Run as the module `sweep`, so the classes the workers unpickle live in an importable module.
    import sweep as _self

    sys.exit(_self.main())
