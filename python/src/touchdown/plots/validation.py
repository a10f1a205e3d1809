"""The figures of docs/validation.md: class timelines and orbits of the noise-free perfect
installation, accuracy against the SNR, and the robustness plots."""
from __future__ import annotations

import math
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.lines import Line2D

from ..validation.conditions import CLASSIFIERS, OFFSET, snr_label
from . import save


def legacy(results, names, entries, snrs, noisy, figs: Path, quick: bool):
    """timelines.png and orbits.png of the noise-free perfect installation, and (not quick)
    noise.png, the accuracy against the SNR."""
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
    save(fig, figs / "timelines.png", 110)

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
    save(fig, figs / "orbits.png", 110)

    if not quick:
        fig, ax = plt.subplots(figsize=(7, 4))
        for i, n in enumerate(names):
            ax.plot(snrs, [100 * noisy[(n, s)][0] for s in snrs], "o-", color=f"C{i}", label=n)
            ax.plot(snrs, [100 * noisy[(n, s)][2] for s in snrs], "x:", color=f"C{i}", alpha=0.6)
        ax.set_xlabel("SNR [dB]")
        ax.set_ylabel("accuracy after warm-up [%]")
        ax.set_title("full identifier (o, solid) and paper rule alone (x, dotted)")
        ax.invert_xaxis()
        ax.legend(fontsize=7)
        save(fig, figs / "noise.png", 110)


def robustness(names, rsnrs, conds, cell, figs: Path):
    """robustness_clearance.png (accuracy against the clearance error, and the wear points at
    their equivalent error) and robustness_offset.png (against the offset direction), from the
    cells (snr, condition key, scenario) -> scores."""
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
    save(fig, figs / "robustness_offset.png", 110)


def latency_clearance(corpus_latency: list, figs: Path):
    """latency_clearance.png: the latency of every established response of the orbit corpus
    (perfect installation, every noise level) against the clearance, per rule, with one
    pendulum period + 30 ms for reference."""
    rules = [("identifier", "o", 14), ("single window", "s", 10), ("paper", "^", 10)]
    fig, ax = plt.subplots(figsize=(7, 4))
    for rule, marker, size in rules:
        c, l, miss = [], [], []
        for r in corpus_latency:
            for v in r["latency"].get(rule, []):
                (l.append(v), c.append(r["clearance"])) if v is not None else miss.append(r["clearance"])
        ax.scatter(1e3 * np.array(c), 1e3 * np.array(l), s=size, marker=marker, alpha=0.5,
                   label=f"{rule} ({len(miss)} never found)")
    cs = np.geomspace(1e-4, 1e-3, 50)
    ax.plot(1e3 * cs, 1e3 * (2 * np.pi * np.sqrt(cs / 9.80665) + 0.03), "k--", lw=1,
            label="one pendulum period + 30 ms")
    ax.set_xscale("log")
    ax.set_xlabel("clearance [mm]")
    ax.set_ylabel("latency [ms] (held 50 ms)")
    ax.set_title("Orbit corpus: latency of each established response", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, figs / "latency_clearance.png", 110)
