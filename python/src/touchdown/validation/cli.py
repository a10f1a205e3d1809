"""Regenerates docs/validation.md and its plots from scratch: the coupled FMUs (RotorTdb ->
OrbitIdentifier under fmpy) on the reference scenarios of scenarios/index.json, noise-free and
with white Gaussian sensor noise, the paper's rule against the full identifier, detection
latency, and the robustness study "Real installation" (clearance parameter error, TDB wear,
sensor zero offset, sensor gains, runout, and their combinations).

    scripts/validation.py                     # the full study (616 coupled runs, about 2 min on 2 cores)
    scripts/validation.py --quick             # shorter runs, fewer cases (what the test runs, ~30 s)
    scripts/validation.py --no-robustness     # without the robustness study
    scripts/validation.py --robustness-only   # only the robustness study, spliced into the
                                              # existing document and summary.json

Every run couples ONE RotorTdb to TWO OrbitIdentifier instances in the one loop of
touchdown.cosim (Jacobi: the identifiers get the plant outputs of the end of the previous
step): one with bore_estimation = true (the default, the identifier as shipped) and one with
bore_estimation = false (every cue measured against the clearance parameter and the sensor
zero). The FMUs are copied from target/fmu (or TOUCHDOWN_FMU_DIR) once at the start, so a
rebuild during the study does not mix two builds.

Definitions used throughout (touchdown.scoring; also stated in the generated document):
- accuracy: the share of communication points where the identified class equals the plant's
  orbit_truth, counted after the warm-up (the first `warmup` seconds) and away from every
  change of the truth: from one truth window before it (the run's `truth_window`, the plant's
  start value of 0.1 s unless the scenario sets it), since the truth is itself a trailing-window
  estimate, to one analysis window after it, since the identifier cannot know a new response
  before a window of it has been seen;
- SNR: 10 log10(P_s / sigma^2) with P_s = c^2 / 2, the power per axis of the displacement of a
  rotor on its bearing (|x + i y| = c, c the scenario's true clearance), sigma the noise
  standard deviation per axis;
- latency: for every established response (a stretch of constant truth lasting two analysis
  windows or more), the time from its start (from the drop for the first one) to the instant
  after which the identified class equals it until the stretch ends;
- analysis window: the identifier's, as it derives it from its parameters (three pendulum
  periods of sqrt(g / clearance) at the FMU's start values; touchdown.reference.orbit_id_numpy).
"""
from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

from .. import scenarios
from ..paths import ROOT
from . import report, runs
from .conditions import CONDITIONS, QUICK_CONDITIONS, ROBUST_SEED, ROBUST_SNRS, SNRS, all_conditions


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true",
                   help="1 seed, noise-free and 20 dB only, 0.6 s runs, a reduced robustness set")
    p.add_argument("--seeds", type=int, default=3, help="noise seeds of the SNR sweep (default 3)")
    p.add_argument("--out", type=Path, default=ROOT / "docs")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--warmup", type=float, default=0.25, help="warm-up excluded from accuracy [s]")
    p.add_argument("--scenarios", help="comma-separated subset of the scenarios (development)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--no-robustness", action="store_true", help="skip the robustness study")
    g.add_argument("--robustness-only", action="store_true",
                   help="only the robustness study: replaces the 'Real installation' section of an existing "
                        "<out>/validation.md and the robustness part of its summary.json")
    a = p.parse_args(argv)

    index = scenarios.index()
    if a.scenarios:
        wanted = a.scenarios.split(",")
        unknown = set(wanted) - {e["name"] for e in index}
        if unknown:
            raise SystemExit(f"validation: unknown scenario(s) {', '.join(sorted(unknown))}")
        index = [e for e in index if e["name"] in wanted]
    names = [e["name"] for e in index]
    entries = {e["name"]: e for e in index}
    snrs = [20] if a.quick else SNRS
    seeds = list(range(1, 2 if a.quick else a.seeds + 1))
    stop = 0.6 if a.quick else None
    robust = not a.no_robustness
    legacy = not a.robustness_only
    rsnrs = [None, 20] if a.quick else ROBUST_SNRS
    conds = [CONDITIONS[k] for k in QUICK_CONDITIONS] if a.quick else all_conditions()

    # Jobs: (scenario, condition, snr, seed); the ideal runs are shared by both parts.
    keys = []
    if legacy:
        keys += [(n, "ideal", None, 1) for n in names]
        keys += [(n, "ideal", s, k) for n in names for s in snrs for k in seeds]
        keys += [(n, "explicit", None, 1) for n in names]
    if robust:
        keys += [(n, c.key, s, ROBUST_SEED) for s in rsnrs for c in conds for n in names]
    keys = list(dict.fromkeys(keys))

    tmp = Path(tempfile.mkdtemp(prefix="validation-fmus-"))
    try:
        fmus = runs.snapshot_fmus(tmp)
        jobs = [k + (stop, a.warmup, str(tmp)) for k in keys]
        t0 = time.perf_counter()
        results = {}
        with mp.get_context("spawn").Pool(a.workers) as pool:
            for i, (key, out, wall) in enumerate(pool.imap_unordered(runs.one_run, jobs), 1):
                results[key] = out
                el = time.perf_counter() - t0
                sys.stderr.write(f"\r  {i}/{len(jobs)} coupled runs, {el:.0f} s, about {el / i * (len(jobs) - i):.0f} s to go  ")
                sys.stderr.flush()
        sys.stderr.write("\n")
        elapsed = time.perf_counter() - t0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)

    figs = a.out / "validation"
    figs.mkdir(parents=True, exist_ok=True)
    grace = {n: results[(n, "ideal", None, 1)]["window"] for n in names} if legacy else {}
    windows = [r["truth_window"] for r in results.values()]
    cpu_h = f"{len(jobs)} coupled co-simulations, {elapsed:.0f} s wall time on {a.workers} worker(s)"
    fmu_line = ("FMUs: OrbitIdentifier.fmu sha256 {0[sha256]} (built {0[built]}), RotorTdb.fmu sha256 {1[sha256]} "
                "(built {1[built]})").format(fmus["OrbitIdentifier.fmu"], fmus["RotorTdb.fmu"])

    # Documented limits: ideal cells with noise that every classifier misses while the flights
    # of the noise-free run are smaller than the noise standard deviation.
    limits = report.find_limits(results, names,
                                sorted({s for s in (snrs if legacy else []) + rsnrs if s is not None}, reverse=True),
                                seeds if legacy else [ROBUST_SEED])
    limited = {(l["scenario"], l["snr"]) for l in limits}

    summary = {"scenarios": names, "quick": a.quick, "fmus": fmus, "limits": limits}
    md = report.header(a, fmu_line, cpu_h, report.truth_window_text(windows, "the run's `truth_window`"))
    if legacy:
        md += report.legacy_section(a, results, names, entries, grace, snrs, seeds, figs, limits, limited, summary)
    if robust:
        rob_md, rob_summary = report.robustness_section(
            a, results, names, entries, rsnrs, conds, figs, limits, limited,
            len([k for k in keys if k[2] in rsnrs and k[3] == ROBUST_SEED]), elapsed if not legacy else None,
            report.truth_window_text(windows, "truth window"))
        summary["robustness"] = rob_summary
    if legacy:
        if robust:
            md += rob_md
        md += report.latency_section(results, names, snrs, seeds, figs, summary)
        md += report.integration_section(results, names, summary)
        md += report.corpus_section()
        md += report.compute_cost()
    doc = a.out / "validation.md"
    sum_path = figs / "summary.json"
    if legacy:
        text = "\n".join(md) + "\n"
    else:
        old = doc.read_text() if doc.exists() else ""
        text = report.splice(old, "\n".join(rob_md) + "\n", "\n".join(md) + "\n")
        if sum_path.exists():
            prev = json.loads(sum_path.read_text())
            prev.update({"robustness": summary["robustness"], "fmus_robustness": fmus,
                         "limits": report.merge_limits(prev.get("limits", []), limits)})
            summary = prev
    doc.write_text(text)
    sum_path.write_text(json.dumps(summary, indent=1, default=float))
    print(text)
    print(f"validation: {cpu_h}; wrote {doc} and {figs}/", file=sys.stderr)
    return 0
