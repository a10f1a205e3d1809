"""Maps of a what-if study from its results table (scripts/sweep.py).

    scripts/sweep_plots.py studies/friction_unbalance.toml                # the study's table
    scripts/sweep_plots.py out/studies/my.csv --x plant.unbalance --y plant.friction_coefficient

Writes, into --out-dir (default: beside the table):
  <name>_regimes.png   truth class (dominant after warm-up) over two parameters; points where the
                       identifier's dominant class differs are crossed, failed points greyed,
                       points where the plant left its validity (model_validity) hatched;
  <name>_accuracy.png  identifier accuracy (share of samples after warm-up with orbit_class ==
                       orbit_truth) over the same two parameters, invalid points hatched;
  <name>_latency.png   distribution of the detection latency (drop to the first correct ready
                       identification of the dominant truth class), per truth class;
  <name>_confusion.png dominant truth class against dominant identified class, point counts;
and prints a summary (points, regimes, accuracy). With more than two varied parameters the maps
show, per cell of the two chosen ones, the most frequent class and the mean accuracy.
"""
from __future__ import annotations

import argparse
import math
import sys
from collections import Counter
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from ..study.spec import Study, StudyError, load_study, tasks
from ..study.table import read_table
from . import save

CLASS_LABELS = ["none", "bouncing", "pendulum", "full rub"]
CLASS_COLORS = ["#9fd89f", "#e6862e", "#3a7dc9", "#b8312f"]
LABELS = {
    "plant.friction_coefficient": "friction coefficient μ",
    "plant.unbalance": "unbalance e [m]",
    "plant.clearance": "plant clearance [m]",
    "plant.initial_speed": "initial speed [rad/s]",
    "plant.race_inertia": "race inertia [kg·m²]",
    "noise.snr_db": "SNR [dB]",
    "noise.std": "noise std [m]",
}


def _float(s: str) -> float:
    return float(s) if s not in ("", None) else math.nan


def load(table: Path, study: Study | None = None) -> tuple[list[dict], list[str]]:
    """Rows of the table (restricted to the study's points when a study is given) and the
    parameter columns."""
    rows = read_table(table)
    if not rows:
        raise SystemExit(f"sweep_plots: {table} has no finished points")
    params = [c for c in rows[0] if "." in c]
    if study is not None:
        ids = {t["point_id"] for t in tasks(study)}
        rows = [r for r in rows if r["point_id"] in ids]
        params = study.param_columns
    # A point recorded twice (it cannot happen through sweep.py) counts once: the last row.
    rows = list({r["point_id"]: r for r in rows}.values())
    return rows, params


def _axis_scale(values: np.ndarray, declared: str | None) -> str:
    if declared:
        return declared
    v = values[np.isfinite(values)]
    if v.size and v.min() > 0 and v.max() / v.min() > 30:
        return "log"
    return "linear"


def _edges(centres: np.ndarray, scale: str) -> np.ndarray:
    c = np.log(centres) if scale == "log" else centres
    if c.size == 1:
        e = np.array([c[0] - 0.5, c[0] + 0.5])
    else:
        mid = (c[1:] + c[:-1]) / 2
        e = np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])
    return np.exp(e) if scale == "log" else e


class Cells:
    """The points binned on the distinct values of two parameters (a grid), or None when the
    points do not lie on one (a Latin hypercube: plotted as a scatter)."""

    def __init__(self, x: np.ndarray, y: np.ndarray):
        self.xs, self.ys = np.unique(x), np.unique(y)
        self.grid = self.xs.size * self.ys.size <= max(4, x.size) and self.xs.size > 1 and self.ys.size > 1
        self.ix = np.searchsorted(self.xs, x)
        self.iy = np.searchsorted(self.ys, y)

    def reduce(self, values: np.ndarray, how: str) -> np.ndarray:
        out = np.full((self.ys.size, self.xs.size), np.nan)
        for j in range(self.ys.size):
            for i in range(self.xs.size):
                sel = (self.ix == i) & (self.iy == j)
                v = values[sel]
                v = v[np.isfinite(v)]
                if v.size == 0:
                    continue
                if how == "mode":
                    out[j, i] = Counter(v.astype(int)).most_common(1)[0][0]
                else:
                    out[j, i] = v.mean()
        return out


def _failed_cells(ax, cells: Cells, ok: np.ndarray, sx: str, sy: str):
    """Greys the cells whose points all failed."""
    failed = cells.reduce((~ok).astype(float), "mean")
    shade = np.ma.masked_where(~(failed == 1.0), np.ones_like(failed))
    if shade.count():
        ax.pcolormesh(_edges(cells.xs, sx), _edges(cells.ys, sy), shade, cmap="Greys", vmin=0, vmax=4,
                      shading="flat", edgecolors="white", linewidth=0.3)


VALIDITY_REASONS = {1: "Hertz range", 2: "housing on its stop", 4: "temperature"}


def _validity(rows: list[dict]) -> np.ndarray:
    """Each row's model_validity bits over its run (0: valid throughout; -1: not recorded, a
    failed point or a table written before the column)."""
    return np.array([int(r["model_validity"]) if r.get("model_validity") not in (None, "") else -1
                     for r in rows])


def _reasons(bits: int) -> str:
    return ", ".join(name for bit, name in VALIDITY_REASONS.items() if bits & bit)


def _invalid_marks(ax, cells: Cells, x, y, invalid: np.ndarray, sx: str, sy: str):
    """Hatches the cells (or rings the scattered points) where the plant left its validity at
    some point of the cell."""
    if not invalid.any():
        return
    if cells.grid:
        share = cells.reduce(invalid.astype(float), "mean")
        xe, ye = _edges(cells.xs, sx), _edges(cells.ys, sy)
        for j, i in zip(*np.nonzero(share > 0)):
            ax.add_patch(Rectangle((xe[i], ye[j]), xe[i + 1] - xe[i], ye[j + 1] - ye[j],
                                   fill=False, hatch="////", edgecolor="black", linewidth=0.0,
                                   alpha=0.55))
    else:
        ax.scatter(x[invalid], y[invalid], marker="o", s=90, facecolors="none",
                   edgecolors="black", linewidths=1.0)


def _invalid_handle(invalid: np.ndarray, bits: int, grid: bool):
    label = (f"plant left its validity ({invalid.sum()}: {_reasons(bits)})" if invalid.any()
             else "plant valid at every point")
    if grid:
        return Patch(facecolor="none", edgecolor="black", hatch="////", label=label)
    return Line2D([], [], marker="o", ls="none", mfc="none", mec="black", label=label)


def plot_all(rows: list[dict], params: list[str], xcol: str, ycol: str, out_dir: Path, name: str,
             scales: dict[str, str] | None = None, title: str | None = None) -> dict:
    scales = scales or {}
    title = title or name
    out_dir.mkdir(parents=True, exist_ok=True)
    x = np.array([_float(r[xcol]) for r in rows])
    y = np.array([_float(r[ycol]) for r in rows])
    ok = np.array([r["status"] == "ok" for r in rows])
    truth = np.array([_float(r["truth_class"]) for r in rows])
    ident = np.array([_float(r["ident_class"]) for r in rows])
    acc = np.array([_float(r["accuracy"]) for r in rows])
    lat = np.array([_float(r["latency"]) for r in rows])
    validity = _validity(rows)
    invalid = ok & (validity > 0)
    bits = int(np.bitwise_or.reduce(validity[invalid])) if invalid.any() else 0
    recorded = bool((validity[ok] >= 0).all()) if ok.any() else False
    sx = _axis_scale(x, scales.get(xcol))
    sy = _axis_scale(y, scales.get(ycol))
    cells = Cells(x, y)
    cmap = ListedColormap(CLASS_COLORS)
    norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5, 3.5], cmap.N)
    disagree = ok & (truth != ident)
    files = {}

    def frame(ax):
        ax.set_xscale(sx)
        ax.set_yscale(sy)
        ax.set_xlabel(LABELS.get(xcol, xcol))
        ax.set_ylabel(LABELS.get(ycol, ycol))

    # Regime map.
    fig, ax = plt.subplots(figsize=(7.2, 5.4))
    if cells.grid:
        t_cell = cells.reduce(np.where(ok, truth, np.nan), "mode")
        ax.pcolormesh(_edges(cells.xs, sx), _edges(cells.ys, sy), t_cell, cmap=cmap, norm=norm,
                      shading="flat", edgecolors="white", linewidth=0.3)
        _failed_cells(ax, cells, ok, sx, sy)
    else:
        ax.scatter(x[ok], y[ok], c=truth[ok], cmap=cmap, norm=norm, s=36, edgecolors="none")
    ax.scatter(x[disagree], y[disagree], marker="x", s=22, c="black", linewidths=1.0)
    ax.scatter(x[~ok], y[~ok], marker="s", s=60, facecolors="none", edgecolors="#333333", hatch="///")
    frame(ax)
    present = sorted({int(t) for t in truth[ok]})
    handles = [Patch(color=CLASS_COLORS[k], label=f"truth: {CLASS_LABELS[k]}") for k in present]
    handles.append(Line2D([], [], marker="x", ls="none", color="black",
                          label=f"identifier's class differs ({disagree.sum()})"))
    if (~ok).any():
        handles.append(Line2D([], [], marker="s", ls="none", mfc="none", mec="#555555",
                              label=f"failed point, grey cell ({(~ok).sum()})"))
    _invalid_marks(ax, cells, x, y, invalid, sx, sy)
    if recorded:
        handles.append(_invalid_handle(invalid, bits, cells.grid))
    ax.legend(handles=handles, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title(f"{title}: orbit response (plant truth) and identifier disagreement", fontsize=10)
    files["regimes"] = out_dir / f"{name}_regimes.png"
    save(fig, files["regimes"], 120)

    # Accuracy map.
    fig, ax = plt.subplots(figsize=(7.2, 5.4))
    if cells.grid:
        a_cell = cells.reduce(np.where(ok, acc, np.nan), "mean")
        m = ax.pcolormesh(_edges(cells.xs, sx), _edges(cells.ys, sy), a_cell, cmap="viridis",
                          vmin=0, vmax=1, shading="flat", edgecolors="white", linewidth=0.3)
        _failed_cells(ax, cells, ok, sx, sy)
    else:
        m = ax.scatter(x[ok], y[ok], c=acc[ok], cmap="viridis", vmin=0, vmax=1, s=36)
    ax.scatter(x[~ok], y[~ok], marker="s", s=60, facecolors="none", edgecolors="#333333", hatch="///")
    _invalid_marks(ax, cells, x, y, invalid, sx, sy)
    fig.colorbar(m, ax=ax, label="accuracy after warm-up")
    if recorded and invalid.any():
        ax.legend(handles=[_invalid_handle(invalid, bits, cells.grid)], fontsize=8,
                  loc="lower left", bbox_to_anchor=(0.0, 1.06))
    frame(ax)
    ax.set_title(f"{title}: identifier accuracy (orbit_class = orbit_truth)", fontsize=10)
    files["accuracy"] = out_dir / f"{name}_accuracy.png"
    save(fig, files["accuracy"], 120)

    # Latency distribution per truth class.
    fig, ax = plt.subplots(figsize=(7.2, 3.8))
    finite = ok & np.isfinite(lat)
    if finite.any():
        bins = np.linspace(0, np.nanmax(lat[finite]) * 1.02 + 1e-9, 31)
        for k in present:
            sel = finite & (truth == k)
            missed = int((ok & (truth == k) & ~np.isfinite(lat)).sum())
            if sel.any() or missed:
                med = f", median {1e3 * np.median(lat[sel]):.0f} ms" if sel.any() else ""
                ax.hist(lat[sel], bins=bins, histtype="step", lw=1.8, color=CLASS_COLORS[k],
                        label=f"{CLASS_LABELS[k]}: {sel.sum()} detected{med}, {missed} never")
    ax.set_xlabel("detection latency: drop to the first correct identification [s]")
    ax.set_ylabel("points")
    ax.legend(fontsize=8)
    ax.set_title(f"{title}: detection latency per truth class", fontsize=10)
    files["latency"] = out_dir / f"{name}_latency.png"
    save(fig, files["latency"], 120)

    # Confusion of the dominant classes.
    conf = np.zeros((4, 4), dtype=int)
    for t, i in zip(truth[ok].astype(int), ident[ok].astype(int)):
        conf[t, i] += 1
    fig, ax = plt.subplots(figsize=(4.8, 4.2))
    ax.imshow(conf, cmap="Blues")
    for t in range(4):
        for i in range(4):
            if conf[t, i]:
                ax.text(i, t, str(conf[t, i]), ha="center", va="center",
                        color="white" if conf[t, i] > conf.max() / 2 else "black", fontsize=9)
    ax.set_xticks(range(4), CLASS_LABELS, fontsize=8)
    ax.set_yticks(range(4), CLASS_LABELS, fontsize=8)
    ax.set_xlabel("identified (dominant after warm-up)")
    ax.set_ylabel("truth (dominant after warm-up)")
    ax.set_title(f"{title}: points per class pair", fontsize=10)
    files["confusion"] = out_dir / f"{name}_confusion.png"
    save(fig, files["confusion"], 120)

    summary = {
        "points": len(rows), "ok": int(ok.sum()), "failed": int((~ok).sum()),
        "regimes": {CLASS_LABELS[k]: int((ok & (truth == k)).sum()) for k in present},
        "mean_accuracy": float(np.nanmean(acc[ok])) if ok.any() else math.nan,
        "class_agreement": float(np.mean(truth[ok] == ident[ok])) if ok.any() else math.nan,
        "accuracy_by_truth": {CLASS_LABELS[k]: float(np.nanmean(acc[ok & (truth == k)])) for k in present},
        "median_latency": float(np.median(lat[finite])) if finite.any() else math.nan,
        "never_detected": int((ok & ~np.isfinite(lat)).sum()),
        "validity_recorded": recorded,
        "invalid": int(invalid.sum()),
        "invalid_reasons": _reasons(bits),
        "files": files,
    }
    return summary


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("source", type=Path, help="a study file (.toml) or a results table (.csv)")
    p.add_argument("--table", type=Path, help="the table of a study file (default: its output)")
    p.add_argument("--x", help="parameter column on the x axis (default: the first varied)")
    p.add_argument("--y", help="parameter column on the y axis (default: the second varied)")
    p.add_argument("--out-dir", type=Path, help="where the figures go (default: beside the table)")
    a = p.parse_args(argv)

    study, scales = None, {}
    if a.source.suffix == ".toml":
        try:
            study = load_study(a.source, a.table)
        except StudyError as e:
            print(f"sweep_plots: {e}", file=sys.stderr)
            return 2
        table, name = study.output, study.name
        scales = {q.column: q.scale for q in study.params if q.values is None}
    else:
        table, name = a.source, a.source.stem
    if not table.exists():
        raise SystemExit(f"sweep_plots: {table} not found (run scripts/sweep.py first)")
    rows, params = load(table, study)
    if not rows:
        raise SystemExit(f"sweep_plots: {table} holds none of the study's points yet")
    if len(params) < 2 and not (a.x and a.y):
        raise SystemExit("sweep_plots: a map needs two varied parameters")
    xcol, ycol = a.x or params[0], a.y or params[1]
    for c in (xcol, ycol):
        if c not in rows[0]:
            raise SystemExit(f"sweep_plots: no column {c!r} (parameters: {', '.join(params)})")
    title = name
    s = plot_all(rows, params, xcol, ycol, a.out_dir or table.parent, name, scales, title)
    total = study and len(tasks(study))
    print(f"{name}: {s['points']} points" + (f" of {total}" if total else "") +
          f", {s['ok']} ok, {s['failed']} failed")
    print("  regimes (dominant truth class): " + ", ".join(f"{k} {v}" for k, v in s["regimes"].items()))
    print(f"  identifier: mean accuracy {100 * s['mean_accuracy']:.1f} %, dominant class right at "
          f"{100 * s['class_agreement']:.1f} % of the points; by truth class: " +
          ", ".join(f"{k} {100 * v:.1f} %" for k, v in s["accuracy_by_truth"].items()))
    print(f"  detection latency: median {1e3 * s['median_latency']:.0f} ms, never detected at "
          f"{s['never_detected']} points")
    if not s["validity_recorded"]:
        print("  plant validity: not recorded in this table (written before model_validity)")
    elif s["invalid"]:
        print(f"  plant validity: left at {s['invalid']} points ({s['invalid_reasons']}), hatched")
    else:
        print("  plant validity: kept at every point")
    print("  wrote " + ", ".join(str(f) for f in s["files"].values()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
