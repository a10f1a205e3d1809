#!/usr/bin/env python3
"""Co-simulates RotorTdb -> OrbitIdentifier under fmpy (FMU2Slave API).

The plant's sensor outputs x, y feed the identifier's inputs x, y; both FMUs step on the same
fixed communication grid (Jacobi coupling: the identifier sees the plant outputs of the end
of the previous step, a delay of one communication step).

    scripts/cosim.py --scenario pendulum_reference --out out/pendulum_reference
    scripts/cosim.py --params my_rig.json --clearance 0.3e-3 --stop-time 2 --snr-db 20

Writes <out>/cosim.csv (every output of both units per communication point), plots
<out>/orbit.png, <out>/x_t.png, <out>/spectrum.png, <out>/classes.png, and prints a summary.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = Path(os.environ.get("TOUCHDOWN_FMU_DIR", ROOT / "target" / "fmu"))
SCENARIOS = ROOT / "scenarios"
CLASS_NAMES = {0: "none", 1: "bouncing", 2: "pendulum", 3: "full rub"}

PLANT_OUTPUTS = [
    "x", "y", "x_true", "y_true", "speed", "inner_race_speed", "contact_force",
    "friction_force", "slip_velocity", "tdb_temperature", "rotor_temperature",
    "effective_clearance", "in_contact", "orbit_truth", "contact_duty",
]
ID_OUTPUTS = [
    "orbit_class", "raw_class", "paper_class", "mean_radius_ratio", "dominant_frequency",
    "whirl_frequency", "horizontal_amplitude_ratio", "centroid_ratio", "confidence", "ready",
]


def load_scenario(name: str) -> tuple[dict, dict]:
    """Start values and index entry of a named reference scenario."""
    index = json.loads((SCENARIOS / "index.json").read_text())
    for entry in index["scenarios"]:
        if entry["name"] == name:
            return json.loads((SCENARIOS / entry["file"]).read_text()), entry
    names = ", ".join(e["name"] for e in index["scenarios"])
    raise SystemExit(f"cosim: unknown scenario {name!r}; the scenarios are: {names}")


def scenario_names() -> list[str]:
    return [e["name"] for e in json.loads((SCENARIOS / "index.json").read_text())["scenarios"]]


class Unit:
    """One FMU instance behind fmpy's FMU2Slave, with variables addressed by name."""

    def __init__(self, path: Path, name: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        if not path.exists():
            raise SystemExit(f"cosim: {path} not found; build the FMUs first (scripts/build-fmus)")
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.initialized = False

    def refs(self, names: list[str]) -> dict[str, list]:
        """Value references grouped by type, in the order of `names`."""
        groups: dict[str, list] = {"Real": [], "Integer": [], "Boolean": []}
        for n in names:
            if n not in self.vars:
                raise SystemExit(f"cosim: {self.md.modelName} has no variable {n!r}")
            v = self.vars[n]
            groups[v.type].append((n, v.valueReference))
        return groups

    def set_start_values(self, values: dict):
        for name, value in values.items():
            if name not in self.vars:
                known = ", ".join(sorted(self.vars))
                raise SystemExit(f"cosim: {self.md.modelName} has no parameter {name!r} (known: {known})")
            v = self.vars[name]
            vr = [v.valueReference]
            if v.type == "Real":
                self.fmu.setReal(vr, [float(value)])
            elif v.type == "Integer":
                self.fmu.setInteger(vr, [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean(vr, [bool(value)])
            else:
                raise SystemExit(f"cosim: {name!r} has unsupported type {v.type}")

    def get(self, groups: dict[str, list]) -> dict:
        out = {}
        if groups["Real"]:
            vals = self.fmu.getReal([vr for _, vr in groups["Real"]])
            out.update({n: x for (n, _), x in zip(groups["Real"], vals)})
        if groups["Integer"]:
            vals = self.fmu.getInteger([vr for _, vr in groups["Integer"]])
            out.update({n: x for (n, _), x in zip(groups["Integer"], vals)})
        if groups["Boolean"]:
            vals = self.fmu.getBoolean([vr for _, vr in groups["Boolean"]])
            out.update({n: int(x) for (n, _), x in zip(groups["Boolean"], vals)})
        return out

    def free(self):
        """Terminates if it was initialised, then always frees the instance and removes the
        unpacked FMU; a refused Terminate (after a failed step) does not hide the first error."""
        from fmpy.fmi1 import FMICallException

        try:
            if self.initialized:
                self.fmu.terminate()
        except FMICallException:
            pass
        finally:
            self._release()

    def _release(self):
        import shutil

        try:
            self.fmu.freeInstance()
        finally:
            shutil.rmtree(self.dir, ignore_errors=True)


@dataclass
class Result:
    columns: dict[str, np.ndarray]
    clearance: float
    step: float
    wall_time: float
    scenario: dict = field(default_factory=dict)


def noise_std_for_snr(snr_db: float, clearance: float) -> float:
    """Noise standard deviation per axis for a signal-to-noise ratio in dB.

    The signal is the displacement of a rotor on its bearing, |x + i y| = c, whose power per
    axis is c^2 / 2: SNR = 10 log10((c^2 / 2) / sigma^2)."""
    return math.sqrt(clearance**2 / 2.0 / 10 ** (snr_db / 10.0))


def run(
    plant_values: dict,
    clearance: float,
    stop_time: float,
    step: float,
    identifier_values: dict | None = None,
    progress: bool = False,
) -> Result:
    """Runs the coupled system; returns every output per communication point."""
    plant = Unit(FMU_DIR / "RotorTdb.fmu", "plant")
    ident = Unit(FMU_DIR / "OrbitIdentifier.fmu", "identifier")
    try:
        for u in (plant, ident):
            u.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        plant.set_start_values(plant_values)
        id_values = {"clearance": clearance, "sample_rate": 1.0 / step}
        id_values.update(identifier_values or {})
        ident.set_start_values(id_values)
        for u in (plant, ident):
            u.fmu.enterInitializationMode()
            u.fmu.exitInitializationMode()
            u.initialized = True
        p_refs = plant.refs(PLANT_OUTPUTS)
        i_refs = ident.refs(ID_OUTPUTS)
        x_in = [ident.vars["x"].valueReference, ident.vars["y"].valueReference]
        xy = [plant.vars["x"].valueReference, plant.vars["y"].valueReference]
        n = int(round(stop_time / step))
        rows = {k: np.zeros(n + 1) for k in ["time"] + PLANT_OUTPUTS + ID_OUTPUTS}

        def record(k: int, t: float):
            rows["time"][k] = t
            for name, v in plant.get(p_refs).items():
                rows[name][k] = v
            for name, v in ident.get(i_refs).items():
                rows[name][k] = v

        record(0, 0.0)
        bar = _progress(n) if progress else None
        t_wall = time.perf_counter()
        for k in range(n):
            t = k * step
            ident.fmu.setReal(x_in, plant.fmu.getReal(xy))
            # fmpy raises an FMICallException when a step fails.
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            ident.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            record(k + 1, (k + 1) * step)
            if bar and k % max(1, n // 100) == 0:
                bar(k)
        wall = time.perf_counter() - t_wall
        if bar:
            bar(n)
            print(file=sys.stderr)
    finally:
        plant.free()
        ident.free()
    return Result(rows, clearance, step, wall)


def _progress(total: int):
    def show(k: int):
        frac = k / total if total else 1.0
        filled = int(40 * frac)
        sys.stderr.write(f"\r  [{'#' * filled}{'.' * (40 - filled)}] {100 * frac:5.1f} %")
        sys.stderr.flush()

    return show


def agreement(res: Result, warmup: float) -> float:
    """Share of communication points after `warmup` where orbit_class equals orbit_truth."""
    c = res.columns
    mask = c["time"] >= warmup
    return float(np.mean(c["orbit_class"][mask] == c["orbit_truth"][mask]))


def summarize(res: Result, warmup: float) -> str:
    c = res.columns
    lines = []
    t = c["time"]
    cls = c["orbit_class"].astype(int)
    truth = c["orbit_truth"].astype(int)
    lines.append(f"  simulated {t[-1]:.3f} s in {res.wall_time:.2f} s wall time "
                 f"({t[-1] / res.wall_time:.1f} x real time), step {res.step:g} s")
    for label, series in (("identified", cls), ("truth     ", truth)):
        shares = ", ".join(f"{CLASS_NAMES[k]} {100 * np.mean(series == k):.1f} %" for k in range(4))
        lines.append(f"  {label}: {shares}")
    # Timeline of reported class changes.
    changes = [(t[0], cls[0])] + [(t[i], cls[i]) for i in range(1, len(cls)) if cls[i] != cls[i - 1]]
    lines.append("  identified class timeline: " + ", ".join(f"{tt:.3f} s -> {CLASS_NAMES[k]}" for tt, k in changes))
    lines.append(f"  agreement with orbit_truth after {warmup:.2f} s: {100 * agreement(res, warmup):.1f} %")
    last = len(t) - 1
    lines.append(
        f"  at the end: mean radius/c {c['mean_radius_ratio'][last]:.3f}, dominant x frequency "
        f"{c['dominant_frequency'][last]:.1f} Hz, whirl frequency {c['whirl_frequency'][last]:.1f} Hz, "
        f"confidence {c['confidence'][last]:.2f}"
    )
    return "\n".join(lines)


def write_csv(res: Result, path: Path):
    cols = list(res.columns)
    tmp = path.with_suffix(".csv.partial")
    with tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in zip(*(res.columns[k] for k in cols)):
            w.writerow([f"{v:.10g}" for v in row])
    tmp.replace(path)


def plot(res: Result, out: Path, title: str):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = res.columns
    t = c["time"]
    cl = res.clearance
    um = 1e6

    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    a = np.linspace(0, 2 * np.pi, 361)
    ax.plot(cl * um * np.cos(a), cl * um * np.sin(a), "k--", lw=0.8, label="clearance")
    ax.plot(c["x"] * um, c["y"] * um, lw=0.4, label="rotor centre (sensor)")
    ax.set_aspect("equal")
    ax.set_xlabel("x [µm]")
    ax.set_ylabel("y [µm]")
    ax.set_title(f"{title}: orbit")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "orbit.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(t, c["x"] * um, lw=0.5, label="x")
    ax.plot(t, c["y"] * um, lw=0.5, label="y")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("displacement [µm]")
    ax.set_title(f"{title}: displacements")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "x_t.png", dpi=120)
    plt.close(fig)

    # Spectrum of x over the second half of the run (Hann taper), and the full spectrum of x + iy.
    half = t >= t[-1] / 2
    x = c["x"][half] - c["x"][half].mean()
    z = (c["x"][half] + 1j * c["y"][half])
    z = z - z.mean()
    w = np.hanning(len(x))
    fs = 1.0 / res.step
    fx = np.fft.rfftfreq(len(x), 1 / fs)
    X = np.abs(np.fft.rfft(x * w)) * 2 / w.sum()
    fz = np.fft.fftshift(np.fft.fftfreq(len(z), 1 / fs))
    Z = np.abs(np.fft.fftshift(np.fft.fft(z * w))) / w.sum()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 5))
    a1.semilogy(fx, X * um + 1e-12, lw=0.7)
    a1.set_xlim(0, min(fs / 2, 1500))
    a1.set_xlabel("f [Hz]")
    a1.set_ylabel("|X| [µm]")
    a1.set_title(f"{title}: spectrum of x (second half of the run)")
    a2.semilogy(fz, Z * um + 1e-12, lw=0.7, color="C1")
    a2.set_xlim(-1500, 1500)
    a2.set_xlabel("f [Hz] (negative: backward whirl)")
    a2.set_ylabel("|Z| [µm]")
    a2.set_title("full spectrum of x + i·y")
    fig.tight_layout()
    fig.savefig(out / "spectrum.png", dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 3))
    ax.step(t, c["orbit_truth"], where="post", lw=2.5, alpha=0.5, label="orbit_truth (plant)")
    ax.step(t, c["orbit_class"], where="post", lw=1.2, label="orbit_class (identifier)")
    ax.set_yticks([0, 1, 2, 3], [CLASS_NAMES[k] for k in range(4)])
    ax.set_xlabel("t [s]")
    ax.set_title(f"{title}: identified orbit response")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out / "classes.png", dpi=120)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    src = p.add_mutually_exclusive_group()
    src.add_argument("--scenario", help=f"a reference scenario: {', '.join(scenario_names())}")
    src.add_argument("--params", type=Path, help="a JSON file of RotorTdb start values")
    p.add_argument("--clearance", type=float, help="clearance given to the identifier [m] (default: the scenario's or the plant's)")
    p.add_argument("--stop-time", type=float, help="stop time [s] (default: the scenario's, or 1)")
    p.add_argument("--step", type=float, default=1e-4, help="communication step [s]; the identifier samples at 1/step (default 1e-4)")
    noise = p.add_mutually_exclusive_group()
    noise.add_argument("--snr-db", type=float, help="sensor noise as an SNR in dB on the displacement signal (power c^2/2 per axis)")
    noise.add_argument("--noise-std", type=float, help="sensor noise standard deviation [m]")
    p.add_argument("--seed", type=int, default=1, help="noise seed (default 1)")
    p.add_argument("--warmup", type=float, default=0.2, help="time excluded from the agreement figure [s] (default 0.2)")
    p.add_argument("--out", type=Path, help="output folder (default out/<scenario>)")
    p.add_argument("--no-plots", action="store_true", help="skip the plots")
    a = p.parse_args(argv)

    entry: dict = {}
    if a.params:
        try:
            values = json.loads(a.params.read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise SystemExit(f"cosim: cannot read {a.params}: {e}")
        if not isinstance(values, dict):
            raise SystemExit(f"cosim: {a.params} must hold a JSON object of parameter values")
        name = a.params.stem
    else:
        name = a.scenario or "pendulum_reference"
        values, entry = load_scenario(name)
    clearance = a.clearance or entry.get("identifier_clearance") or values.get("clearance", 2.5e-4)
    stop = a.stop_time or entry.get("stop_time", 1.0)
    values = dict(values)
    if a.snr_db is not None:
        values["sensor_noise_std"] = noise_std_for_snr(a.snr_db, clearance)
    elif a.noise_std is not None:
        values["sensor_noise_std"] = a.noise_std
    values["noise_seed"] = a.seed
    out = a.out or ROOT / "out" / name
    out.mkdir(parents=True, exist_ok=True)

    print(f"co-simulating {name}: RotorTdb -> OrbitIdentifier, {stop:g} s, step {a.step:g} s, "
          f"identifier clearance {clearance * 1e3:.3f} mm, sensor noise std {values.get('sensor_noise_std', 0.0):.3g} m")
    res = run(values, clearance, stop, a.step, progress=sys.stderr.isatty())
    write_csv(res, out / "cosim.csv")
    if not a.no_plots:
        plot(res, out, name)
    print(summarize(res, a.warmup))
    print(f"  wrote {out / 'cosim.csv'}" + ("" if a.no_plots else f" and orbit.png, x_t.png, spectrum.png, classes.png in {out}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
