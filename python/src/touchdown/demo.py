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
import sys
from pathlib import Path

import numpy as np

from . import cosim, scoring
from .paths import ROOT
from .scenarios import load_scenario, noise_std_for_snr, scenario_names

CLASS_NAMES = scoring.CLASS_NAMES


def summarize(res: cosim.Result, warmup: float) -> str:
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
    changes = [(t[s], cls[s]) for s in scoring.stretches(cls)[0]]
    lines.append("  identified class timeline: " + ", ".join(f"{tt:.3f} s -> {CLASS_NAMES[k]}" for tt, k in changes))
    acc = scoring.accuracy(cls, truth, scoring.after(t, warmup))
    lines.append(f"  agreement with orbit_truth after {warmup:.2f} s: {100 * acc:.1f} %")
    last = len(t) - 1
    lines.append(
        f"  at the end: mean radius/c {c['mean_radius_ratio'][last]:.3f}, dominant x frequency "
        f"{c['dominant_frequency'][last]:.1f} Hz, whirl frequency {c['whirl_frequency'][last]:.1f} Hz, "
        f"confidence {c['confidence'][last]:.2f}"
    )
    validity = c["model_validity"].astype(int)
    if validity.any():
        lines.append(f"  the plant left its validity (model_validity {np.bitwise_or.reduce(validity)}, "
                     f"docs/model.md, section Validity) from {t[np.argmax(validity != 0)]:.4f} s")
    else:
        lines.append("  the plant stayed within its validity (model_validity 0 throughout)")
    return "\n".join(lines)


def write_csv(res: cosim.Result, path: Path):
    cols = list(res.columns)
    tmp = path.with_suffix(".csv.partial")
    with tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for row in zip(*(res.columns[k] for k in cols)):
            w.writerow([f"{v:.10g}" for v in row])
    tmp.replace(path)


def _progress(total: int):
    """A bar on standard error, redrawn for every hundredth of the run."""
    def show(k: int):
        frac = k / total if total else 1.0
        filled = int(40 * frac)
        sys.stderr.write(f"\r  [{'#' * filled}{'.' * (40 - filled)}] {100 * frac:5.1f} %")
        sys.stderr.flush()

    return show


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
    n = cosim.steps(stop, a.step)
    bar = _progress(n) if sys.stderr.isatty() else None
    res = cosim.run(values, clearance, stop, a.step, every=max(1, n // 100), on_step=bar)
    if bar:
        bar(n)
        print(file=sys.stderr)
    write_csv(res, out / "cosim.csv")
    if not a.no_plots:
        from .plots.run import plot

        plot(res, out, name)
    print(summarize(res, a.warmup))
    print(f"  wrote {out / 'cosim.csv'}" + ("" if a.no_plots else f" and orbit.png, x_t.png, spectrum.png, classes.png in {out}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
