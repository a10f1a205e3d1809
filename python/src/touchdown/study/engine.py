"""Running a study: its points on Dask, every finished point appended to the table at once.

A point is one coupled run of the study's inputs, made by a *point runner* on a worker
(`run_point`), then scored into the table's result columns (`metrics`). The runner here is
`FmpyRunner`: fmpy's FMU2Slave, one RotorTdb and one OrbitIdentifier per worker thread,
reused through fmi2Reset from point to point (`FmuPlugin` hands them out). A point that fails
(a refused parameter, a failed initialisation or step, a worker that died) becomes a row with
its error; the rest go on. The FMUs travel from the client to the workers inside the plugin;
the workers import this installed package.
"""
from __future__ import annotations

import hashlib
import os
import socket
import sys
import threading
import time
from pathlib import Path

import numpy as np
from distributed.diagnostics.plugin import WorkerPlugin

from .. import scoring
from ..cosim import System
from ..paths import FMU_DIR, IDENTIFIER_FMU, PLANT_FMU
from .spec import Study, tasks
from .table import Table

PLANT_RECORD = ["orbit_truth", "contact_force", "tdb_temperature", "speed", "inner_race_speed"]
IDENT_RECORD = ["orbit_class", "ready"]


# --------------------------------------------------------------------------------------------
# Worker side


class FmpyRunner:
    """The fmpy point runner: a RotorTdb and an OrbitIdentifier instance, reused point after
    point through fmi2Reset; the FMUs' warnings and errors are kept for the table."""

    def __init__(self, fmus: dict[str, Path], tag: str, unzipdir: Path | None = None):
        self.log: list[str] = []
        self.system = System(fmu_dir=fmus[PLANT_FMU].parent, tag=tag, log=self.log, unzipdir=unzipdir)

    def run_point(self, inputs: dict) -> dict[str, np.ndarray]:
        """One coupled run of a point's inputs; the series `metrics` scores. Raises on an FMU
        failure."""
        stop, step = inputs["stop_time"], inputs["step"]
        s = self.system
        if s.used:
            s.reset()
        del self.log[:]
        s.start(stop, inputs["plant"], [inputs["identifier"]])
        ident = s.identifiers[0]
        tr = s.run(stop, step, record={s.plant: PLANT_RECORD, ident: IDENT_RECORD})
        s.terminate()
        return {"time": tr.time, **tr[s.plant], **tr[ident]}

    def messages(self) -> list[str]:
        """The FMUs' last log messages, for the error of a failed point."""
        return self.log[-3:]

    def recover(self):
        """After a failed point: back to a state the next point can start from (raises if the
        instances cannot be reset)."""
        self.system.reset()

    def free(self):
        self.system.free()


def metrics(cols: dict, warmup: float) -> dict:
    """The table's result columns from one run's time series."""
    t = cols["time"]
    truth, ident, ready = cols["orbit_truth"].astype(int), cols["orbit_class"].astype(int), cols["ready"]
    m = scoring.after(t, warmup)
    ts = scoring.shares(truth, m)
    ids = scoring.shares(ident, m)
    dominant = int(np.argmax(ts))
    row = {"truth_class": dominant, "ident_class": int(np.argmax(ids))}
    row.update({f"truth_share_{k}": float(ts[i]) for i, k in enumerate(scoring.CLASS_KEYS)})
    row.update({f"ident_share_{k}": float(ids[i]) for i, k in enumerate(scoring.CLASS_KEYS)})
    row.update(
        accuracy=scoring.accuracy(ident, truth, m),
        truth_onset=scoring.first_time(t, truth == dominant),
        latency=scoring.first_time(t, ready & (ident == dominant)),
        peak_contact_force=float(np.max(cols["contact_force"])),
        peak_tdb_temperature=float(np.max(cols["tdb_temperature"])),
        final_speed=float(cols["speed"][-1]),
        final_inner_race_speed=float(cols["inner_race_speed"][-1]),
        final_truth=int(truth[-1]),
        final_ident=int(ident[-1]),
    )
    return row


class FmuPlugin(WorkerPlugin):
    """Dask worker plugin: receives the FMUs' bytes, writes them into the worker's directory and
    hands each worker thread its own point runner (created on first use, freed at teardown).
    A runner is made as `runner(fmu_paths, tag, unzipdir)` and offers `run_point(inputs)`,
    `messages()`, `recover()` and `free()`, as `FmpyRunner` does."""

    idempotent = False

    def __init__(self, fmus: dict[str, bytes], key: str, runner=FmpyRunner):
        self.fmus = fmus
        self.key = key
        self.make_runner = runner

    def setup(self, worker):
        base = Path(getattr(worker, "local_directory", None) or os.getcwd()) / f"touchdown-fmus-{self.key}"
        base.mkdir(parents=True, exist_ok=True)
        self.base = base
        self.paths = {}
        for name, data in self.fmus.items():
            p = base / name
            if not p.exists() or p.stat().st_size != len(data):
                tmp = p.with_suffix(".part")
                tmp.write_bytes(data)
                tmp.replace(p)
            self.paths[name] = p
        name = getattr(worker, "name", None)
        self.worker_name = f"{socket.gethostname()}/{name if name is not None else os.getpid()}"
        self._local = threading.local()
        self._runners: list = []
        self._lock = threading.Lock()

    def runner(self):
        runner = getattr(self._local, "runner", None)
        if runner is None:
            tag = f"{self.worker_name}-{threading.get_ident()}"
            runner = self.make_runner(self.paths, tag, self.base / "instances")
            self._local.runner = runner
            with self._lock:
                self._runners.append(runner)
        return runner

    def drop(self):
        """Forgets this thread's runner after a failure it may not recover from."""
        runner = getattr(self._local, "runner", None)
        if runner is not None:
            self._local.runner = None
            with self._lock:
                self._runners.remove(runner)
            runner.free()

    def teardown(self, worker):
        for runner in list(self._runners):
            runner.free()
        self._runners.clear()


def run_task(task: dict, plugin_name: str) -> dict:
    """A Dask task: one point. Never raises; a failure becomes a row with status 'error'."""
    from distributed import get_worker

    t0 = time.perf_counter()
    row = {"point_id": task["point_id"], "point": task["point"], **task["varied"]}
    plugin = get_worker().plugins[plugin_name]
    row["worker"] = plugin.worker_name
    row["fmu_build"] = plugin.key
    runner = None
    try:
        runner = plugin.runner()
        series = runner.run_point(task["inputs"])
        row.update(metrics(series, task["inputs"]["warmup"]))
        row["status"] = "ok"
    except BaseException as e:  # noqa: BLE001 - the point is recorded, the study goes on
        if isinstance(e, KeyboardInterrupt):
            raise
        detail = "; ".join(runner.messages()) if runner is not None else ""
        row["status"] = "error"
        row["error"] = f"{type(e).__name__}: {e}" + (f" [{detail}]" if detail else "")
        if runner is not None:
            try:  # a runner that cannot recover is replaced by a new one on the next point
                runner.recover()
            except Exception:
                plugin.drop()
    row["sim_wall_time"] = time.perf_counter() - t0
    return row


# --------------------------------------------------------------------------------------------
# Client side


def _fmu_bytes() -> tuple[dict[str, bytes], str]:
    fmus = {}
    for name in (PLANT_FMU, IDENTIFIER_FMU):
        p = FMU_DIR / name
        if not p.exists():
            raise SystemExit(f"sweep: {p} not found; build the FMUs first (scripts/build-fmus)")
        fmus[name] = p.read_bytes()
    h = hashlib.sha256(b"".join(fmus.values())).hexdigest()[:12]
    return fmus, h


def _progress(total: int, initial: int, enabled: bool):
    """A tqdm bar on a terminal; elsewhere (a log file, CI) a line every tenth of the study."""
    if enabled and sys.stderr.isatty():
        from tqdm import tqdm

        return tqdm(total=total, initial=initial, unit="pt", smoothing=0.1, dynamic_ncols=True)

    class Lines:
        def __init__(self):
            self.n, self.note, self.every = initial, "", max(1, total // 10)

        def update(self, k=1):
            self.n += k
            if enabled and (self.n % self.every == 0 or self.n == total):
                print(f"  {self.n}/{total} points{self.note}", file=sys.stderr, flush=True)

        def set_postfix_str(self, s):
            self.note = f", {s}"

        def close(self):
            pass

    return Lines()


def run_study(study: Study, workers: int | None = None, scheduler: str | None = None,
              progress: bool = True, max_points: int | None = None, log=print, runner=FmpyRunner) -> dict:
    """Runs the points of `study` missing from its table, each with a `runner` (see FmuPlugin)
    on a worker. Returns counts and timings."""
    from distributed import Client, LocalCluster, as_completed

    all_tasks = tasks(study)
    table = Table(study.output, study.columns)
    if table.dropped_partial:
        log(f"sweep: dropped an unfinished last line of {study.output} (a write cut short)")
    known = {t["point_id"] for t in all_tasks}
    foreign = len(set(table.done) - known)
    missing = [t for t in all_tasks if t["point_id"] not in table.done]
    done_before = len(all_tasks) - len(missing)
    todo = missing[:max_points] if max_points is not None else missing
    log(f"sweep {study.name}: {len(all_tasks)} points ({study.method}), {done_before} already in "
        f"{study.output}, {len(todo)} to run" + (f"; {foreign} rows of other settings kept" if foreign else ""))
    summary = {"points": len(all_tasks), "already_done": done_before, "computed": 0, "failed": 0,
               "wall_time": 0.0, "workers": 0}
    if not todo:
        table.close()
        return summary

    cluster = None
    t_start = time.perf_counter()
    try:
        if scheduler:
            client = Client(scheduler)
        else:
            n = workers or (len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                            else os.cpu_count() or 1)
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        try:
            fmus, key = _fmu_bytes()
            others = sum(1 for r in table.done.values() if r.get("fmu_build") not in (None, key))
            if others:
                log(f"  note: {others} finished rows were computed with another build of the FMUs "
                    f"(column fmu_build); this build is {key}")
            plugin_name = f"touchdown-fmus-{key}"
            client.register_plugin(FmuPlugin(fmus, key, runner), name=plugin_name)
            nworkers = len(client.scheduler_info().get("workers", {}))
            summary["workers"] = nworkers
            log(f"  on {nworkers} worker(s) at {client.scheduler.address}"
                + ("" if nworkers else ": waiting for workers to join"))
            futures = [client.submit(run_task, t, plugin_name, pure=False, key=f"point-{t['point_id']}")
                       for t in todo]
            by_key = {f.key: t for f, t in zip(futures, todo)}
            bar = _progress(len(all_tasks), done_before, progress)
            t_first = time.perf_counter()
            try:
                for fut in as_completed(futures):
                    t = by_key[fut.key]
                    try:
                        row = fut.result()
                    except Exception as e:  # a worker died, the task was lost, ...
                        row = {"point_id": t["point_id"], "point": t["point"], **t["varied"],
                               "status": "error", "error": f"{type(e).__name__}: {e}", "fmu_build": key}
                    table.append(row)
                    summary["computed"] += 1
                    if row.get("status") != "ok":
                        summary["failed"] += 1
                        bar.set_postfix_str(f"{summary['failed']} failed")
                    bar.update(1)
                    fut.release()
            finally:
                bar.close()
            summary["wall_time"] = time.perf_counter() - t_first
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()
        table.close()
    summary["total_time"] = time.perf_counter() - t_start
    return summary


