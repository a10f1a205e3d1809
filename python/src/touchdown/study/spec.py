"""Study files: a what-if study's base scenario, the plant / identifier parameters it varies
and how (a full grid or a seeded Latin hypercube), the stop time, the step and the sensor
noise; checked before anything runs, every mistake located by file, line and field. And the
study's points, each resolved into the full inputs of one coupled run and keyed by a hash of
them (`point_id`, the resume key of the table)."""
from __future__ import annotations

import hashlib
import itertools
import json
import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..fmu import parameters, variables
from ..paths import FMU_DIR, IDENTIFIER_FMU, PLANT_FMU
from ..scenarios import load_scenario, noise_std_for_snr, scenario_names
from ..scoring import CLASS_KEYS

UNITS = ("plant", "identifier", "noise")
NOISE_KEYS = ("snr_db", "std")
STUDY_KEYS = {"name", "scenario", "stop_time", "step", "warmup", "output", "description"}
SAMPLING_KEYS = {"method", "points", "seed"}
PARAM_KEYS = {"min", "max", "points", "scale", "values"}

RESULT_COLUMNS = (
    ["truth_class"] + [f"truth_share_{k}" for k in CLASS_KEYS]
    + ["ident_class"] + [f"ident_share_{k}" for k in CLASS_KEYS]
    + ["accuracy", "truth_onset", "latency", "peak_contact_force", "peak_tdb_temperature",
       "final_speed", "final_inner_race_speed", "final_truth", "final_ident",
       "model_validity", "invalid_onset"]
)
TAIL_COLUMNS = ["status", "error", "sim_wall_time", "worker", "fmu_build", "finished_at"]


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
        if scen not in scenario_names():
            raise err(("study", "scenario"), f"unknown scenario {scen!r} (known: {', '.join(scenario_names())})")
        base, entry = load_scenario(scen)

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
        "plant": variables(FMU_DIR / PLANT_FMU),
        "identifier": variables(FMU_DIR / IDENTIFIER_FMU),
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
    defaults = dict(parameters(FMU_DIR / PLANT_FMU))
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
    plant_clearance = float(plant.get("clearance", study.plant_defaults["clearance"]))
    ident.setdefault("clearance", plant_clearance)
    ident.setdefault("sample_rate", 1.0 / study.step)
    if "snr_db" in noise:
        plant["sensor_noise_std"] = noise_std_for_snr(noise["snr_db"], plant_clearance)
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


