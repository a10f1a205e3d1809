"""The figures of docs/benchmarks.md, from the results of one scripts/bench run."""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import matplotlib.ticker
import numpy as np

from . import save


def draw(ident: dict, plant: dict, co: dict, rows: list, figs: Path, stepping: list | None = None):
    """Every figure of the page into `figs`; `rows` are the summary's comparisons
    (touchdown.bench.report.Row), `stepping` the plant's stepping rows at the targets'
    communication step, each with its target (report.stepping_rows)."""
    best = plant["scipy_best"]
    ratios(rows, figs)
    identifier_window(ident, figs)
    plant_agreement(plant, figs)
    plant_scaling(plant, best, figs)
    if stepping:
        plant_stepping(plant, stepping, figs)
    cosim(co, figs)
    memory(co, figs)


def ratios(rows, figs: Path):
    """ratios.png: the speed-ups of the summary against their targets (the rows that are a
    speed-up; the shares and rates are in the table only)."""
    rows = [row for row in rows if row.kind == "×"]
    fig, ax = plt.subplots(figsize=(max(8, 0.85 * len(rows)), 3.8))
    labels = [row.label or row.name for row in rows]
    vals = [row.ratio for row in rows]
    tg = [row.target for row in rows]
    colors = ["C2" if v >= t else "C3" for v, t in zip(vals, tg)]
    x = np.arange(len(vals))
    ax.bar(x, vals, color=colors)
    ax.scatter(x, tg, marker="_", s=900, color="k", zorder=3, label="target")
    for xi, v in zip(x, vals):
        ax.text(xi, v * 1.08, f"{v:.0f}×" if v >= 10 else f"{v:.2f}×", ha="center", fontsize=8)
    ax.set_yscale("log")
    ax.set_xticks(x, labels, fontsize=7)
    ax.set_ylabel("speed-up of the Rust code (×)")
    ax.set_title("Speed-ups measured in one run (green: target met, red: missed)")
    ax.legend(fontsize=8, loc="upper left")
    save(fig, figs / "ratios.png", 110)


def identifier_window(ident, figs: Path):
    """identifier_window.png: the identifier's cost against the window length."""
    sw = ident["rust"]["window_sweep"]
    psw = ident["numpy"]["window_sweep"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    L = [s["window_len"] for s in sw]
    a1.loglog(L, [s["per_sample_ns"] for s in sw], "o-", label="Rust, mean per sample")
    a1.loglog([s["window_len"] for s in psw], [s["vectorised_per_sample_ns"] for s in psw], "s-",
              label="NumPy vectorised")
    a1.loglog([s["window_len"] for s in psw], [s["streaming_per_sample_ns"] for s in psw], "^-",
              label="NumPy streaming")
    a1.set_xlabel("window length [samples] (hop = L/6)")
    a1.set_ylabel("time per sample [ns]")
    a1.set_title("identifier cost per sample")
    a1.legend(fontsize=7)
    a2.loglog(L, [s["hop_push_ns"] for s in sw], "o-", label="hop push: copy + FFT")
    a2.loglog(L, [s["finish_push_ns"] for s in sw], "s-", label="next push: spectra + decision")
    nlogn = np.array([s["fft_len"] * np.log2(s["fft_len"]) for s in sw])
    a2.loglog(L, nlogn * sw[2]["hop_push_ns"] / nlogn[2], "k:", label="∝ N log N")
    a2.set_xlabel("window length [samples]")
    a2.set_ylabel("time of one push [ns]")
    a2.set_title("Rust: the two halves of an analysis")
    a2.legend(fontsize=7)
    save(fig, figs / "identifier_window.png", 110)


def plant_agreement(plant, figs: Path):
    """plant_agreement.png: the distance between the Rust and the SciPy rotor centres."""
    fig, ax = plt.subplots(figsize=(8, 3.4))
    for run in (plant, plant["second"]):
        ag = run["agreement"]
        ax.semilogy(ag["t_series"], np.maximum(ag["d_series"], 1e-9), label=run["scenario"])
    ax.axhline(0.01, color="k", ls=":", lw=0.8, label="1 % of the clearance")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|p_Rust − p_SciPy| / c")
    ax.set_title("Rust plant vs SciPy RK45 port: distance between the rotor centres")
    ax.legend(fontsize=8)
    save(fig, figs / "plant_agreement.png", 110)


def plant_scaling(plant, best, figs: Path):
    """plant_scaling.png: the plant's cost against stiffness and simulated time."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    st = plant["stiffness"]
    a1.loglog([s["contact_stiffness"] for s in st], [s["wall_s"] * 1e3 / s["stop_time"] for s in st], "o-",
              label="Rust plant (0.2 s, 1 ms steps, integration only)")
    if "scipy_stiffness" in plant:
        ss = plant["scipy_stiffness"]
        a1.loglog([s["contact_stiffness"] for s in ss], [s["wall_s"] * 1e3 / s["stop_time"] for s in ss], "^-",
                  label=f"SciPy {best} (0.2 s, 1 ms grid)")
    a1.set_xlabel("contact stiffness K [N/m^1.5]")
    a1.set_ylabel("wall time per simulated second [ms]")
    a1.set_title(f"{plant['scenario']}: cost against stiffness")
    a1.legend(fontsize=7)
    for name in dict.fromkeys(s["scenario"] for s in plant["sim_time"]):
        pts = [s for s in plant["sim_time"] if s["scenario"] == name]
        a2.loglog([s["stop_time"] for s in pts], [s["wall_s"] * 1e3 for s in pts], "o-", label=name)
    tt = np.array([0.1, 3.0])
    a2.loglog(tt, tt * 30, "k:", label="∝ simulated time")
    a2.set_xlabel("simulated time [s]")
    a2.set_ylabel("wall time [ms]")
    a2.set_title("Rust plant, 1 ms steps, integration only")
    a2.legend(fontsize=7)
    save(fig, figs / "plant_scaling.png", 110)


def plant_stepping(plant, stepping, figs: Path):
    """plant_stepping.png: per reference scenario, the dense output's speed-up over stepping to
    every communication point, at both communication steps, with its target."""
    names = [q["scenario"] for q in stepping]
    steps = sorted({q["step_s"] for q in plant["stepping"]})
    fig, ax = plt.subplots(figsize=(9, 3.8))
    x = np.arange(len(names))
    width = 0.8 / len(steps)
    for j, step in enumerate(steps):
        by = {q["scenario"]: q["ratio"] for q in plant["stepping"] if q["step_s"] == step}
        vals = [by.get(n, np.nan) for n in names]
        xs = x + (j - (len(steps) - 1) / 2) * width
        target_step = abs(step - stepping[0]["step_s"]) < 1e-12
        colors = (["C2" if v >= q["target"] else "C3" for v, q in zip(vals, stepping)] if target_step
                  else ["0.7"] * len(vals))
        ax.bar(xs, vals, width, color=colors, label=f"{step * 1e3:g} ms" + (" (target step)" if target_step else ""))
        for xi, v in zip(xs, vals):
            ax.text(xi, v + 0.03, f"{v:.2f}", ha="center", fontsize=7)
    ax.scatter(x, [q["target"] for q in stepping], marker="_", s=900, color="k", zorder=3, label="target")
    ax.axhline(1.0, color="k", lw=0.6, ls=":")
    top = max([q["ratio"] for q in plant["stepping"]] + [q["target"] for q in stepping])
    ax.set_ylim(0, 1.3 * top)
    ax.set_xticks(x, [n.replace("_", "\n", 1) for n in names], fontsize=7)
    ax.set_ylabel("stepping wall / dense wall (×)")
    ax.set_title("Plant: dense output against stepping to every communication point (green: target met, red: missed)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper right", ncol=3)
    save(fig, figs / "plant_stepping.png", 110)


def cosim(co, figs: Path):
    """cosim.png: the time per communication step of each master."""
    fig, ax = plt.subplots(figsize=(7, 3.6))
    rates = [r["rate_hz"] for r in co["rates"]]
    for key, label in [("fmpy", "fmpy master (scripts/cosim.py)"), ("fmpy_mirror", "fmpy, the Rust master's loop"),
                       ("fmpy_lean", "lean fmpy loop (x, y, doStep)"),
                       ("ssp", "fmpy.ssp"), ("rust", "Rust-native master (touchdown-cosim)")]:
        if all(f"{key}_us_per_step" in r for r in co["rates"]):
            ax.loglog(rates, [r[f"{key}_us_per_step"] for r in co["rates"]], "o-", label=label)
    ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("communication rate [Hz]")
    ax.set_ylabel("wall time per communication step [µs]")
    ax.set_title(f"RotorTdb → OrbitIdentifier, {co['scenario']}")
    ax.legend(fontsize=7)
    save(fig, figs / "cosim.png", 110)


def memory(co, figs: Path):
    """memory.png: the RSS of a long co-simulation."""
    mem = co["memory"]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.4))
    rs = np.array(mem["rust_samples"]) if mem["rust_samples"] else np.zeros((0, 3))
    if len(rs):
        frac = np.clip(rs[:, 0] / max(mem["rust_wall_s"], 1e-9), 0, 1)
        trace = frac * mem["steps"] * mem["trace_bytes_per_step"] / 1024
        a1.plot(frac * mem["stop_time"], rs[:, 1] / 1024, label="VmRSS")
        a1.plot(frac * mem["stop_time"], (rs[:, 1] - trace) / 1024, label="VmRSS − its trace (56 B/step)")
    a1.set_xlabel("simulated time [s] (≈ wall-time fraction × stop time)")
    a1.set_ylabel("RSS [MiB]")
    a1.set_ylim(bottom=0)
    a1.set_title("Rust master (touchdown-cosim)")
    a1.legend(fontsize=7)
    ls = np.array(mem["lean_fmpy_samples"])
    if len(ls):
        a2.plot(ls[:, 0], ls[:, 2] / 1024, label="VmRSS of the Python process")
    a2.set_ylim(bottom=0)
    a2.set_xlabel("simulated time [s]")
    a2.set_title("lean fmpy loop, no record")
    a2.legend(fontsize=7)
    fig.suptitle(f"Memory of a {mem['stop_time']:g} s co-simulation at {1 / mem['step'] / 1e3:g} kHz", fontsize=10)
    save(fig, figs / "memory.png", 110)
