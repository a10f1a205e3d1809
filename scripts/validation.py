#!/usr/bin/env python3
"""Regenerates docs/validation.md and its plots from scratch: the coupled FMUs (RotorTdb ->
OrbitIdentifier under fmpy) on the six reference scenarios, noise-free and with white Gaussian
sensor noise, the paper's rule against the full identifier, and detection latency.

    scripts/validation.py                 # the full study (a few minutes on 2 cores)
    scripts/validation.py --quick         # fewer seeds, shorter runs (what the tests run)

Definitions used throughout (also stated in the generated document):
- accuracy: the share of communication points where the identified class equals the plant's
  orbit_truth, counted after the warm-up (the first `warmup` seconds) and away from every
  change of the truth: from one truth window (0.1 s) before it, since the truth is itself a
  trailing-window estimate, to one analysis window after it, since the identifier cannot know a
  new response before a window of it has been seen;
- SNR: 10 log10(P_s / sigma^2) with P_s = c^2 / 2, the power per axis of the displacement of a
  rotor on its bearing (|x + i y| = c), sigma the noise standard deviation per axis;
- latency: for every established response (a stretch of constant truth lasting two analysis
  windows or more), the time from its start (from the drop for the first one) to the instant
  after which the identified class equals it until the stretch ends.
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import cosim  # noqa: E402

SNRS = [40, 30, 20, 10, 5, 0]
STEP = 1e-4
NAMES = cosim.CLASS_NAMES


def window_seconds(clearance: float, fs: float = 1 / STEP) -> float:
    """Analysis window of the identifier at its derived defaults: three pendulum periods."""
    fp = np.sqrt(9.80665 / clearance) / (2 * np.pi)
    return np.ceil(3 * fs / fp) / fs


TRUTH_WINDOW = 0.1  # RotorTdb's default truth_window [s]; no scenario changes it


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
            out.append((t[s], int(truth[s]), "transient"))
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
            out.append((t[origin], int(truth[s]), None))
            continue
        else:
            settled = s + wrong[-1] + 1
        out.append((t[origin], int(truth[s]), t[settled] - t[origin]))
    return out


def one_run(job):
    """A coupled run; returns the arrays the study needs (picklable)."""
    name, snr, seed, stop = job
    values, entry = cosim.load_scenario(name)
    values = dict(values)
    clearance = entry["identifier_clearance"]
    values["sensor_noise_std"] = 0.0 if snr is None else cosim.noise_std_for_snr(snr, clearance)
    values["noise_seed"] = seed
    res = cosim.run(values, clearance, stop or entry["stop_time"], STEP)
    c = res.columns
    keep = ["time", "x", "y", "orbit_truth", "orbit_class", "raw_class", "paper_class"]
    return job, {k: c[k] for k in keep}, res.wall_time


def accuracy(run, key, warmup, grace):
    t, truth = run["time"], run["orbit_truth"]
    m = scored_mask(t, truth, warmup, grace)
    return float(np.mean(run[key][m] == truth[m]))


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="1 seed, SNR 20 dB and noise-free, 0.6 s runs")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--out", type=Path, default=ROOT / "docs")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--warmup", type=float, default=0.25, help="warm-up excluded from accuracy [s]")
    a = p.parse_args()

    index = json.loads((cosim.SCENARIOS / "index.json").read_text())["scenarios"]
    names = [e["name"] for e in index]
    snrs = [20] if a.quick else SNRS
    seeds = range(1, 2 if a.quick else a.seeds + 1)
    stop = 0.6 if a.quick else None
    jobs = [(n, None, 1, stop) for n in names] + [(n, s, k, stop) for n in names for s in snrs for k in seeds]

    t0 = time.perf_counter()
    results = {}
    with mp.get_context("spawn").Pool(a.workers) as pool:
        for i, (job, run, wall) in enumerate(pool.imap_unordered(one_run, jobs), 1):
            results[job] = run
            sys.stderr.write(f"\r  {i}/{len(jobs)} coupled runs")
    sys.stderr.write("\n")
    elapsed = time.perf_counter() - t0

    figs = a.out / "validation"
    figs.mkdir(parents=True, exist_ok=True)
    entries = {e["name"]: e for e in index}
    grace = {n: window_seconds(entries[n]["identifier_clearance"]) for n in names}

    # Tables.
    rows_clean = []
    for n in names:
        r = results[(n, None, 1, stop)]
        rows_clean.append((n, accuracy(r, "orbit_class", a.warmup, grace[n]),
                           accuracy(r, "raw_class", a.warmup, grace[n]),
                           accuracy(r, "paper_class", a.warmup, grace[n]),
                           latencies(r["time"], r["orbit_truth"], r["orbit_class"], grace[n])))
    noisy = {}  # (name, snr) -> (identifier mean, min over seeds, paper mean)
    for n in names:
        for s in snrs:
            acc = [accuracy(results[(n, s, k, stop)], "orbit_class", a.warmup, grace[n]) for k in seeds]
            pap = [accuracy(results[(n, s, k, stop)], "paper_class", a.warmup, grace[n]) for k in seeds]
            noisy[(n, s)] = (float(np.mean(acc)), float(np.min(acc)), float(np.mean(pap)))

    # Plots: class timelines and orbits of the noise-free runs; accuracy against SNR.
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(names), 1, figsize=(8, 1.6 * len(names)), sharex=True)
    for ax, n in zip(axes, names):
        r = results[(n, None, 1, stop)]
        ax.step(r["time"], r["orbit_truth"], where="post", lw=3, alpha=0.45, label="truth")
        ax.step(r["time"], r["orbit_class"], where="post", lw=1.2, label="identifier")
        ax.step(r["time"], r["paper_class"], where="post", lw=0.8, ls=":", label="paper rule")
        ax.set_yticks([0, 1, 2, 3], ["none", "bounce", "pend.", "rub"], fontsize=7)
        ax.set_title(n, fontsize=9, loc="left")
    axes[0].legend(fontsize=7, ncol=3, loc="lower right")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(figs / "timelines.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(2, 3, figsize=(10, 6.8))
    for ax, n in zip(axes.flat, names):
        r = results[(n, None, 1, stop)]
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

    # The document.
    md = ["# Validation of the orbit identifier", "",
          "Generated by `scripts/validation.py`" + (" --quick" if a.quick else "") +
          f" on {time.strftime('%Y-%m-%d')}: {len(jobs)} coupled co-simulations of RotorTdb -> "
          f"OrbitIdentifier under fmpy (communication step {STEP:g} s, identifier sampling at "
          f"{1 / STEP:g} Hz, default identifier settings), {elapsed:.0f} s wall time. "
          "Do not edit by hand.", "",
          "**Definitions.** *Accuracy*: share of communication points where the identified class "
          "equals the plant's `orbit_truth` (decided from the plant's contact physics, never from "
          f"spectra), counted after the first {a.warmup:g} s and away from every change of the truth "
          f"(from one truth window, {TRUTH_WINDOW:g} s, before it — the truth is itself a trailing-window "
          "estimate — to one analysis window after it). *SNR*: 10·log10(P_s/σ²) with "
          "P_s = c²/2, the power per axis of the displacement of a rotor on its bearing, σ the "
          "white Gaussian noise standard deviation per axis (`sensor_noise_std` of RotorTdb). "
          "*Latency*: for every established response (a stretch of constant truth lasting two "
          "analysis windows or more), the time from its start — from the drop for the first one — "
          "to the instant after which the identified class equals it until the stretch ends; "
          "shorter stretches (the first impacts before a response settles) are transients. "
          "*Paper rule*: the source paper's method alone on the same window — mean radial "
          "displacement against the clearance, then the dominant frequency of `x` "
          "(`paper_class`, not debounced); *raw*: the full identifier on one analysis, not "
          "debounced.", "",
          "## Noise-free", "",
          "| scenario | purpose | identifier | raw | paper rule | latency per truth stretch |",
          "| --- | --- | --- | --- | --- | --- |"]
    def show(lat):
        if lat is None:
            return "never"
        if lat == "transient":
            return "transient, shorter than two windows"
        return f"{1e3 * lat:.0f} ms"

    for n, acc, raw, pap, lats in rows_clean:
        lat = "; ".join(f"{NAMES[k]} (from {s:.2f} s): {show(l)}" for s, k, l in lats)
        md.append(f"| {n} | {entries[n]['purpose']} | {100 * acc:.1f} % | {100 * raw:.1f} % | "
                  f"{100 * pap:.1f} % | {lat} |")
    md += ["", "Two analysis windows are "
           + ", ".join(f"{1e3 * 2 * grace[n]:.0f} ms ({n})" for n in names) + ".", "",
           "![class timelines](validation/timelines.png)", "", "![orbits](validation/orbits.png)", "",
           "## With sensor noise", "",
           f"Accuracy of the identifier, mean over {len(seeds)} seed(s) (worst seed in brackets), "
           "and of the paper rule alone (mean), per scenario and SNR.", "",
           "| scenario | " + " | ".join(f"{s} dB" for s in snrs) + " |",
           "| --- | " + " | ".join("---" for _ in snrs) + " |"]
    for n in names:
        cells = [f"{100 * noisy[(n, s)][0]:.1f} ({100 * noisy[(n, s)][1]:.1f}) / paper {100 * noisy[(n, s)][2]:.1f}"
                 for s in snrs]
        md.append(f"| {n} | " + " | ".join(cells) + " |")
    if not a.quick:
        md += ["", "![accuracy against SNR](validation/noise.png)"]
    md += ["", "## Targets", ""]
    for s, floor in [(40, 0.99), (30, 0.99), (20, 0.99), (10, 0.95)]:
        if s in snrs:
            worst = min(noisy[(n, s)][1] for n in names)
            md.append(f"- {s} dB: worst scenario and seed {100 * worst:.1f} % "
                      f"(target ≥ {100 * floor:.0f} %): {'met' if worst >= floor else 'MISSED'}")
    if 0 in snrs:
        md.append(f"- 0 dB: worst {100 * min(noisy[(n, 0)][1] for n in names):.1f} %, "
                  f"mean {100 * np.mean([noisy[(n, 0)][0] for n in names]):.1f} % (no target; stated)")
    worst_clean = min(r[1] for r in rows_clean)
    md.append(f"- noise-free: worst scenario {100 * worst_clean:.1f} %")
    est = [(n, l) for n, *_, lats in rows_clean for (_, _, l) in lats if l != "transient"]
    missed = [n for n, l in est if l is None]
    worst = max((l / (2 * grace[n]), n, l) for n, l in est if l is not None)
    md.append(f"- latency: {len(est) - len(missed)} of {len(est)} established responses identified"
              + (f" (never: {', '.join(missed)})" if missed else "")
              + f"; the slowest {1e3 * worst[2]:.0f} ms in {worst[1]}, {worst[0]:.2f} of its two-window target "
              + ("(met)" if worst[0] <= 1 and not missed else "(MISSED)"))
    md += ["", "## Compute cost", ""]
    bench = ROOT / "docs" / "benchmarks" / "results.json"
    if bench.exists():
        b = json.loads(bench.read_text())
        rust = b["identifier"]["rust"]
        lat = rust["latency"]["all"]
        md.append(f"From the identifier benchmark (`scripts/bench`, [benchmarks.md](benchmarks.md), measured "
                  f"{b['date']}): {rust['per_sample_ns']:.0f} ns per sample on average at the default settings "
                  f"({rust['settings']['window_len']}-sample window, FFT {rust['settings']['fft_len']}, hop "
                  f"{rust['settings']['hop']}), p99 {lat['p99_ns'] / 1e3:.1f} µs per sample: "
                  f"{100 * rust['per_sample_ns'] / 100e3:.2f} % of a 100 µs (10 kHz) control cycle on average.")
    else:
        md.append("Run `scripts/bench` for the identifier's cost per sample (docs/benchmarks.md).")
    md.append("")
    (a.out / "validation.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))
    summary = {"clean": {n: acc for n, acc, *_ in rows_clean},
               "noisy": {f"{n}@{s}": v for (n, s), v in noisy.items()}}
    (figs / "summary.json").write_text(json.dumps(summary, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
