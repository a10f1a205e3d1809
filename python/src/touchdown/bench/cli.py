"""One step of scripts/bench (which runs them all, in order, on one machine):

    touchdown-bench identifier RUST_BENCH_BINARY OUT.json [--quick]
    touchdown-bench plant RUST_BENCH_BINARY OUT.json [--quick]
    touchdown-bench cosim TOUCHDOWN_COSIM_BINARY OUT.json [--quick]
    touchdown-bench study OUT.json [--quick]
    touchdown-bench fullrub OUT.json [--quick]
    touchdown-bench report RESULTS_DIR DOCS_DIR [--quick]

The first four measure and write their JSON file (`study` finds the FMUs and the Rust master
as the study engine does, through touchdown.paths); `report` writes DOCS_DIR/benchmarks.md and
its figures from a folder of those files.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from . import cosim, fullrub, identifier, plant, report, study

STEPS = {
    "identifier": (identifier.run, "the Rust identifier against the NumPy ports", "the orbit-id reference_compare bench binary"),
    "plant": (plant.run, "the Rust plant against the SciPy port", "the rotor-dynamics reference_compare bench binary"),
    "cosim": (cosim.run, "the co-simulation under three masters, and its memory", "the touchdown-cosim binary"),
}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="step", required=True)
    for name, (_, what, binary) in STEPS.items():
        q = sub.add_parser(name, help=what)
        q.add_argument("binary", help=binary)
        q.add_argument("out", type=Path, help="the JSON file of the results")
        q.add_argument("--quick", action="store_true", help="shorter signals and spans, fewer repetitions")
    q = sub.add_parser("study", help="study points through the Rust master and through fmpy")
    q.add_argument("out", type=Path, help="the JSON file of the results")
    q.add_argument("--quick", action="store_true", help=f"every {study.QUICK_EVERY}th point of the study only")
    q = sub.add_parser("fullrub", help="the plant alone under fmpy: full rub against pendulum and bouncing")
    q.add_argument("out", type=Path, help="the JSON file of the results")
    q.add_argument("--quick", action="store_true", help="one repetition instead of three")
    q = sub.add_parser("report", help="docs/benchmarks.md and its figures from the results")
    q.add_argument("results", type=Path, help="the folder of the JSON files, criterion's estimates and the load")
    q.add_argument("docs", type=Path, help="the folder of benchmarks.md (its figures go to benchmarks/ in it)")
    q.add_argument("--quick", action="store_true", help="the results are of a quick run")
    a = p.parse_args(argv)
    if a.step == "report":
        report.write(report.load(a.results, a.docs, a.quick), a.docs)
        return 0
    if a.step == "study":
        return study.run(a.out, a.quick)
    if a.step == "fullrub":
        return fullrub.run(a.out, a.quick)
    return STEPS[a.step][0](a.binary, a.out, a.quick)
