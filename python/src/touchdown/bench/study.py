"""Study throughput: the points of the example study through the Rust master and through fmpy.

    touchdown-bench study OUT.json [--quick]

The points of studies/friction_unbalance.toml (all 320; every 8th in the quick mode, which on
its 20 x 16 grid, unbalance varying fastest, keeps only two of the 16 unbalances and none of the
full rub points, so the quick rates are not the study's), each resolved and scored as the study
engine does (touchdown.study.spec.tasks, runners.point_result), run one after another in this
process, without Dask, first through `NativeRunner` (one long-lived `touchdown-cosim serve`
process, the FMU pair reset between points) and then through `FmpyRunner` (the FMUs loaded into
this process), on the same points. Each runner first runs the first point once, untimed (the
first use of the instances).

Time per point and in total: wall time (`time.perf_counter`) and CPU time, which is this
process's `time.process_time()` (the Python side, and under fmpy the FMUs too) plus, for the
native master, the serve process's utime + stime read from `/proc/<pid>/stat` before and
after each point while it waits for the next request. `resource.getrusage(RUSAGE_CHILDREN)`
would count the child only once it has exited and been waited for, with its start (opening
the FMUs, instantiation) and any other child of this process in it; it is kept as a cross-check
(`child_rusage_cpu_s`, the whole life of the serve process). Points per CPU second is the rate
a free core would give; points per wall second is what this run got on the shared machine.

The two masters' rows are compared point by point: the class columns exactly, and every
result column as the study table writes it (10 significant digits).
"""
from __future__ import annotations

import json
import os
import resource
import time
from pathlib import Path

from ..paths import FMU_DIR, IDENTIFIER_FMU, MASTER, MASTER_BINARY, PLANT_FMU, ROOT
from ..scoring import CLASS_NAMES
from ..study.runners import FmpyRunner, NativeRunner, point_result
from ..study.spec import RESULT_COLUMNS, load_study, tasks
from ..study.table import fmt

STUDY = "studies/friction_unbalance.toml"
QUICK_EVERY = 8
CLASS_COLUMNS = ["truth_class", "ident_class", "final_truth", "final_ident"]
TICK = os.sysconf("SC_CLK_TCK")


def child_cpu_s(pid: int) -> float:
    """utime + stime of a running process [s], from /proc/<pid>/stat (clock ticks)."""
    text = Path(f"/proc/{pid}/stat").read_text()
    # The fields after the command name (which may hold spaces and parentheses): state is the
    # first, utime the 12th and stime the 13th.
    rest = text[text.rindex(")") + 2:].split()
    return (int(rest[11]) + int(rest[12])) / TICK


def run_points(runner, todo: list[dict], child_pid: int | None) -> tuple[list[dict], list[dict]]:
    """Every task of `todo` through `runner`, scored as the study engine scores it; the rows
    and per point its wall and CPU time (this process, and the child `child_pid` if any)."""
    rows, times = [], []
    child = (lambda: child_cpu_s(child_pid)) if child_pid else (lambda: 0.0)
    for t in todo:
        w0, c0, k0 = time.perf_counter(), time.process_time(), child()
        fields, usable = point_result(runner, t["inputs"])
        if not usable:
            raise RuntimeError(f"point {t['point']}: the runner could not recover after: {fields['error']}")
        row = {"point_id": t["point_id"], "point": t["point"], **fields}
        w1, c1, k1 = time.perf_counter(), time.process_time(), child()
        rows.append(row)
        times.append({"wall_s": w1 - w0, "own_cpu_s": c1 - c0, "child_cpu_s": k1 - k0})
    return rows, times


def totals(rows: list[dict], times: list[dict], classes: list[int | None]) -> dict:
    """Points, seconds and points per second, in all and per truth class of the point
    (`classes`, one per row: the same grouping for both masters)."""

    def rate(sel: list[int]) -> dict:
        wall = sum(times[i]["wall_s"] for i in sel)
        own = sum(times[i]["own_cpu_s"] for i in sel)
        child = sum(times[i]["child_cpu_s"] for i in sel)
        cpu = own + child
        return {"points": len(sel), "wall_s": wall, "cpu_s": cpu, "own_cpu_s": own, "child_cpu_s": child,
                "points_per_wall_s": len(sel) / wall if wall else None,
                "points_per_cpu_s": len(sel) / cpu if cpu else None}

    out = rate(list(range(len(rows))))
    out["failed"] = sum(r["status"] != "ok" for r in rows)
    by_class = {}
    for code, name in CLASS_NAMES.items():
        sel = [i for i, c in enumerate(classes) if c == code]
        if sel:
            by_class[name] = rate(sel)
    out["by_truth_class"] = by_class
    return out


def agreement(native: list[dict], fmpy: list[dict]) -> dict:
    """How many points the two masters' rows agree on: the classes exactly; every result
    column as the table writes it."""
    same_classes = same_rows = 0
    differ = []
    for a, b in zip(native, fmpy, strict=True):
        if a["status"] != "ok" or b["status"] != "ok":
            ok = a["status"] == b["status"]
            same_classes += ok
            same_rows += ok
            continue
        if all(a[c] == b[c] for c in CLASS_COLUMNS):
            same_classes += 1
        else:
            differ.append({"point": a["point"], **{f"native_{c}": a[c] for c in CLASS_COLUMNS},
                           **{f"fmpy_{c}": b[c] for c in CLASS_COLUMNS}})
        same_rows += all(fmt(a[c], exact=False) == fmt(b[c], exact=False) for c in RESULT_COLUMNS)
    return {"points": len(native), "same_classes": same_classes, "same_rows": same_rows,
            "class_columns": CLASS_COLUMNS, "differing": differ[:20]}


def run(out_path: Path, quick: bool) -> int:
    study = load_study(ROOT / STUDY)
    every = QUICK_EVERY if quick else 1
    all_tasks = tasks(study)
    todo = all_tasks[::every]
    files = {PLANT_FMU: FMU_DIR / PLANT_FMU, IDENTIFIER_FMU: FMU_DIR / IDENTIFIER_FMU, MASTER_BINARY: MASTER}
    rows, times, results = {}, {}, {}

    def through(make, points, native: bool):
        """The points through a new runner (its first point once, untimed), then freed."""
        runner = make(files, "bench")
        try:
            pid = runner.proc.pid if native else None
            run_points(runner, points[:1], pid)
            return run_points(runner, points, pid)
        finally:
            runner.free()

    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    rows["native"], times["native"] = through(NativeRunner, todo, True)
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    # The same points with every plant step explicit (implicit_slip false): the integration
    # before the slip's implicit steps, as the baseline of the native rate (its own process).
    explicit = [{**t, "inputs": {**t["inputs"], "plant": {**t["inputs"]["plant"], "implicit_slip": False}}}
                for t in todo]
    rows["explicit"], times["explicit"] = through(NativeRunner, explicit, True)
    rows["fmpy"], times["fmpy"] = through(FmpyRunner, todo, False)
    classes = [r.get("truth_class") for r in rows["native"]]
    for master in ("native", "fmpy", "explicit"):
        results[master] = totals(rows[master], times[master], classes)
        print(f"study: {master} master, {len(todo)} points in {results[master]['wall_s']:.1f} s wall, "
              f"{results[master]['cpu_s']:.1f} s CPU ({results[master]['failed']} failed)", flush=True)
    results["native"]["child_rusage_cpu_s"] = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)

    n, f = results["native"], results["fmpy"]
    ratios = {"per_cpu_s": n["points_per_cpu_s"] / f["points_per_cpu_s"],
              "per_wall_s": n["points_per_wall_s"] / f["points_per_wall_s"],
              "by_truth_class": {k: n["by_truth_class"][k]["points_per_cpu_s"] / v["points_per_cpu_s"]
                                 for k, v in f["by_truth_class"].items() if k in n["by_truth_class"]}}
    e = results["explicit"]
    ratios["native_over_explicit_per_cpu_s"] = n["points_per_cpu_s"] / e["points_per_cpu_s"]
    out = {"study": STUDY, "points_in_study": len(all_tasks), "every": every, "points": len(todo),
           "stop_time": study.stop_time, "step": study.step, "native": n, "fmpy": f, "explicit": e,
           "ratio": ratios, "explicit_agreement": agreement(rows["native"], rows["explicit"]),
           "agreement": agreement(rows["native"], rows["fmpy"]),
           "fmpy_version": __import__("fmpy").__version__}
    out_path.write_text(json.dumps(out, indent=1))
    return 0
