"""What-if studies of the coupled RotorTdb -> OrbitIdentifier system on Dask.

A study file (TOML) names a base scenario, the plant / identifier parameters to vary and how
(a full grid or a seeded Latin hypercube), the stop time, the step and the sensor noise. Every
point is a full coupled co-simulation (the loop of touchdown.cosim); each finished point is
appended to one tidy CSV table at once, keyed by a hash of its inputs, so a re-run resumes
with the points still missing and never recomputes or rewrites a finished one.

    scripts/sweep.py studies/friction_unbalance.toml                 # local cluster, all cores
    scripts/sweep.py studies/friction_unbalance.toml --workers 1
    scripts/sweep.py studies/friction_unbalance.toml --scheduler tcp://10.0.0.5:8786
    scripts/sweep.py studies/friction_unbalance.toml --list           # the points, nothing run
    scripts/sweep.py studies/friction_unbalance.toml --master fmpy    # through fmpy (cross-check)

Each point runs through the Rust co-simulation master (`touchdown-cosim serve`, one process
per Dask worker thread) unless `--master fmpy` asks for fmpy's loop; either keeps one RotorTdb
and one OrbitIdentifier instance per worker thread and reuses them through fmi2Reset between
points, and both give the same rows. A point that fails (a refused parameter, a failed
initialisation or step, a worker that died) is recorded with its error; the rest go on.
The FMUs (and the native master) are shipped to the workers by the client, so a remote
cluster needs only Python with scripts/requirements.txt and this package (python/), on
x86-64 Linux for the native master. See docs/studies.md for the study file
format and the table.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from .engine import run_study
from .runners import FmpyRunner, NativeRunner
from .spec import StudyError, load_study, tasks
from .table import fmt, read_table


MASTERS = {"native": NativeRunner, "fmpy": FmpyRunner}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("study", type=Path, help="study file (TOML)")
    p.add_argument("--workers", type=int, help="workers of the local cluster (default: all cores)")
    p.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://host:8786)")
    p.add_argument("--out", type=Path, help="results table (default: the study's output)")
    p.add_argument("--max-points", type=int, help="run at most this many of the missing points")
    p.add_argument("--list", action="store_true", help="print the points (and whether done); run nothing")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--master", choices=sorted(MASTERS), default="native",
                   help="co-simulation master of each point: native, the Rust master touchdown-cosim "
                        "(default), or fmpy, fmpy's loop (for cross-checks; the same rows)")
    p.add_argument("--plots", action="store_true",
                   help="draw the maps (scripts/sweep_plots.py, touchdown.plots.maps) beside the table at the end")
    a = p.parse_args(argv)
    if a.workers is not None and a.workers < 1:
        p.error("--workers must be at least 1")
    if a.workers and a.scheduler:
        p.error("--workers is for the local cluster; an existing cluster (--scheduler) has its own")
    try:
        study = load_study(a.study, a.out)
    except StudyError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2
    for w in study.warnings:
        print(f"sweep: warning: {w}", file=sys.stderr)
    if a.list:
        done = {r["point_id"] for r in read_table(study.output)} if study.output.exists() else set()
        print("\t".join(["point_id", "point", *study.param_columns, "done"]))
        for t in tasks(study):
            print("\t".join([t["point_id"], str(t["point"]), *(fmt(v) for v in t["varied"].values()),
                             "yes" if t["point_id"] in done else "no"]))
        return 0
    try:
        s = run_study(study, a.workers, a.scheduler, progress=not a.no_progress, max_points=a.max_points,
                      runner=MASTERS[a.master])
    except KeyboardInterrupt:
        print(f"\nsweep: interrupted; the finished points are in {study.output}: "
              f"run the same command again to resume", file=sys.stderr)
        return 130
    if s["computed"]:
        rate = s["computed"] / s["wall_time"] if s["wall_time"] else float("nan")
        print(f"  computed {s['computed']} points ({s['failed']} failed) in {s['wall_time']:.1f} s "
              f"on {s['workers']} worker(s): {rate:.2f} points/s; table {study.output}")
    else:
        print(f"  nothing to compute; table {study.output}")
    if a.plots:
        from ..plots import maps

        return maps.main([str(a.study), "--table", str(study.output)])
    return 0


