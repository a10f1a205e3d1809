"""The plant's slip-implicit steps against the all-explicit integration: runs the example
`implicit_slip` of crates/rotor-dynamics (the seven reference scenarios and the example study's
full-rub corner, both settings and an explicit reference at a hundredth of the tolerances) and
draws docs/model/implicit_slip.png from its table (docs/model/implicit_slip.json) and series.

    scripts/plot_implicit_slip.py [--out docs/model]
"""
from __future__ import annotations

import argparse
import json
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from ..paths import ROOT

# The runs drawn over time, with their clearance [m] and the window of the orbit panel [s].
TIMELINES = [
    ("pendulum_heavy_rotor", 0.5e-3, (0.9, 1.0)),
    ("study corner mu 0.8 e 100 um", 0.25e-3, (0.5, 0.52)),
]


def series_file(folder: Path, name: str) -> Path:
    return folder / (name.replace(" ", "_").replace(".", "_") + ".csv")


def draw(table: list[dict], series: Path, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(12, 8.5))
    grid = fig.add_gridspec(3, 2, height_ratios=[1.1, 1, 1])
    ax = fig.add_subplot(grid[0, :])
    names = [r["name"] for r in table]
    x = np.arange(len(names))
    steps_i = np.array([r["steps_implicit"] / r["stop_time"] for r in table])
    steps_e = np.array([r["steps_explicit"] / r["stop_time"] for r in table])
    ax.bar(x - 0.2, steps_e, 0.4, label="every step explicit", color="0.6")
    ax.bar(x + 0.2, steps_i, 0.4, label="slip-implicit steps (default)", color="C0")
    for xi, (a, b) in enumerate(zip(steps_i, steps_e)):
        ax.text(xi, max(a, b) * 1.15, f"{b / a:.2g}×", ha="center", fontsize=8)
    ax.set_yscale("log")
    ax.set_ylim(top=max(steps_e.max(), steps_i.max()) * 4)
    ax.set_ylabel("integrator steps per simulated second")
    ax.set_xticks(x, [n.replace("study corner ", "corner\n").replace("_", "_\n", 1) for n in names], fontsize=7)
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Steps (the ratio above each pair: explicit / implicit)")
    for row, (name, c, (t0, t1)) in enumerate(TIMELINES, start=1):
        d = np.genfromtxt(series_file(series, name), delimiter=",", names=True)
        t = d["t"]
        dist = np.hypot(d["x"] - d["x_ref"], d["y"] - d["y_ref"]) / c
        a = fig.add_subplot(grid[row, 0])
        a.semilogy(t, np.maximum(dist, 1e-9), lw=0.8)
        a.set_ylim(1e-7, 1)
        a.set_ylabel("|Δ centre| / c")
        a.set_title(f"{name}: implicit − explicit, rotor centre", fontsize=9)
        a.set_xlabel("t [s]")
        b = fig.add_subplot(grid[row, 1])
        sel = (t >= t0) & (t <= t1)
        b.plot(t[sel], d["x_ref"][sel] / c, color="0.5", lw=2.5, label="x, explicit")
        b.plot(t[sel], d["x"][sel] / c, color="C0", lw=0.9, label="x, implicit")
        b.plot(t[sel], d["y_ref"][sel] / c, color="0.75", lw=2.5, label="y, explicit")
        b.plot(t[sel], d["y"][sel] / c, color="C1", lw=0.9, label="y, implicit")
        b.set_ylabel("position / c")
        b.set_xlabel("t [s]")
        b.legend(fontsize=7, ncol=2, loc="lower right")
        b.set_title(f"{name}: the orbit over {1e3 * (t1 - t0):g} ms", fontsize=9)
    fig.tight_layout()
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "implicit_slip.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=ROOT / "docs" / "model")
    a = p.parse_args(argv)
    a.out.mkdir(parents=True, exist_ok=True)
    table_path = a.out / "implicit_slip.json"
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run(["cargo", "run", "--release", "-q", "-p", "rotor-dynamics", "--example", "implicit_slip", "--",
                        str(table_path), "--series", tmp], check=True, cwd=ROOT)
        draw(json.loads(table_path.read_text()), Path(tmp), a.out)
    print(f"wrote {table_path} and {a.out / 'implicit_slip.png'}")
    return 0
